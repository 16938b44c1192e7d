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

Pure module: standard library, numpy and scipy. Violations are measured against the real
obstacles, which the robots never see directly. The counts over every route and step are
vectorised (:func:`visibility.crossings`, the closest pairs by ``scipy.spatial.cKDTree``),
and the optimal routes of all robots share one visibility graph of the obstacles' corners
(:func:`shortest_route_lengths`), so a run of 100 robots costs milliseconds, not seconds.
"""

import functools
import itertools
import math
from typing import Callable, Iterator, List, Sequence, Tuple, Union

import numpy as np

from ..world.geometry import distance, Point, Rectangle
from ..world.visibility import crossings, rectangle_bounds, VisibilityGraph


def path_length(route: Sequence[Point]) -> float:
    """Return the summed length of a route's segments [units]."""
    # math.dist is geometry.distance's very arithmetic (CPython's hypot), without the call.
    return sum(map(math.dist, route[:-1], route[1:]))


def longest_step(route: Sequence[Point]) -> float:
    """Return the longest single move of a route [units] (0 for a route of one point)."""
    return max(map(math.dist, route[:-1], route[1:]), default=0.0)


# The real obstacles: all of them, or where they are at each iteration (moving obstacles).
Truth = Union[Sequence[Rectangle], Callable[[int], Sequence[Rectangle]]]


def _positions(routes: Sequence[Sequence[Point]]) -> np.ndarray:
    # Every route's positions as one (robots, iterations, 2) array, NaN after a route ends.
    longest = max((len(route) for route in routes), default=0)
    table = np.full((len(routes), longest, 2), np.nan)
    for row, route in zip(table, routes):
        if route:
            row[:len(route)] = route
    return table


def _by_iteration(routes: Sequence[Sequence[Point]],
                  first: int) -> Iterator[Tuple[int, np.ndarray, np.ndarray]]:
    # For each iteration k from ``first`` on: k, the positions before it and at it, (n, 2),
    # of the robots that have a position at k.
    table = _positions(routes)
    for k in range(first, table.shape[1]):
        here = table[:, k]
        present = ~np.isnan(here[:, 0])
        yield k, table[present, max(k - 1, 0)], here[present]


def _strictly_inside(points: np.ndarray, bounds: np.ndarray) -> np.ndarray:
    # (n, R): Rectangle.contains of each point and obstacle.
    x, y = points[:, 0:1], points[:, 1:2]
    return (bounds[:, 0] < x) & (x < bounds[:, 2]) & (bounds[:, 1] < y) & (y < bounds[:, 3])


def count_inside(routes: Sequence[Sequence[Point]], obstacles: Truth) -> int:
    """
    Count route positions strictly inside a real obstacle, over all robots and steps.

    ``obstacles`` is a sequence, or a function of the iteration for moving obstacles: the
    position after step ``k`` counts against the obstacles at iteration ``k``.
    """
    if not callable(obstacles):
        points = _positions(routes).reshape(-1, 2)
        return int(_strictly_inside(points, rectangle_bounds(obstacles)).any(axis=1).sum())
    return sum(int(_strictly_inside(here, rectangle_bounds(obstacles(k))).any(axis=1).sum())
               for k, _, here in _by_iteration(routes, 0))


def count_crossings(routes: Sequence[Sequence[Point]], obstacles: Truth) -> int:
    """
    Count route segments that pass through a real obstacle's interior.

    With a function of the iteration, step ``k``'s segment counts against the obstacles at
    iteration ``k`` (where they are when the step ends).
    """
    if not callable(obstacles):
        table = _positions(routes)
        starts, ends = table[:, :-1].reshape(-1, 2), table[:, 1:].reshape(-1, 2)
        present = ~np.isnan(ends[:, 0])
        return int(crossings(starts[present], ends[present],
                             rectangle_bounds(obstacles)).any(axis=1).sum())
    return sum(int(crossings(before, here, rectangle_bounds(obstacles(k))).any(axis=1).sum())
               for k, before, here in _by_iteration(routes, 1))


# Where a violation is: (robot, index of the position in its route, ids of the obstacles).
Place = Tuple[int, int, Tuple[int, ...]]


def crossing_places(routes: Sequence[Sequence[Point]], obstacles: Truth) -> List[Place]:
    """
    Return where :func:`count_crossings` counts: each segment ``k - 1 -> k`` through an obstacle.

    One place per segment (its length is the count), with every obstacle it passes through,
    by robot and then ``k``.
    """
    return _places(routes, obstacles, 1, lambda before, here, bounds: crossings(
        before, here, bounds))


def inside_places(routes: Sequence[Sequence[Point]], obstacles: Truth) -> List[Place]:
    """Return where :func:`count_inside` counts: each position ``k`` inside an obstacle."""
    return _places(routes, obstacles, 0, lambda _, here, bounds: _strictly_inside(here, bounds))


