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

"""The follower, the unicycle and a driven leg: commands, integration and the chord bound."""

import math

from hypothesis import given, settings
from hypothesis import strategies as st
import pytest
from swarm_route_core.drive.follower import (arrived, chord_deviation_bound, command,
                                             FollowerLimits, planning_margin, Pose, wrap_angle)
from swarm_route_core.drive.lockstep import drive_leg, drive_swarm, LegDriver, settle
from swarm_route_core.drive.unicycle import (heading_quaternion, integrate, observed,
                                             quaternion_heading)
from swarm_route_core.method.particle import ParticleState
from swarm_route_core.world.geometry import World

LIMITS = FollowerLimits()


def test_a_step_starts_by_turning_on_the_spot_within_the_angular_limit():
    linear, angular, turning = command(Pose(0.0, 0.0, 0.0), (0.0, 1.0), LIMITS)
    assert (linear, angular, turning) == (0.0, LIMITS.max_angular_speed, True)
    linear, angular, turning = command(Pose(0.0, 0.0, 0.0), (0.0, -1.0), LIMITS)
    assert (linear, angular, turning) == (0.0, -LIMITS.max_angular_speed, True)


def test_the_tick_that_turns_onto_the_bearing_ends_the_turn():
    # 0.05 rad off: within one tick of 0.1 rad at most, so this tick aligns exactly.
    pose = Pose(0.0, 0.0, math.atan2(1.0, 1.0) - 0.05)
    linear, angular, turning = command(pose, (1.0, 1.0), LIMITS)
    assert linear == 0.0 and angular == pytest.approx(0.05 / LIMITS.period) and not turning
    after = integrate(pose, linear, angular, LIMITS.period)
    assert after[:2] == pose[:2] and after.heading == pytest.approx(math.pi / 4)


def test_driving_keeps_to_the_speed_limit_and_never_passes_the_waypoint():
    linear, angular, turning = command(Pose(0.0, 0.0, 0.0), (1.0, 0.0), LIMITS, turning=False)
    assert (linear, angular, turning) == (LIMITS.max_linear_speed, 0.0, False)
    near = FollowerLimits(goal_tolerance=0.01)
    linear, _, _ = command(Pose(0.0, 0.0, 0.0), (0.02, 0.0), near, turning=False)
    assert linear == pytest.approx(0.02 / near.period)
    assert integrate(Pose(0.0, 0.0, 0.0), linear, 0.0, near.period).x == pytest.approx(0.02)


def test_a_heading_error_beyond_the_tolerance_stops_the_base_to_turn():
    # 10 degrees off: more than one tick of the angular limit (0.1 rad), so it keeps turning.
    pose = Pose(0.0, 0.0, math.radians(10.0))
    assert command(pose, (1.0, 0.0), LIMITS, turning=False) == (
        0.0, -LIMITS.max_angular_speed, True)
    # Within the tolerance while driving: drive on, correcting the heading in the tick.
    pose = Pose(0.0, 0.0, math.radians(4.0))
    linear, angular, turning = command(pose, (1.0, 0.0), LIMITS, turning=False)
    assert linear == LIMITS.max_linear_speed and not turning
    assert angular == pytest.approx(-math.radians(4.0) / LIMITS.period)


def test_within_the_goal_tolerance_the_base_holds_still():
    assert arrived(Pose(1.0, 1.0, 2.0), (1.03, 1.03), LIMITS)
    assert command(Pose(1.0, 1.0, 2.0), (1.03, 1.03), LIMITS)[:2] == (0.0, 0.0)


def test_the_unicycle_drives_lines_and_arcs_exactly():
    assert integrate(Pose(1.0, 2.0, 0.5), 0.0, 0.0, 0.1) == Pose(1.0, 2.0, 0.5)
    line = integrate(Pose(0.0, 0.0, math.pi / 2), 2.0, 0.0, 0.5)
    assert line.x == pytest.approx(0.0, abs=1e-15) and line.y == 1.0
    # A quarter circle of radius 1 from (1, 0) heading +y about the origin.
    arc = integrate(Pose(1.0, 0.0, math.pi / 2), math.pi / 2, math.pi / 2, 1.0)
    assert arc.x == pytest.approx(0.0, abs=1e-12) and arc.y == pytest.approx(1.0)
    assert arc.heading == pytest.approx(-math.pi)   # wrapped into [-pi, pi)
    # The tiniest turn stays on its straight line (no cancellation).
    nearly = integrate(Pose(0.0, 0.0, 0.0), 0.3, 1e-13, 0.1)
    assert abs(nearly.y) < 1e-15 and nearly.x == pytest.approx(0.03)


@given(st.floats(-10.0, 10.0))
def test_odometry_reports_the_heading_through_its_quaternion(heading):
    z, w = heading_quaternion(heading)
    assert z * z + w * w == pytest.approx(1.0)
    assert observed(Pose(1.0, 2.0, heading)).heading == pytest.approx(wrap_angle(heading),
                                                                      abs=1e-12)
    assert quaternion_heading(*heading_quaternion(0.0)) == 0.0


