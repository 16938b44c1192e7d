# Copyright 2026 The swarm_route Authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""The ray-caster: beams, hits, misses, peers as discs, noise and dropouts."""

import math

from hypothesis import example, given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
from swarm_route_core.world.geometry import Rectangle
from swarm_route_core.world.raycast import (beam_angles, cast, directions, disc_entries,
                                            disc_ranges, NOISE_BOUND_SIGMAS,
                                            rectangle_entries, Sensor, sensor_generator)
from swarm_route_core.world.visibility import rectangle_bounds

WALL = Rectangle(0, 1.0, -1.0, 2.0, 1.0)   # right of the origin, facing it at x = 1


def _beam(sensor, angle):
    # The index of the beam pointing nearest ``angle`` [rad] at heading 0.
    angles = beam_angles(sensor.angle_min, sensor.angle_increment, sensor.beams)
    return int(np.argmin(np.abs(np.angle(np.exp(1j * (angles - angle))))))


def test_a_full_circle_starts_behind_the_robot_and_never_repeats_a_beam():
    sensor = Sensor(beams=4)
    assert sensor.angle_min == float(np.float32(-math.pi))
    assert sensor.angle_increment == float(np.float32(math.pi / 2))
    angles = beam_angles(sensor.angle_min, sensor.angle_increment, 4)
    assert angles[-1] < math.pi   # the last beam is not the first one again


def test_a_narrower_field_of_view_spans_it_end_to_end():
    sensor = Sensor(beams=3, fov_deg=90.0)
    assert sensor.angle_min == float(np.float32(-math.pi / 4))
    assert sensor.angle_increment == float(np.float32(math.pi / 4))


def test_the_beam_facing_a_wall_measures_the_distance_to_it_and_the_others_miss():
    sensor = Sensor(beams=4, range_max=5.0)
    scan = cast(sensor, (0.0, 0.0, 0.0), [WALL])
    assert scan.ranges.dtype == np.float32
    ahead = _beam(sensor, 0.0)
    assert scan.ranges[ahead] == np.float32(1.0)
    assert np.isposinf(np.delete(scan.ranges, ahead)).all()   # misses are +inf (REP 117)


def test_beyond_range_max_is_a_miss():
    scan = cast(Sensor(beams=4, range_max=0.99), (0.0, 0.0, 0.0), [WALL])
    assert np.isposinf(scan.ranges).all()


def test_the_heading_turns_the_beams():
    sensor = Sensor(beams=4, range_max=5.0)
    scan = cast(sensor, (0.0, 0.0, math.pi / 2), [Rectangle(0, -1.0, 1.5, 1.0, 2.0)])
    assert scan.ranges[_beam(sensor, 0.0)] == pytest.approx(1.5, abs=1e-6)


def test_a_beam_running_along_an_edge_meets_nothing():
    # The beam at angle 0 runs along y = 0, the bottom edge: the boundary is free space.
    scan = cast(Sensor(beams=4, range_max=5.0), (0.0, 0.0, 0.0), [Rectangle(0, 1, 0, 2, 1)])
    assert np.isposinf(scan.ranges[_beam(Sensor(beams=4), 0.0)])


def test_a_peer_is_a_disc_of_the_robot_radius_and_a_point_robot_is_invisible():
    sensor = Sensor(beams=4, range_max=5.0)
    up = _beam(sensor, math.pi / 2)
    scan = cast(sensor, (0.0, 0.0, 0.0), [], peers=[(0.0, 1.0)], robot_radius=0.25)
    assert scan.ranges[up] == pytest.approx(0.75, abs=1e-6)
    assert np.isposinf(cast(sensor, (0.0, 0.0, 0.0), [], peers=[(0.0, 1.0)]).ranges).all()


def test_the_nearest_of_several_things_on_a_beam_is_what_it_measures():
    sensor = Sensor(beams=4, range_max=5.0)
    far = Rectangle(1, 3.0, -1.0, 4.0, 1.0)
    scan = cast(sensor, (0.0, 0.0, 0.0), [far, WALL], peers=[(1.5, 5.0)], robot_radius=0.2)
    assert scan.ranges[_beam(sensor, 0.0)] == np.float32(1.0)


