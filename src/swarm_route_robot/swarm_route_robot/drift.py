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
The paper's circular drift (section III): sidestep an obstacle around its nearest corner.

Pure module: standard library only (plus the world package's pure geometry).
"""

from dataclasses import dataclass
import math
from typing import Optional, Sequence, Tuple

from swarm_route_world.geometry import distance, Point, Rectangle, World


@dataclass(frozen=True)
class DriftChoice:
    """
    The outcome of one circular drift.

    ``point`` is where the robot goes, or None when both points on the circle are blocked
    (the robot stays put). ``corner`` is the circle's centre, ``candidates`` the two points
    at ``+angle`` and ``-angle`` in that order, ``preferred`` the index the choice rule
    picked first.
    """

    point: Optional[Point]
    corner: Point
    candidates: Tuple[Point, Point]
    preferred: int


def drift_points(position: Point, corner: Point, angle_rad: float) -> Tuple[Point, Point]:
    """
    Return the two points on the circle about ``corner`` through ``position``.

    They lie at ``+angle_rad`` (counter-clockwise) and ``-angle_rad`` from the robot's angle
    about the corner; each is a chord of length ``2 r sin(angle / 2)`` away from the robot.
    """
    dx, dy = position[0] - corner[0], position[1] - corner[1]
    radius = math.hypot(dx, dy)
    phi = math.atan2(dy, dx)
    return tuple(  # type: ignore[return-value]
        (corner[0] + radius * math.cos(phi + sign * angle_rad),
         corner[1] + radius * math.sin(phi + sign * angle_rad))
        for sign in (1.0, -1.0))


def circular_drift(position: Point, obstacle: Rectangle, known_obstacles: Sequence[Rectangle],
                   angle_rad: float, world: World) -> DriftChoice:
    """
    Drift around ``obstacle``'s corner nearest to ``position`` by ``angle_rad`` (eq. 5).

    Of the two points on the circle, prefer the one whose summed distance to the obstacle's
    other three corners is larger (ties go to the counter-clockwise one); if it lies strictly
    inside a known obstacle or outside the world, take the other; if both do, return a
    choice with ``point=None``: the step is blocked.
    """
    corners = obstacle.corners
    corner = min(corners, key=lambda c: distance(position, c))
    others = [c for c in corners if c != corner]
    candidates = drift_points(position, corner, angle_rad)
    spread = [sum(distance(point, c) for c in others) for point in candidates]
    preferred = 0 if spread[0] >= spread[1] else 1
    for index in (preferred, 1 - preferred):
        point = candidates[index]
        if world.contains(point) and not any(rect.contains(point) for rect in known_obstacles):
            return DriftChoice(point, corner, candidates, preferred)
    return DriftChoice(None, corner, candidates, preferred)
