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

"""Perception: hits, peers, segments, estimates, merges and the belief."""

import math
import random

from hypothesis import example, given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
from swarm_route_core.sense.perception import (ESTIMATE_ID_BLOCK, hit_points, LINK_DISTANCE,
                                               off_peers, Perception, segments, uncovered)
from swarm_route_core.world.geometry import Rectangle
from swarm_route_core.world.raycast import (cast, NOISE_BOUND_SIGMAS, Scan, Sensor,
                                            sensor_generator)

SENSOR = Sensor(beams=360, range_max=2.0)
SQUARE = Rectangle(0, 5.0, 5.0, 7.0, 7.0)


def _scan(ranges, increment=2.0 * math.pi / 4, angle_min=-math.pi, range_max=5.0):
    return Scan(angle_min, increment, range_max, np.asarray(ranges, dtype=np.float32))


def _contains(rect, point, slack=1e-9):
    x, y = point
    return (rect.min_x - slack <= x <= rect.max_x + slack
            and rect.min_y - slack <= y <= rect.max_y + slack)


def _within(estimate, truth, margin):
    return (estimate.min_x >= truth.min_x - margin and estimate.min_y >= truth.min_y - margin
            and estimate.max_x <= truth.max_x + margin
            and estimate.max_y <= truth.max_y + margin)


def test_hits_are_the_finite_ranges_in_the_world_frame():
    # Four beams at -pi, -pi/2, 0, pi/2; the robot at (1, 2) facing +y.
    scan = _scan([1.0, math.inf, math.nan, 2.0])
    hits = hit_points(scan, (1.0, 2.0, math.pi / 2))
    assert hits.beams.tolist() == [0, 3]
    np.testing.assert_allclose(hits.points, [[1.0, 1.0], [-1.0, 2.0]], atol=1e-6)
    assert hits.ranges.tolist() == [1.0, 2.0]


def test_readings_outside_the_range_limits_are_no_hits():
    scan = Scan(-math.pi, math.pi / 2, 3.0, np.array([0.05, 3.5, 1.0, 2.0], np.float32), 0.1)
    assert hit_points(scan, (0.0, 0.0, 0.0)).beams.tolist() == [2, 3]


def test_a_scan_of_misses_and_dropouts_makes_no_estimate():
    scan = _scan([math.inf, math.nan, math.inf, math.nan])
    assert Perception(0).perceive(scan, (0.0, 0.0, 0.0)) == []


def test_hits_on_a_peer_are_dropped_but_an_obstacle_beside_it_is_kept():
    pose = (4.0, 6.0, 0.0)
    peer = (4.0, 5.0)
    scan = cast(SENSOR, pose, [SQUARE], peers=[peer], robot_radius=0.15)
    hits = hit_points(scan, pose)
    kept = off_peers(hits, [peer], 0.15, 0.0)
    assert 0 < len(kept) < len(hits)
    assert (np.hypot(*(kept.points - peer).T) > 0.15).all()
    alone = cast(SENSOR, pose, [], peers=[peer], robot_radius=0.15)
    assert Perception(0).perceive(alone, pose, [peer], 0.15) == []
    estimates = Perception(0).perceive(scan, pose, [peer], 0.15)
    assert estimates and all(_within(e, SQUARE, 2.0 * SENSOR.angle_increment)
                             for e in estimates)


def test_segments_break_where_successive_hits_lie_apart_and_join_across_the_seam():
    # Hits at beams 0, 1 close together, 2 far away, 3 close to 0 again (full circle).
    scan = _scan([1.0, 1.0, 4.0, 1.0], increment=0.1, angle_min=0.0)
    hits = hit_points(scan, (0.0, 0.0, 0.0))
    assert [p.tolist() for p in segments(hits, 0.3, False)] == [[0, 1], [2], [3]]
    assert [p.tolist() for p in segments(hits, 0.35, True)] == [[3, 0, 1], [2]]


def test_one_face_seen_makes_one_estimate_holding_its_hits_inside_the_grown_square():
    pose = (4.0, 6.0, 0.0)
    scan = cast(SENSOR, pose, [SQUARE])
    hits = hit_points(scan, pose)
    [estimate] = Perception(3).perceive(scan, pose)
    assert estimate.id == 3 * ESTIMATE_ID_BLOCK
    assert all(_contains(estimate, p) for p in hits.points)
    spacing = hits.ranges.max() * SENSOR.angle_increment
    assert _within(estimate, SQUARE, spacing + 1e-9)
    # The face at x = 5 only: the estimate is a slab no thicker than two beam spacings.
    assert estimate.max_x - estimate.min_x <= 2.0 * spacing + 1e-9


