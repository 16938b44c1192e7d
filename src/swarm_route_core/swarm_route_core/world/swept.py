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
Whether a robot and a moving rectangle meet during a step, in continuous time.

Pure module: standard library only. Time is in iterations (real numbers: iteration ``k``'s
step runs from time ``k - 1`` to ``k``). During a step the robot moves along a straight
line at constant speed; a moving obstacle moves at its constant velocity too, except that
it may bounce off a world edge within the step, so its path is piecewise linear. Its
*knots* (:meth:`moving.MovingObstacle.knots`) are the times at which the pieces meet, with
the rectangle there: the step's start and end, and each bounce between.

Within a piece both motions are linear, so the robot's position relative to the rectangle
is linear too, and "the robot's centre is strictly inside the rectangle grown by the robot
radius" is four linear inequalities in time: their solution is one open interval, found
exactly (:func:`contact_intervals`). That is the relative segment against the grown
rectangle, piece by piece. A radius of 0 is a point robot (the paper's). The grown
rectangle has square corners: a disc touching a rectangle's corner diagonally counts a
little early (by at most ``(sqrt(2) - 1) radius``), the same growth the safe profile plans
with (:func:`move_checks.inflate`).
"""

import math
from typing import List, Optional, Sequence, Tuple, Union

from .geometry import Point, Rectangle, World
from .moving import Knot, MovingObstacle, Sighting

Moving = Union[MovingObstacle, Sighting]


def _open_interval(c0: float, c1: float, low: float, high: float) -> Tuple[float, float]:
    # Narrow the open interval (low, high) of u to where c0 + c1 u > 0.
    if c1 > 0.0:
        return max(low, -c0 / c1), high
    if c1 < 0.0:
        return low, min(high, -c0 / c1)
    return (low, high) if c0 > 0.0 else (math.inf, -math.inf)


def _piece(a: Point, b: Point, ra: Rectangle, rb: Rectangle,
           radius: float) -> Optional[Tuple[float, float]]:
    # The open interval of u in [0, 1] in which the robot at a + u (b - a) is strictly
    # inside the rectangle ra + u (rb - ra) grown by radius; None if it never is.
    low, high = -math.inf, math.inf
    for c0, c1 in ((a[0] - ra.min_x + radius, (b[0] - a[0]) - (rb.min_x - ra.min_x)),
                   (ra.max_x + radius - a[0], (rb.max_x - ra.max_x) - (b[0] - a[0])),
                   (a[1] - ra.min_y + radius, (b[1] - a[1]) - (rb.min_y - ra.min_y)),
                   (ra.max_y + radius - a[1], (rb.max_y - ra.max_y) - (b[1] - a[1]))):
        low, high = _open_interval(c0, c1, low, high)
        if not low < high:
            return None
    if low >= 1.0 or high <= 0.0:
        return None
    return max(low, 0.0), min(high, 1.0)


def contact_intervals(start: Point, end: Point, path: Sequence[Knot],
                      radius: float = 0.0) -> List[Tuple[float, float]]:
    """
    Return when a robot moving from ``start`` to ``end`` is inside a moving obstacle.

    The robot moves at constant speed over the time ``path`` spans (its first knot's time
    to its last's, :meth:`moving.MovingObstacle.knots`); it is inside while its centre is
    strictly inside the obstacle's rectangle grown by ``radius`` [units]. The answer is a
    list of open intervals ``(entry, exit)`` of the fraction of the move (0 at ``start``, 1
    at ``end``), one per piece of the obstacle's path that the robot meets, in time order
    (those of consecutive pieces may join); empty if the two never meet. A path of one
    knot (no time passes) is a robot at ``start`` against the rectangle there:
    ``[(0.0, 0.0)]`` if inside.
    """
    if not radius >= 0.0:
        raise ValueError(f'robot radius must be >= 0 (got {radius!r})')
    if len(path) == 1:
        rect = path[0][1].inflated(radius) if radius > 0.0 else path[0][1]
        return [(0.0, 0.0)] if rect.contains(start) else []
    t0, t1 = path[0][0], path[-1][0]
    duration = t1 - t0
    dx, dy = end[0] - start[0], end[1] - start[1]
    intervals = []
    for (ta, ra), (tb, rb) in zip(path[:-1], path[1:]):
        sa, sb = (ta - t0) / duration, (tb - t0) / duration
        a = (start[0] + sa * dx, start[1] + sa * dy)
        b = end if sb == 1.0 else (start[0] + sb * dx, start[1] + sb * dy)
        hit = _piece(a, b, ra, rb, radius)
        if hit is not None:
            intervals.append((sa + hit[0] * (sb - sa), sa + hit[1] * (sb - sa)))
    return intervals


def first_contact(start: Point, end: Point, path: Sequence[Knot],
                  radius: float = 0.0) -> Optional[float]:
    """Return the fraction of the move at which the robot first meets the obstacle, or None."""
    intervals = contact_intervals(start, end, path, radius)
    return intervals[0][0] if intervals else None


def meets(start: Point, end: Point, path: Sequence[Knot], radius: float = 0.0) -> bool:
    """Return True if the robot moving from ``start`` to ``end`` ever meets the obstacle."""
    return bool(contact_intervals(start, end, path, radius))


def obstacles_met(start: Point, end: Point, iteration: int, moving: Sequence[Moving],
                  world: World, radius: float = 0.0) -> List[int]:
    """
    Return the ids of the moving obstacles a robot meets during step ``iteration``.

    The robot moves from ``start`` (at time ``iteration - 1``) to ``end`` (at
    ``iteration``); ``moving`` are :class:`moving.MovingObstacle` or their sightings.
    """
    return [m.id for m in moving
            if contact_intervals(start, end, m.knots(iteration - 1, iteration, world), radius)]
