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
The safe profile's stagnation escape: leave a trap along the known obstacles' boundary.

Pure module: standard library and numpy; the route is :mod:`visibility`'s (one graph per
known map, and per robot only the legs from where it stands).

A robot that has not come closer to the target for :data:`STALL_STEPS` steps (say at the
bottom of a U facing it) follows the boundary of the obstacles it knows, tangent-bug style:
its heading is the first leg of the shortest route to the target that keeps out of every
known (inflated) obstacle and treats unknown space as free. That route runs from corner to
corner of the known obstacles, so the robot moves along their outline, and each step replans
with what the swarm has learnt meanwhile. The escape ends once the robot is closer to the
target than where it got stuck and sees the target past every known obstacle.
"""

import functools
import math
from typing import List, Optional, Sequence, Tuple

import numpy as np

from .geometry import Point, Rectangle, World
from .visibility import line_of_sight, rectangle_bounds, sight_lines, VisibilityGraph

# Steps without progress before a robot escapes [iterations].
STALL_STEPS = 2
# Progress is coming closer to the target by this fraction of v_max.
PROGRESS_FRACTION = 0.1
# A robot of some size stuck this long [iterations] among its peers, moving less than this
# fraction of v_max, sidesteps in a random direction (see particle.step).
JIGGLE_STEPS = 5
JIGGLE_FRACTION = 0.1
# The route keeps this much [units] off the inflated obstacles, so that a move along it is
# never taken for one into them through rounding.
ROUTE_CLEARANCE = 1e-6


@functools.lru_cache(maxsize=128)
def _corner_routes(obstacles: Tuple[Rectangle, ...], target: Point,
                   world: World) -> Tuple[Tuple[Point, ...], Tuple[float, ...], np.ndarray]:
    # The visibility graph of the grown obstacles' corners and the target, solved once per
    # known map (the swarm shares it, and it changes only when an obstacle is discovered):
    # a pure function of its arguments, cached because every robot asks it every step.
    # The route's corners lie ROUTE_CLEARANCE outside the obstacles and its legs are checked
    # against the obstacles themselves: a leg that only grazes a corner is never taken for
    # one that crosses (at a corner the crossing test is at the mercy of rounding).
    grown = tuple(rect.inflated(ROUTE_CLEARANCE) for rect in obstacles)
    corners = [c for rect in grown for c in rect.corners
               if world.contains(c) and not any(other.contains(c) for other in obstacles)]
    nodes: List[Point] = [target] + corners
    remaining = VisibilityGraph(nodes, obstacles).route_lengths(0).tolist()
    return tuple(nodes[1:]), tuple(remaining[1:]), np.array(corners, dtype=float).reshape(-1, 2)


def detour_waypoint(position: Point, target: Point, obstacles: Sequence[Rectangle],
                    world: World, passage_margin: float = 0.0) -> Optional[Point]:
    """
    Return the next corner (or the target) on the shortest route around ``obstacles``.

    ``obstacles`` are the known ones, already grown by the robot radius; the route treats
    everything else as free. With ``passage_margin`` [units] the route between corners keeps
    that much farther from the obstacles, so it avoids gaps that robots can pass only one at
    a time, if there is another way; else it takes them. None if no route is known (the
    target is walled in).
    """
    if line_of_sight(position, target, obstacles):
        return target
    tries = [tuple(rect.inflated(passage_margin) for rect in obstacles)] if (
        passage_margin > 0) else []
    bounds = rectangle_bounds(obstacles)
    for graph in tries + [tuple(obstacles)]:
        corners, remaining, corner_array = _corner_routes(graph, target, world)
        seen = sight_lines(position, corner_array, bounds)
        best, best_length = None, math.inf
        for corner, rest, visible in zip(corners, remaining, seen.tolist()):
            leg = math.dist(position, corner)
            if not visible or leg < 1e-6 or math.isinf(rest) or leg + rest >= best_length:
                continue
            best, best_length = corner, leg + rest
        if best is not None:
            return best
    return None


def towards(position: Point, waypoint: Point, reach: float) -> Point:
    """Return the move from ``position`` straight towards ``waypoint``, at most ``reach``."""
    dx, dy = waypoint[0] - position[0], waypoint[1] - position[1]
    length = math.hypot(dx, dy)
    if length <= reach:
        return (dx, dy)
    return (dx * reach / length, dy * reach / length)