def test_a_corner_seen_from_outside_is_covered():
    pose = (4.0, 4.0, 0.0)
    [estimate] = Perception(0).perceive(cast(SENSOR, pose, [SQUARE]), pose)
    assert estimate.contains((5.0, 5.0)) or _contains(estimate, (5.0, 5.0))
    assert estimate.min_x < 5.0 < estimate.max_x and estimate.min_y < 5.0 < estimate.max_y


def test_abutting_walls_seen_from_their_inner_corner_never_fill_the_space_between():
    # A U's closed end from inside: the estimates keep to the walls, not the free corner.
    walls = [Rectangle(0, 8.0, 13.0, 14.0, 13.6), Rectangle(2, 13.4, 7.0, 14.0, 13.0)]
    pose = (12.6, 12.2, 0.3)
    estimates = Perception(1).perceive(cast(SENSOR, pose, walls), pose)
    assert estimates
    for point in [(12.9, 12.5), (13.2, 12.8), (12.5, 12.0)]:
        assert not any(e.contains(point) for e in estimates)
    margin = SENSOR.range_max * SENSOR.angle_increment + 1e-9
    assert all(any(_within(e, wall, margin) for wall in walls) or _within(
        e, Rectangle(9, 13.4, 13.0, 14.0, 13.6), margin) for e in estimates)


def test_a_second_look_merges_with_the_belief_into_a_new_estimate_that_covers_it():
    perception = Perception(2)
    wall = Rectangle(0, 5.0, 0.0, 6.0, 10.0)
    first_pose, second_pose = (4.0, 3.0, 0.0), (4.0, 4.5, 0.0)
    first = perception.perceive(cast(SENSOR, first_pose, [wall]), first_pose)
    second = perception.perceive(cast(SENSOR, second_pose, [wall]), second_pose,
                                 belief=first)
    assert [e.id for e in first] == [2 * ESTIMATE_ID_BLOCK]
    assert [e.id for e in second] == [2 * ESTIMATE_ID_BLOCK + 1]
    assert uncovered(first + second) == second
    assert second[0].min_y == first[0].min_y and second[0].max_y > first[0].max_y + 1.0
    # Nothing new from where it already looked: no estimate at all.
    assert perception.perceive(cast(SENSOR, first_pose, [wall]), first_pose,
                               belief=second) == []


def test_perception_is_deterministic():
    pose = (4.2, 4.1, 0.7)
    sensor = Sensor(noise_sigma=0.02, dropout=0.05)
    runs = [Perception(0, 0.02).perceive(
        cast(sensor, pose, [SQUARE], rng=sensor_generator(5, 0)), pose) for _ in range(2)]
    assert runs[0] == runs[1] and runs[0]


def test_uncovered_keeps_what_no_other_covers_the_lower_id_of_equals_in_any_order():
    big = Rectangle(7, 0.0, 0.0, 2.0, 2.0)
    inside = Rectangle(3, 0.5, 0.5, 1.0, 1.0)
    twin = Rectangle(9, 0.0, 0.0, 2.0, 2.0)
    apart = Rectangle(12, 3.0, 0.0, 4.0, 1.0)
    overlapping = Rectangle(1, 1.5, 1.5, 3.0, 3.0)
    rects = [big, inside, twin, apart, overlapping]
    for seed in range(5):
        random.Random(seed).shuffle(rects)
        assert uncovered(rects) == [overlapping, big, apart]


@pytest.mark.parametrize('scan, problem', [
    (Scan(-math.pi, 0.0, 2.0, np.ones(4, np.float32)), 'angle_increment'),
    (Scan(math.nan, 0.1, 2.0, np.ones(4, np.float32)), 'angle_min'),
    (Scan(-math.pi, 0.1, -1.0, np.ones(4, np.float32)), 'range_max'),
    (Scan(-math.pi, 0.1, 2.0, np.ones(0, np.float32)), 'ranges'),
    (Scan(-math.pi, 0.1, 2.0, np.ones(100, np.float32)), 'full turn'),
])
def test_a_malformed_scan_is_refused(scan, problem):
    with pytest.raises(ValueError, match=problem):
        Perception(0).perceive(scan, (0.0, 0.0, 0.0))


