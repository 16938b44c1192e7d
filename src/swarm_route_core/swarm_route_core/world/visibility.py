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
Shortest obstacle-free routes over a visibility graph, for the detour and the metrics.

Pure module: numpy and scipy. Routes run from point to point of a node list (the obstacles'
corners, the start, the target); a leg is free if it crosses no obstacle's interior
(:meth:`Rectangle.crossed_by`). :func:`crossings` is that test for many segments and
obstacles at once, with the very float operations of :meth:`Rectangle.entry_fraction`, so
it gives the same answers. A :class:`VisibilityGraph` tests its nodes' mutual visibility
once; adding a point (a robot's start) tests only that point's legs. The shortest routes
are ``scipy.sparse.csgraph.dijkstra``'s (scipy is here for that well-kept solver instead of
a hand-written Dijkstra): it sums a route's legs from its source, as the hand-written one
did, so the lengths are the same to the last bit. scipy is imported where a graph is
solved: a robot of the paper's profile never solves one, and the import (about half a
second of CPU) would slow every robot process's start-up.
"""

import math
from typing import List, Sequence, TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from scipy.sparse import csr_matrix

from .geometry import Point, Rectangle

# Segments tested against all obstacles at a time (bounds the temporary arrays).
_CHUNK = 4096
# How much [units] the quick box test grows each obstacle by.
_BOX_MARGIN = 1e-6


def rectangle_bounds(obstacles: Sequence[Rectangle]) -> np.ndarray:
    """Return the obstacles' bounds as an ``(R, 4)`` array of ``min_x, min_y, max_x, max_y``."""
    return np.array([(r.min_x, r.min_y, r.max_x, r.max_y) for r in obstacles],
                    dtype=float).reshape(-1, 4)


def crossings(starts: np.ndarray, ends: np.ndarray, bounds: np.ndarray) -> np.ndarray:
    """
    Return which segments pass through which obstacles' interiors, shape ``(S, R)``.

    ``starts`` and ``ends`` are ``(S, 2)`` arrays [units], ``bounds`` an ``(R, 4)`` array
    (:func:`rectangle_bounds`). Entry ``[s, r]`` is ``Rectangle.crossed_by`` of segment
    ``s`` and obstacle ``r``: the same Liang-Barsky clipping, operation for operation.
    """
    starts = np.asarray(starts, dtype=float).reshape(-1, 2)
    ends = np.asarray(ends, dtype=float).reshape(-1, 2)
    if starts.shape != ends.shape:
        raise ValueError(f'starts {starts.shape} and ends {ends.shape} differ in shape')
    result = np.zeros((len(starts), len(bounds)), dtype=bool)
    if not len(bounds):
        return result
    for first in range(0, len(starts), _CHUNK):
        a, b = starts[first:first + _CHUNK], ends[first:first + _CHUNK]
        # Only a segment whose box meets the obstacle's (grown a little, so that no rounding
        # of the exact test below is cut off) can cross it.
        near = ((np.minimum(a[:, 0:1], b[:, 0:1]) <= bounds[:, 2] + _BOX_MARGIN)
                & (np.maximum(a[:, 0:1], b[:, 0:1]) >= bounds[:, 0] - _BOX_MARGIN)
                & (np.minimum(a[:, 1:2], b[:, 1:2]) <= bounds[:, 3] + _BOX_MARGIN)
                & (np.maximum(a[:, 1:2], b[:, 1:2]) >= bounds[:, 1] - _BOX_MARGIN))
        segment, obstacle = np.nonzero(near)
        result[first + segment, obstacle] = _crossings(a[segment], b[segment],
                                                       bounds[obstacle])
    return result


def _crossings(starts: np.ndarray, ends: np.ndarray, bounds: np.ndarray) -> np.ndarray:
    # Pairs side by side: segment i against obstacle i, shape (n,).
    x0, y0 = starts[:, 0], starts[:, 1]
    dx, dy = ends[:, 0] - x0, ends[:, 1] - y0
    low_x, low_y, high_x, high_y = bounds.T
    t_enter, t_exit = np.zeros(len(x0)), np.ones(len(x0))
    dead = np.zeros(len(x0), dtype=bool)
    with np.errstate(divide='ignore', invalid='ignore'):
        for p, q in ((-dx, x0 - low_x), (dx, high_x - x0), (-dy, y0 - low_y),
                     (dy, high_y - y0)):
            flat = p == 0.0
            dead |= flat & (q < 0.0)
            t = q / p
            t_enter = np.where(~flat & (p < 0.0) & (t > t_enter), t, t_enter)
            t_exit = np.where(~flat & (p > 0.0) & (t < t_exit), t, t_exit)
    # Entry only grows and exit only shrinks, so one test at the end is the loop's early out.
    dead |= t_enter > t_exit
    t_mid = 0.5 * (t_enter + t_exit)
    mid_x, mid_y = x0 + t_mid * dx, y0 + t_mid * dy
    inside = (low_x < mid_x) & (mid_x < high_x) & (low_y < mid_y) & (mid_y < high_y)
    return ~dead & inside


def line_of_sight(start: Point, end: Point, obstacles: Sequence[Rectangle]) -> bool:
    """Return True if the segment passes through no obstacle's interior."""
    return not any(rect.crossed_by(start, end) for rect in obstacles)


