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
radius 0.15 do not fit. The rule for robots with a radius: every robot's centre in the
completion disk or, when that disk cannot hold them at two radii apart, in the smallest
disk about the target that packs them: the disk through the ``N``-th nearest point to the
target of the hexagonal lattice of spacing two radii centred on the target
(:func:`packing_radius`; the densest packing of the plane, so within a few per cent of the
best known packings of ``N`` equal circles in a disk). Point robots (the paper's profile)
keep the completion distance as it is.
"""

import functools
import math

# The rule's name, as the JSON result states it.
ARRIVAL_RULE = ('every robot within the completion distance of the target or, for robots '
                'of a radius that the completion disk cannot hold two radii apart, within '
                'the smallest disk about the target holding that many points of the '
                'hexagonal lattice of spacing two radii centred on the target')


@functools.lru_cache(maxsize=64)
def packing_radius(robots: int, robot_radius: float) -> float:
    """
    Return the radius [units] of the smallest disk about the target that packs the robots.

    The distance from the target of the ``robots``-th nearest point of the hexagonal lattice
    of spacing ``2 robot_radius`` with a point on the target (0 for one robot).
    """
    if robots < 1:
        raise ValueError(f'robots must be 1 or more (got {robots!r})')
    if not (robot_radius > 0 and math.isfinite(robot_radius)):
        raise ValueError(f'robot radius must be a positive number (got {robot_radius!r})')
    spacing = 2.0 * robot_radius
    rings = math.isqrt(robots) + 2
    distances = sorted(spacing * math.hypot(i + 0.5 * j, 0.5 * math.sqrt(3.0) * j)
                       for i in range(-rings, rings + 1) for j in range(-rings, rings + 1))
    return distances[robots - 1]


def arrival_radius(completion_radius: float, robots: int, robot_radius: float) -> float:
    """
    Return the distance [units] of the target within which every robot must be.

    ``completion_radius`` for point robots (``robot_radius`` 0) or when its disk holds the
    robots two radii apart; else :func:`packing_radius`.
    """
    if robot_radius <= 0.0:
        return completion_radius
    return max(completion_radius, packing_radius(robots, robot_radius))
