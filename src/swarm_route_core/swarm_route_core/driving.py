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

from typing import List, Sequence, Tuple

from .follower import arrived, command, FollowerLimits, Pose
from .geometry import Point
from .particle import ParticleState
from .pso import fitness
from .unicycle import integrate, observed

# The heading [rad] every driven base starts with (ROS's convention: facing +x).
START_HEADING = 0.0


def drive_leg(pose: Pose, waypoint: Point, limits: FollowerLimits) -> List[Pose]:
    """
    Return the base's pose after each tick of driving from ``pose`` to ``waypoint``.

    Empty if it starts within the goal tolerance; at most ``limits.timeout_ticks`` poses.
    """
    poses: List[Pose] = []
    period = limits.period
    turning = True
    for _ in range(limits.timeout_ticks):
        seen = observed(pose)
        if arrived(seen, waypoint, limits):
            break
        linear, angular, turning = command(seen, waypoint, limits, turning)
        pose = integrate(pose, linear, angular, period)
        poses.append(pose)
    return poses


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
           target: Point) -> ParticleState:
    """
    Return the state ``stepped`` with the position its base reached instead of its waypoint.

    The velocity is the move made from ``before``; the fitness (towards ``target``) and the
    personal best are those of the position reached (the best position the robot has
    occupied). What else the step decided (the avoidance, the stagnation escape's memory)
    stays as it is.
    """
    position = (float(reached[0]), float(reached[1]))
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
