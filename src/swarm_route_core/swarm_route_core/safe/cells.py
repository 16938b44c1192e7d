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
Buffered Voronoi cells: the half-planes that keep a robot off its peers and the obstacles.

Pure module: standard library and numpy. Points are ``(x, y)`` tuples in world units. Only
peers that can bind within one step are looked at: :func:`near_peers` filters a robot's
peers in one vectorised pass, so the per-pair arithmetic grows with a robot's neighbours,
not the swarm.

In lock-step every robot moves from the iteration ``k - 1`` positions of all robots at
once, so each robot of a pair keeps to its own side of a line between them, at least
``radius`` from it. The two sides are disjoint half-planes, so whatever both do at the same
time, they end at least ``2 radius`` apart. The line is the bisector shifted towards the
robot nearer the target (see :func:`separation_constraints`), and moved along with robots
that head the same way (:mod:`commitments`): every robot computes every line from what all
robots know alike, so the two robots of a pair always agree on it. A robot whose peer's end
is known to all (a robot fleeing a moving obstacle, :mod:`flight_plan`) keeps off that end
instead (see :func:`keep_off`). Where a move ends inside its cell is :mod:`projection`'s.
"""

import math
from typing import List, Optional, Sequence, Tuple

import numpy as np

from ..world.geometry import Point, Rectangle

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
    from the same iteration-``k - 1`` positions (:func:`commitments.shifted_cell` moves
    the lines along with robots heading the same way; :class:`commitments._Splits` is this
    split for a whole swarm's pairs at once). A peer whose share for this robot is ``reach``
    or more cannot bind and gives no half-plane; a peer already closer than ``2 radius``
    (never, while the rule holds) only forbids getting closer; a peer at the very same
    position is ignored.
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
    robots' planned ends, :mod:`flight_plan`): this robot may take the whole free gap to each.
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


def _inside(points: np.ndarray, bounds: np.ndarray) -> np.ndarray:
    # Which points lie strictly inside one of the rectangles (Rectangle.contains).
    if not len(bounds):
        return np.zeros(len(points), dtype=bool)
    x, y = points[:, :1], points[:, 1:]
    return ((bounds[:, 0] < x) & (x < bounds[:, 2]) & (bounds[:, 1] < y)
            & (y < bounds[:, 3])).any(axis=1)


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
