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
The unicycle: a differential-drive base integrated at a fixed rate, and its odometry.

Pure module: standard library only. :func:`integrate` advances a pose by one tick of a
constant command along the exact arc (a straight line when the angular speed is zero), so
the stand-in base and the headless simulator compute the very same floats. Odometry carries
the heading as a quaternion about z; :func:`observed` is the pose as a robot reads it back
(:func:`heading_quaternion` then :func:`quaternion_heading`), which both use.
"""

import math
from typing import Tuple

from .follower import Pose, wrap_angle


def integrate(pose: Pose, linear: float, angular: float, period: float) -> Pose:
    """
    Return ``pose`` after ``period`` [s] of ``linear`` [units/s] and ``angular`` [rad/s].

    The exact unicycle motion, an arc of radius ``linear / angular`` (a straight line for
    no turn), written as its chord: ``linear * period * sin(turn / 2) / (turn / 2)`` long,
    at the heading plus half the turn, which stays exact for the tiniest turns (the arc's
    centre form cancels catastrophically there).
    """
    half = 0.5 * angular * period
    chord = linear * period * (math.sin(half) / half if half != 0.0 else 1.0)
    direction = pose.heading + half
    return Pose(pose.x + chord * math.cos(direction), pose.y + chord * math.sin(direction),
                wrap_angle(pose.heading + 2.0 * half))


def heading_quaternion(heading: float) -> Tuple[float, float]:
    """Return the ``(z, w)`` of the rotation by ``heading`` [rad] about z (x = y = 0)."""
    return math.sin(0.5 * heading), math.cos(0.5 * heading)


def quaternion_heading(z: float, w: float) -> float:
    """Return the heading [rad] of a rotation about z given as its quaternion's ``z, w``."""
    return wrap_angle(2.0 * math.atan2(z, w))


def observed(pose: Pose) -> Pose:
    """Return ``pose`` as odometry reports it: the heading through its quaternion."""
    return Pose(pose.x, pose.y, quaternion_heading(*heading_quaternion(pose.heading)))
