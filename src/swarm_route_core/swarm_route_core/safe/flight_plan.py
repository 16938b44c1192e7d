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
The swarm's flight from moving obstacles: one plan that every robot computes alike.

Pure module: standard library only. Points are
``(x, y)`` tuples in world units.

A robot standing where a moving obstacle is or will be within the look-ahead (a *fleeing*
robot) has little time, and its peers' buffered Voronoi cells may leave it no way out:
packed robots under an obstacle's path each wait for the other. So the fleeing robots get
their ends from one plan, computed from what all robots know alike (the iteration-``k - 1``
positions, the obstacles where they will be, the world): one by one, those with the
shortest way out first (a file of robots leaves from its front, each following into the
room the one before left), each takes the best end within ``v_max`` that keeps
``2 radius`` from every end already taken and from every robot not planned yet, where it
stands now. The plan depends on the positions as a set, not on their order, so every robot
derives the very same ends; a fleeing robot goes exactly to its end, and the others keep off
the ends with half-planes (:func:`cells.keep_off`), so every pair ends ``2 radius`` apart.

With the obstacles' motion (:class:`sweeps.Sweeps`) the plan is in continuous time: a robot
also flees if an obstacle comes over where it stands during the step, an end is good only if
the move to it meets no moving obstacle on the way (before anything else; the move may then
pass where one will be when the step ends, as a robot fleeing ahead of it must, but better
not), and of two ends clear equally many layers the one clear for longer after is better.
"""

import functools
import math
from typing import Dict, List, Optional, Sequence, Tuple

from .cells import buffer_width
from .projection import cap_step
from .sweeps import Sweeps
from ..world.geometry import Point, Rectangle, World

# Directions tried for a way out, and the fractions of v_max along each.
FLIGHT_HEADINGS = 24
FLIGHT_REACHES = (1.0, 0.75, 0.5, 0.25)
# A way out across an obstacle's edge ends this far beyond it [units].
_EXIT_MARGIN = 1e-6

# Where obstacles are (grown by the robot radius): item 0 at the step's end, item j at j
# iterations after it.
Layers = Tuple[Tuple[Rectangle, ...], ...]


def flight_plan(positions: Sequence[Point], layers: Layers, world: World, v_max: float,
                radius: float, sweep: Optional[Sweeps] = None) -> Dict[Point, Point]:
    """
    Return the fleeing robots' ends, by their iteration-``k - 1`` positions.

    ``positions`` are all robots' positions (in any order: the plan is the same); ``layers``
    where the obstacles are, grown by ``radius``, at the step's end (item 0) and the
    iterations after; ``sweep`` (if given) the moving obstacles' motion over the step and
    after. A robot flees if one of the layers holds its position, or the motion comes over
    it during the step.
    """
    return dict(_plan(tuple(sorted(positions)), layers, world, v_max, radius, sweep or None))


@functools.lru_cache(maxsize=64)
def _plan(positions: Tuple[Point, ...], layers: Layers, world: World, v_max: float,
          radius: float, sweep: Optional[Sweeps]) -> Tuple[Tuple[Point, Point], ...]:
    fleeing = sorted((p for p in positions if safe_until(p, layers) < len(layers)
                      or (sweep is not None and not sweep.step_clear(p, p))),
                     key=lambda p: (way_out_length(p, layers), p))
    claims = {p: p for p in positions}   # where each robot will be, as far as known yet
    ends = []
    for position in fleeing:
        del claims[position]
        end = _best_end(position, list(claims.values()), layers, world, v_max, radius, sweep)
        claims[position] = end
        ends.append((position, end))
    return tuple(ends)


def safe_until(point: Point, layers: Layers) -> int:
    """Return the first layer holding ``point`` (``len(layers)`` if none does)."""
    for index, layer in enumerate(layers):
        if any(rect.contains(point) for rect in layer):
            return index
    return len(layers)


def way_out_length(point: Point, layers: Layers) -> float:
    """Return how far ``point`` lies inside the obstacles holding it: the nearest edge's."""
    return max((min(point[0] - r.min_x, r.max_x - point[0], point[1] - r.min_y,
                    r.max_y - point[1])
                for layer in layers for r in layer if r.contains(point)), default=0.0)


def _candidates(position: Point, layers: Layers, world: World, v_max: float) -> List[Point]:
    # Straight across each edge of every obstacle holding the robot, and a fan of headings.
    x, y = position
    ends = []
    for rect in (r for layer in layers for r in layer if r.contains(position)):
        ends += [(rect.min_x - _EXIT_MARGIN, y), (rect.max_x + _EXIT_MARGIN, y),
                 (x, rect.min_y - _EXIT_MARGIN), (x, rect.max_y + _EXIT_MARGIN)]
    for k in range(FLIGHT_HEADINGS):
        heading = 2.0 * math.pi * k / FLIGHT_HEADINGS
        ends += [(x + f * v_max * math.cos(heading), y + f * v_max * math.sin(heading))
                 for f in FLIGHT_REACHES]
    ends = [cap_step(position, end, v_max) for end in ends]
    return [end for end in ends if world.contains(end)]


def _crossable(position: Point, obstacles: Sequence[Rectangle],
               radius: float) -> List[Rectangle]:
    # What a move must not pass through: the grown obstacles not holding the robot, and
    # the real extent of those holding it, unless that holds it too (then it is too late).
    kept = []
    for rect in obstacles:
        if rect.contains(position):
            rect = rect.inflated(-radius)
        if not rect.contains(position):
            kept.append(rect)
    return kept


def _best_end(position: Point, claims: Sequence[Point], layers: Layers, world: World,
              v_max: float, radius: float, sweep: Optional[Sweeps]) -> Point:
    # The end that stays clear longest, then the one least deep in the obstacles, then
    # the shortest move; standing still if none is better (standing still always is
    # clear of the claims). With the motion, first of all a move that meets none on the way.
    buffer = buffer_width(radius)
    now = _crossable(position, layers[0], radius)
    # With the motion, a move may pass where a moving obstacle will be when the step ends
    # (fleeing ahead of it, it must), though better not; never through a static one.
    moving = [] if sweep is None else [rect for rect in now if rect.id in sweep.ids]
    now = [rect for rect in now if rect not in moving]
    best = position
    best_key = _end_key(position, position, layers, sweep, moving)
    for end in _candidates(position, layers, world, v_max):
        if any(math.dist(end, claim) < buffer for claim in claims):
            continue
        if any(rect.crossed_by(position, end) for rect in now):
            continue
        key = _end_key(position, end, layers, sweep, moving)
        if key > best_key:
            best, best_key = end, key
    return best


def _end_key(position: Point, end: Point, layers: Layers, sweep: Optional[Sweeps],
             moving: Sequence[Rectangle]) -> tuple:
    key = (safe_until(end, layers), -way_out_length(end, layers), -math.dist(position, end))
    if sweep is None:
        return key
    behind = not any(rect.crossed_by(position, end) for rect in moving)
    return (sweep.step_clear(position, end), behind, key[0], sweep.clear_for(end)) + key[1:]
