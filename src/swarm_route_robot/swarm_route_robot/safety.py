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
The safe profile's checks of one move: swept segments, robot size, peers, step length.

Pure module: standard library only (plus the world package's pure geometry). Points are
``(x, y)`` tuples in world units.

Peers are kept apart with buffered Voronoi cells: in lock-step every robot moves from the
iteration ``k - 1`` positions of all robots at once, so each robot of a pair keeps to its
own side of a line between them, at least ``radius`` from it. The two sides are disjoint
half-planes, so whatever both do at the same time, they end at least ``2 radius`` apart.
The line is the bisector shifted towards the robot nearer the target (see
:func:`separation_constraints`).
"""

import functools
import math
from typing import List, Optional, Sequence, Tuple

from swarm_route_world.geometry import first_containing, Point, Rectangle, World

# A half-plane ``a_x x + a_y y <= b`` with ``(a_x, a_y)`` a unit normal.
HalfPlane = Tuple[float, float, float]

# Rounding guards: a bisector constraint is built this much tighter than the radius, and a
# shortened move backs off this fraction before an obstacle's edge, so that the float
# results stay on the safe side of the exact bound.
_BUFFER_SLACK = 1e-9
_FEASIBLE_TOLERANCE = 1e-10
_EDGE_BACKOFF = 1e-9
# How strongly the robot farther from the target gets the larger share of a gap [units]:
# a difference of this much in distance to the target splits the gap about 88 : 12.
PRIORITY_SCALE = 0.25
# The share of a gap that goes to a robot in a moving obstacle's way when its peer is not.
WAY_SHARE = 0.95


def inflate(obstacles: Sequence[Rectangle], radius: float) -> List[Rectangle]:
    """Return the obstacles grown by ``radius`` [units] (a robot's centre must stay out)."""
    if radius <= 0.0:
        return list(obstacles)
    return [rect.inflated(radius) for rect in obstacles]


def first_entered(start: Point, end: Point,
                  obstacles: Sequence[Rectangle]) -> Optional[Tuple[float, Rectangle]]:
    """Return ``(t, obstacle)`` of the first interior the segment enters (ties: lowest id)."""
    best = None
    for rect in obstacles:
        t = rect.entry_fraction(start, end)
        if t is not None and (best is None or (t, rect.id) < (best[0], best[1].id)):
            best = (t, rect)
    return best


def blocking_obstacle(start: Point, end: Point, obstacles: Sequence[Rectangle],
                      swept: bool) -> Optional[Rectangle]:
    """
    Return the obstacle a move runs into, or None.

    Without ``swept`` that is the paper's test: the lowest-id obstacle holding ``end``. With
    it, any obstacle whose interior the segment passes through counts; the first one entered
    along the segment is returned.
    """
    if not swept:
        return first_containing(obstacles, end)
    hit = first_entered(start, end, obstacles)
    return None if hit is None else hit[1]


def move_is_free(start: Point, end: Point, obstacles: Sequence[Rectangle],
                 world: World, swept: bool) -> bool:
    """Return True if ``end`` is in the world and the move runs into no obstacle."""
    return world.contains(end) and blocking_obstacle(start, end, obstacles, swept) is None


def last_free_point(start: Point, end: Point, obstacles: Sequence[Rectangle]) -> Point:
    """
    Return the farthest point towards ``end`` before the segment enters an obstacle.

    ``start`` itself when the segment enters one right away; ``end`` when it enters none.
    """
    hit = first_entered(start, end, obstacles)
    if hit is None:
        return end
    t = hit[0] * (1.0 - _EDGE_BACKOFF)
    point = (start[0] + t * (end[0] - start[0]), start[1] + t * (end[1] - start[1]))
    if t <= 0.0 or first_entered(start, point, obstacles) is not None:
        return start
    return point


def evasion(position: Point, obstacles: Sequence[Rectangle], world: World, v_max: float,
            planes: Sequence[HalfPlane] = ()) -> Optional[Point]:
    """
    Return where to step out of the obstacles ``position`` lies in, or None if it is free.

    A moving obstacle can come onto a robot that stands still (or that nothing else moves
    out of the way). A way out runs straight across an edge of an obstacle containing the
    robot to a point in the world and in no obstacle, on a segment through no other one. If
    the robot's cell among its peers (``planes``) holds the end of a way out, or of a way
    bent into the cell, the shortest such is taken; otherwise the shortest way out, at most
    ``v_max`` of it (the caller decides whether leaving the cell is worth it), so a robot too
    deep inside gets as far out as one step goes.
    """
    inside = [rect for rect in obstacles if rect.contains(position)]
    if not inside:
        return None
    x, y = position
    exits = []
    for rect in inside:
        margin = _EDGE_BACKOFF * max(1.0, rect.max_x - rect.min_x, rect.max_y - rect.min_y)
        exits += [(rect.min_x - margin, y), (rect.max_x + margin, y),
                  (x, rect.min_y - margin), (x, rect.max_y + margin)]
    others = [rect for rect in obstacles if not rect.contains(position)]

    def clear(point: Point) -> bool:
        return (world.contains(point) and first_containing(obstacles, point) is None
                and not any(rect.crossed_by(position, point) for rect in others))

    steps = {p: cap_step(position, p, v_max) for p in exits}
    free = [p for p in exits if clear(steps[p]) or clear(p)]
    if planes:
        in_cell = [q for q in (project_into_cell(position, steps[p], planes, world)
                               for p in free or exits) if clear(q)]
        if in_cell:
            return min(in_cell, key=lambda q: math.dist(position, q))
    goal = min(free or [world.clip(p) for p in exits], key=lambda p: math.dist(position, p))
    return cap_step(position, goal, v_max)


def separation_constraints(position: Point, peers: Sequence[Point], radius: float,
                           reach: float, target: Point,
                           in_the_way: Sequence[Rectangle] = ()) -> List[HalfPlane]:
    """
    Return the buffered Voronoi cell of a robot at ``position`` as half-planes.

    For each peer the free gap ``d - 2 radius`` between the two robots (``d`` apart) is
    split into two shares, one for each robot, so that wherever both go within their shares
    at the same time they stay at least ``2 radius`` apart. Plain buffered Voronoi cells
    split it in halves; here the robot farther from ``target`` gets the larger share
    (weight ``(1 + tanh(delta / PRIORITY_SCALE)) / 2`` for a distance difference ``delta``),
    because the last robot to arrive decides when the swarm completes; but a robot standing
    in one of ``in_the_way`` (where a moving obstacle will come) and its peer not gets
    :data:`WAY_SHARE` of the gap, so that it has room to get out (both robots know the same
    obstacles, so both compute the same split); a share beyond
    ``reach`` (the longest move) goes to the other robot. Both robots compute the same split
    from the same iteration-``k - 1`` positions. A peer whose share for this robot is
    ``reach`` or more cannot bind and gives no half-plane; a peer already closer than
    ``2 radius`` (never, while the rule holds) only forbids getting closer; a peer at the
    very same position is ignored.
    """
    planes = []
    buffer = 2.0 * (radius * (1.0 + _BUFFER_SLACK) + _BUFFER_SLACK)
    px, py = position
    own = math.hypot(target[0] - px, target[1] - py)
    mine = bool(in_the_way) and first_containing(in_the_way, position) is not None
    for qx, qy in peers:
        gap = math.hypot(qx - px, qy - py)
        if gap == 0.0:
            continue
        nx, ny = (qx - px) / gap, (qy - py) / gap
        free = gap - buffer
        if free <= 0.0:
            planes.append((nx, ny, nx * px + ny * py))
            continue
        if free >= 2.0 * reach:
            continue
        theirs = bool(in_the_way) and first_containing(in_the_way, (qx, qy)) is not None
        if mine != theirs:
            weight = WAY_SHARE if mine else 1.0 - WAY_SHARE
        else:
            other = math.hypot(target[0] - qx, target[1] - qy)
            weight = 0.5 + 0.5 * math.tanh((own - other) / PRIORITY_SCALE)
        share, rest = weight * free, (1.0 - weight) * free
        if share > reach:
            share, rest = reach, rest + share - reach
        elif rest > reach:
            share, rest = share + rest - reach, reach
        if share < reach:
            planes.append((nx, ny, nx * px + ny * py + share))
    return planes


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

    The cell is the intersection of ``planes`` and the world; it holds ``position``. The
    nearest point is ``point`` itself, its projection onto one boundary line, or a vertex
    where two lines meet: all are tried, the nearest feasible one wins. ``position`` if
    nothing is feasible (only through rounding).
    """
    planes = list(planes) + [(-1.0, 0.0, 0.0), (1.0, 0.0, world.width),
                             (0.0, -1.0, 0.0), (0.0, 1.0, world.height)]
    if _feasible(point, planes):
        return point
    x, y = point
    options = []
    for ax, ay, b in planes:
        excess = ax * x + ay * y - b
        options.append((x - excess * ax, y - excess * ay))
    for i, (ax, ay, b) in enumerate(planes):
        for cx, cy, d in planes[i + 1:]:
            det = ax * cy - ay * cx
            if abs(det) > 1e-12:
                options.append(((b * cy - ay * d) / det, (ax * d - b * cx) / det))
    feasible = [option for option in options if _feasible(option, planes)]
    if not feasible:
        return position
    return min(feasible, key=lambda option: math.hypot(option[0] - x, option[1] - y))


# The right-hand rule: a move cut to less than this fraction inside the cell is tried
# again turned clockwise by RIGHT_HAND_TURN_RAD, and the longer of the two is made.
RIGHT_HAND_FRACTION = 0.5
RIGHT_HAND_TURN_RAD = math.radians(60.0)


def keep_to_cell(position: Point, point: Point, planes: Sequence[HalfPlane],
                 world: World) -> Point:
    """
    Return where a robot heading for ``point`` goes inside its cell: the right-hand rule.

    The cell's point nearest to ``point`` (:func:`project_into_cell`); when that keeps
    less than :data:`RIGHT_HAND_FRACTION` of the move, the move turned clockwise is tried
    too and the longer result is taken, so robots pressing against each other circle
    (all the same way) instead of locking up.
    """
    kept = project_into_cell(position, point, planes, world)
    wanted = math.dist(position, point)
    if math.dist(position, kept) >= RIGHT_HAND_FRACTION * wanted:
        return kept
    dx, dy = point[0] - position[0], point[1] - position[1]
    cos, sin = math.cos(RIGHT_HAND_TURN_RAD), math.sin(RIGHT_HAND_TURN_RAD)
    turned = (position[0] + cos * dx + sin * dy, position[1] - sin * dx + cos * dy)
    other = project_into_cell(position, turned, planes, world)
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


# Arrival slots fill a disk of this fraction of the completion radius.
SLOT_DISK_FRACTION = 0.75
# Neighbouring slots are at least this many robot diameters apart.
SLOT_SPACING = 1.25
_GOLDEN_ANGLE = math.pi * (3.0 - math.sqrt(5.0))


@functools.lru_cache(maxsize=16)
def _slot_offsets(completion_radius: float, radius: float) -> Tuple[Point, ...]:
    # The longest sunflower pattern in the disk whose points keep SLOT_SPACING diameters.
    disk = SLOT_DISK_FRACTION * completion_radius
    best: Tuple[Point, ...] = ((0.0, 0.0),)
    for count in range(2, 200):
        points = tuple((disk * math.sqrt((i + 0.5) / count) * math.cos(i * _GOLDEN_ANGLE),
                        disk * math.sqrt((i + 0.5) / count) * math.sin(i * _GOLDEN_ANGLE))
                       for i in range(count))
        if min(math.dist(a, b) for i, a in enumerate(points) for b in points[i + 1:]) < (
                SLOT_SPACING * 2.0 * radius):
            break
        best = points
    return best


def arrival_slot(target: Point, completion_radius: float, radius: float,
                 robot_id: int) -> Point:
    """
    Return robot ``robot_id``'s own point near ``target``: its slot in the completion disk.

    Robots of radius ``radius`` cannot all stand on the target; the slots are a sunflower
    pattern inside the completion disk, far enough apart for robots not to jam there (ids
    beyond the pattern's length share slots). The target itself for point robots.
    """
    if radius <= 0.0:
        return target
    offsets = _slot_offsets(completion_radius, radius)
    dx, dy = offsets[robot_id % len(offsets)]
    return (target[0] + dx, target[1] + dy)