def test_bad_perception_parameters_are_refused():
    for kwargs, problem in (({'robot_id': -1}, 'robot id'), ({'robot_id': 5000}, 'robot id'),
                            ({'robot_id': 0, 'noise_sigma': -1.0}, 'noise_sigma'),
                            ({'robot_id': 0, 'link': 0.0}, 'link')):
        with pytest.raises(ValueError, match=problem):
            Perception(**kwargs)


# Rectangles far enough apart that no link joins two of them, even with noise.
SEPARATION = LINK_DISTANCE + 2 * NOISE_BOUND_SIGMAS * 0.05 + 0.05


@st.composite
def worlds(draw):
    rects = []
    for index in range(draw(st.integers(1, 4))):
        x, y = draw(st.floats(0.0, 6.0)), draw(st.floats(0.0, 6.0))
        rect = Rectangle(index, x, y, x + draw(st.floats(0.1, 2.5)),
                         y + draw(st.floats(0.1, 2.5)))
        if not any(rect.inflated(SEPARATION / 2).overlaps(r.inflated(SEPARATION / 2))
                   for r in rects):
            rects.append(rect)
    return rects


@settings(max_examples=120, deadline=None)
# Noise clipped a range at 0, at the laser itself (a fresh clone's CI found it).
@example([Rectangle(0, 0.0, 0.0, 1.0, 1.1875)], 0.0, 1.25, 0.0, 0.05, 0.0, [], 0)
@given(worlds(), st.floats(-1.0, 9.0), st.floats(-1.0, 9.0), st.floats(-math.pi, math.pi),
       st.sampled_from([0.0, 0.02, 0.05]), st.sampled_from([0.0, 0.05]),
       st.lists(st.tuples(st.floats(-1.0, 9.0), st.floats(-1.0, 9.0)), max_size=4),
       st.integers(0, 2 ** 16))
def test_estimates_hold_their_hits_and_lie_inside_one_true_rectangle_grown(
        rects, x, y, heading, sigma, dropout, peers, seed):
    radius = 0.15
    if any(r.distance_to((x, y)) < 0.05 for r in rects):
        return
    peers = [p for p in peers if all(r.distance_to(p) > radius for r in rects)
             and math.dist(p, (x, y)) > 2 * radius]
    sensor = Sensor(beams=180, range_max=3.0, noise_sigma=sigma, dropout=dropout)
    pose = (x, y, heading)
    scan = cast(sensor, pose, rects, peers, radius, sensor_generator(seed, 0))
    estimates = Perception(0, sigma).perceive(scan, pose, peers, radius)
    hits = off_peers(hit_points(scan, pose), peers, radius, sigma)
    # Every hit point is in an estimate it was built from (with no belief, a new one).
    assert all(any(_contains(e, p) for e in estimates) for p in hits.points)
    for estimate in estimates:
        assert estimate.id // ESTIMATE_ID_BLOCK == 0
        own = hits.ranges[[_contains(estimate, p) for p in hits.points]]
        assert len(own)   # built of hits; none of a peer (their hits are gone)
        margin = NOISE_BOUND_SIGMAS * sigma + own.max() * sensor.angle_increment + 1e-6
        assert any(_within(estimate, rect, margin) for rect in rects)
        assert not estimate.contains((x, y))


def test_a_box_grown_towards_a_robot_backs_off_to_its_clearance_but_keeps_its_hits():
    # Robot 0 stands 0.17 below the wall's face; robot 1 scans the face from farther away,
    # where the beam spacing grows a box 0.03 towards robot 0: within its radius 0.15.
    # (Robot 0 is left out of the scan so that it shadows no beam: one box either way.)
    wall = Rectangle(0, 0.0, 5.0, 10.0, 6.0)
    near, pose = (4.0, 4.83), (4.5, 3.3, 0.0)
    scan = cast(SENSOR, pose, [wall])
    hits = hit_points(scan, pose)
    [estimate] = Perception(1).perceive(scan, pose, [near], 0.15)
    assert estimate.distance_to(near) == pytest.approx(0.15)   # as far back as it needs
    assert all(_contains(estimate, p) for p in hits.points)
    [grown] = Perception(1).perceive(scan, pose)
    assert grown.distance_to(near) < 0.15
    assert (grown.min_x, grown.max_x) == (estimate.min_x, estimate.max_x)


def test_few_beams_grow_a_hit_by_half_its_range_at_most():
    # Four beams a quarter turn apart would grow a hit at range 1 by 1.57, over the robot;
    # the growth stops at half the range (MAX_GROWTH): a unit square about the hit.
    [estimate] = Perception(0).perceive(_scan([np.inf, np.inf, 1.0, np.inf]), (2.0, 3.0, 0.0))
    assert (estimate.min_x, estimate.min_y, estimate.max_x, estimate.max_y) == pytest.approx(
        (2.5, 2.5, 3.5, 3.5))


