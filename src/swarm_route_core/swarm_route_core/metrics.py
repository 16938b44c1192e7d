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
Metrics of a run: path lengths, ground-truth violations, and optimal-route bounds.

Pure module: standard library only. Violations are measured against the real obstacles,
which the robots never see directly.
"""

import math
from typing import Callable, List, Sequence, Union

from .geometry import distance, Point, Rectangle
from .visibility import route_lengths


def path_length(route: Sequence[Point]) -> float:
    """Return the summed length of a route's segments [units]."""
    return sum(distance(a, b) for a, b in zip(route, route[1:]))


def longest_step(route: Sequence[Point]) -> float:
    """Return the longest single move of a route [units] (0 for a route of one point)."""
    return max((distance(a, b) for a, b in zip(route, route[1:])), default=0.0)


# The real obstacles: all of them, or where they are at each iteration (moving obstacles).
Truth = Union[Sequence[Rectangle], Callable[[int], Sequence[Rectangle]]]


def _at(obstacles: Truth) -> Callable[[int], Sequence[Rectangle]]:
    return obstacles if callable(obstacles) else (lambda iteration: obstacles)


def count_inside(routes: Sequence[Sequence[Point]], obstacles: Truth) -> int:
    """
    Count route positions strictly inside a real obstacle, over all robots and steps.

    ``obstacles`` is a sequence, or a function of the iteration for moving obstacles: the
    position after step ``k`` counts against the obstacles at iteration ``k``.
    """
    at = _at(obstacles)
    return sum(1 for route in routes for k, p in enumerate(route)
               if any(r.contains(p) for r in at(k)))


def count_crossings(routes: Sequence[Sequence[Point]], obstacles: Truth) -> int:
    """
    Count route segments that pass through a real obstacle's interior.

    With a function of the iteration, step ``k``'s segment counts against the obstacles at
    iteration ``k`` (where they are when the step ends).
    """
    at = _at(obstacles)
    return sum(1 for route in routes for k, (a, b) in enumerate(zip(route, route[1:]), 1)
               if any(r.crossed_by(a, b) for r in at(k)))


def min_robot_distance(routes: Sequence[Sequence[Point]]) -> float:
    """
    Return the smallest distance between two robots at the same iteration [units].

    Routes may differ in length (a robot dropped midway); each iteration compares the robots
    that have a position then. Infinity for a single robot.
    """
    best = math.inf
    for k in range(max((len(r) for r in routes), default=0)):
        here = [route[k] for route in routes if k < len(route)]
        for i, a in enumerate(here):
            for b in here[i + 1:]:
                best = min(best, distance(a, b))
    return best


def lower_bound_iterations(starts: Sequence[Point], target: Point, completion_radius: float,
                           v_max: float) -> int:
    """Return the straight-line bound: farthest start's distance to the disk over v_max."""
    farthest = max(max(0.0, distance(s, target) - completion_radius) for s in starts)
    return math.ceil(farthest / v_max - 1e-12)


def shortest_route_length(start: Point, target: Point,
                          obstacles: Sequence[Rectangle]) -> float:
    """
    Return the length of the shortest obstacle-free route from ``start`` to ``target``.

    Dijkstra over the visibility graph of the start, the target and the obstacles' corners
    (corners inside another obstacle are left out); a segment is free if it crosses no
    obstacle's interior. Infinity if the target cannot be reached.
    """
    nodes: List[Point] = [start, target]
    nodes += [c for rect in obstacles for c in rect.corners
              if not any(other.contains(c) for other in obstacles)]
    return route_lengths(nodes, 0, obstacles, stop=1)[1]
