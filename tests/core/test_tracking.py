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

"""Tracking what moves with scans: verdicts, velocities, sightings, carving, expiry."""

import math

from hypothesis import given, settings
from hypothesis import strategies as st
import pytest
from swarm_route_core.sense.scan_belief import ScanBelief, TRACK_MEMORY, Tracking
from swarm_route_core.sense.tracking import static_tolerance, Tracker
from swarm_route_core.world.geometry import Rectangle, World
from swarm_route_core.world.moving import Sighting
from swarm_route_core.world.raycast import cast, Sensor

SENSOR = Sensor(beams=360, range_max=2.0)
WORLD = World(20.0, 20.0)
TRACKING = Tracking(WORLD, 1.0)
RADIUS = 0.15


def _belief(robot=0, sigma=0.0):
    return ScanBelief(robot, sigma, RADIUS, TRACKING)


def _look(belief, pose, obstacles, iteration, peers=()):
    scan = cast(SENSOR, pose, obstacles, peers=list(peers), robot_radius=RADIUS)
    return belief.perceive(scan, pose, list(peers), iteration)


def _moved(rect, velocity, iterations):
    return Rectangle(rect.id, rect.min_x + velocity[0] * iterations,
                     rect.min_y + velocity[1] * iterations,
                     rect.max_x + velocity[0] * iterations, rect.max_y + velocity[1] * iterations)


@st.composite
def sightings_of_a_box(draw):
    # A box near a robot at rest, and the velocity it moves at (at most the speed bound).
    width, height = draw(st.floats(0.3, 2.0)), draw(st.floats(0.3, 2.0))
    angle, gap = draw(st.floats(-math.pi, math.pi)), draw(st.floats(0.4, 1.0))
    x, y = 10.0 + gap * math.cos(angle), 10.0 + gap * math.sin(angle)
    # The box's nearest corner (or side) lies ``gap`` from the robot at (10, 10).
    min_x = x if x >= 10.0 else x - width
    min_y = y if y >= 10.0 else y - height
    rect = Rectangle(7, min_x, min_y, min_x + width, min_y + height)
    speed, heading = draw(st.floats(0.0, 0.7)), draw(st.floats(-math.pi, math.pi))
    return rect, (speed * math.cos(heading), speed * math.sin(heading))


@settings(max_examples=40, deadline=None)
@given(sightings_of_a_box(), st.floats(-math.pi, math.pi))
def test_a_sighting_moves_as_the_obstacle_within_the_tolerance_and_holds_what_was_seen(
        case, heading):
    rect, velocity = case
    pose = (10.0, 10.0, heading)
    belief = _belief()
    for k in range(3):
        here = _moved(rect, velocity, k)
        if here.contains(pose[:2]) or here.distance_to(pose[:2]) <= RADIUS:
            return   # it came onto the robot: nothing to learn here
        _look(belief, pose, [here], k)
    tolerance = static_tolerance(0.0)
    scan = cast(SENSOR, pose, [here], peers=[], robot_radius=RADIUS)
    hits = [(pose[0] + r * math.cos(a + heading), pose[1] + r * math.sin(a + heading))
            for r, a in zip(scan.ranges.tolist(), _angles(scan)) if math.isfinite(r)]
    for sighting in belief.made_sightings:
        assert sighting.iteration == 2
        # Along an axis the tracker knows, the velocity is within the tolerance.
        grown_x = sighting.rect.max_x - sighting.rect.min_x >= TRACKING.speed_bound
        grown_y = sighting.rect.max_y - sighting.rect.min_y >= TRACKING.speed_bound
        assert grown_x or abs(sighting.velocity[0] - velocity[0]) <= tolerance + 1e-6
        assert grown_y or abs(sighting.velocity[1] - velocity[1]) <= tolerance + 1e-6
    # Every hit of the scan is planned with: in an estimate, a sighting or a grown box.
    planned = belief.belief + [s.rect for s in belief.made_sightings]
    for x, y in hits:
        assert any(r.min_x - 1e-6 <= x <= r.max_x + 1e-6 and r.min_y - 1e-6 <= y <= r.max_y + 1e-6
                   for r in planned)
    if math.hypot(*velocity) <= 0.5 * tolerance:
        assert belief.made_sightings == []   # what barely moves is no track


def _angles(scan):
    return [scan.angle_min + i * scan.angle_increment for i in range(len(scan.ranges))]


@settings(max_examples=40, deadline=None)
@given(st.floats(4.0, 8.0), st.floats(4.0, 8.0), st.floats(0.3, 2.5), st.floats(0.3, 2.5),
       st.floats(-math.pi, math.pi), st.floats(0.0, 1.0), st.floats(-math.pi, math.pi))