def _places(routes, obstacles: Truth, first: int, hit: Callable) -> List[Place]:
    # hit(before, here, bounds) -> (n, R) for n positions and their predecessors; static
    # obstacles: all indices at once (vectorised as the counts), moving ones: index by index.
    table = _positions(routes)
    length = table.shape[1]
    if not callable(obstacles):
        rects = list(obstacles)
        if not rects or length <= first:
            return []
        before = table[:, :length - first].reshape(-1, 2)
        here = table[:, first:].reshape(-1, 2)
        present = np.flatnonzero(~np.isnan(here[:, 0]))
        hits = hit(before[present], here[present], rectangle_bounds(rects))
        span = length - first
        return sorted((int(present[row] // span), int(present[row] % span) + first,
                       tuple(rects[j].id for j in np.flatnonzero(hits[row])))
                      for row in np.flatnonzero(hits.any(axis=1)))
    found: List[Place] = []
    for k in range(first, length):
        at = table[:, k]
        present = np.flatnonzero(~np.isnan(at[:, 0]))
        rects = list(obstacles(k))
        if not len(present) or not rects:
            continue
        hits = hit(table[present, max(k - 1, 0)], at[present], rectangle_bounds(rects))
        found += [(int(present[row]), k, tuple(rects[j].id for j in np.flatnonzero(hits[row])))
                  for row in np.flatnonzero(hits.any(axis=1))]
    return sorted(found)


# Nearest pairs whose distance from the k-d tree is this close (relative) to the least are
# measured again with math.hypot, so the result is exactly the pairwise loop's.
_NEAREST_SLACK = 1e-9


def min_robot_distance(routes: Sequence[Sequence[Point]]) -> float:
    """
    Return the smallest distance between two robots at the same iteration [units].

    Routes may differ in length (a robot dropped midway); each iteration compares the robots
    that have a position then. Infinity for a single robot.
    """
    table = _positions(routes)
    present = ~np.isnan(table[..., 0])
    if present.sum(axis=0).max(initial=0) < 2:
        return math.inf
    robot, iteration = np.nonzero(present)
    points = table[robot, iteration]
    # One k-d tree over (x, y, k * apart): iterations lie so far apart along the third axis
    # that a point's nearest neighbour is in its own iteration whenever it has one.
    span = float(np.ptp(points, axis=0).max())
    apart = 4.0 * span + 1.0
    from scipy.spatial import cKDTree   # here: the nodes import this module, not scipy
    tree = cKDTree(np.column_stack([points, iteration * apart]))
    gaps, nearest = tree.query(np.column_stack([points, iteration * apart]), k=2)
    # At a tie of gap 0 (coincident points, or a gap whose square underflows) the query may
    # list a point itself second: the other point is then the first.
    own = np.arange(len(points))
    nearest = np.where(nearest[:, 1] == own, nearest[:, 0], nearest[:, 1])
    gaps = gaps[:, 1]
    same = gaps < apart
    least = gaps[same].min()
    best = math.inf
    candidates = np.flatnonzero(same & (gaps <= least * (1.0 + _NEAREST_SLACK)))
    for i in candidates.tolist():
        best = min(best, distance(tuple(points[i]), tuple(points[nearest[i]])))
    # Both points of the closest pair are candidates, but a tie (at a gap whose square
    # underflows to 0, say) may have given one of them another nearest: every pair of
    # candidates of one iteration is measured too (usually just the one pair).
    for k in np.unique(iteration[candidates]).tolist():
        group = [tuple(points[i]) for i in candidates[iteration[candidates] == k].tolist()]
        for a, b in itertools.combinations(group, 2):
            best = min(best, distance(a, b))
    return best


def lower_bound_iterations(starts: Sequence[Point], target: Point, completion_radius: float,
                           v_max: float) -> int:
    """Return the straight-line bound: farthest start's distance to the disk over v_max."""
    farthest = max(max(0.0, distance(s, target) - completion_radius) for s in starts)
    return math.ceil(farthest / v_max - 1e-12)


@functools.lru_cache(maxsize=32)
def corner_graph(obstacles: Tuple[Rectangle, ...], target: Point) -> VisibilityGraph:
    """
    Return the visibility graph of the obstacles' corners and ``target`` (the target last).

    Corners inside another obstacle are left out. Computed once per obstacle set and target:
    the runs of an experiment and every robot of a run share it.
    """
    corners = [c for rect in obstacles for c in rect.corners
               if not any(other.contains(c) for other in obstacles)]
    return VisibilityGraph(corners + [target], obstacles)


def shortest_route_lengths(starts: Sequence[Point], target: Point,
                           obstacles: Sequence[Rectangle]) -> List[float]:
    """
    Return the length [units] of the shortest obstacle-free route from each start to ``target``.

    Over the visibility graph of the obstacles' corners (:func:`corner_graph`), to which each
    start adds only its own legs, leading out of it (so no route runs through another
    robot's start); a leg is free if it crosses no obstacle's interior. Infinity where the
    target cannot be reached.
    """
    graph = corner_graph(tuple(obstacles), (float(target[0]), float(target[1])))
    return graph.lengths_from(starts, len(graph.nodes) - 1).tolist()


def shortest_route_length(start: Point, target: Point,
                          obstacles: Sequence[Rectangle]) -> float:
    """
    Return the length of the shortest obstacle-free route from ``start`` to ``target``.

    See :func:`shortest_route_lengths`; infinity if the target cannot be reached.
    """
    return shortest_route_lengths([start], target, obstacles)[0]
