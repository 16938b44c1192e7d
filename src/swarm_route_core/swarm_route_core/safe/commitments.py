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
The commitments of the swarm: separating lines moved along with robots heading the same way.

Pure module: standard library, numpy and scipy (plus the detour's route). Each pair of
robots whose nominal moves the plain buffered Voronoi split (:mod:`cells`) forbids moves its
line, and the robot it moves towards commits to getting out of the way; every robot judges
the whole swarm's commitments alike, from what all know, once a step for all robots
(:class:`_Judgement`, on numpy arrays over the pairs, which a ``scipy.spatial.cKDTree`` of
the swarm finds). scipy is imported where it is used: the paper's profile never needs it,
and its import (about 0.9 s of CPU) would double every robot process's start-up.
"""

import functools
import itertools
import math
from typing import FrozenSet, List, Optional, Sequence, Tuple

import numpy as np

from .cell_cores import cell_extents, CORE_LEAST, CORE_MARGIN
from .cells import (_bounds, _FEASIBLE_TOLERANCE, _inside, _keeps, _NEAR_SLACK,
                    _obstacle_planes, _packed, buffer_width, HalfPlane, PRIORITY_SCALE)
from .detour import detour_waypoints, towards
from .projection import _project_table
from .shared_answers import latest
from ..world.geometry import Point, Rectangle, World


def nominal_moves(positions: Sequence[Point], target: Point, reach: float,
                  obstacles: Sequence[Rectangle] = (), world: Optional[World] = None,
                  margin: float = 0.0) -> List[Point]:
    """
    Return each robot's move along the shortest known route towards ``target``, at most ``reach``.

    The waypoints of all of ``positions`` at once (:func:`detour.detour_waypoints`).
    """
    waypoints: Sequence[Optional[Point]] = [target] * len(positions)
    if obstacles and world is not None:
        waypoints = detour_waypoints(positions, target, obstacles, world, margin)
    return [towards(position, target if waypoint is None else waypoint, reach)
            for position, waypoint in zip(positions, waypoints)]


def pair_shifts(splits: '_Splits', moves: np.ndarray) -> np.ndarray:
    """
    Return how far each pair's line moves towards its second robot [units], all at once.

    ``splits`` are the pairs ``(i, j)`` with ``i`` first in sorted order and their splits
    from ``i``'s side; ``moves`` the swarm's nominal moves (:func:`nominal_moves`), one row
    per robot. Each robot's nominal move must keep to its side of the line: that holds for
    the shifts from ``n . m - s`` to ``n . m' + s'`` (``n`` the unit normal towards ``j``,
    ``m`` and ``m'`` the two nominal moves, ``s`` and ``s'`` the two shares of the free gap).
    The shift of that range nearest zero is taken (zero when the plain split already allows
    both nominal moves, or when no shift allows both). The line moves towards ``i`` by the
    negative of it: both robots of a pair compute it from the same orientation.
    """
    first, second = splits.first, splits.second
    mine = splits.nx * moves[first, 0] + splits.ny * moves[first, 1]
    theirs = splits.nx * moves[second, 0] + splits.ny * moves[second, 1]
    low, high = mine - splits.share, theirs + splits.rest
    apart = np.where((mine > 0.0) & (theirs > 0.0), high,
                     np.where((mine < 0.0) & (theirs < 0.0), low, 0.0))
    shift = np.where(low <= high, np.minimum(np.maximum(0.0, low), high), apart)
    return np.where(splits.binds & (splits.share + splits.rest != 0.0), shift, 0.0)


class _Splits:
    """Every directed pair of robots that can bind within one step, and its split."""

    def __init__(self, points: np.ndarray, first: np.ndarray, second: np.ndarray,
                 buffer: float, reach: float, target: Point):
        # The split of the free gap between robots ``first[k]`` and ``second[k]`` from
        # ``first[k]``'s side, as _split computes it for one pair, operation for operation.
        self.first, self.second = first, second
        dx = points[second, 0] - points[first, 0]
        dy = points[second, 1] - points[first, 1]
        gap = np.hypot(dx, dy)
        apart = gap > 0.0
        safe_gap = np.where(apart, gap, 1.0)
        self.nx, self.ny = dx / safe_gap, dy / safe_gap
        free = gap - buffer
        to_target = np.hypot(target[0] - points[:, 0], target[1] - points[:, 1])
        weight = 0.5 + 0.5 * np.tanh((to_target[first] - to_target[second]) / PRIORITY_SCALE)
        share, rest = weight * free, (1.0 - weight) * free
        over, under = share > reach, (share <= reach) & (rest > reach)
        share, rest = (np.where(over, reach, np.where(under, share + rest - reach, share)),
                       np.where(over, rest + share - reach, np.where(under, reach, rest)))
        closer = free <= 0.0
        self.share = np.where(closer, 0.0, share)
        self.rest = np.where(closer, 0.0, rest)
        # A pair too far apart to bind (or on the very same point) gives no half-plane.
        self.binds = apart & (closer | (free < 2.0 * reach))


# How many levels of the peers' own commitments a robot's commitment looks through.
COMMIT_DEPTH = 6


def shifted_cell(position: Point, peers: Sequence[Point], radius: float, reach: float,
                 target: Point, obstacles: Sequence[Rectangle],
                 world: World) -> Tuple[List[HalfPlane], Point]:
    """
    Return a robot's cell among its peers, its lines moved with the commitments, and its anchor.

    The cell is :func:`cells.separation_constraints`' with each pair's line moved along with the
    robots. A pair of robots whose nominal moves the plain split forbids moves its
    separating line (:func:`pair_shifts`): the robot it moves towards commits to move out of
    the way, and the line moves only if that robot can keep every commitment at once, that
    is if its own nominal move keeps to its shifted cell (and to the world, out of the known
    obstacles), or else a point of that cell within ``reach``. Every robot judges this
    alike from what all know (the positions of iteration ``k - 1``, the target and the known
    obstacles), so both robots of a pair decide the same. A robot's judgement counts the
    shifts towards it that its peers' commitments allow, :data:`COMMIT_DEPTH` levels deep;
    each level only widens cells, so a shallower judgement never promises what a deeper one
    takes back. A robot that does not commit keeps the lines moved towards its peers only.
    The anchor is a point known to keep to the robot's cell: its position, or when it
    commits the end of its nominal move (or the cell's point nearest to that end).
    """
    return _step_judgement(position, peers, radius, reach, target, obstacles,
                           world).cell_of_position(position)


def shifted_cell_core(position: Point, peers: Sequence[Point], radius: float, reach: float,
                      target: Point, obstacles: Sequence[Rectangle],
                      world: World) -> Tuple[List[HalfPlane], Point, List[HalfPlane]]:
    """
    Return :func:`shifted_cell`'s cell and anchor, and the cell's core.

    The core is the cell's half-planes that can bound it: a half-plane whose line lies
    farther from the robot than the cell of its nearest few lines reaches holds that whole
    cell, so the core cuts out the very same cell (with the world and obstacles too); the
    projection onto it runs over a crowd's few binding neighbours instead of all of them.
    """
    judgement = _step_judgement(position, peers, radius, reach, target, obstacles, world)
    index = judgement.index[position]
    planes, anchor = judgement.cell_of(index)
    return planes, anchor, judgement.core_of(index)


def _step_judgement(position: Point, peers: Sequence[Point], radius: float, reach: float,
                    target: Point, obstacles: Sequence[Rectangle],
                    world: World) -> '_Judgement':
    # The judgement of the step (one for the whole swarm).
    judgement = _LATEST.find(position, peers, (radius, reach, target, tuple(obstacles), world))
    if judgement is None:
        crowd = frozenset((position, *peers))
        if len(crowd) == len(peers) + 1:
            judgement = _swarm_judgement(crowd, radius, reach, target, tuple(obstacles), world)
        else:   # robots on the very same point: the set would lose one
            judgement = _judgement(tuple(sorted([position] + list(peers))), radius, reach,
                                   target, tuple(obstacles), world)
        _LATEST.keep(position, peers, (radius, reach, target, tuple(obstacles), world),
                     judgement)
    return judgement


class _Latest:
    """
    The latest judgement, and the swarm as the robot that asked first listed it.

    In a step every robot lists its peers alike, all positions but its own in one order
    (the simulator's, say), so a robot whose own position and peers make up that list
    again is found by comparing two lists (of the very same tuples, mostly), without
    building a set of the swarm for each robot. Any other listing goes the long way. The
    entry is one tuple, replaced whole, so a reader never mixes two entries.
    """

    def __init__(self):
        """Start with no judgement."""
        self.entry: Tuple[List[Point], dict, tuple, Optional['_Judgement']] = ([], {}, (), None)

    def find(self, position: Point, peers: Sequence[Point],
             arguments: tuple) -> Optional['_Judgement']:
        """Return the latest judgement if it is of this swarm and arguments, else None."""
        swarm, where, known, judgement = self.entry
        index = where.get(position)
        if (index is None or len(peers) + 1 != len(swarm) or arguments != known
                or swarm[index] != position):
            return None
        if not isinstance(peers, list):
            peers = list(peers)
        if peers[:index] != swarm[:index] or peers[index:] != swarm[index + 1:]:
            return None
        return judgement

    def keep(self, position: Point, peers: Sequence[Point], arguments: tuple,
             judgement: '_Judgement') -> None:
        """Remember ``judgement`` of the swarm ``position`` and ``peers``."""
        swarm = [position, *peers]
        self.entry = (swarm, {point: index for index, point in enumerate(swarm)}, arguments,
                      judgement)


_LATEST = _Latest()


@latest(2)
def _swarm_judgement(crowd: FrozenSet[Point], radius: float, reach: float, target: Point,
                     obstacles: Tuple[Rectangle, ...], world: World) -> '_Judgement':
    # One judgement per step: every robot's shifted_cell asks it for its own part, from
    # the same positions (a set, so the order a robot lists its peers in does not matter;
    # compared, not hashed, see memo).
    return _judgement(tuple(sorted(crowd)), radius, reach, target, obstacles, world)


@functools.lru_cache(maxsize=2)
def _judgement(everyone: Tuple[Point, ...], radius: float, reach: float, target: Point,
               obstacles: Tuple[Rectangle, ...], world: World) -> '_Judgement':
    # The judgement of the swarm at ``everyone`` (sorted).
    return _Judgement(everyone, radius, reach, target, obstacles, world)


def kd_tree():
    """Return scipy's ``cKDTree``, imported here on first use (see the module's docstring)."""
    from scipy.spatial import cKDTree
    return cKDTree


class _Judgement:
    """
    The commitments of a swarm at one step, judged for every robot at once.

    Level by level: at level 0 a robot that a peer's line moves towards commits if it can
    with the lines moved towards it alone; at level ``d`` it counts too the lines moved
    towards its peers that committed at level ``d - 1``. The pairs, their splits and shifts
    and the test of each nominal end against its cell are numpy arrays over the swarm's
    pairs (a ``cKDTree`` finds the pairs that can bind); a robot's level is judged again
    only when a peer it moves towards changed its commitment, and the levels stop early
    when none did (every later level would be the same).
    """

    def __init__(self, everyone: Tuple[Point, ...], radius: float, reach: float,
                 target: Point, obstacles: Tuple[Rectangle, ...], world: World):
        self.everyone = everyone
        self.index = {p: i for i, p in reversed(list(enumerate(everyone)))}
        self.reach, self.obstacles, self.world = reach, obstacles, world
        points = np.array(everyone, dtype=float).reshape(-1, 2)
        self.points = points
        buffer = buffer_width(radius)
        limit = (buffer + 2.0 * reach) * (1.0 + _NEAR_SLACK) + _NEAR_SLACK
        pairs = kd_tree()(points).query_pairs(limit, output_type='ndarray').reshape(-1, 2)
        pairs = pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]
        # Directed pairs, each robot's together: (src, dst) in both orders.
        src = np.concatenate([pairs[:, 0], pairs[:, 1]])
        dst = np.concatenate([pairs[:, 1], pairs[:, 0]])
        order = np.lexsort((dst, src))
        self.src, self.dst = src[order], dst[order]
        self.starts = np.searchsorted(self.src, np.arange(len(points) + 1))
        self.splits = _Splits(points, self.src, self.dst, buffer, reach, target)
        # The shifts from the sorted side of each pair, negated for the other side.
        forward = _Splits(points, pairs[:, 0], pairs[:, 1], buffer, reach, target)
        moving = np.unique(pairs[forward.binds & (forward.share + forward.rest != 0.0)])
        self.moves = np.zeros_like(points)
        if len(moving):
            # Every robot's nominal move (its route's waypoint is what a robot's stagnation
            # escape asks next, detour.detour_waypoint), those of the moving ones kept.
            self.moves[moving] = np.array(nominal_moves(everyone, target, reach, obstacles,
                                                        world, radius))[moving]
        forward_shift = pair_shifts(forward, self.moves)
        self.shift = np.concatenate([forward_shift, -forward_shift])[order]
        self.bases = (self.splits.nx * points[self.src, 0]
                      + self.splits.ny * points[self.src, 1])
        # Each robot's anchor when it commits (NaN when it does not).
        self.anchors = np.full_like(points, np.nan)
        self.committed = self._judge()
        self.cells: Optional[List[Tuple[List[HalfPlane], Point]]] = None
        self.cores: List[List[HalfPlane]] = []

    def _judge(self) -> np.ndarray:
        # Every robot's commitment COMMIT_DEPTH levels deep; returns who commits.
        positive = self.shift > 0.0
        candidates = np.zeros(len(self.points), dtype=bool)
        candidates[self.src[self.shift < 0.0]] = True
        if not candidates.any():
            return candidates
        bounds = _bounds(self.obstacles)
        candidates &= ~_inside(self.points, bounds)
        ends = self.points + self.moves
        world = self.world
        in_world = ((ends[:, 0] >= 0.0) & (ends[:, 0] <= world.width) & (ends[:, 1] >= 0.0)
                    & (ends[:, 1] <= world.height))
        # Each robot's half-planes off the known obstacles, and whether its nominal end
        # keeps to them.
        walls, near = _packed(*_obstacle_planes(self.points, bounds, self.reach))
        walls_kept = _keeps(ends, walls, near)
        committed = np.zeros(len(self.points), dtype=bool)
        included = None
        for _ in range(COMMIT_DEPTH + 1):
            now = ~positive | committed[self.dst]
            if included is None:
                todo = candidates
            else:
                todo = np.zeros_like(candidates)
                todo[self.src[now != included]] = True
                todo &= candidates
                if not todo.any():
                    break   # no commitment changed: every deeper level is this one
            included = now
            offsets = self.splits.share + np.where(now, self.shift, 0.0)
            active = self.splits.binds & (offsets < self.reach)
            outside = active & (self.splits.nx * ends[self.src, 0]
                                + self.splits.ny * ends[self.src, 1]
                                > self.bases + offsets + _FEASIBLE_TOLERANCE)
            clear = in_world & (np.bincount(self.src[outside], minlength=len(ends)) == 0)
            kept = todo & clear & walls_kept
            self.anchors[kept] = ends[kept]
            cut = np.flatnonzero(todo & ~kept)
            if len(cut):
                # The nominal end leaves the cell: the cell's nearest point, if within reach.
                planes, valid = self._tables(cut, offsets, active)
                planes = np.concatenate([planes, walls[cut]], axis=1)
                valid = np.concatenate([valid, near[cut]], axis=1)
                starts = self.points[cut]
                best_x, best_y, found = _project_table(starts, ends[cut], planes, valid, world)
                points = np.where(found[:, None], np.stack([best_x, best_y], axis=1), starts)
                within = np.array([math.dist(p, q) <= self.reach for p, q in
                                   zip(starts.tolist(), points.tolist())], dtype=bool)
                good = (within & _keeps(points, planes, valid) & (points[:, 0] >= 0.0)
                        & (points[:, 0] <= world.width) & (points[:, 1] >= 0.0)
                        & (points[:, 1] <= world.height))
                self.anchors[cut] = np.where(good[:, None], points, np.nan)
            committed = ~np.isnan(self.anchors[:, 0])
        return committed

    def _tables(self, rows: np.ndarray, offsets: np.ndarray,
                active: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
        # The half-planes among its peers of each robot of ``rows``: its pairs' shares
        # moved by ``offsets``, those ``active`` only (rows x widest x 3, and which count).
        begin, count = self.starts[rows], self.starts[rows + 1] - self.starts[rows]
        columns = np.arange(int(count.max(initial=0)))
        edges = begin[:, None] + columns
        valid = columns < count[:, None]
        edges = np.where(valid, edges, 0)
        if not len(self.src):
            return np.zeros(edges.shape + (3,)), valid
        planes = np.stack([self.splits.nx[edges], self.splits.ny[edges],
                           (self.bases + offsets)[edges]], axis=-1)
        return planes, valid & active[edges]

    def cell_of_position(self, position: Point) -> Tuple[List[HalfPlane], Point]:
        """Return the cell and anchor of the robot at ``position``."""
        return self.cell_of(self.index[position])

    def cell_of(self, i: int) -> Tuple[List[HalfPlane], Point]:
        """Return robot i's cell among its peers and its anchor (see shifted_cell)."""
        if self.cells is None:
            self.cells, self.cores = self._cells()
        return self.cells[i]

    def core_of(self, i: int) -> List[HalfPlane]:
        """Return the half-planes of robot i's cell that can bound it (see shifted_cell_core)."""
        if self.cells is None:
            self.cells, self.cores = self._cells()
        return self.cores[i]

    def _cells(self) -> Tuple[List[Tuple[List[HalfPlane], Point]], List[List[HalfPlane]]]:
        # Every robot's cell and anchor (a robot that does not commit keeps the lines moved
        # towards its peers only), and the cores of the cells.
        committed = self.committed[self.src]
        shift = np.where(committed, self.shift, np.maximum(0.0, self.shift))
        counted = (self.shift <= 0.0) | self.committed[self.dst]
        offsets = self.splits.share + np.where(counted, shift, 0.0)
        active = self.splits.binds & (offsets < self.reach)
        bounds = self.bases + offsets
        planes = list(zip(self.splits.nx[active].tolist(), self.splits.ny[active].tolist(),
                          bounds[active].tolist()))
        count = len(self.points)
        ends = np.cumsum(np.bincount(self.src[active], minlength=count)).tolist()
        cells = [(planes[begin:end], tuple(anchor) if commits else position)
                 for position, begin, end, anchor, commits in zip(
                     self.everyone, [0] + ends[:-1], ends, self.anchors.tolist(),
                     self.committed.tolist())]
        # A line farther from the robot than its cell reaches cannot bound the cell (looked
        # for in cells of CORE_LEAST half-planes or more only).
        crowded = np.flatnonzero(np.bincount(self.src[active], minlength=count) >= CORE_LEAST)
        reach = np.full(count, np.inf)
        if len(crowded):
            reach[crowded] = cell_extents(self.starts, self.src, self.splits, crowded,
                                          offsets, active)
        core = active & (offsets <= reach[self.src] + CORE_MARGIN)
        kept = list(itertools.compress(planes, core[active].tolist()))
        ends = np.cumsum(np.bincount(self.src[core], minlength=count)).tolist()
        return cells, [kept[begin:end] for begin, end in zip([0] + ends[:-1], ends)]
