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

Pure module: standard library only.
"""

from dataclasses import dataclass
import math
from typing import Optional, Sequence, Tuple

from ..world.geometry import distance, Point, Rectangle, World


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
                   angle_rad: float, world: World, swept: bool = False,
                   toward: Optional[Point] = None) -> DriftChoice:
    """
    Drift around ``obstacle``'s corner nearest to ``position`` by ``angle_rad`` (eq. 5).

    Of the two points on the circle, prefer the one whose summed distance to the obstacle's
    other three corners is larger (ties go to the counter-clockwise one); if it lies strictly
    inside a known obstacle or outside the world, take the other; if both do, return a
    choice with ``point=None``: the step is blocked. With ``swept`` (the safe profile's swept
    check) a point is blocked also when the chord to it passes through a known obstacle.
    With ``toward`` (the safe profile's target attraction) the point nearer to it is
    preferred instead (ties: counter-clockwise).
    """
    corner, candidates, preferred = _drift_circle(position, obstacle, angle_rad, toward)
    for index in (preferred, 1 - preferred):
        point = candidates[index]
        if _free(position, point, known_obstacles, world, swept):
            return DriftChoice(point, corner, candidates, preferred)
    return DriftChoice(None, corner, candidates, preferred)


# The drift fallback's further angles, as multiples of the drift angle, in the order tried
# after the drift angle itself: wider first (past a neighbouring obstacle), then narrower.
FALLBACK_ANGLE_FACTORS = (1.5, 2.0, 2.5, 0.5, 0.25)


def bounded_drift(position: Point, obstacle: Rectangle, known_obstacles: Sequence[Rectangle],
                  angle_rad: float, world: World, max_step: float,
                  swept: bool = True, toward: Optional[Point] = None) -> DriftChoice:
    """
    Drift like :func:`circular_drift`, never farther than ``max_step``, trying more points.

    The safe profile's drift fallback. Every point lies on the same circle about the nearest
    corner; an angle whose chord would exceed ``max_step`` [units] is narrowed to the angle
    whose chord is ``max_step`` (a shorter step along the circle). The drift angle is tried
    first (preferred point, then the other), then :data:`FALLBACK_ANGLE_FACTORS` times it
    (below 180 degrees). ``point`` is None only if every one of them is blocked. ``swept``
    and ``toward`` as for :func:`circular_drift`.
    """
    corner, candidates, preferred = _drift_circle(position, obstacle, angle_rad, toward)
    radius = distance(position, corner)
    # Narrowed by a hair so that the chord's float length stays within max_step.
    widest = math.pi if 2.0 * radius <= max_step else (
        2.0 * math.asin(max_step / (2.0 * radius)) * (1.0 - 1e-9))
    tried = set()
    for factor in (1.0,) + FALLBACK_ANGLE_FACTORS:
        angle = min(angle_rad * factor, widest, math.pi * (1.0 - 1e-9))
        if angle in tried:
            continue
        tried.add(angle)
        points = drift_points(position, corner, angle)
        for index in (preferred, 1 - preferred):
            point = points[index]
            if distance(position, point) <= max_step and _free(position, point,
                                                               known_obstacles, world, swept):
                return DriftChoice(point, corner, candidates, preferred)
    return DriftChoice(None, corner, candidates, preferred)


def _drift_circle(position: Point, obstacle: Rectangle, angle_rad: float,
                  toward: Optional[Point]) -> Tuple[Point, Tuple[Point, Point], int]:
    corners = obstacle.corners
    corner = min(corners, key=lambda c: distance(position, c))
    candidates = drift_points(position, corner, angle_rad)
    if toward is not None:
        gaps = [distance(point, toward) for point in candidates]
        return corner, candidates, 0 if gaps[0] <= gaps[1] else 1
    others = [c for c in corners if c != corner]
    spread = [sum(distance(point, c) for c in others) for point in candidates]
    preferred = 0 if spread[0] >= spread[1] else 1
    return corner, candidates, preferred


def _free(position: Point, point: Point, known_obstacles: Sequence[Rectangle], world: World,
          swept: bool) -> bool:
    if not world.contains(point) or any(rect.contains(point) for rect in known_obstacles):
        return False
    return not (swept and any(rect.crossed_by(position, point) for rect in known_obstacles))