@pytest.mark.parametrize('changes, problem', [
    ({'rate': 0.0}, 'rate must be a positive number'),
    ({'max_linear_speed': -0.1}, 'max_linear_speed must be a positive number'),
    ({'max_angular_speed': math.inf}, 'max_angular_speed must be a positive number'),
    ({'goal_tolerance': 0.0}, 'goal_tolerance must be a positive number'),
    ({'goal_tolerance': 1.0}, 'goal_tolerance must be smaller than a step'),
    ({'heading_tolerance': 2.0}, 'heading_tolerance must be less than 90 degrees'),
    ({'step_timeout': 0.01}, 'step_timeout must be at least one tick'),
])
def test_limits_the_follower_cannot_drive_with_are_refused(changes, problem):
    with pytest.raises(ValueError, match=problem):
        FollowerLimits(**changes)


def _distance_to_segment(point, start, end):
    (px, py), (ax, ay), (bx, by) = point, start, end
    length = (bx - ax) ** 2 + (by - ay) ** 2
    t = 0.0 if length == 0 else max(0.0, min(1.0, ((px - ax) * (bx - ax)
                                                   + (py - ay) * (by - ay)) / length))
    return math.hypot(px - ax - t * (bx - ax), py - ay - t * (by - ay))


limits = st.builds(
    FollowerLimits, rate=st.sampled_from([5.0, 10.0, 20.0, 50.0]),
    max_linear_speed=st.floats(0.05, 2.0), max_angular_speed=st.floats(0.2, 4.0),
    heading_tolerance=st.floats(0.001, 1.2), goal_tolerance=st.floats(0.005, 0.3),
    step_timeout=st.floats(20.0, 60.0))


@settings(max_examples=300, deadline=None)
@given(limits, st.floats(-math.pi, math.pi), st.floats(0.0, 1.0), st.floats(-math.pi, math.pi))
def test_every_driven_sample_keeps_within_the_stated_bound_of_the_chord(
        limits, heading, length, bearing):
    start = Pose(3.0, 4.0, heading)
    waypoint = (3.0 + length * math.cos(bearing), 4.0 + length * math.sin(bearing))
    poses = drive_leg(start, waypoint, limits)
    bound = chord_deviation_bound(length, limits)
    assert bound <= planning_margin(limits) + 1e-12
    # These legs turn onto the bearing first, so their samples keep to the chord up to
    # rounding and any bound holds: the bound itself is held by the two tests of legs driven
    # from a heading off the bearing below.
    for pose in poses:
        assert _distance_to_segment(pose[:2], start[:2], waypoint) <= bound + 1e-12
    assert len(poses) <= limits.timeout_ticks
    if len(poses) < limits.timeout_ticks:
        assert arrived(observed(poses[-1] if poses else start), waypoint, limits)
    assert drive_leg(start, waypoint, limits) == poses   # deterministic


def _drive_from_mid_leg(start, waypoint, limits):
    # Drive a leg as drive_leg does, but from the middle of one: driving, not turning, with
    # the heading off the bearing by whatever ``start`` says (drive_leg turns onto the
    # bearing first, so its legs never test the bound: their deviation is rounding).
    pose, turning, poses = start, False, []
    for _ in range(limits.timeout_ticks):
        if arrived(observed(pose), waypoint, limits):
            break
        linear, angular, turning = command(observed(pose), waypoint, limits, turning)
        pose = integrate(pose, linear, angular, limits.period)
        poses.append(pose)
    return poses


def test_a_leg_driven_just_under_the_heading_tolerance_comes_near_the_bound():
    # Tolerance 0.5 rad, but one tick turns at most 1 rad/s x 0.1 s = 0.1 rad (clamped): the
    # chord of a driving tick points within a = 0.5 - 0.1 / 2 = 0.45 rad of the bearing, and
    # the bound on a chord of 0.3 is 2 x 0.3 x sin(0.225) = 0.1339. Driving 3 units/s, the
    # first tick covers the whole 0.3 along an arc leaving at 0.5 rad less a hair: 0.1304
    # off the chord, above the unclamped bound 2 x 0.3 x sin(0.125) = 0.0748.
    limits = FollowerLimits(heading_tolerance=0.5, max_angular_speed=1.0,
                            max_linear_speed=3.0, goal_tolerance=0.01)
    assert chord_deviation_bound(0.3, limits) == pytest.approx(0.6 * math.sin(0.225))
    start = Pose(0.0, 0.0, 0.5 - 1e-6)
    poses = _drive_from_mid_leg(start, (0.3, 0.0), limits)
    worst = max(_distance_to_segment(p[:2], start[:2], (0.3, 0.0)) for p in poses)
    assert 0.6 * math.sin(0.125) < worst == pytest.approx(0.1304, abs=1e-4)
    assert worst <= chord_deviation_bound(0.3, limits)
    assert arrived(observed(poses[-1]), (0.3, 0.0), limits)
    # Unclamped (6 rad/s x 0.1 s > 0.5 rad): a = 0.25, the bound 2 x 0.3 x sin(0.125).
    unclamped = FollowerLimits(heading_tolerance=0.5, max_angular_speed=6.0,
                               max_linear_speed=3.0, goal_tolerance=0.01)
    assert chord_deviation_bound(0.3, unclamped) == pytest.approx(0.6 * math.sin(0.125))


