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
The cores of crowded cells: the few half-planes of a cell that can bound it.

Pure module: standard library and numpy. A half-plane whose line lies farther from the
robot than the cell of its nearest lines reaches holds that whole cell, so leaving it out
cuts out the very same cell (:func:`commitments.shifted_cell_core`); the projection onto
the core runs over a crowd's few binding neighbours instead of all of them.
"""

import math

import numpy as np

# A cell's core (commitments.shifted_cell_core), looked for in cells of at least CORE_LEAST
# half-planes: the cell of a robot's nearest lines in _CORE_LINES sectors of directions
# bounds how far the cell reaches; a line this much [units] beyond
# that is left out; a vertex this much outside a line still counts as inside it; lines this
# close to parallel (the sine of their angle) leave the reach unknown.
_CORE_LINES = 8
CORE_LEAST = 40
CORE_MARGIN = 1e-6
_CORE_TOLERANCE = 1e-9
_CORE_PARALLEL = 1e-9


def cell_extents(starts: np.ndarray, src: np.ndarray, splits, robots: np.ndarray,
                 offsets: np.ndarray, active: np.ndarray) -> np.ndarray:
    """
    Return how far from each of ``robots`` its cell among its peers reaches at most [units].

    inf when not known: the farthest vertex of the cell cut by its nearest line in each of
    _CORE_LINES sectors of directions (a line's distance from the robot is its offset), if
    that cell is bounded, not empty and without two lines nearly parallel. The directed
    pairs are ``src`` (sorted, robot ``i``'s from ``starts[i]`` to ``starts[i + 1]``) with
    the unit normals of ``splits`` (``commitments._Splits``); ``offsets`` are the lines'
    distances from their robots and ``active`` which of them count.
    """
    with np.errstate(divide='ignore', invalid='ignore'):
        return _reaches(starts, src, splits, robots, offsets, active)


def _reaches(starts: np.ndarray, src: np.ndarray, splits, robots: np.ndarray,
             offsets: np.ndarray, active: np.ndarray) -> np.ndarray:
    # cell_extents of ``robots``, with numpy's warnings of the padding's infinities off.
    count = len(robots)
    begin = starts[robots]
    width = starts[robots + 1] - begin
    columns = np.arange(int(width.max(initial=0)))
    valid = columns < width[:, None]
    if not len(src) or len(columns) < 3:
        return np.full(count, np.inf)
    edges = np.where(valid, begin[:, None] + columns, 0)
    distance = np.where(valid & active[edges], offsets[edges], np.inf)
    # The nearest line of each of _CORE_LINES sectors of directions round the robot.
    sector = np.floor((np.arctan2(splits.ny, splits.nx) + math.pi)
                      * (_CORE_LINES / (2.0 * math.pi))).astype(int)[edges]
    rows = np.arange(count)[:, None]
    nearest = np.stack([np.where(sector == s, distance, np.inf).argmin(axis=1)
                        for s in range(_CORE_LINES)], axis=1)
    used = np.isfinite(distance[rows, nearest])
    chosen = edges[rows, nearest]
    lines = _CORE_LINES
    nx, ny, d = splits.nx[chosen], splits.ny[chosen], offsets[chosen]
    first, second = np.triu_indices(lines, 1)
    both = used[:, first] & used[:, second]
    det = nx[:, first] * ny[:, second] - ny[:, first] * nx[:, second]
    vx = (d[:, first] * ny[:, second] - d[:, second] * ny[:, first]) / det
    vy = (nx[:, first] * d[:, second] - nx[:, second] * d[:, first]) / det
    corner = both & (np.abs(det) > _CORE_PARALLEL) & (
        (nx[:, None, :] * vx[:, :, None] + ny[:, None, :] * vy[:, :, None]
         <= d[:, None, :] + _CORE_TOLERANCE) | ~used[:, None, :]).all(axis=2)
    far = np.where(corner, np.hypot(vx, vy), -np.inf).max(axis=1)
    # Bounded: the normals leave no gap of half a turn between them.
    angles = np.sort(np.where(used, np.arctan2(ny, nx), np.inf), axis=1)
    last = angles[np.arange(count), np.maximum(used.sum(axis=1) - 1, 0)]
    gaps = np.where(np.isfinite(angles[:, 1:]), np.diff(angles, axis=1), 0.0)
    widest = np.maximum(gaps.max(axis=1, initial=0.0), angles[:, 0] + 2.0 * math.pi - last)
    known = ((used.sum(axis=1) >= 3) & (widest < math.pi - _CORE_PARALLEL)
             & ~(both & (np.abs(det) <= _CORE_PARALLEL)).any(axis=1) & np.isfinite(far))
    return np.where(known, far, np.inf)