@pytest.mark.parametrize('x, y', [(12.5, 12.8), (12.4, 12.8), (12.5, 12.5)])
def test_abutting_walls_split_at_their_corner_into_one_estimate_each(x, y):
    # From inside the corner of two walls the ranges peak at the corner: the one segment
    # splits there, one estimate a wall (split at its middle it makes three here).
    walls = [Rectangle(0, 8.0, 13.0, 14.0, 13.6), Rectangle(2, 13.4, 7.0, 14.0, 13.0)]
    estimates = Perception(1).perceive(cast(SENSOR, (x, y, 0.0), walls), (x, y, 0.0))
    margin = SENSOR.range_max * SENSOR.angle_increment + 1e-9
    assert len(estimates) == 2
    assert [any(_within(e, wall, margin) for e in estimates) for wall in walls] == [True, True]


def test_a_merge_that_would_come_near_a_robot_is_not_made():
    # The face of a wall at x = 1 seen from the origin overlaps a peer's estimate behind it;
    # their bounding box would come 0.13 from a robot of radius 0.15 standing below it, so
    # the new estimate stays the face alone.
    wall = Rectangle(0, 1.0, -0.3, 1.2, 0.3)
    pose, peer = (0.0, 0.0, 0.0), (1.3, -0.45)
    scan = cast(SENSOR, pose, [wall])
    belief = [Rectangle(7 * ESTIMATE_ID_BLOCK, 1.01, -0.2, 1.5, 0.2)]
    [alone] = Perception(0).perceive(scan, pose, [peer], 0.15, belief)
    assert alone.distance_to(peer) >= 0.15 and alone.max_x < 1.05
    # With no robot there they merge.
    [merged] = Perception(0).perceive(scan, pose, belief=belief)
    assert merged.max_x == 1.5 and merged.distance_to(peer) < 0.15


def test_a_box_backs_off_a_robot_no_farther_than_its_hits():
    # Robot 0 stands 0.1 below the wall's face, nearer than its radius: the box backs off
    # to the hits themselves and no farther (it keeps every hit).
    wall = Rectangle(0, 0.0, 5.0, 10.0, 6.0)
    near, pose = (4.0, 4.9), (4.5, 3.3, 0.0)
    scan = cast(SENSOR, pose, [wall])
    hits = hit_points(scan, pose)
    [estimate] = Perception(1).perceive(scan, pose, [near], 0.15)
    assert all(_contains(estimate, p) for p in hits.points)
    assert estimate.min_y == hits.points[:, 1].min()


def test_the_parts_a_scan_merged_into_one_estimate_are_not_reported():
    # A wall's face with a dropout gap of 0.5 in the middle: two segments, each overlapping
    # a peer's estimate of the middle. The first merges with it, the second with that
    # merge: one estimate, the one merge nobody heard of is not reported.
    wall = Rectangle(0, 0.0, 5.0, 10.0, 6.0)
    pose = (4.0, 3.5, 0.0)
    scan = cast(SENSOR, pose, [wall])
    hits = hit_points(scan, pose)
    ranges = scan.ranges.copy()
    ranges[hits.beams[np.abs(hits.points[:, 0] - 4.0) < 0.25]] = np.nan
    gapped = Scan(scan.angle_min, scan.angle_increment, scan.range_max, ranges)
    belief = [Rectangle(7 * ESTIMATE_ID_BLOCK, 3.6, 5.0, 4.4, 5.3)]
    [estimate] = Perception(0).perceive(gapped, pose, belief=belief)
    assert estimate.min_x < 2.7 and estimate.max_x > 5.3 and estimate.max_y == 5.3


def test_one_noisy_face_makes_one_estimate():
    # Noise of 0.05 moves hits 0.15 either way: a beam may run past the nearest hit into the
    # box, and the box's core that beams must not enter is shrunk by that much.
    sensor = Sensor(beams=360, range_max=2.0, noise_sigma=0.05)
    pose = (4.0, 6.0, 0.0)
    for seed in range(5):
        scan = cast(sensor, pose, [SQUARE], rng=sensor_generator(seed, 0))
        [estimate] = Perception(0, 0.05).perceive(scan, pose)
        assert all(_contains(estimate, p) for p in hit_points(scan, pose).points)
