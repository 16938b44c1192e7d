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
from typing import Callable, Iterator, List, Optional, Sequence, Tuple, Union

import numpy as np

from ..world.geometry import distance, Point, Rectangle, World
from ..world.moving import MovingObstacle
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


def count_moving_contacts(routes: Sequence[Sequence[Point]], moving: Sequence[MovingObstacle],
                          world: World, radius: float = 0.0,
                          times: Optional[Sequence[float]] = None) -> int:
    """
    Count route steps in which a robot meets a moving obstacle, in continuous time.

    Position ``j`` of every route is taken at time ``times[j]`` [iterations] (default ``j``:
    the positions of the iterations); between two positions the robot moves in a straight
    line at constant speed, and each obstacle as its motion has it (bounces included). A
    step counts once if the robot's centre is, at any time during it, strictly inside some
    moving obstacle grown by ``radius`` [units] (0: a point robot):
    :func:`swept.contact_intervals` over every step, robot and obstacle at once. Raises
    ValueError if ``times`` do not increase.
    """
    table = _positions(routes)
    steps = table.shape[1] - 1
    if not moving or steps < 1:
        return 0
    times = np.arange(steps + 1, dtype=float) if times is None else np.asarray(times, float)
    if len(times) != steps + 1 or not (np.diff(times) > 0.0).all():
        raise ValueError(f'times must increase, one per position ({steps + 1}); got '
                         f'{len(times)} of them, increasing: {bool((np.diff(times) > 0).all())}')
    pieces = _motion_pieces(moving, times.tolist(), world)
    index = pieces[:, 0].astype(int)
    starts, ends = table[:, index], table[:, index + 1]          # (robots, pieces, 2)
    a = starts + pieces[:, 1:2] * (ends - starts)
    b = np.where(pieces[:, 2:3] == 1.0, ends, starts + pieces[:, 2:3] * (ends - starts))
    ra, rb = pieces[:, 3:7], pieces[:, 7:11]
    low = np.full(a.shape[:2], -np.inf)
    high = np.full(a.shape[:2], np.inf)
    possible = np.ones(a.shape[:2], dtype=bool)
    for axis in (0, 1):
        d = b[..., axis] - a[..., axis]
        for c0, c1 in ((a[..., axis] - ra[:, axis] + radius,
                        d - (rb[:, axis] - ra[:, axis])),
                       (ra[:, axis + 2] + radius - a[..., axis],
                        (rb[:, axis + 2] - ra[:, axis + 2]) - d)):
            with np.errstate(divide='ignore', invalid='ignore'):
                root = -c0 / c1
            low = np.where(c1 > 0.0, np.maximum(low, root), low)
            high = np.where(c1 < 0.0, np.minimum(high, root), high)
            possible &= (c1 != 0.0) | (c0 > 0.0)
    meet = possible & (low < high) & (low < 1.0) & (high > 0.0)
    hit = np.zeros((steps, table.shape[0]), dtype=bool)
    np.logical_or.at(hit, index, meet.T)
    return int(hit.sum())


def _motion_pieces(moving: Sequence[MovingObstacle], times: Sequence[float],
                   world: World) -> np.ndarray:
    # One row per piece of an obstacle's path during a step: the step's index (from 0),
    # the piece's start and end as fractions of the step, the rectangle's bounds at both.
    rows = []
    for mover in moving:
        for j in range(len(times) - 1):
            t0, t1 = times[j], times[j + 1]
            path = mover.knots(t0, t1, world)
            for (ta, ra), (tb, rb) in zip(path[:-1], path[1:]):
                rows.append((j, (ta - t0) / (t1 - t0), (tb - t0) / (t1 - t0),
                             ra.min_x, ra.min_y, ra.max_x, ra.max_y,
                             rb.min_x, rb.min_y, rb.max_x, rb.max_y))
    return np.array(rows, dtype=float)


def step_times(iterations: Sequence[int]) -> List[float]:
    """
    Return the time [iterations] of each sample of a driven run, by the iteration it is of.

    ``iterations[j]`` is the PSO iteration whose step sample ``j`` belongs to (0: the
    start, ``result.DriveTrace``); the ``n`` samples of step ``k`` are spread evenly over
    its time, at ``k - 1 + i / n`` for ``i = 1 .. n``, so the last is at ``k``, where the
    moving obstacles are when the step ends.
    """
    counts = {}
    for k in iterations:
        counts[k] = counts.get(k, 0) + 1
    seen = {}
    times = []
    for k in iterations:
        seen[k] = seen.get(k, 0) + 1
        times.append(0.0 if k == 0 else k - 1 + seen[k] / counts[k])
    return times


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
# Up to this many (pair of robots, iteration) the pairs are compared directly: no scipy to
# import, whose 0.7 s of CPU (several seconds at load 8) delayed every small run's result,
# an interrupted one's too. Past it, one k-d tree.
_DIRECT_PAIRS = 1_000_000
# Squared gaps this small may have underflowed: every one of them is measured again.
_TINY_SQUARE = 1e-290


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
    robots, length = table.shape[:2]
    if robots * (robots - 1) // 2 * length <= _DIRECT_PAIRS:
        return _closest_directly(table)
    return _closest_by_tree(table, present)


def _closest_directly(table: np.ndarray) -> float:
    # Every pair at every iteration by its squared gap; the least (and any within the slack
    # of it, or small enough to have underflowed) measured again with math.hypot.
    first, second = np.triu_indices(table.shape[0], 1)
    gaps = table[first] - table[second]
    squares = np.einsum('pki,pki->pk', gaps, gaps)
    least = np.nanmin(squares)
    pair, iteration = np.nonzero(squares <= max(least * (1.0 + 4 * _NEAREST_SLACK),
                                                _TINY_SQUARE))
    return min(distance(tuple(table[first[p], k]), tuple(table[second[p], k]))
               for p, k in zip(pair.tolist(), iteration.tolist()))


def _closest_by_tree(table: np.ndarray, present: np.ndarray) -> float:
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
