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
Driven steps: a PSO step's waypoint driven by the follower on a unicycle, in lock-step ticks.

Pure module: standard library only. In step ``k`` every robot starts at the same tick and
drives to its waypoint, one follower command per tick from its pose as odometry reports it
(:func:`unicycle.observed`), until it is within the goal tolerance or the step timeout has
run out; then it holds still until the slowest robot is done. :func:`settle` makes the
position reached the robot's PSO position, from which it senses, broadcasts and steps next.
"""

from typing import List, Optional, Sequence, Tuple

from .follower import arrived, command, FollowerLimits, Pose
from .unicycle import integrate, observed
from ..method.particle import ParticleState
from ..method.pso import fitness
from ..world.geometry import Point, World
# The command that stops a base and ends its step; the follower sends no other (0, 0).
STOP = (0.0, 0.0)


class LegDriver:
    """
    One robot's drive of one step's leg: the follower's command for each pose it is shown.

    The robot node shows it each fresh odometry pose; the headless simulator and the
    stand-in's goal mode show it the pose each tick reached. A leg is over (``answer``
    returns None) within the goal tolerance, or once it has commanded ``timeout_ticks``
    ticks: then the base is stopped where it is.
    """

    def __init__(self, waypoint: Point, limits: FollowerLimits):
        """Start the leg to ``waypoint``, turning on the spot first."""
        self.waypoint = (float(waypoint[0]), float(waypoint[1]))
        self.limits = limits
        self.turning = True
        self.commands = 0

    def answer(self, pose: Pose) -> Optional[Tuple[float, float]]:
        """Return ``(linear, angular)`` for the tick starting at ``pose``, or None: stop."""
        if self.commands >= self.limits.timeout_ticks or arrived(pose, self.waypoint,
                                                                 self.limits):
            return None
        linear, angular, self.turning = command(pose, self.waypoint, self.limits, self.turning)
        self.commands += 1
        return linear, angular


class LockStepLeg:
    """
    A robot's side of a step driven in lock-step with the stand-in (``base: unicycle``).

    Built from the pose the robot holds (its latest odometry: the base has stood still since
    its last step), it gives the step's first command at once (:attr:`first`). After that
    only *fresh* odometry is answered: a tick newer than the last answered (``stamp``) in
    which the base moved (its twist not zero). Odometry of ticks in which the robot was
    still (its peers driving the last step on, or the stand-in saying where it stands) is
    skipped, so every command answers the very tick it is applied in.
    """

    def __init__(self, waypoint: Point, limits: FollowerLimits, pose: Pose, stamp: int):
        """Start the leg from ``pose``, odometry of tick ``stamp`` [ns]."""
        self.driver = LegDriver(waypoint, limits)
        self.pose, self.stamp = pose, stamp
        move = self.driver.answer(pose)
        self.done = move is None
        self.first: Tuple[float, float] = STOP if move is None else move

    def offer(self, pose: Pose, stamp: int, moved: bool) -> Optional[Tuple[float, float]]:
        """Return the command answering odometry ``(pose, stamp)``, None if it is not fresh."""
        if self.done or stamp <= self.stamp or not moved:
            return None
        self.pose, self.stamp = pose, stamp
        move = self.driver.answer(pose)
        if move is None:
            self.done = True
            return STOP
        return move


def drive_leg(pose: Pose, waypoint: Point, limits: FollowerLimits) -> List[Pose]:
    """
    Return the base's pose after each tick of driving from ``pose`` to ``waypoint``.

    Empty if it starts within the goal tolerance; at most ``limits.timeout_ticks`` poses.
    """
    driver = LegDriver(waypoint, limits)
    poses: List[Pose] = []
    while True:
        move = driver.answer(observed(pose))
        if move is None:
            return poses
        pose = integrate(pose, move[0], move[1], limits.period)
        poses.append(pose)


def drive_swarm(poses: Sequence[Pose], waypoints: Sequence[Point],
                limits: FollowerLimits) -> Tuple[List[Pose], List[List[Pose]]]:
    """
    Drive every robot of one step in lock-step; return the poses reached and each tick's.

    ``ticks[j][i]`` is robot ``i``'s pose after tick ``j + 1`` of the step; a robot done
    earlier holds its pose. The step lasts as long as its slowest robot.
    """
    legs = [drive_leg(pose, waypoint, limits) for pose, waypoint in zip(poses, waypoints)]
    reached = [leg[-1] if leg else pose for pose, leg in zip(poses, legs)]
    length = max((len(leg) for leg in legs), default=0)
    ticks = [[leg[j] if j < len(leg) else end for leg, end in zip(legs, reached)]
             for j in range(length)]
    return reached, ticks


def settle(before: ParticleState, stepped: ParticleState, reached: Point,
           target: Point, world: Optional[World] = None) -> ParticleState:
    """
    Return the state ``stepped`` with the position its base reached instead of its waypoint.

    The velocity is the move made from ``before``; the fitness (towards ``target``) and the
    personal best are those of the position reached (the best position the robot has
    occupied). What else the step decided (the avoidance, the stagnation escape's memory)
    stays as it is. A base that ended a hair outside ``world`` (a waypoint on its edge, a
    base that slips) is taken at the nearest point inside: the world is all it may sense.
    """
    position = (float(reached[0]), float(reached[1]))
    if world is not None:
        position = world.clip(position)
    if position == stepped.position:
        return stepped
    value = fitness(position, target)
    if value < before.personal_best_fitness:
        best, best_value = position, value
    else:
        best, best_value = before.personal_best, before.personal_best_fitness
    return ParticleState(
        stepped.robot_id, stepped.iteration, position,
        (position[0] - before.position[0], position[1] - before.position[1]),
        best, best_value, value, stepped.avoidance, stepped.progress_fitness,
        stepped.stalled_steps, stepped.escape_fitness)