def test_a_static_obstacle_seen_from_a_moving_robot_is_never_a_track(
        x, y, width, height, heading, step, course):
    rect = Rectangle(3, 8.0, 8.0, 8.0 + width, 8.0 + height)
    belief = _belief()
    poses = [(x, y, heading), (x + step * math.cos(course), y + step * math.sin(course),
                               heading)]
    for k, pose in enumerate(poses):
        if rect.distance_to(pose[:2]) <= RADIUS:
            return
        _look(belief, pose, [rect], k)
        assert belief.made_sightings == []


def test_a_peer_moving_by_is_neither_an_estimate_nor_a_track():
    belief = _belief()
    pose = (10.0, 10.0, 0.0)
    for k in range(4):
        peer = (9.0 + 0.5 * k, 11.0)
        assert _look(belief, pose, [], k, peers=[peer]) == []
        assert belief.made_sightings == []
    obstacles, ahead, shared, sightings = belief.planning(4)
    assert obstacles == [] and ahead == [] and sightings == ()


def test_an_obstacle_crossing_in_front_becomes_a_track_with_its_velocity():
    bar = Rectangle(5, 10.5, 9.0, 10.8, 11.0)    # upright, east of the robot
    velocity = (0.4, 0.0)
    belief = _belief()
    pose = (10.0, 10.0, 0.0)
    for k in range(3):
        _look(belief, pose, [_moved(Rectangle(5, 9.9, 11.5, 10.1, 11.7), (0, 0), 0),
                             _moved(bar, velocity, k)], k)
    moving = belief.made_sightings
    assert len(moving) == 1
    assert moving[0].velocity[0] == pytest.approx(0.4, abs=1e-6)
    assert moving[0].velocity[1] == pytest.approx(0.0, abs=1e-6)
    obstacles, ahead, _, sightings = belief.planning(3)
    assert sightings == tuple(moving)
    # Planned with where it will be at the step's end, and after.
    assert any(r.id == moving[0].id and r.min_x == pytest.approx(moving[0].rect.min_x + 0.4)
               for r in obstacles)
    assert len(ahead) >= 1 and ahead[0][0].min_x == pytest.approx(moving[0].rect.min_x + 0.8)


def test_where_an_obstacle_was_is_carved_free_once_a_beam_runs_through_it():
    box = Rectangle(9, 11.0, 9.5, 11.6, 10.5)
    belief = _belief()
    pose = (10.0, 10.0, 0.0)
    first = _look(belief, pose, [box], 0)
    assert first, 'the first sight is an estimate'
    # It leaves northwards, out of range: the beams east now run through where it was.
    _look(belief, pose, [_moved(box, (0.0, 3.0), 1)], 1)
    obstacles, _, shared, _ = belief.planning(2)
    assert not any(r.id == first[0].id for r in obstacles)
    assert any(r.id == first[0].id for r in shared)   # what all know alike keeps it


def test_a_sighting_not_renewed_is_forgotten_after_the_track_memory():
    belief = _belief(1)
    heard = Sighting(Rectangle(2_000_001, 15.0, 15.0, 16.0, 16.0), (0.3, 0.0), 0)
    belief.hear([], [heard])
    pose = (5.0, 5.0, 0.0)
    for k in range(TRACK_MEMORY + 1):
        _look(belief, pose, [], k)
        assert belief.planning(k + 1)[3] == (heard,)
    _look(belief, pose, [], TRACK_MEMORY + 1)
    assert belief.planning(TRACK_MEMORY + 2)[3] == ()


def test_the_belief_of_tracks_is_the_same_in_any_order_heard():
    a = Sighting(Rectangle(1_000_000, 15.0, 15.0, 16.0, 16.0), (0.3, 0.0), 3)
    b = Sighting(Rectangle(1_000_000, 15.3, 15.0, 16.3, 16.0), (0.3, 0.0), 4)
    c = Sighting(Rectangle(2_000_000, 3.0, 3.0, 4.0, 4.0), (0.0, -0.5), 4)
    results = []
    for order in ([a, b, c], [c, b, a], [b, a, c]):
        belief = _belief(0)
        for s in order:
            belief.hear([], [s])
        _look(belief, (10.0, 10.0, 0.0), [], 5)
        results.append(belief.planning(6))
    assert results[0] == results[1] == results[2]
    assert results[0][3] == (b, c)


def test_tracking_refuses_a_speed_bound_that_is_not_positive():
    with pytest.raises(ValueError, match='speed_bound'):
        Tracker(0.0, 0.0)