def test_from_inside_an_obstacle_the_range_is_zero():
    scan = cast(Sensor(beams=8), (1.5, 0.0, 0.0), [WALL])
    assert (scan.ranges == 0.0).all()


def test_noise_stays_within_three_sigma_and_repeats_from_the_same_stream():
    sensor = Sensor(beams=360, range_max=5.0, noise_sigma=0.05)
    clean = cast(Sensor(beams=360, range_max=5.0), (0.0, 0.0, 0.0), [WALL]).ranges
    first = cast(sensor, (0.0, 0.0, 0.0), [WALL], rng=sensor_generator(1, 0)).ranges
    again = cast(sensor, (0.0, 0.0, 0.0), [WALL], rng=sensor_generator(1, 0)).ranges
    other = cast(sensor, (0.0, 0.0, 0.0), [WALL], rng=sensor_generator(1, 1)).ranges
    np.testing.assert_array_equal(first, again)
    assert not np.array_equal(first, other)
    hit = np.isfinite(clean)
    assert hit.sum() > 40
    np.testing.assert_array_equal(np.isfinite(first), hit)   # a miss stays a miss
    error = np.abs(first[hit].astype(float) - clean[hit].astype(float))
    assert error.max() <= NOISE_BOUND_SIGMAS * 0.05 + 1e-6 and error.max() > 0.05


# A room about the origin: walls 1 unit off on every side, so every beam hits one.
ROOM = [Rectangle(0, 1.0, -2.0, 2.0, 2.0), Rectangle(1, -2.0, -2.0, -1.0, 2.0),
        Rectangle(2, -1.0, 1.0, 1.0, 2.0), Rectangle(3, -1.0, -2.0, 1.0, -1.0)]


def test_the_noise_is_cut_at_three_sigma_not_merely_mostly_within_it():
    # 3600 beams draw 3600 Gaussians: some beyond three sigma (a share of 0.27 %), each cut
    # to the bound itself, so the largest error is the bound (to float32's rounding).
    sensor = Sensor(beams=3600, range_max=5.0, noise_sigma=0.05)
    clean = cast(Sensor(beams=3600, range_max=5.0), (0.0, 0.0, 0.0), ROOM).ranges
    noisy = cast(sensor, (0.0, 0.0, 0.0), ROOM, rng=sensor_generator(1, 0)).ranges
    assert np.isfinite(clean).all() and np.isfinite(noisy).all()
    error = np.abs(noisy.astype(float) - clean.astype(float))
    assert error.max() == pytest.approx(NOISE_BOUND_SIGMAS * 0.05, abs=1e-6)
    assert (error > NOISE_BOUND_SIGMAS * 0.05 - 1e-6).sum() > 2   # more than one beam cut


def test_noise_never_makes_a_range_negative():
    # A wall 0.01 off, noise of 0.05: about 40 % of the beams facing it would read below 0;
    # they read 0 (the laser itself) instead.
    near = Rectangle(0, 0.01, -1.0, 1.0, 1.0)
    sensor = Sensor(beams=360, range_max=5.0, noise_sigma=0.05)
    ranges = cast(sensor, (0.0, 0.0, 0.0), [near], rng=sensor_generator(3, 0)).ranges
    facing = ranges[_beam(sensor, -0.1):_beam(sensor, 0.1) + 1]
    assert (ranges[np.isfinite(ranges)] >= 0.0).all()
    assert (facing == 0.0).sum() > 2 and (facing > 0.0).sum() > 2


