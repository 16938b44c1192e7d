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
Moving obstacles: rectangles that travel at a constant speed and bounce off the world's edges.

Pure module: standard library only. A moving obstacle is given by where it is at iteration 0
and its velocity [units/iteration]; :meth:`MovingObstacle.at` says where it is at any
iteration, in closed form, so the world node, the headless simulator and the metrics agree
on every position without stepping anything. Along each axis the rectangle's lower edge
travels in ``[0, world size - rectangle size]`` and is reflected at both ends (a triangle
wave), which keeps the whole rectangle inside the world. Time may be any real number
[iterations]: between two iterations an obstacle moves in a straight line but for its
bounces, and :meth:`MovingObstacle.knots` says where those are (for :mod:`swept`, the
continuous-time contact of a robot and a moving obstacle during a step).
"""

from dataclasses import dataclass
import math
from typing import List, Sequence, Tuple

from .geometry import Point, Rectangle, World


# Where a moving obstacle is at a time: (time [iterations], rectangle then).
Knot = Tuple[float, Rectangle]


def _reflect(start: float, speed: float, span: float, iteration: float) -> Tuple[float, float]:
    """Return the position and velocity at ``iteration`` of a point bouncing in [0, span]."""
    if span <= 0.0 or speed == 0.0:
        return start, (speed if span > 0.0 else 0.0)
    travelled = (start + speed * iteration) % (2.0 * span)
    if travelled <= span:
        return travelled, speed
    return 2.0 * span - travelled, -speed


def _bounces(start: float, speed: float, span: float, t0: float, t1: float) -> List[float]:
    # The times in (t0, t1) at which a point bouncing as _reflect has it reaches an end of
    # its span: where start + speed * t is a whole multiple of the span.
    if span <= 0.0 or speed == 0.0:
        return []
    a, b = start + speed * t0, start + speed * t1
    low, high = min(a, b), max(a, b)
    times = []
    for m in range(math.floor(low / span) + 1, math.ceil(high / span)):
        t = (m * span - start) / speed
        if t0 < t < t1:
            times.append(t)
    return times


@dataclass(frozen=True)
class MovingObstacle:
    """A rectangle at iteration 0 and its velocity [units/iteration]."""

    rect: Rectangle
    velocity: Point

    def __post_init__(self):
        """Refuse a non-finite velocity."""
        if not all(math.isfinite(v) for v in self.velocity):
            raise ValueError(f'moving obstacle {self.rect.id}: non-finite velocity '
                             f'{self.velocity}')

    @property
    def id(self) -> int:  # noqa: A003, the paper and the messages call it id
        """Return the obstacle's identifier, its rectangle's."""
        return self.rect.id

    def state_at(self, iteration: float, world: World) -> Tuple[Rectangle, Point]:
        """Return the rectangle and its velocity at ``iteration`` (after every bounce)."""
        r = self.rect
        width, height = r.max_x - r.min_x, r.max_y - r.min_y
        x, vx = _reflect(r.min_x, self.velocity[0], world.width - width, iteration)
        y, vy = _reflect(r.min_y, self.velocity[1], world.height - height, iteration)
        return Rectangle(r.id, x, y, x + width, y + height), (vx, vy)

    def at(self, iteration: float, world: World) -> Rectangle:
        """Return where the rectangle is at ``iteration``."""
        return self.state_at(iteration, world)[0]

    def knots(self, t0: float, t1: float, world: World) -> Tuple[Knot, ...]:
        """
        Return where the rectangle is from time ``t0`` to ``t1`` [iterations], in time order.

        Between two consecutive knots it moves in a straight line: the first knot is at
        ``t0``, the last at ``t1`` (one knot if they are equal), the others at the bounces
        between. Raises ValueError if ``t1 < t0``.
        """
        if not t1 >= t0:
            raise ValueError(f'a time span must not end before it begins (got {t0} to {t1})')
        r, (vx, vy) = self.rect, self.velocity
        inner = sorted(set(
            _bounces(r.min_x, vx, world.width - (r.max_x - r.min_x), t0, t1)
            + _bounces(r.min_y, vy, world.height - (r.max_y - r.min_y), t0, t1)))
        times = [t0, *inner] + ([t1] if t1 > t0 else [])
        return tuple((t, self.at(t, world)) for t in times)


def obstacles_at(static: Sequence[Rectangle], moving: Sequence[MovingObstacle],
                 iteration: int, world: World) -> Tuple[Rectangle, ...]:
    """Return every obstacle where it is at ``iteration``: the static ones, then the moving."""
    if not moving:
        return tuple(static)
    return tuple(static) + tuple(m.at(iteration, world) for m in moving)


@dataclass(frozen=True)
class Sighting:
    """A moving obstacle as a robot saw it: its rectangle and velocity at ``iteration``."""

    rect: Rectangle
    velocity: Point
    iteration: int

    @property
    def id(self) -> int:  # noqa: A003, the paper and the messages call it id
        """Return the obstacle's id."""
        return self.rect.id

    def predicted(self, iteration: int, world: World) -> Rectangle:
        """
        Return where the obstacle will be at ``iteration`` by its motion model.

        The motion is known (constant velocity, bouncing off the world's edges), so the
        prediction from a sighting is exact as long as nothing else moves the obstacle.
        """
        if iteration == self.iteration:
            return self.rect
        return MovingObstacle(self.rect, self.velocity).at(iteration - self.iteration, world)

    def knots(self, t0: float, t1: float, world: World) -> Tuple[Knot, ...]:
        """Return where its motion model has it from ``t0`` to ``t1``: see ``MovingObstacle``."""
        path = MovingObstacle(self.rect, self.velocity).knots(t0 - self.iteration,
                                                              t1 - self.iteration, world)
        return tuple((t + self.iteration, rect) for t, rect in path)


def sightings_at(moving: Sequence[MovingObstacle], iteration: int,
                 world: World) -> Tuple[Sighting, ...]:
    """Return every moving obstacle as it would be seen at ``iteration``."""
    return tuple(Sighting(*m.state_at(iteration, world), iteration) for m in moving)
