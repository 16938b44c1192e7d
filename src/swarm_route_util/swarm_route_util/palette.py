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
The robots' colours, one palette for every drawing: markers, the live scene, the plots.

Robot ``i`` is drawn in ``ROBOT_RGB[i % 20]``: matplotlib's tab10 first (the route plots'
colours since the start, and the shipped RViz config's), then tab20's ten lighter shades of
the same hues, so that twenty robots get twenty distinct colours. Plain numbers from the
standard library, so that pure code (the live scene) and the nodes share it.
"""

from typing import Tuple

RGB = Tuple[float, float, float]

_TAB10 = ((31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189),
          (140, 86, 75), (227, 119, 194), (127, 127, 127), (188, 189, 34), (23, 190, 207))
_TAB20_LIGHT = ((174, 199, 232), (255, 187, 120), (152, 223, 138), (255, 152, 150),
                (197, 176, 213), (196, 156, 148), (247, 182, 210), (199, 199, 199),
                (219, 219, 141), (158, 218, 229))
ROBOT_RGB: Tuple[RGB, ...] = tuple((r / 255, g / 255, b / 255)
                                   for r, g, b in _TAB10 + _TAB20_LIGHT)


def robot_rgb(robot: int) -> RGB:
    """Return robot ``robot``'s colour: red, green, blue in 0..1."""
    return ROBOT_RGB[robot % len(ROBOT_RGB)]
