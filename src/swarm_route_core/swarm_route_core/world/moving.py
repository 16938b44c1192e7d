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
wave), which keeps the whole rectangle inside the world.
"""

from dataclasses import dataclass
import math
from typing import Sequence, Tuple

from .geometry import Point, Rectangle, World


def _reflect(start: float, speed: float, span: float, iteration: int) -> Tuple[float, float]:
    """Return the position and velocity at ``iteration`` of a point bouncing in [0, span]."""
    if span <= 0.0 or speed == 0.0:
        return start, (speed if span > 0.0 else 0.0)
    travelled = (start + speed * iteration) % (2.0 * span)
    if travelled <= span:
        return travelled, speed
    return 2.0 * span - travelled, -speed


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

    def state_at(self, iteration: int, world: World) -> Tuple[Rectangle, Point]:
        """Return the rectangle and its velocity at ``iteration`` (after every bounce)."""
        r = self.rect
        width, height = r.max_x - r.min_x, r.max_y - r.min_y
        x, vx = _reflect(r.min_x, self.velocity[0], world.width - width, iteration)
        y, vy = _reflect(r.min_y, self.velocity[1], world.height - height, iteration)
        return Rectangle(r.id, x, y, x + width, y + height), (vx, vy)

    def at(self, iteration: int, world: World) -> Rectangle:
        """Return where the rectangle is at ``iteration``."""
        return self.state_at(iteration, world)[0]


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


def sightings_at(moving: Sequence[MovingObstacle], iteration: int,
                 world: World) -> Tuple[Sighting, ...]:
    """Return every moving obstacle as it would be seen at ``iteration``."""
    return tuple(Sighting(*m.state_at(iteration, world), iteration) for m in moving)
