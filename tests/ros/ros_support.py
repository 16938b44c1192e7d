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

"""Helpers for the ROS integration tests: bounded waits and message comparison."""

import time

from geometry_msgs.msg import Point
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from swarm_route_msgs.msg import Obstacle, RobotState

# Per-iteration data: reliable, volatile, deep enough for one iteration of a swarm.
TEST_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=16,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)

# Generous for a loaded 2-core CI machine; every wait ends as soon as its condition holds.
TIMEOUT = 20.0  # [s]


def spin_until(executor, condition, timeout=TIMEOUT, what='condition'):
    """Spin executor until condition() is true; fail after timeout seconds."""
    deadline = time.monotonic() + timeout
    while not condition():
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            raise AssertionError(f'timed out after {timeout} s waiting for {what}')
        executor.spin_once(timeout_sec=min(0.05, remaining))


def message_to_dict(message):
    """Convert a ROS message to plain Python data, field by field (arrays become lists)."""
    if hasattr(message, 'get_fields_and_field_types'):
        return {
            field: message_to_dict(getattr(message, field))
            for field in message.get_fields_and_field_types()
        }
    if isinstance(message, (list, tuple)) or hasattr(message, 'tolist'):
        return [message_to_dict(item) for item in message]
    return message


def point(x, y):
    """Return a geometry_msgs/Point in the plane [units]."""
    return Point(x=float(x), y=float(y), z=0.0)


def square_obstacle(obstacle_id, x, y, size):
    """Return an Obstacle message for the square [x, x+size] x [y, y+size] [units]."""
    return Obstacle(id=obstacle_id, corners=[
        point(x, y), point(x + size, y), point(x + size, y + size), point(x, y + size)])


def sample_robot_state():
    """Return a RobotState with every field set to a distinct, non-default value."""
    state = RobotState()
    state.header.stamp.sec = 1234
    state.header.stamp.nanosec = 567
    state.header.frame_id = 'world'
    state.robot_id = 7
    state.iteration = 42
    state.position = point(3.25, 4.5)
    state.velocity.x = -0.75
    state.velocity.y = 0.5
    state.personal_best = point(2.5, 6.125)
    state.personal_best_fitness = 16.5
    state.fitness = 17.25
    state.avoidance = RobotState.AVOIDANCE_DRIFT
    state.discovered_obstacles = [
        square_obstacle(1, 4.0, 4.0, 2.0),
        square_obstacle(2, 10.5, 3.0, 2.0),
        square_obstacle(3, 7.0, 12.25, 2.0),
    ]
    state.reached = True
    return state


def trace_difference(ours, theirs):
    """
    Return where two drive traces first differ, in one line (None: they are equal).

    Compared as a whole, a failing ``==`` of two traces of thousands of poses makes pytest
    compute a diff for many minutes; this names the first difference instead.
    """
    if ours.period_ns != theirs.period_ns:
        return f'tick period {ours.period_ns} ns against {theirs.period_ns} ns'
    if ours.iterations != theirs.iterations:
        tick = next((j for j, (a, b) in enumerate(zip(ours.iterations, theirs.iterations))
                     if a != b), min(len(ours.iterations), len(theirs.iterations)))
        return (f'{len(ours.iterations)} ticks against {len(theirs.iterations)}; tick {tick} '
                f'in iteration {ours.iterations[tick:tick + 1]} against '
                f'{theirs.iterations[tick:tick + 1]}')
    for robot, (a, b) in enumerate(zip(ours.poses, theirs.poses)):
        if a != b:
            tick = next((j for j, (p, q) in enumerate(zip(a, b)) if p != q), min(len(a), len(b)))
            return (f'robot {robot}: {len(a)} poses against {len(b)}; tick {tick}: '
                    f'{a[tick:tick + 1]} against {b[tick:tick + 1]}')
    if len(ours.poses) != len(theirs.poses):
        return f'{len(ours.poses)} robots against {len(theirs.poses)}'
    return None
