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
Where a move ends inside its cell: the cell's nearest point, the right-hand rule, the caps.

Pure module: standard library and numpy. A cell is the world cut by half-planes
(:mod:`cells`); :func:`project_into_cell` finds its point nearest to where a robot heads
(an incremental two-dimensional program, as RVO2's ``linearProgram2``) and
:func:`project_many` does so for many robots at once on arrays; :func:`keep_to_cell` adds
the right-hand rule, and :func:`cap_step` and its kin pull a move back to its longest step.
"""

import itertools
import math
from typing import List, Optional, Sequence, Tuple

import numpy as np

from .cells import _feasible, _FEASIBLE_TOLERANCE, _NEAR_SLACK, _packed, _PARALLEL, HalfPlane
from ..world.geometry import Point, World


def project_into_cell(position: Point, point: Point, planes: Sequence[HalfPlane],
                      world: World) -> Point:
    """
    Return the point of the cell (and the world) nearest to ``point``.

    The cell is the intersection of ``planes`` and the world; it holds ``position``. An
    incremental two-dimensional program, as RVO2's ``linearProgram2``: the half-planes are
    taken one by one, and when the best point so far lies outside the next one, the new
    best point is the nearest one on that half-plane's line within the half-planes before it
    (a one-dimensional program over an interval). Expected linear time in the number of
    half-planes for a random order, at worst quadratic, instead of trying every vertex.
    ``position`` if nothing is feasible (only through rounding).

    The nearest point is no farther from ``point`` than ``position`` is, so a half-plane
    holding the whole disk of that radius about ``point`` cannot bind: the program runs
    over the others (the world's sides included), and the result is tested against all.
    """
    cell, binding = _program(position, point, planes, world)
    x, y = point
    best = point
    for index, (ax, ay, b) in enumerate(binding):
        if ax * best[0] + ay * best[1] <= b + _FEASIBLE_TOLERANCE:
            continue
        on_line = _nearest_on_line(x, y, ax, ay, b, binding[:index])
        if on_line is None:
            return position
        best = on_line
    best = _into_world(best, world)
    return best if _feasible(best, cell) else position


def _into_world(point: Point, world: World) -> Point:
    # The program meets the world's sides within _FEASIBLE_TOLERANCE; a point a rounding
    # error outside (x = -1.1e-16) would be refused as outside the world (World.contains is
    # exact), so it is put on the side.
    return (min(max(point[0], 0.0), world.width), min(max(point[1], 0.0), world.height))


def _program(position: Point, point: Point, planes: Sequence[HalfPlane],
             world: World) -> Tuple[List[HalfPlane], List[HalfPlane]]:
    # The whole cell (the world's sides first) and, sorted (so the result is a function of
    # the cell, whatever order its planes come in), the half-planes that can bind.
    x, y = point
    cell = [(-1.0, 0.0, 0.0), (1.0, 0.0, world.width), (0.0, -1.0, 0.0),
            (0.0, 1.0, world.height)] + list(planes)
    near = math.dist(position, point) * (1.0 + _NEAR_SLACK) + _NEAR_SLACK
    return cell, sorted(plane for plane in cell if plane[0] * x + plane[1] * y
                        > plane[2] - near * math.hypot(plane[0], plane[1]))


def project_many(positions: Sequence[Point], points: Sequence[Point],
                 cells: Sequence[Sequence[HalfPlane]], world: World) -> List[Point]:
    """
    Return :func:`project_into_cell` of each ``(position, point, cell)``, all at once.

    On numpy arrays, without a loop over robots or half-planes: a point outside the cell
    has its nearest point on the line of a half-plane it violates, as that line's nearest
    point within the other half-planes (a one-dimensional program), so the programs of
    every robot's violated lines are solved in one pass and each robot's nearest answer is
    taken. Over the half-planes that can bind, as :func:`project_into_cell`; the answers
    agree with its answers up to rounding.
    """
    count = len(points)
    if not count:
        return []
    widest = max(len(planes) for planes in cells)
    table = np.zeros((count, widest, 3))
    valid = np.zeros((count, widest), dtype=bool)
    for row, planes in enumerate(cells):
        if planes:
            table[row, :len(planes)] = planes
            valid[row, :len(planes)] = True
    starts = np.array(positions, dtype=float).reshape(-1, 2)
    ends = np.array(points, dtype=float).reshape(-1, 2)
    best_x, best_y, kept = _project_table(starts, ends, table, valid, world)
    return [(float(x), float(y)) if ok else position
            for position, x, y, ok in zip(positions, best_x.tolist(), best_y.tolist(),
                                          kept.tolist())]


def _project_table(starts: np.ndarray, ends: np.ndarray, table: np.ndarray, valid: np.ndarray,
                   world: World) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    # project_into_cell of each row: from starts[r] (inside the cell) to the cell's point
    # nearest ends[r]; the cell is the world and the half-planes table[r, valid[r]]. Returns
    # the nearest points and which of them keep to the cell (the others: use the start).
    #
    # An end outside the cell has its nearest point on the line of a half-plane the end
    # violates (at least one of the half-planes there holds it on its far side), and there
    # it is the nearest point of that line within all the other half-planes: a
    # one-dimensional program. So every violated line's program is solved at once (V x P
    # for V violated of P half-planes, no loop), and the nearest answer is the cell's
    # nearest point: every answer is a point of the cell. As in _program, only the
    # half-planes that can bind take part; the answer is tested against all.
    count = len(ends)
    sides = np.array([(-1.0, 0.0, 0.0), (1.0, 0.0, world.width), (0.0, -1.0, 0.0),
                      (0.0, 1.0, world.height)])
    cell = np.concatenate([np.broadcast_to(sides, (count, 4, 3)), table], axis=1)
    cell_valid = np.concatenate([np.ones((count, 4), dtype=bool), valid], axis=1)
    ax, ay, b = cell[:, :, 0], cell[:, :, 1], cell[:, :, 2]
    x, y = ends[:, 0], ends[:, 1]
    near = (np.hypot(starts[:, 0] - x, starts[:, 1] - y) * (1.0 + _NEAR_SLACK)
            + _NEAR_SLACK)[:, None]
    program, binding = _packed(cell, cell_valid & (ax * x[:, None] + ay * y[:, None]
                                                   > b - near * np.hypot(ax, ay)))
    outside = binding & (program[:, :, 0] * x[:, None] + program[:, :, 1] * y[:, None]
                         > program[:, :, 2] + _FEASIBLE_TOLERANCE)
    lines, violated = _packed(program, outside)
    best_x, best_y = x.copy(), y.copy()
    failed = np.zeros(count, dtype=bool)
    if lines.shape[1]:
        with np.errstate(divide='ignore', invalid='ignore', over='ignore'):
            on_x, on_y, dead = _nearest_on_lines(x[:, None], y[:, None], lines,
                                                 program[:, None], binding[:, None])
            gaps = np.where(violated & ~dead, np.hypot(on_x - x[:, None], on_y - y[:, None]),
                            np.inf)
        pick, across = np.argmin(gaps, axis=1), np.arange(count)
        moved = violated.any(axis=1)
        failed = moved & np.isinf(gaps[across, pick])
        best_x = np.where(moved, on_x[across, pick], x)
        best_y = np.where(moved, on_y[across, pick], y)
        # Two lines nearly parallel (not quite) through the nearest point leave a sliver of
        # points all within rounding of the nearest distance: those robots run
        # project_into_cell's own program, so that the answer is its answer there too.
        through = binding & (np.abs(program[:, :, 0] * best_x[:, None]
                                    + program[:, :, 1] * best_y[:, None] - program[:, :, 2])
                             <= _THROUGH)
        rows = np.flatnonzero(moved & (through.sum(axis=1) >= 2))
        rows = rows[[_nearly_parallel(program[row, through[row], :2].tolist())
                     for row in rows.tolist()]].reshape(-1)
        if len(rows):
            best_x[rows], best_y[rows], failed[rows] = _programs(x[rows], y[rows],
                                                                 program[rows], binding[rows])
    best_x = np.minimum(np.maximum(best_x, 0.0), world.width)
    best_y = np.minimum(np.maximum(best_y, 0.0), world.height)
    inside = ((ax * best_x[:, None] + ay * best_y[:, None] <= b + _FEASIBLE_TOLERANCE)
              | ~cell_valid).all(axis=1)
    return best_x, best_y, inside & ~failed


def _nearly_parallel(normals: List[Tuple[float, float]]) -> bool:
    # Whether two of ``normals`` are less than _ILL_ANGLE apart (the sine of their angle)
    # but not parallel within rounding, as _nearest_on_line takes them.
    for (ax, ay), (bx, by) in itertools.combinations(normals, 2):
        sine = abs(ax * by - ay * bx) / math.hypot(ax, ay) / math.hypot(bx, by)
        if _PARALLEL <= sine < _ILL_ANGLE and ax * bx + ay * by > 0.0:
            return True
    return False


def _programs(x: np.ndarray, y: np.ndarray, planes: np.ndarray,
              valid: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    # project_into_cell's incremental program for each row, in lock-step on arrays (the
    # k-th half-plane of every row's sorted program at the k-th step): the nearest points
    # to (x[r], y[r]) within planes[r, valid[r]] and which rows found none.
    order = np.lexsort((planes[:, :, 2], planes[:, :, 1], planes[:, :, 0], ~valid), axis=-1)
    rows = np.arange(len(x))[:, None]
    program, in_program = planes[rows, order], valid[rows, order]
    best_x, best_y = x.copy(), y.copy()
    failed = np.zeros(len(x), dtype=bool)
    with np.errstate(divide='ignore', invalid='ignore', over='ignore'):
        for k in range(int(valid.sum(axis=1).max(initial=0))):
            pa, pb, pc = program[:, k, 0], program[:, k, 1], program[:, k, 2]
            now = np.flatnonzero(in_program[:, k] & ~failed
                                 & (pa * best_x + pb * best_y > pc + _FEASIBLE_TOLERANCE))
            if not len(now):
                continue
            on_x, on_y, dead = _nearest_on_lines(x[now], y[now], program[now, k],
                                                 program[now, :k], in_program[now, :k])
            failed[now[dead]] = True
            best_x[now], best_y[now] = on_x, on_y
    return best_x, best_y, failed


# Normals closer than this (the sine of their angle) make the nearest point ill-conditioned
# (_nearly_parallel), where their lines pass within this much [units] of it.
_ILL_ANGLE = 1e-2
_THROUGH = 1e-9


def _nearest_on_lines(x: np.ndarray, y: np.ndarray, line: np.ndarray, earlier: np.ndarray,
                      valid: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    # _nearest_on_line on arrays (broadcast over the leading axes): the point (x, y), the
    # line line[..., :] and the half-planes earlier[..., valid, :]; the nearest points and
    # which are dead (no point of the line within the half-planes).
    norm = np.hypot(line[..., 0], line[..., 1])
    ax, ay, b = line[..., 0] / norm, line[..., 1] / norm, line[..., 2] / norm
    base_x, base_y = ax * b, ay * b
    dx, dy = -ay, ax
    cx, cy, d = earlier[..., 0], earlier[..., 1], earlier[..., 2]
    slope = cx * dx[..., None] + cy * dy[..., None]
    room = d - (cx * base_x[..., None] + cy * base_y[..., None])
    parallel = np.abs(slope) < _PARALLEL
    dead = (valid & parallel & (room < -_FEASIBLE_TOLERANCE)).any(axis=-1)
    ratio = room / slope
    high = np.where(valid & ~parallel & (slope > 0.0), ratio, np.inf).min(
        axis=-1, initial=np.inf)
    low = np.where(valid & ~parallel & (slope < 0.0), ratio, -np.inf).max(
        axis=-1, initial=-np.inf)
    crossed = low > high
    dead |= crossed & (low - high > _FEASIBLE_TOLERANCE)
    high = np.where(crossed, low, high)
    t = np.minimum(np.maximum((x - base_x) * dx + (y - base_y) * dy, low), high)
    return base_x + t * dx, base_y + t * dy, dead


def _nearest_on_line(x: float, y: float, ax: float, ay: float, b: float,
                     earlier: Sequence[HalfPlane]) -> Optional[Point]:
    # The point of the line ax x + ay y = b nearest to (x, y) within the half-planes
    # ``earlier``; None if they leave nothing of the line. The line is p(t) = base + t d.
    norm = math.hypot(ax, ay)
    ax, ay, b = ax / norm, ay / norm, b / norm
    base_x, base_y = ax * b, ay * b
    dx, dy = -ay, ax
    low, high = -math.inf, math.inf
    for cx, cy, d in earlier:
        slope = cx * dx + cy * dy
        room = d - (cx * base_x + cy * base_y)
        if abs(slope) < _PARALLEL:
            if room < -_FEASIBLE_TOLERANCE:
                return None   # parallel to an earlier line, on its far side
            continue
        bound = room / slope
        if slope > 0.0:
            if bound < high:
                high = bound
        elif bound > low:
            low = bound
    if low > high:
        if low - high > _FEASIBLE_TOLERANCE:
            return None
        high = low
    t = min(max((x - base_x) * dx + (y - base_y) * dy, low), high)
    return (base_x + t * dx, base_y + t * dy)


# The right-hand rule: a move cut to less than this fraction inside the cell is tried
# again turned clockwise by RIGHT_HAND_TURN_RAD, and the longer of the two is made.
RIGHT_HAND_FRACTION = 0.5
RIGHT_HAND_TURN_RAD = math.radians(60.0)


def keep_to_cell(position: Point, point: Point, planes: Sequence[HalfPlane],
                 world: World, anchor: Optional[Point] = None) -> Point:
    """
    Return where a robot heading for ``point`` goes inside its cell: the right-hand rule.

    The cell's point nearest to ``point`` (:func:`project_into_cell`); when that keeps
    less than :data:`RIGHT_HAND_FRACTION` of the move, the move turned clockwise is tried
    too and the longer result is taken, so robots pressing against each other circle
    (all the same way) instead of locking up.
    """
    anchor = position if anchor is None else anchor
    kept = project_into_cell(anchor, point, planes, world)
    wanted = math.dist(position, point)
    if math.dist(position, kept) >= RIGHT_HAND_FRACTION * wanted:
        return kept
    dx, dy = point[0] - position[0], point[1] - position[1]
    cos, sin = math.cos(RIGHT_HAND_TURN_RAD), math.sin(RIGHT_HAND_TURN_RAD)
    turned = (position[0] + cos * dx + sin * dy, position[1] - sin * dx + cos * dy)
    other = project_into_cell(anchor, turned, planes, world)
    return other if math.dist(position, other) > math.dist(position, kept) else kept


def cap_step(position: Point, point: Point, max_step: float) -> Point:
    """Return ``point`` pulled back along the move so the move is at most ``max_step`` long."""
    length = math.dist(position, point)
    if length <= max_step:
        return point
    scale = max_step / length
    while True:
        capped = (position[0] + scale * (point[0] - position[0]),
                  position[1] + scale * (point[1] - position[1]))
        if math.dist(position, capped) <= max_step:
            return capped
        scale *= 1.0 - 1e-12


def cap_towards(position: Point, point: Point, anchor: Point, max_step: float) -> Point:
    """
    Return ``point`` pulled back towards ``anchor`` until it is ``max_step`` from ``position``.

    ``anchor`` must lie within ``max_step`` of ``position``; every point between ``point``
    and ``anchor`` keeps to a convex cell holding both, so the result does too.
    """
    if anchor == position:
        return cap_step(position, point, max_step)
    return last_within(anchor, point, position, max_step)


def last_within(start: Point, end: Point, centre: Point, radius: float) -> Point:
    """Return the last point of the segment from ``start`` (in the disk) still in the disk."""
    if math.dist(centre, end) <= radius:
        return end
    low, high = 0.0, 1.0   # fractions of the way from start to end: low is in the disk
    for _ in range(60):
        mid = 0.5 * (low + high)
        trial = (start[0] + mid * (end[0] - start[0]), start[1] + mid * (end[1] - start[1]))
        if math.dist(centre, trial) <= radius:
            low = mid
        else:
            high = mid
    return (start[0] + low * (end[0] - start[0]), start[1] + low * (end[1] - start[1]))
