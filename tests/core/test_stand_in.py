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

"""
The stand-in's lock-step: the headless ticks exactly, however its messages are delivered.

The robots and the stand-in below talk through queues emptied in a random order, as DDS
delivers the topics of different writers (each writer's own messages stay in order): the
status may come before the last stop of a step, a robot may see the next status before the
odometry of the tick its peers finished at. The routes still equal drive_swarm's, tick for
tick.
"""

import random

from hypothesis import given, settings
from hypothesis import strategies as st
import pytest
from swarm_route_core.drive.follower import FollowerLimits, Pose
from swarm_route_core.drive.lockstep import drive_swarm, LockStepLeg, STOP
from swarm_route_core.drive.stand_in import FreeBases, Goal, LockStepBases, UnicycleMotion
from swarm_route_core.drive.unicycle import observed

LIMITS = FollowerLimits(rate=10.0, max_linear_speed=0.5, step_timeout=3.0)


class Robot:
    """A robot's lock-step side: one leg per step, from the odometry it has been given."""

    def __init__(self, robot_id, start, goal_mode, stamp=0):
        self.robot_id, self.goal_mode = robot_id, goal_mode
        self.odom = (Pose(start[0], start[1], 0.0), stamp, False)   # pose, stamp, moved
        self.leg = None
        self.reached = []

    def start_step(self, waypoint, out):
        pose, stamp, _ = self.odom
        self.leg = LockStepLeg(waypoint, LIMITS, pose, stamp)
        out.append(Goal(waypoint) if self.goal_mode else self.leg.first)
        self._finish_if_done()

    def hear_odom(self, pose, stamp, moved, out):
        self.odom = (pose, stamp, moved)
        if self.leg is not None and not self.leg.done:
            move = self.leg.offer(pose, stamp, moved)
            if move is not None and not self.goal_mode:
                out.append(move)
            self._finish_if_done()

    def _finish_if_done(self):
        if self.leg.done:
            self.reached.append(self.leg.pose)
            self.leg = None


def run_lock_step(starts, steps, goal_modes, rng, bases=None):
    """
    Drive ``steps`` (a list of waypoint lists) with messages delivered in random order.

    With ``bases``, on those (an episode after another: restarted at ``starts``).
    """
    bases = bases or LockStepBases(starts, LIMITS)
    robots = [Robot(i, start, mode, bases.tick)
              for i, (start, mode) in enumerate(zip(starts, goal_modes))]
    # One queue per writer and reader: robot i's commands, the stand-in's odometry of robot
    # i, the status to each robot and to the stand-in.
    commands = [[] for _ in robots]
    odometry = [[] for _ in robots]
    status_to_robot = [[] for _ in robots]
    status_to_bases = []
    samples = [[pose] for pose in bases.poses]
    issued = 0
    while True:
        if issued < len(steps) and all(len(robot.reached) == issued for robot in robots):
            # Every robot is done (the coordinator heard them all): the next status goes
            # out, whatever odometry or commands are still on their way.
            issued += 1
            for queue in status_to_robot:
                queue.append((issued, steps[issued - 1]))
            status_to_bases.append(issued)
        ready = [q for q in (*commands, *odometry, *status_to_robot, status_to_bases) if q]
        if not ready:
            break
        queue = rng.choice(ready)
        item = queue.pop(0)
        if queue is status_to_bases:
            bases.begin(item, range(len(robots)))
        elif any(queue is q for q in status_to_robot):
            robot = robots[[id(q) for q in status_to_robot].index(id(queue))]
            robot.start_step(item[1][robot.robot_id], commands[robot.robot_id])
        elif any(queue is q for q in commands):
            bases.add([id(q) for q in commands].index(id(queue)), item)
        else:
            robot = robots[[id(q) for q in odometry].index(id(queue))]
            robot.hear_odom(*item, commands[robot.robot_id])
        for tick in bases.advance():
            for i, (pose, twist) in enumerate(zip(tick.poses, tick.twists)):
                odometry[i].append((observed(pose), tick.number, twist != STOP))
                samples[i].append(pose)
    assert issued == len(steps) and all(len(robot.reached) == issued for robot in robots)
    return robots, samples


