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
Planar geometry of the swarm's world: points, axis-aligned rectangles, sensing.

Pure module: standard library only. Points are ``(x, y)`` tuples in world units.
An obstacle's *interior* is the open rectangle; its boundary is free space, so a robot may
touch an edge or pass exactly through a corner (the paper checks "inside the obstacle").
"""

from dataclasses import dataclass
import math
from typing import Iterable, List, Optional, Sequence, Tuple

Point = Tuple[float, float]


@dataclass(frozen=True)
class Rectangle:
    """An axis-aligned obstacle ``[min_x, max_x] x [min_y, max_y]`` [units] with an id."""

    id: int  # noqa: A003, the paper and the messages call it id
    min_x: float
    min_y: float
    max_x: float
    max_y: float

    def __post_init__(self):
        """Refuse degenerate or non-finite rectangles."""
        values = (self.min_x, self.min_y, self.max_x, self.max_y)
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f'rectangle {self.id}: non-finite bound in {values}')
        if not (self.max_x > self.min_x and self.max_y > self.min_y):
            raise ValueError(
                f'rectangle {self.id}: max {(self.max_x, self.max_y)} must exceed '
                f'min {(self.min_x, self.min_y)} in both axes')

    @property
    def corners(self) -> Tuple[Point, Point, Point, Point]:
        """Return the four corners counter-clockwise from the lower-left one."""
        return ((self.min_x, self.min_y), (self.max_x, self.min_y),
                (self.max_x, self.max_y), (self.min_x, self.max_y))

    def contains(self, point: Point) -> bool:
        """Return True if ``point`` lies strictly inside (not on the boundary)."""
        x, y = point
        return self.min_x < x < self.max_x and self.min_y < y < self.max_y

    def distance_to(self, point: Point) -> float:
        """Return the Euclidean distance [units] from ``point`` to the rectangle (0 inside)."""
        x, y = point
        dx = max(self.min_x - x, 0.0, x - self.max_x)
        dy = max(self.min_y - y, 0.0, y - self.max_y)
        return math.hypot(dx, dy)

    def overlaps(self, other: 'Rectangle') -> bool:
        """Return True if the interiors of the two rectangles intersect."""
        return (self.min_x < other.max_x and other.min_x < self.max_x
                and self.min_y < other.max_y and other.min_y < self.max_y)

    def crossed_by(self, start: Point, end: Point) -> bool:
        """
        Return True if the segment ``start``-``end`` passes through the interior.

        Liang-Barsky clipping against the closed rectangle, then a check that the clipped
        piece is not just a touch of the boundary (its midpoint must be strictly inside).
        """
        return self.entry_fraction(start, end) is not None

    def entry_fraction(self, start: Point, end: Point) -> Optional[float]:
        """
        Return where the segment ``start``-``end`` enters the interior, or None if it never does.

        The result ``t`` in ``[0, 1]`` is the fraction of the segment from ``start`` at which
        its clipped piece through the closed rectangle begins (see :meth:`crossed_by`).
        """
        (x0, y0), (x1, y1) = start, end
        dx, dy = x1 - x0, y1 - y0
        t_enter, t_exit = 0.0, 1.0
        for p, q in ((-dx, x0 - self.min_x), (dx, self.max_x - x0),
                     (-dy, y0 - self.min_y), (dy, self.max_y - y0)):
            if p == 0.0:
                if q < 0.0:
                    return None
                continue
            t = q / p
            if p < 0.0:
                t_enter = max(t_enter, t)
            else:
                t_exit = min(t_exit, t)
            if t_enter > t_exit:
                return None
        t_mid = 0.5 * (t_enter + t_exit)
        return t_enter if self.contains((x0 + t_mid * dx, y0 + t_mid * dy)) else None

    def inflated(self, margin: float) -> 'Rectangle':
        """Return the rectangle grown by ``margin`` [units] on every side (same id)."""
        return Rectangle(self.id, self.min_x - margin, self.min_y - margin,
                         self.max_x + margin, self.max_y + margin)


@dataclass(frozen=True)
class World:
    """The rectangular search space ``[0, width] x [0, height]`` [units]."""

    width: float
    height: float

    def contains(self, point: Point) -> bool:
        """Return True if ``point`` lies in the closed world rectangle."""
        x, y = point
        return 0.0 <= x <= self.width and 0.0 <= y <= self.height

    def clip(self, point: Point) -> Point:
        """Return ``point`` moved to the nearest point of the world."""
        x, y = point
        return (min(max(x, 0.0), self.width), min(max(y, 0.0), self.height))

    def contains_rectangle(self, rect: Rectangle) -> bool:
        """Return True if ``rect`` lies entirely inside the world."""
        return (rect.min_x >= 0.0 and rect.min_y >= 0.0
                and rect.max_x <= self.width and rect.max_y <= self.height)


def distance(a: Point, b: Point) -> float:
    """Return the Euclidean distance between two points [units]."""
    return math.hypot(a[0] - b[0], a[1] - b[1])


def first_containing(obstacles: Iterable[Rectangle], point: Point) -> Optional[Rectangle]:
    """Return the lowest-id obstacle whose interior holds ``point``, or None."""
    inside = [rect for rect in obstacles if rect.contains(point)]
    return min(inside, key=lambda rect: rect.id) if inside else None


def sense(position: Point, obstacles: Sequence[Rectangle],
          sensor_range: float) -> List[Rectangle]:
    """Return the obstacles whose boundary comes within ``sensor_range`` [units], by id."""
    # A box test a little wider than the range first (every rectangle within range passes
    # it), so that only the near ones pay for the exact distance.
    x, y = position
    box = sensor_range * (1.0 + 1e-9) + 1e-9
    return sorted((rect for rect in obstacles
                   if rect.min_x - x <= box and x - rect.max_x <= box and rect.min_y - y <= box
                   and y - rect.max_y <= box and rect.distance_to(position) <= sensor_range),
                  key=lambda rect: rect.id)
