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
Buffered Voronoi cells: how each robot keeps its distance from its peers in one step.

Pure module: standard library, numpy and scipy (plus the detour's route). Points are
``(x, y)`` tuples in world units. Only peers that can bind within one step are looked at:
:func:`near_peers` filters a robot's peers in one vectorised pass, and the commitments of
:func:`shifted_cell` walk a ``scipy.spatial.cKDTree`` of the swarm (scipy is here for that
spatial index), so the per-pair arithmetic grows with a robot's neighbours, not the swarm.
scipy is imported where it is used: the paper's profile never needs it, and its import
(about 0.9 s of CPU) would double every robot process's start-up.

In lock-step every robot moves from the iteration ``k - 1`` positions of all robots at
once, so each robot of a pair keeps to its own side of a line between them, at least
``radius`` from it. The two sides are disjoint half-planes, so whatever both do at the same
time, they end at least ``2 radius`` apart. The line is the bisector shifted towards the
robot nearer the target (see :func:`separation_constraints`), and moved along with robots
that head the same way (see :func:`shifted_cell`): every robot computes every line from
what all robots know alike, so the two robots of a pair always agree on it. A robot whose
peer's end is known to all (a robot fleeing a moving obstacle, :mod:`flight`) keeps off that
end instead (see :func:`keep_off`).
"""

import functools
import itertools
import math
from typing import FrozenSet, List, Optional, Sequence, Tuple

import numpy as np

from .detour import detour_waypoints, towards
from .shared_answers import latest
from ..world.geometry import Point, Rectangle, World

# A half-plane ``a_x x + a_y y <= b`` with ``(a_x, a_y)`` a unit normal.
HalfPlane = Tuple[float, float, float]

# Rounding guards: a bisector constraint is built this much tighter than the radius, and a
# point this close outside a half-plane counts as inside it, so that the float results stay
# on the safe side of the exact bound.
_BUFFER_SLACK = 1e-9
_FEASIBLE_TOLERANCE = 1e-10
# Two lines whose directions' cross product is below this are parallel.
_PARALLEL = 1e-12
# The peer filter keeps peers this much (relative and absolute) beyond its distance.
_NEAR_SLACK = 1e-9
# How strongly the robot farther from the target gets the larger share of a gap [units]:
# a difference of this much in distance to the target splits the gap about 88 : 12.
PRIORITY_SCALE = 0.25


def separation_constraints(position: Point, peers: Sequence[Point], radius: float,
                           reach: float, target: Point) -> List[HalfPlane]:
    """
    Return the buffered Voronoi cell of a robot at ``position`` as half-planes.

    For each peer the free gap ``d - 2 radius`` between the two robots (``d`` apart) is
    split into two shares, one for each robot, so that wherever both go within their shares
    at the same time they stay at least ``2 radius`` apart. Plain buffered Voronoi cells
    split it in halves; here the robot farther from ``target`` gets the larger share
    (weight ``(1 + tanh(delta / PRIORITY_SCALE)) / 2`` for a distance difference ``delta``),
    because the last robot to arrive decides when the swarm completes; a share beyond
    ``reach`` (the longest move) goes to the other robot. Both robots compute the same split
    from the same iteration-``k - 1`` positions (:func:`shifted_cell` moves the lines along
    with robots heading the same way; :class:`_Splits` is this split for a whole swarm's
    pairs at once). A peer whose share for this robot is ``reach`` or more
    cannot bind and gives no half-plane; a peer already closer than ``2 radius`` (never,
    while the rule holds) only forbids getting closer; a peer at the very same position is
    ignored.
    """
    planes = []
    buffer = buffer_width(radius)
    for index in near_peers(position, peers, buffer + 2.0 * reach):
        split = _split(position, peers[index], buffer, reach, target)
        if split is None:
            continue
        nx, ny, share, _ = split
        if share < reach:
            planes.append((nx, ny, nx * position[0] + ny * position[1] + share))
    return planes


def near_peers(position: Point, peers: Sequence[Point], distance: float) -> List[int]:
    """
    Return the indices of ``peers`` that may lie within ``distance`` [units] of ``position``.

    Ascending; every peer within ``distance`` is among them (and perhaps one a rounding
    error farther), so a caller that tests each one exactly misses none. One vectorised
    pass: only the peers that can bind within one step reach the per-pair arithmetic.
    """
    if not len(peers):
        return []
    array = np.asarray(peers, dtype=float).reshape(-1, 2)
    gaps = np.hypot(array[:, 0] - position[0], array[:, 1] - position[1])
    return np.flatnonzero(gaps <= distance * (1.0 + _NEAR_SLACK) + _NEAR_SLACK).tolist()


def buffer_width(radius: float) -> float:
    """Return how far apart two robots of ``radius`` are kept: two radii, rounded up."""
    return 2.0 * (radius * (1.0 + _BUFFER_SLACK) + _BUFFER_SLACK)


def keep_off(position: Point, ends: Sequence[Point], radius: float,
             reach: float) -> List[HalfPlane]:
    """
    Return half-planes that keep a robot at ``position`` two radii off each of ``ends``.

    ``ends`` are where other robots will certainly be at the step's end (the fleeing
    robots' planned ends, :mod:`flight`): this robot may take the whole free gap to each.
    One that is farther than ``reach`` beyond the gap cannot bind and gives no half-plane;
    one already closer than two radii only forbids getting closer.
    """
    planes = []
    buffer = buffer_width(radius)
    for end in ends:
        gap = math.dist(position, end)
        if gap == 0.0 or gap - buffer >= reach:
            continue
        nx, ny = (end[0] - position[0]) / gap, (end[1] - position[1]) / gap
        planes.append((nx, ny, nx * position[0] + ny * position[1] + max(0.0, gap - buffer)))
    return planes


def _split(position: Point, peer: Point, buffer: float, reach: float,
           target: Point) -> Optional[Tuple[float, float, float, float]]:
    # The unit normal towards ``peer`` and the two shares of the free gap (this robot's
    # first); None when the peer cannot bind (or stands on the very same point); shares
    # of zero when the robots are already closer than ``buffer``.
    px, py = position
    qx, qy = peer
    gap = math.hypot(qx - px, qy - py)
    if gap == 0.0:
        return None
    nx, ny = (qx - px) / gap, (qy - py) / gap
    free = gap - buffer
    if free <= 0.0:
        return nx, ny, 0.0, 0.0
    if free >= 2.0 * reach:
        return None
    own = math.hypot(target[0] - px, target[1] - py)
    other = math.hypot(target[0] - qx, target[1] - qy)
    weight = 0.5 + 0.5 * math.tanh((own - other) / PRIORITY_SCALE)
    share, rest = weight * free, (1.0 - weight) * free
    if share > reach:
        share, rest = reach, rest + share - reach
    elif rest > reach:
        share, rest = share + rest - reach, reach
    return nx, ny, share, rest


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


def _inside(points: np.ndarray, bounds: np.ndarray) -> np.ndarray:
    # Which points lie strictly inside one of the rectangles (Rectangle.contains).
    if not len(bounds):
        return np.zeros(len(points), dtype=bool)
    x, y = points[:, :1], points[:, 1:]
    return ((bounds[:, 0] < x) & (x < bounds[:, 2]) & (bounds[:, 1] < y)
            & (y < bounds[:, 3])).any(axis=1)


# How many levels of the peers' own commitments a robot's commitment looks through.
COMMIT_DEPTH = 6
# A cell's core (shifted_cell_core), looked for in cells of at least _CORE_LEAST
# half-planes: the cell of a robot's nearest lines in _CORE_LINES sectors of directions
# bounds how far the cell reaches; a line this much [units] beyond
# that is left out; a vertex this much outside a line still counts as inside it; lines this
# close to parallel (the sine of their angle) leave the reach unknown.
_CORE_LINES = 8
_CORE_LEAST = 40
_CORE_MARGIN = 1e-6
_CORE_TOLERANCE = 1e-9
_CORE_PARALLEL = 1e-9


def shifted_cell(position: Point, peers: Sequence[Point], radius: float, reach: float,
                 target: Point, obstacles: Sequence[Rectangle],
                 world: World) -> Tuple[List[HalfPlane], Point]:
    """
    Return a robot's cell among its peers, its lines moved with the commitments, and its anchor.

    The cell is :func:`separation_constraints`' with each pair's line moved along with the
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
        # for in cells of _CORE_LEAST half-planes or more only).
        crowded = np.flatnonzero(np.bincount(self.src[active], minlength=count) >= _CORE_LEAST)
        reach = np.full(count, np.inf)
        if len(crowded):
            reach[crowded] = self._extents(crowded, offsets, active)
        core = active & (offsets <= reach[self.src] + _CORE_MARGIN)
        kept = list(itertools.compress(planes, core[active].tolist()))
        ends = np.cumsum(np.bincount(self.src[core], minlength=count)).tolist()
        return cells, [kept[begin:end] for begin, end in zip([0] + ends[:-1], ends)]

    def _extents(self, robots: np.ndarray, offsets: np.ndarray,
                 active: np.ndarray) -> np.ndarray:
        # How far from each robot its cell among its peers reaches at most [units], inf when
        # not known: the farthest vertex of the cell cut by its nearest line in each of
        # _CORE_LINES sectors of directions (a line's distance from the robot is its
        # offset), if that cell is bounded, not empty and without two lines nearly parallel.
        with np.errstate(divide='ignore', invalid='ignore'):
            return self._reaches(robots, offsets, active)

    def _reaches(self, robots: np.ndarray, offsets: np.ndarray,
                 active: np.ndarray) -> np.ndarray:
        # _extents of ``robots``, with numpy's warnings of the padding's infinities off.
        count = len(robots)
        begin = self.starts[robots]
        width = self.starts[robots + 1] - begin
        columns = np.arange(int(width.max(initial=0)))
        valid = columns < width[:, None]
        if not len(self.src) or len(columns) < 3:
            return np.full(count, np.inf)
        edges = np.where(valid, begin[:, None] + columns, 0)
        distance = np.where(valid & active[edges], offsets[edges], np.inf)
        # The nearest line of each of _CORE_LINES sectors of directions round the robot.
        sector = np.floor((np.arctan2(self.splits.ny, self.splits.nx) + math.pi)
                          * (_CORE_LINES / (2.0 * math.pi))).astype(int)[edges]
        rows = np.arange(count)[:, None]
        nearest = np.stack([np.where(sector == s, distance, np.inf).argmin(axis=1)
                            for s in range(_CORE_LINES)], axis=1)
        used = np.isfinite(distance[rows, nearest])
        chosen = edges[rows, nearest]
        lines = _CORE_LINES
        nx, ny, d = self.splits.nx[chosen], self.splits.ny[chosen], offsets[chosen]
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


def _keeps(points: np.ndarray, planes: np.ndarray, valid: np.ndarray) -> np.ndarray:
    # Whether each points[r] keeps to the half-planes planes[r, valid[r]] (_feasible).
    return ((planes[:, :, 0] * points[:, :1] + planes[:, :, 1] * points[:, 1:]
             <= planes[:, :, 2] + _FEASIBLE_TOLERANCE) | ~valid).all(axis=1)


def obstacle_constraints(position: Point, obstacles: Sequence[Rectangle],
                         reach: float) -> List[HalfPlane]:
    """
    Return one half-plane per obstacle within ``reach``: the robot's side of the obstacle.

    Each holds ``position`` and no point of its obstacle; its boundary touches the
    obstacle's point nearest to ``position`` (for a robot on the obstacle's edge: that edge's
    line), so the cell the half-planes cut out is convex, holds the robot, and every move
    inside it keeps out of the obstacles. One robot's loop (:func:`obstacle_constraints_many`
    is the same for many robots at once, on numpy arrays).
    """
    planes = []
    px, py = position
    for rect in obstacles:
        qx = min(max(px, rect.min_x), rect.max_x)
        qy = min(max(py, rect.min_y), rect.max_y)
        gap = math.hypot(px - qx, py - qy)
        if gap > reach:
            continue
        if gap > 0.0:
            nx, ny = (px - qx) / gap, (py - qy) / gap
        else:
            # On the edge (or a rounding error inside): the nearest edge's outward normal.
            _, nx, ny = min((px - rect.min_x, -1.0, 0.0), (rect.max_x - px, 1.0, 0.0),
                            (py - rect.min_y, 0.0, -1.0), (rect.max_y - py, 0.0, 1.0))
            qx = rect.min_x if nx < 0 else (rect.max_x if nx > 0 else px)
            qy = rect.min_y if ny < 0 else (rect.max_y if ny > 0 else py)
        planes.append((-nx, -ny, -(nx * qx + ny * qy) - _BUFFER_SLACK))
    return planes


def obstacle_constraints_many(positions: Sequence[Point], obstacles: Sequence[Rectangle],
                              reach: float) -> List[List[HalfPlane]]:
    """
    Return :func:`obstacle_constraints` of each of ``positions``, all at once (numpy).

    The same operations on arrays; numpy's ``hypot`` may round a gap one unit in the last
    place off ``math.hypot``'s.
    """
    if not len(positions) or not len(obstacles):
        return [[] for _ in positions]
    planes, near = _obstacle_planes(np.asarray(positions, dtype=float).reshape(-1, 2),
                                    _bounds(obstacles), reach)
    rows, columns = np.nonzero(near)
    result: List[List[HalfPlane]] = [[] for _ in positions]
    for row, plane in zip(rows.tolist(), planes[rows, columns].tolist()):
        result[row].append(tuple(plane))
    return result


def _bounds(obstacles: Sequence[Rectangle]) -> np.ndarray:
    # The rectangles' (min_x, min_y, max_x, max_y), one row each.
    return np.array([(r.min_x, r.min_y, r.max_x, r.max_y) for r in obstacles],
                    dtype=float).reshape(-1, 4)


def _obstacle_planes(points: np.ndarray, bounds: np.ndarray,
                     reach: float) -> Tuple[np.ndarray, np.ndarray]:
    # obstacle_constraints of every point against every rectangle: the half-planes
    # (points x rectangles x 3) and which of them are within reach.
    low_x, low_y, high_x, high_y = bounds.T
    px, py = points[:, :1], points[:, 1:]
    qx = np.minimum(np.maximum(px, low_x), high_x)
    qy = np.minimum(np.maximum(py, low_y), high_y)
    gap = np.hypot(px - qx, py - qy)
    with np.errstate(divide='ignore', invalid='ignore'):
        nx, ny = (px - qx) / gap, (py - qy) / gap
    # On the edge (or a rounding error inside): the nearest edge's outward normal, ties
    # to the left, bottom, top and right edge in that order.
    edge = np.argmin(np.stack([px - low_x, py - low_y, high_y - py, high_x - px]), axis=0)
    on_edge = gap == 0.0
    nx = np.where(on_edge, np.array([-1.0, 0.0, 0.0, 1.0])[edge], nx)
    ny = np.where(on_edge, np.array([0.0, -1.0, 1.0, 0.0])[edge], ny)
    qx = np.where(on_edge, np.where(nx < 0, low_x, np.where(nx > 0, high_x, px)), qx)
    qy = np.where(on_edge, np.where(ny < 0, low_y, np.where(ny > 0, high_y, py)), qy)
    offsets = -(nx * qx + ny * qy) - _BUFFER_SLACK
    return np.stack([-nx, -ny, offsets], axis=-1), gap <= reach


def _packed(planes: np.ndarray, keep: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    # The half-planes ``keep`` of each row moved to its front, in their order, and the
    # columns no row keeps dropped: (rows x widest x 3) and which entries are kept.
    widest = int(keep.sum(axis=1).max(initial=0))
    rows = np.arange(len(keep))[:, None]
    order = np.argsort(~keep, axis=1, kind='stable')[:, :widest]
    return planes[rows, order], keep[rows, order]


def violated(point: Point, planes: Sequence[HalfPlane]) -> bool:
    """Return True if ``point`` lies outside one of ``planes``."""
    return not _feasible(point, planes)


def _feasible(point: Point, planes: Sequence[HalfPlane]) -> bool:
    x, y = point
    for ax, ay, b in planes:
        if not ax * x + ay * y <= b + _FEASIBLE_TOLERANCE:
            return False
    return True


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
