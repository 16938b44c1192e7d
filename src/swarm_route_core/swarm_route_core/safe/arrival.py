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
Arrival at scale: the disk about the target that every robot of a swarm must be in.

Pure module: standard library only. The paper's run is complete when every robot is within
the completion distance (half the sensor range) of the target. Robots of radius ``r`` must
stay two radii apart, and a disk of radius 1 holds only so many of them: 100 robots of
radius 0.15 do not fit. The rule for robots with a radius:

- when the completion disk can hold them two radii apart (the ``N``-th nearest point to the
  target of the hexagonal lattice of spacing ``2 r`` centred on it lies within the
  completion distance, :func:`packing_radius`), every robot's centre in the completion disk;
- else the swarm is *crowded*: every robot has a slot of its own, the ``N`` points nearest
  the target of the hexagonal lattice of spacing :data:`SLOT_SPACING` diameters centred on
  it (robot ``i`` the ``i``-th nearest, :func:`lattice_slot`), and every robot's centre
  must be within the disk through the farthest slot grown by one radius
  (:func:`arrival_radius`).

The densest disk (the lattice at ``2 r``, 98.5 % of the hexagonal packing's density for 100
robots) was this rule's first form; a swarm does not reach it: 100 safe robots of radius
0.15 had 88 in that disk after 300 iterations, the last ones jammed 2.2 to 2.4 units out,
as robots that may not touch cannot be pushed into a perfect lattice. Slots 1.25 diameters
apart leave each robot room to pass its neighbours on the way in. Point robots (the paper's
profile) keep the completion distance as it is.
"""

import functools
import math
from typing import List, Tuple

# Neighbouring arrival slots are this many robot diameters apart.
SLOT_SPACING = 1.25

# The rule's name, as the JSON result states it.
ARRIVAL_RULE = ('every robot within the completion distance of the target or, for robots '
                'of a radius that the completion disk cannot hold two radii apart, within '
                'the disk about the target through the farthest of their slots (the points '
                'of the hexagonal lattice of spacing 1.25 diameters centred on the target '
                'nearest to it, one a robot) grown by one robot radius')


def _check(robots: int, robot_radius: float) -> None:
    if robots < 1:
        raise ValueError(f'robots must be 1 or more (got {robots!r})')
    if not (robot_radius > 0 and math.isfinite(robot_radius)):
        raise ValueError(f'robot radius must be a positive number (got {robot_radius!r})')


@functools.lru_cache(maxsize=64)
def _lattice(robots: int, spacing: float) -> Tuple[Tuple[float, float], ...]:
    # The ``robots`` points of the hexagonal lattice of ``spacing`` with a point on the origin
    # nearest to it, by distance, then counter-clockwise from the +x axis.
    rings = math.isqrt(robots) + 2
    points: List[Tuple[float, float, float, float]] = []
    for i in range(-rings, rings + 1):
        for j in range(-rings, rings + 1):
            x, y = spacing * (i + 0.5 * j), spacing * 0.5 * math.sqrt(3.0) * j
            angle = math.atan2(y, x) % (2.0 * math.pi)
            points.append((round(math.hypot(x, y) / spacing, 9), round(angle, 9), x, y))
    points.sort()
    return tuple((x, y) for _, _, x, y in points[:robots])


@functools.lru_cache(maxsize=64)
def packing_radius(robots: int, robot_radius: float) -> float:
    """
    Return the radius [units] of the smallest disk about the target that packs the robots.

    The distance from the target of the ``robots``-th nearest point of the hexagonal lattice
    of spacing ``2 robot_radius`` with a point on the target (0 for one robot).
    """
    _check(robots, robot_radius)
    return math.hypot(*_lattice(robots, 2.0 * robot_radius)[-1])


def crowded(completion_radius: float, robots: int, robot_radius: float) -> bool:
    """Tell whether the completion disk cannot hold ``robots`` robots two radii apart."""
    return robot_radius > 0.0 and packing_radius(robots, robot_radius) > completion_radius


def lattice_slot(robots: int, robot_radius: float, robot_id: int) -> Tuple[float, float]:
    """
    Return robot ``robot_id``'s slot of a crowded swarm, as an offset from the target [units].

    The ``robot_id``-th nearest point to the target of the hexagonal lattice of spacing
    :data:`SLOT_SPACING` diameters centred on it (ids from 0; an id beyond the swarm's
    size takes the slot of its remainder).
    """
    _check(robots, robot_radius)
    return _lattice(robots, 2.0 * SLOT_SPACING * robot_radius)[robot_id % robots]


def arrival_radius(completion_radius: float, robots: int, robot_radius: float) -> float:
    """
    Return the distance [units] of the target within which every robot must be.

    ``completion_radius`` for point robots (``robot_radius`` 0) or when its disk holds the
    robots two radii apart; else the farthest slot's distance plus ``robot_radius``.
    """
    if not crowded(completion_radius, robots, robot_radius):
        return completion_radius
    return math.hypot(*lattice_slot(robots, robot_radius, robots - 1)) + robot_radius