def test_dropouts_are_nan_in_their_share_and_take_the_same_draws_hit_or_miss():
    sensor = Sensor(beams=3600, range_max=5.0, dropout=0.05)
    ranges = cast(sensor, (0.0, 0.0, 0.0), [WALL], rng=sensor_generator(2, 0)).ranges
    assert 0.03 < np.isnan(ranges).mean() < 0.07
    rng = sensor_generator(2, 0)
    cast(sensor, (0.0, 0.0, 0.0), [WALL], rng=rng)
    empty = sensor_generator(2, 0)
    cast(sensor, (0.0, 0.0, 0.0), [], rng=empty)
    assert rng.random() == empty.random()


def test_noise_without_a_generator_is_refused():
    with pytest.raises(ValueError, match='generator'):
        cast(Sensor(noise_sigma=0.1), (0.0, 0.0, 0.0), [WALL])


@pytest.mark.parametrize('values, key', [
    ({'beams': 0}, 'sensor.beams'), ({'beams': 2.5}, 'sensor.beams'),
    ({'beams': True}, 'sensor.beams'), ({'fov_deg': 0.0}, 'sensor.fov_deg'),
    ({'fov_deg': 400.0}, 'sensor.fov_deg'), ({'fov_deg': 90.0, 'beams': 1}, 'sensor.beams'),
    ({'range_max': -1.0}, 'sensor.range_max'), ({'range_max': math.inf}, 'sensor.range_max'),
    ({'noise_sigma': -0.1}, 'sensor.noise_sigma'), ({'noise_sigma': math.nan},
                                                    'sensor.noise_sigma'),
    ({'dropout': 1.0}, 'sensor.dropout'), ({'dropout': -0.5}, 'sensor.dropout'),
])
def test_a_sensor_that_cannot_scan_is_refused_naming_the_key(values, key):
    with pytest.raises(ValueError, match=key.replace('.', r'\.')):
        Sensor(**values)


coordinate = st.floats(-5.0, 5.0, allow_nan=False)


@st.composite
def rectangles(draw):
    x, y = draw(coordinate), draw(coordinate)
    w, h = draw(st.floats(0.05, 3.0)), draw(st.floats(0.05, 3.0))
    return Rectangle(draw(st.integers(0, 99)), x, y, x + w, y + h)


@settings(max_examples=150, deadline=None)
@given(st.lists(rectangles(), min_size=1, max_size=5), coordinate, coordinate,
       st.floats(-math.pi, math.pi))
def test_every_range_is_the_first_entry_along_its_beam(obstacles, x, y, heading):
    # Against the scalar Liang-Barsky of Rectangle.entry_fraction along each whole beam.
    if any(rect.contains((x, y)) for rect in obstacles):
        return
    sensor = Sensor(beams=36, range_max=6.0)
    scan = cast(sensor, (x, y, heading), obstacles)
    angles = beam_angles(sensor.angle_min, sensor.angle_increment, sensor.beams) + heading
    for angle, measured in zip(angles, scan.ranges.astype(float)):
        end = (x + 6.0 * math.cos(angle), y + 6.0 * math.sin(angle))
        entries = [rect.entry_fraction((x, y), end) for rect in obstacles]
        entries = [6.0 * t for t in entries if t is not None]
        expected = min(entries, default=math.inf)
        if math.isinf(expected):
            assert math.isinf(measured)
        else:
            assert measured == pytest.approx(expected, rel=1e-6, abs=1e-6)


