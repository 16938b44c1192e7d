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
import math
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np
from scipy.spatial import cKDTree

from .detour import detour_waypoint, towards
from .geometry import first_containing, Point, Rectangle, World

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
                           reach: float, target: Point,
                           shifts: Sequence[float] = ()) -> List[HalfPlane]:
    """
    Return the buffered Voronoi cell of a robot at ``position`` as half-planes.

    For each peer the free gap ``d - 2 radius`` between the two robots (``d`` apart) is
    split into two shares, one for each robot, so that wherever both go within their shares
    at the same time they stay at least ``2 radius`` apart. Plain buffered Voronoi cells
    split it in halves; here the robot farther from ``target`` gets the larger share
    (weight ``(1 + tanh(delta / PRIORITY_SCALE)) / 2`` for a distance difference ``delta``),
    because the last robot to arrive decides when the swarm completes; a share beyond
    ``reach`` (the longest move) goes to the other robot. Both robots compute the same split
    from the same iteration-``k - 1`` positions; ``shifts[i]`` moves the line towards peer
    ``i`` (:func:`shifted_cell`). A peer whose share for this robot is ``reach`` or more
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
        if shifts:
            share += shifts[index]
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


def nominal_move(position: Point, target: Point, reach: float,
                 obstacles: Sequence[Rectangle] = (), world: Optional[World] = None,
                 margin: float = 0.0) -> Point:
    """Return the move along the shortest known route towards ``target``, at most ``reach``."""
    return _nominal_move(position, target, reach, tuple(obstacles), world, margin)


@functools.lru_cache(maxsize=4096)
def _nominal_move(position: Point, target: Point, reach: float,
                  obstacles: Tuple[Rectangle, ...], world: Optional[World],
                  margin: float) -> Point:
    # A pure function of its arguments, cached: in a step every robot near a peer asks for
    # that peer's nominal move, from the same positions and known map.
    if obstacles and world is not None:
        waypoint = detour_waypoint(position, target, obstacles, world, margin)
        if waypoint is not None:
            target = waypoint
    return towards(position, target, reach)


def pair_shift(position: Point, move: Point, peer: Point, peer_move: Point, buffer: float,
               reach: float, target: Point) -> float:
    """
    Return how far the line between two robots moves towards ``peer`` [units].

    Each robot's nominal move (:func:`nominal_move`) must keep to its side of the line:
    that holds for the shifts from ``n . m - s`` to ``n . m' + s'`` (``n`` the unit normal
    towards the peer, ``m`` and ``m'`` the two nominal moves, ``s`` and ``s'`` the two
    shares of the free gap). The shift of that range nearest zero is taken (zero when the
    plain split already allows both nominal moves, or when no shift allows both). Both
    robots compute it from the same orientation, so the peer's answer is exactly the
    negative of this one.
    """
    if peer < position:
        return -pair_shift(peer, peer_move, position, move, buffer, reach, target)
    split = _split(position, peer, buffer, reach, target)
    if split is None or split[2] + split[3] == 0.0:
        return 0.0
    nx, ny, share, rest = split
    mx, my = move
    ox, oy = peer_move
    mine, theirs = nx * mx + ny * my, nx * ox + ny * oy
    low, high = mine - share, theirs + rest
    if low <= high:
        return min(max(0.0, low), high)
    if mine > 0.0 and theirs > 0.0:
        return high
    if mine < 0.0 and theirs < 0.0:
        return low
    return 0.0


# How many levels of the peers' own commitments a robot's commitment looks through.
COMMIT_DEPTH = 6


def shifted_cell(position: Point, peers: Sequence[Point], radius: float, reach: float,
                 target: Point, obstacles: Sequence[Rectangle],
                 world: World) -> Tuple[List[float], Point]:
    """
    Return the shifts of a robot's cell planes towards its peers, and its anchor.

    A pair of robots whose nominal moves the plain split forbids moves its separating line
    (:func:`pair_shift`): the robot it moves towards commits to move out of the way, and
    the line moves only if that robot can keep every commitment at once, that is if its
    own nominal move keeps to its shifted cell (and to the world, out of the known
    obstacles), or else a point of that cell within ``reach``. Every robot judges this
    alike from what all know (the positions of
    iteration ``k - 1``, the target and the known obstacles), so both robots of a pair
    decide the same. A robot's judgement counts the shifts towards it that its peers'
    commitments allow, :data:`COMMIT_DEPTH` levels deep; each level only widens cells, so
    a shallower judgement never promises what a deeper one takes back. The anchor is a
    point known to keep to the robot's shifted cell: its position, or when it commits the
    end of its nominal move (or the cell's point nearest to that end).
    """
    judgement = _judgement(tuple(sorted([position] + list(peers))), radius, reach, target,
                           tuple(obstacles), world)
    me = judgement.index[position]
    shifts_by_peer = judgement.shifts_of(me, COMMIT_DEPTH)
    shifts = [shifts_by_peer.get(judgement.index[peer], 0.0) if peer != position else 0.0
              for peer in peers]
    anchor = judgement.commits(me, COMMIT_DEPTH)
    if anchor is None:
        return [max(0.0, t) for t in shifts], position
    return shifts, anchor


@functools.lru_cache(maxsize=2)
def _judgement(everyone: Tuple[Point, ...], radius: float, reach: float, target: Point,
               obstacles: Tuple[Rectangle, ...], world: World) -> '_Judgement':
    # One judgement per step: every robot's shifted_cell asks it for its own part, from
    # the same positions (sorted, so the order a robot lists its peers in does not matter).
    return _Judgement(everyone, radius, reach, target, obstacles, world)


class _Judgement:
    """The commitments of a swarm at one step, each robot's judged once (memoised)."""

    def __init__(self, everyone: Tuple[Point, ...], radius: float, reach: float,
                 target: Point, obstacles: Tuple[Rectangle, ...], world: World):
        self.everyone = everyone
        self.index = {p: i for i, p in reversed(list(enumerate(everyone)))}
        self.radius, self.reach, self.target = radius, reach, target
        self.obstacles, self.world = obstacles, world
        self.buffer = buffer_width(radius)
        self.tree = cKDTree(np.array(everyone, dtype=float))
        self.limit = (self.buffer + 2.0 * reach) * (1.0 + _NEAR_SLACK) + _NEAR_SLACK
        self.neighbours: Dict[int, List[int]] = {}
        self.nominal: Dict[int, Point] = {}
        self.pairs: Dict[Tuple[int, int], float] = {}
        self.judged: Dict[Tuple[int, int], Optional[Point]] = {}
        self.splits: Dict[Tuple[int, int], Optional[Tuple[float, float, float, float]]] = {}

    def near(self, i: int) -> List[int]:
        """Return robot i's peers that can bind within one step (others shift nothing)."""
        if i not in self.neighbours:
            self.neighbours[i] = sorted(
                j for j in self.tree.query_ball_point(self.everyone[i], self.limit) if j != i)
        return self.neighbours[i]

    def move(self, i: int) -> Point:
        """Return robot i's nominal move."""
        if i not in self.nominal:
            self.nominal[i] = nominal_move(self.everyone[i], self.target, self.reach,
                                           self.obstacles, self.world, self.radius)
        return self.nominal[i]

    def shift(self, i: int, j: int) -> float:
        """Return how far the line between robots i and j moves towards j."""
        if (i, j) not in self.pairs:
            a, b = self.everyone[i], self.everyone[j]
            if math.dist(a, b) - self.buffer >= 2.0 * self.reach:
                self.pairs[i, j] = 0.0   # too far apart to bind
            else:
                self.pairs[i, j] = pair_shift(a, self.move(i), b, self.move(j), self.buffer,
                                              self.reach, self.target)
        return self.pairs[i, j]

    def shifts_of(self, i: int, depth: int) -> Dict[int, float]:
        """Return robot i's commitments in full, and the shifts its peers' allow it, by peer."""
        shifts = {}
        for j in self.near(i):
            t = self.shift(i, j)
            if t <= 0.0 or (depth >= 0 and self.commits(j, depth) is not None):
                shifts[j] = t
        return shifts

    def commits(self, i: int, depth: int) -> Optional[Point]:
        """Return where robot i commits to (its anchor), or None if it does not."""
        if (i, depth) not in self.judged:
            self.judged[i, depth] = None
            shifts = self.shifts_of(i, depth - 1)
            if any(t < 0.0 for t in shifts.values()):
                self.judged[i, depth] = _nominal_end(self.everyone[i], self.move(i),
                                                     self.cell(i, shifts), self.reach,
                                                     self.obstacles, self.world)
        return self.judged[i, depth]

    def cell(self, i: int, shifts: Dict[int, float]) -> List[HalfPlane]:
        """Return robot i's cell among its peers with ``shifts`` (separation_constraints)."""
        planes = []
        px, py = self.everyone[i]
        for j in self.near(i):
            if (i, j) not in self.splits:
                self.splits[i, j] = _split(self.everyone[i], self.everyone[j], self.buffer,
                                           self.reach, self.target)
            split = self.splits[i, j]
            if split is None:
                continue
            nx, ny, share, _ = split
            share += shifts.get(j, 0.0)
            if share < self.reach:
                planes.append((nx, ny, nx * px + ny * py + share))
        return planes


def _nominal_end(position: Point, move: Point, planes: List[HalfPlane], reach: float,
                 obstacles: Sequence[Rectangle], world: World) -> Optional[Point]:
    # The end of the robot's nominal move if it keeps to its cell among its peers
    # (``planes``), else the cell's point nearest to it if that is within ``reach``; None
    # if neither.
    if first_containing(obstacles, position) is not None:
        return None
    end = (position[0] + move[0], position[1] + move[1])
    cell = planes + obstacle_constraints(position, obstacles, reach)
    if world.contains(end) and _feasible(end, cell):
        return end
    nearest = project_into_cell(position, end, cell, world)
    if (math.dist(position, nearest) <= reach and world.contains(nearest)
            and _feasible(nearest, cell)):
        return nearest
    return None


def obstacle_constraints(position: Point, obstacles: Sequence[Rectangle],
                         reach: float) -> List[HalfPlane]:
    """
    Return one half-plane per obstacle within ``reach``: the robot's side of the obstacle.

    Each holds ``position`` and no point of its obstacle; its boundary touches the
    obstacle's point nearest to ``position`` (for a robot on the obstacle's edge: that edge's
    line), so the cell the half-planes cut out is convex, holds the robot, and every move
    inside it keeps out of the obstacles.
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


def violated(point: Point, planes: Sequence[HalfPlane]) -> bool:
    """Return True if ``point`` lies outside one of ``planes``."""
    return not _feasible(point, planes)


def _feasible(point: Point, planes: Sequence[HalfPlane]) -> bool:
    return all(ax * point[0] + ay * point[1] <= b + _FEASIBLE_TOLERANCE for ax, ay, b in planes)


def project_into_cell(position: Point, point: Point, planes: Sequence[HalfPlane],
                      world: World) -> Point:
    """
    Return the point of the cell (and the world) nearest to ``point``.

    The cell is the intersection of ``planes`` and the world; it holds ``position``. An
    incremental two-dimensional program, as RVO2's ``linearProgram2``: the half-planes are
    taken one by one (the world's four first, so every line is bounded), and when the best
    point so far lies outside the next one, the new best point is the nearest one on that
    half-plane's line within the half-planes before it (a one-dimensional program over an
    interval). Expected linear time in the number of half-planes for a random order, at
    worst quadratic, instead of trying every vertex. ``position`` if nothing is feasible
    (only through rounding).
    """
    # Sorted: the result is a function of the cell, whatever order its planes come in.
    planes = [(-1.0, 0.0, 0.0), (1.0, 0.0, world.width), (0.0, -1.0, 0.0),
              (0.0, 1.0, world.height)] + sorted(planes)
    x, y = point
    best = point
    for index, (ax, ay, b) in enumerate(planes):
        if ax * best[0] + ay * best[1] <= b + _FEASIBLE_TOLERANCE:
            continue
        on_line = _nearest_on_line(x, y, ax, ay, b, planes[:index])
        if on_line is None:
            return position
        best = on_line
    return best if _feasible(best, planes) else position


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
        if slope > 0.0:
            high = min(high, room / slope)
        else:
            low = max(low, room / slope)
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