def run_headless(starts, steps):
    poses = [Pose(x, y, 0.0) for x, y in starts]
    reached, samples = [], [[pose] for pose in poses]
    for waypoints in steps:
        poses, ticks = drive_swarm(poses, waypoints, LIMITS)
        reached.append(poses)
        for tick in ticks:
            for i, pose in enumerate(tick):
                samples[i].append(pose)
    return reached, samples


points = st.tuples(st.floats(-2.0, 2.0), st.floats(-2.0, 2.0))


@settings(max_examples=60, deadline=None)
@given(st.lists(points, min_size=1, max_size=4), st.integers(1, 4), st.data(),
       st.integers(0, 2**32 - 1))
def test_lock_step_gives_the_headless_ticks_in_any_delivery_order(starts, steps, data, seed):
    plan = [[data.draw(points) for _ in starts] for _ in range(steps)]
    # Some waypoints where the robot stands: a step with no move (an empty leg).
    plan[0][0] = starts[0]
    modes = [data.draw(st.booleans()) for _ in starts]
    robots, samples = run_lock_step(starts, plan, modes, random.Random(seed))
    reached, headless_samples = run_headless(starts, plan)
    for i, robot in enumerate(robots):
        assert [(p.x, p.y) for p in robot.reached] == [(r[i].x, r[i].y) for r in reached]
    assert samples == headless_samples


@settings(max_examples=30, deadline=None)
@given(st.lists(points, min_size=1, max_size=3), st.integers(1, 3), st.integers(1, 3),
       st.data(), st.integers(0, 2**32 - 1))
def test_an_episode_after_a_run_drives_as_the_headless_from_its_new_starts(
        starts, first_steps, steps, data, seed):
    rng = random.Random(seed)
    modes = [data.draw(st.booleans()) for _ in starts]
    bases = LockStepBases(starts, LIMITS)
    run_lock_step(starts, [[data.draw(points) for _ in starts] for _ in range(first_steps)],
                  modes, rng, bases)
    last = bases.tick
    bases.add(0, (0.5, 0.0))   # a command left over from the first run is forgotten
    new_starts = [data.draw(points) for _ in starts]
    restarted = bases.restart(new_starts)
    # The clock goes on, one tick for the restart; the bases stand at the new starts.
    assert restarted.number == last + 1 and bases.step == 0 and not bases.driving
    assert restarted.poses == tuple(Pose(x, y, 0.0) for x, y in new_starts)
    assert restarted.twists == (STOP,) * len(starts)
    plan = [[data.draw(points) for _ in starts] for _ in range(steps)]
    robots, samples = run_lock_step(new_starts, plan, modes, rng, bases)
    reached, headless_samples = run_headless(new_starts, plan)
    for i, robot in enumerate(robots):
        assert [(p.x, p.y) for p in robot.reached] == [(r[i].x, r[i].y) for r in reached]
    assert samples == headless_samples
    assert bases.tick == restarted.number + len(headless_samples[0]) - 1


class HeardMotion(UnicycleMotion):
    """The unicycle, noting every placing and every base at rest as the bases tell it."""

    def __init__(self, period):
        super().__init__(period)
        self.heard = []

    def place(self, poses, tick):
        self.heard.append(('place', tick, tuple(poses)))

    def rest(self, robot, tick):
        self.heard.append(('rest', robot, tick))


@settings(max_examples=30, deadline=None)
@given(st.lists(points, min_size=1, max_size=3), st.integers(1, 3), st.data(),
       st.integers(0, 2**32 - 1), st.integers(0, 2**32 - 1))
def test_a_motion_moves_the_bases_and_hears_each_step_end_at_the_same_tick_in_any_order(
        starts, steps, data, seed, other_seed):
    plan = [[data.draw(points) for _ in starts] for _ in range(steps)]
    plan[0][0] = starts[0]   # a step with no move rests at once
    modes = [data.draw(st.booleans()) for _ in starts]
    runs = []
    for order in (seed, other_seed):
        motion = HeardMotion(LIMITS.period)
        bases = LockStepBases(starts, LIMITS, motion)
        robots, samples = run_lock_step(starts, plan, modes, random.Random(order), bases)
        runs.append((sorted(motion.heard[1:], key=lambda h: (h[2], h[1])), samples))
        assert motion.heard[0] == ('place', 0, tuple(Pose(x, y, 0.0) for x, y in starts))
        rests = [h for h in motion.heard if h[0] == 'rest']
        # One rest per robot and step, where the robot's base reached its step's end (as
        # the robot hears it: through odometry, the heading by way of its quaternion).
        assert len(rests) == steps * len(starts)
        for robot in range(len(starts)):
            ticks = [tick for _, r, tick in rests if r == robot]
            assert ticks == sorted(ticks)
            assert [observed(samples[robot][tick]) for tick in ticks] == robots[robot].reached
    assert runs[0] == runs[1]


