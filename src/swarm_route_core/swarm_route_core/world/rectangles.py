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
Obstacles as their four corners: the wire form of a rectangle, checked on the way in.

Pure module: standard library only.
"""

import math
from typing import Sequence

from .geometry import Point, Rectangle


def rectangle_from_corners(obstacle_id: int, corners: Sequence[Point]) -> Rectangle:
    """
    Return the rectangle whose four corners are given in ``Rectangle.corners`` order.

    Raises ValueError unless the corners are finite and form an axis-aligned rectangle of
    positive size, lower-left first and counter-clockwise (lower-right, upper-right,
    upper-left).
    """
    if len(corners) != 4:
        raise ValueError(f'obstacle {obstacle_id}: {len(corners)} corners, not 4')
    (x0, y0), (x1, y1), (x2, y2), (x3, y3) = corners
    if not all(math.isfinite(v) for v in (x0, y0, x1, y1, x2, y2, x3, y3)):
        raise ValueError(f'obstacle {obstacle_id}: a corner is not finite')
    if not (y0 == y1 and x1 == x2 and y2 == y3 and x3 == x0 and x1 > x0 and y2 > y1):
        raise ValueError(f'obstacle {obstacle_id}: corners {list(corners)} are not an '
                         'axis-aligned rectangle in counter-clockwise order')
    return Rectangle(obstacle_id, x0, y0, x2, y2)