def sight_lines(point: Point, nodes: np.ndarray, bounds: np.ndarray) -> np.ndarray:
    """Return which of ``nodes`` (``(M, 2)``) ``point`` sees past every obstacle, ``(M,)``."""
    nodes = np.asarray(nodes, dtype=float).reshape(-1, 2)
    starts = np.broadcast_to(np.asarray(point, dtype=float), nodes.shape)
    return ~crossings(starts, nodes, bounds).any(axis=1)


def sparse_graphs():
    """Return scipy's ``csr_matrix`` and ``dijkstra``, imported here on first use."""
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import dijkstra
    return csr_matrix, dijkstra


class VisibilityGraph:
    """
    The visibility graph of a node list among obstacles: legs that cross no interior.

    ``nodes`` are points [units]; two are joined if the segment between them is free both
    ways round (:func:`crossings` of each direction, so the graph is symmetric even where
    rounding at a grazed corner would tell the two directions apart), weighted by their
    ``math.dist``.
    """

    def __init__(self, nodes: Sequence[Point], obstacles: Sequence[Rectangle]):
        """Test every pair of ``nodes`` for a free leg among ``obstacles``."""
        self.nodes: List[Point] = [(float(x), float(y)) for x, y in nodes]
        self.obstacles = tuple(obstacles)
        self.bounds = rectangle_bounds(self.obstacles)
        self._array = np.array(self.nodes, dtype=float).reshape(-1, 2)
        first, second = np.triu_indices(len(self.nodes), k=1)
        a, b = self._array[first], self._array[second]
        free = ~(crossings(a, b, self.bounds).any(axis=1)
                 | crossings(b, a, self.bounds).any(axis=1))
        # Each free pair once (i < j); the graph holds it both ways.
        self._rows = first[free].tolist()
        self._cols = second[free].tolist()
        self._weights = [math.dist(self.nodes[i], self.nodes[j])
                         for i, j in zip(self._rows, self._cols)]

    def _graph(self, extra: np.ndarray) -> 'csr_matrix':
        # The legs among the nodes both ways, and from each point of ``extra`` (appended
        # after the nodes) to every node it sees, leading out of it only.
        count, added = len(self.nodes), len(extra)
        rows, cols, weights = list(self._rows), list(self._cols), list(self._weights)
        rows, cols = rows + cols, cols + rows
        weights = weights + weights
        if added and count:
            here = np.repeat(extra, count, axis=0)
            there = np.tile(self._array, (added, 1))
            free = ~(crossings(here, there, self.bounds).any(axis=1)
                     | crossings(there, here, self.bounds).any(axis=1))
            for index in np.flatnonzero(free).tolist():
                source, node = divmod(index, count)
                rows.append(count + source)
                cols.append(node)
                weights.append(math.dist(extra[source].tolist(), self.nodes[node]))
        total = count + added
        weight_array = np.array(weights, dtype=float)
        # A zero-length leg joins two points at one place; csgraph takes an explicit zero
        # as no edge, so such points share their lengths afterwards instead.
        keep = weight_array > 0.0
        csr_matrix, _ = sparse_graphs()
        return csr_matrix((weight_array[keep], (np.array(rows, dtype=np.int64)[keep],
                                                np.array(cols, dtype=np.int64)[keep])),
                          shape=(total, total))

    def route_lengths(self, source: int) -> np.ndarray:
        """Return the shortest free route's length [units] from node ``source`` to every node."""
        count = len(self.nodes)
        if not 0 <= source < count:
            raise ValueError(f'source {source} is not a node index below {count}')
        _, dijkstra = sparse_graphs()
        lengths = dijkstra(self._graph(np.empty((0, 2))), indices=source)
        return _share_coincident(lengths, self._array)

    def lengths_from(self, sources: Sequence[Point], goal: int) -> np.ndarray:
        """
        Return the shortest free route's length [units] from each of ``sources`` to a node.

        ``sources`` are points off the graph, ``(S, 2)``; each adds only the legs out of it
        (a route never passes through another source). ``goal`` is a node index. Shape
        ``(S,)``, infinity where no route reaches the goal.
        """
        count = len(self.nodes)
        if not 0 <= goal < count:
            raise ValueError(f'goal {goal} is not a node index below {count}')
        extra = np.asarray(sources, dtype=float).reshape(-1, 2)
        if not len(extra):
            return np.empty(0)
        _, dijkstra = sparse_graphs()
        lengths = dijkstra(self._graph(extra), indices=np.arange(count, count + len(extra)))
        return _share_coincident(lengths, np.vstack([self._array, extra]))[:, goal]


def _share_coincident(lengths: np.ndarray, nodes: np.ndarray) -> np.ndarray:
    # Points at the very same place get the least length among them; ``lengths`` is
    # (..., len(nodes)).
    _, group = np.unique(nodes, axis=0, return_inverse=True)
    group = group.reshape(-1)
    rows = np.atleast_2d(lengths)
    least = np.full((len(rows), group.max() + 1 if len(group) else 0), math.inf)
    for row, best in zip(rows, least):
        np.minimum.at(best, group, row)
    return least[:, group].reshape(np.shape(lengths))


def route_lengths(nodes: Sequence[Point], source: int,
                  obstacles: Sequence[Rectangle]) -> List[float]:
    """
    Return the shortest free route's length [units] from ``nodes[source]`` to every node.

    Over the visibility graph of ``nodes`` (:class:`VisibilityGraph`); infinity for a node
    no route reaches.
    """
    return VisibilityGraph(nodes, obstacles).route_lengths(source).tolist()