def test_a_beam_through_a_corner_meets_only_the_interior():
    # Rectangles with a corner exactly on a beam, on each of its four sides: the beam
    # touches the corner, or runs through, and rounding decides by a hair (the corner
    # grazed by 1e-22 that hypothesis once found; random rectangles almost never do this).
    # The boundary is free space: a piece of a beam counts only if its middle is inside.
    rng = np.random.default_rng(5)
    sensor = Sensor(beams=36, range_max=6.0)
    angles = beam_angles(sensor.angle_min, sensor.angle_increment, sensor.beams)
    pieces = 0
    for _ in range(150):
        x, y = (round(float(v), 2) for v in rng.uniform(-3.0, 3.0, 2))
        heading = float(rng.uniform(-math.pi, math.pi))
        angle = float(angles[int(rng.integers(sensor.beams))]) + heading
        gap = float(rng.uniform(0.5, 4.0))
        cx, cy = x + gap * math.cos(angle), y + gap * math.sin(angle)
        w, h = float(rng.uniform(0.1, 2.0)), float(rng.uniform(0.1, 2.0))
        rects = [Rectangle(0, cx, cy, cx + w, cy + h), Rectangle(1, cx - w, cy - h, cx, cy),
                 Rectangle(2, cx - w, cy, cx, cy + h), Rectangle(3, cx, cy - h, cx + w, cy)]
        cos, sin = directions(sensor, heading)
        enter, leave = rectangle_entries((x, y), cos, sin, rectangle_bounds(rects))
        for beam, rect in zip(*np.nonzero(np.isfinite(enter))):
            middle = 0.5 * (enter[beam, rect] + leave[beam, rect])
            assert rects[rect].contains((x + middle * cos[beam], y + middle * sin[beam]))
            pieces += 1
    assert pieces > 300   # the beams that run through are met


@settings(max_examples=400, deadline=None)
@example(peers=[(0.0, -1.0)], x=0.0, y=0.0, heading=1.0, fov=270.0, beams=7, radius=0.5)
@example(peers=[(-1.0, 0.05)], x=0.0, y=0.0, heading=0.0, fov=359.0, beams=359, radius=0.3)
@given(st.lists(st.tuples(coordinate, coordinate), min_size=1, max_size=8), coordinate,
       coordinate, st.floats(-math.pi, math.pi),
       st.sampled_from([360.0, 359.0, 270.0, 90.0]),
       st.sampled_from([7, 90, 360]), st.floats(0.01, 0.5))
def test_the_discs_windowed_ranges_are_every_beams_own_to_the_bit(
        peers, x, y, heading, fov, beams, radius):
    sensor = Sensor(beams=beams, fov_deg=fov, range_max=20.0)
    cos, sin = directions(sensor, heading)
    centres = np.asarray(peers, dtype=float)
    every = disc_entries((x, y), cos, sin, centres, radius).min(axis=1)
    np.testing.assert_array_equal(disc_ranges(sensor, (x, y, heading), cos, sin, centres,
                                              radius), every)


def test_discs_tangent_to_a_beam_are_windowed_to_the_bit():
    # A peer's disc just touching a beam (centre off the beam by asin(r / d), a hair either
    # way) is where the window's beam-wide margin matters, at the seam of a full circle
    # above all: random peers almost never land there.
    rng = np.random.default_rng(35)
    for _ in range(3000):
        beams = int(rng.choice([7, 36, 90, 360]))
        sensor = Sensor(beams=beams, fov_deg=float(rng.choice([360.0, 359.0, 270.0, 90.0])),
                        range_max=20.0)
        heading, radius = float(rng.uniform(-math.pi, math.pi)), float(rng.uniform(0.01, 0.5))
        gap = float(rng.uniform(1.01 * radius, 5.0))
        side = float(rng.choice([-1.0, 1.0])) * (1.0 + float(rng.uniform(-1e-9, 1e-9)))
        angle = (sensor.angle_min + int(rng.integers(beams)) * sensor.angle_increment + heading
                 + side * math.asin(radius / gap))
        centres = np.array([[gap * math.cos(angle), gap * math.sin(angle)]])
        cos, sin = directions(sensor, heading)
        np.testing.assert_array_equal(
            disc_ranges(sensor, (0.0, 0.0, heading), cos, sin, centres, radius),
            disc_entries((0.0, 0.0), cos, sin, centres, radius).min(axis=1))


def test_a_peer_whose_centre_lies_beyond_range_but_its_disc_within_is_seen():
    sensor = Sensor(beams=360, range_max=2.0)
    scan = cast(sensor, (0.0, 0.0, 0.0), [], peers=[(2.1, 0.0)], robot_radius=0.2)
    assert scan.ranges[_beam(sensor, 0.0)] == pytest.approx(1.9, abs=1e-6)
    assert np.isinf(scan.ranges[_beam(sensor, math.pi / 2)])