@settings(max_examples=300, deadline=None)
@given(limits, st.floats(-1.0, 1.0), st.floats(0.0, 1.0), st.floats(-math.pi, math.pi))
def test_a_leg_driven_from_any_heading_within_the_tolerance_keeps_within_the_bound(
        limits, share, length, bearing):
    start = Pose(3.0, 4.0, bearing + share * limits.heading_tolerance)
    waypoint = (3.0 + length * math.cos(bearing), 4.0 + length * math.sin(bearing))
    bound = chord_deviation_bound(length, limits)
    for pose in _drive_from_mid_leg(start, waypoint, limits):
        assert _distance_to_segment(pose[:2], start[:2], waypoint) <= bound + 1e-12


def test_a_step_that_times_out_ends_where_the_base_is():
    slow = FollowerLimits(max_linear_speed=0.05, step_timeout=1.0)
    poses = drive_leg(Pose(0.0, 0.0, 0.0), (0.9, 0.0), slow)
    # Already on the bearing, it drives at once: all ten ticks drive.
    assert len(poses) == slow.timeout_ticks == 10
    assert poses[-1].x == pytest.approx(0.05 * 1.0)


def test_a_base_on_the_bearing_drives_at_once_and_only_a_stop_is_zero():
    # A turn of 0 rad would be a tick of (0, 0), which the lock-step stand-in reads as a stop.
    assert command(Pose(0.0, 0.0, 0.0), (0.9, 0.0), LIMITS) == (
        LIMITS.max_linear_speed, 0.0, False)
    assert command(Pose(0.0, 0.0, 0.0), (0.01, 0.0), LIMITS)[:2] == (0.0, 0.0)


@settings(max_examples=200, deadline=None)
@given(st.floats(-3.0, 3.0), st.floats(-3.0, 3.0), st.floats(-math.pi, math.pi))
def test_every_command_of_a_leg_but_the_stop_moves_the_base(x, y, heading):
    driver = LegDriver((x, y), LIMITS)
    pose = Pose(0.0, 0.0, heading)
    while (move := driver.answer(observed(pose))) is not None:
        assert move != (0.0, 0.0)
        pose = integrate(pose, move[0], move[1], LIMITS.period)
    assert driver.commands == LIMITS.timeout_ticks or arrived(observed(pose), (x, y), LIMITS)


def test_the_swarm_holds_robots_done_early_until_the_slowest_is_done():
    reached, ticks = drive_swarm([Pose(0, 0, 0), Pose(5, 5, 0)], [(0.0, 0.0), (5.6, 5.0)],
                                 LIMITS)
    assert reached[0] == Pose(0, 0, 0) and reached[1].x == pytest.approx(5.6, abs=0.05)
    # Already on the bearing: 0.03 a tick from the first, until within 0.05 of the waypoint.
    assert len(ticks) == 19 and all(tick[0] == Pose(0, 0, 0) for tick in ticks)
    assert ticks[-1][1] == reached[1]


def test_settle_takes_the_position_reached_for_fitness_velocity_and_personal_best():
    before = ParticleState(0, 3, (0.0, 0.0), (0.5, 0.0), (0.0, 0.0), 10.0, 10.0)
    stepped = ParticleState(0, 4, (1.0, 0.0), (1.0, 0.0), (1.0, 0.0), 9.0, 9.0)
    settled = settle(before, stepped, (0.97, 0.0), (10.0, 0.0))
    assert settled.position == (0.97, 0.0) and settled.velocity == (0.97, 0.0)
    assert settled.fitness == settled.personal_best_fitness == pytest.approx(9.03)
    assert settled.personal_best == (0.97, 0.0) and settled.iteration == 4
    back = settle(before, stepped, (-0.5, 0.0), (10.0, 0.0))
    assert back.personal_best == (0.0, 0.0) and back.personal_best_fitness == 10.0


def test_settle_takes_a_base_that_ended_a_hair_outside_the_world_at_its_edge():
    before = ParticleState(0, 3, (19.5, 10.0), (0.5, 0.0), (19.5, 10.0), 9.0, 9.0)
    stepped = ParticleState(0, 4, (20.0, 10.0), (0.5, 0.0), (20.0, 10.0), 8.5, 8.5)
    world = World(20.0, 20.0)
    settled = settle(before, stepped, (20.0 + 1e-12, -1e-12), (10.0, 10.0), world)
    assert settled.position == (20.0, 0.0) and world.contains(settled.position)
    assert settled.velocity == (0.5, -10.0)
    # Inside the world, or without one, the position reached is taken as it is.
    assert settle(before, stepped, (19.9, 9.0), (10.0, 10.0), world).position == (19.9, 9.0)
    assert settle(before, stepped, (20.0 + 1e-12, 10.0), (10.0, 10.0)).position == (
        20.0 + 1e-12, 10.0)