def test_free_bases_tell_their_motion_where_a_base_came_to_rest():
    motion = HeardMotion(LIMITS.period)
    bases = FreeBases([(0.0, 0.0)], LIMITS, motion)
    bases.add(0, (0.5, 0.0))
    ticks = [bases.advance() for _ in range(8)]
    # Held for COMMAND_HOLD_TICKS (5) ticks, still from tick 6 on.
    assert motion.heard[1:] == [('rest', 0, 6)] and ticks[5].twists == (STOP,)


def test_a_restart_with_another_robot_count_is_refused():
    with pytest.raises(ValueError, match='1 starts for 2 bases'):
        LockStepBases([(0.0, 0.0), (1.0, 0.0)], LIMITS).restart([(0.0, 0.0)])


def test_free_bases_forget_their_commands_on_a_restart():
    bases = FreeBases([(0.0, 0.0)], LIMITS)
    bases.add(0, (0.5, 0.0))
    bases.advance()
    tick = bases.restart([(2.0, 2.0)])
    assert tick.number == 2 and bases.advance().poses == (Pose(2.0, 2.0, 0.0),)


def test_a_robot_dropped_mid_step_stops_driving_and_the_next_step_begins():
    bases = LockStepBases([(0.0, 0.0), (5.0, 0.0)], LIMITS)
    bases.begin(1, [0, 1])
    bases.add(0, (0.5, 0.0))
    assert bases.advance() == []          # robot 1 has not answered
    bases.begin(2, [0])                   # robot 1 dropped: the tick goes on without it
    ticks = bases.advance()
    assert [t.number for t in ticks] == [1] and ticks[0].twists == ((0.5, 0.0), STOP)
    bases.add(0, STOP)
    assert bases.advance() == [] and bases.step == 2 and list(bases.driving) == [0]


def test_a_status_heard_again_does_not_start_a_step_twice():
    bases = LockStepBases([(0.0, 0.0)], LIMITS)
    bases.begin(1, [0])
    bases.add(0, STOP)
    bases.advance()
    bases.begin(1, [0])
    assert bases.advance() == [] and bases.step == 1 and not bases.driving


def test_steps_named_before_the_current_one_is_over_are_each_driven_in_turn():
    # Steps without a move end at the robot at once, so the coordinator may name steps 2 and
    # 3 before the stand-in has the robot's stop of step 1; each stop ends one step, and step
    # 3's command moves the base (the example hypothesis found: step 2 was lost, and step 3
    # took step 2's stop, leaving its own command undriven).
    bases = LockStepBases([(0.0, 1.0)], LIMITS)
    for step in (1, 2, 3):
        bases.begin(step, [0])
    for command in (STOP, STOP, (0.5, 0.0)):
        bases.add(0, command)
    ticks = bases.advance()
    assert [t.number for t in ticks] == [1] and ticks[0].twists == ((0.5, 0.0),)
    assert bases.step == 3 and list(bases.driving) == [0]


def test_free_bases_hold_a_command_briefly_then_stop_and_drive_goals():
    bases = FreeBases([(0.0, 0.0), (1.0, 1.0)], LIMITS)
    bases.add(0, (0.5, 0.0))
    bases.add(1, Goal((1.0, 1.2)))
    ticks = [bases.advance() for _ in range(20)]
    assert ticks[-1].poses[0].x == pytest.approx(0.5 * LIMITS.period * 5)
    assert ticks[-1].twists == (STOP, STOP)
    assert abs(ticks[-1].poses[1].y - 1.2) <= LIMITS.goal_tolerance
