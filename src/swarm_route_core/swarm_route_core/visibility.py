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

Pure module: standard library only. Routes run from point to point of a node list (the
obstacles' corners, the start, the target); a leg is free if it crosses no obstacle's
interior (:meth:`Rectangle.crossed_by`).
"""

import heapq
import math
from typing import List, Optional, Sequence

from .geometry import Point, Rectangle


def line_of_sight(start: Point, end: Point, obstacles: Sequence[Rectangle]) -> bool:
    """Return True if the segment passes through no obstacle's interior."""
    return not any(rect.crossed_by(start, end) for rect in obstacles)


def route_lengths(nodes: Sequence[Point], source: int, obstacles: Sequence[Rectangle],
                  stop: Optional[int] = None) -> List[float]:
    """
    Return the shortest free route's length [units] from ``nodes[source]`` to every node.

    Dijkstra over the visibility graph of ``nodes``: two nodes are joined if
    :func:`line_of_sight` holds between them, by their distance. Infinity for a node no route
    reaches. With ``stop``, the search ends once that node's length is final (the lengths
    of nodes not settled by then are upper bounds).
    """
    best = [math.inf] * len(nodes)
    best[source] = 0.0
    done = [False] * len(nodes)
    queue = [(0.0, source)]
    while queue:
        length, i = heapq.heappop(queue)
        if done[i]:
            continue
        done[i] = True
        if i == stop:
            break
        for j, node in enumerate(nodes):
            if not done[j] and line_of_sight(nodes[i], node, obstacles):
                candidate = length + math.dist(nodes[i], node)
                if candidate < best[j]:
                    best[j] = candidate
                    heapq.heappush(queue, (candidate, j))
    return best
