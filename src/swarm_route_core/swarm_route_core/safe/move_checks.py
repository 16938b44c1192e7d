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
The safe profile's checks of one move: swept segments, obstacles, ways out, arrival slots.

Pure module: standard library only. Points are
``(x, y)`` tuples in world units.

Peers are kept apart by :mod:`cells`.
"""

import functools
import math
from typing import List, Optional, Sequence, Tuple

from .arrival import crowded, lattice_slot, SLOT_SPACING
from .cells import HalfPlane
from .projection import cap_step, project_into_cell
from ..world.geometry import first_containing, Point, Rectangle, World

# Rounding guard: a shortened move backs off this fraction before an obstacle's edge, so
# that the float result stays on the safe side of the exact bound.
_EDGE_BACKOFF = 1e-9
# How much [units] first_entered's quick box test grows the segment's box by.
_BOX_MARGIN = 1e-6


def inflate(obstacles: Sequence[Rectangle], radius: float) -> List[Rectangle]:
    """Return the obstacles grown by ``radius`` [units] (a robot's centre must stay out)."""
    if radius <= 0.0:
        return list(obstacles)
    return [rect.inflated(radius) for rect in obstacles]


def first_entered(start: Point, end: Point,
                  obstacles: Sequence[Rectangle]) -> Optional[Tuple[float, Rectangle]]:
    """Return ``(t, obstacle)`` of the first interior the segment enters (ties: lowest id)."""
    best = None
    # Only an obstacle whose box meets the segment's (grown a little, so that no rounding
    # of the exact test is cut off) can be entered.
    low_x, high_x = min(start[0], end[0]) - _BOX_MARGIN, max(start[0], end[0]) + _BOX_MARGIN
    low_y, high_y = min(start[1], end[1]) - _BOX_MARGIN, max(start[1], end[1]) + _BOX_MARGIN
    for rect in obstacles:
        if (rect.max_x < low_x or rect.min_x > high_x or rect.max_y < low_y
                or rect.min_y > high_y):
            continue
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
            planes: Sequence[HalfPlane] = (), radius: float = 0.0,
            tolerance: float = 0.0) -> Optional[Point]:
    """
    Return where to step out of the obstacles ``position`` lies in, or None if it is free.

    A moving obstacle can come onto a robot that stands still (or that nothing else moves
    out of the way). A way out runs straight across an edge of an obstacle containing the
    robot to a point in the world and in no obstacle, on a segment through no other one. If
    the robot's cell among its peers (``planes``) holds the end of a way out, or of a way
    bent into the cell, the shortest such is taken; otherwise the shortest way out, at most
    ``v_max`` of it (which the caller keeps to the cell as far as it goes), so a robot too
    deep inside gets as far out as one step goes.

    The ``obstacles`` are grown by ``radius`` (the robot's). A way out never crosses the body
    of an obstacle (the box without that margin) the robot is not in: a robot within the
    margin of one but outside it (a peer's estimate of it a little larger than its own, under
    noise) never leaves across it to its far side. With no such way out it stays put (None),
    in the margin but outside the obstacle.

    A driven base ends a step anywhere within ``tolerance`` [units] of its waypoint, and
    does not move at all for a waypoint that near. So a way out ends ``2 * tolerance`` past
    the edge: the base drives it and ends at least ``tolerance`` outside. Ending at the
    edge, a base that stopped ``tolerance`` short of it (a hair inside, as a slipping base
    does) was told the same hair of a step out every step, and never moved again.
    """
    inside = [rect for rect in obstacles if rect.contains(position)]
    if not inside:
        return None
    x, y = position
    exits = []
    for rect in inside:
        margin = _EDGE_BACKOFF * max(1.0, rect.max_x - rect.min_x, rect.max_y - rect.min_y)
        margin += 2.0 * tolerance
        exits += [(rect.min_x - margin, y), (rect.max_x + margin, y),
                  (x, rect.min_y - margin), (x, rect.max_y + margin)]
    bodies = [rect.inflated(-radius) for rect in obstacles if radius > 0.0
              and min(rect.max_x - rect.min_x, rect.max_y - rect.min_y) > 2.0 * radius]
    bodies = [body for body in bodies if not body.contains(position)]
    exits = [p for p in exits if not any(body.crossed_by(position, p) for body in bodies)]
    if not exits:
        return None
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


# Arrival slots fill a disk of this fraction of the completion radius.
SLOT_DISK_FRACTION = 0.75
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
                 robot_id: int, swarm_size: int = 1) -> Point:
    """
    Return robot ``robot_id``'s own point near ``target``: its slot in the completion disk.

    Robots of radius ``radius`` cannot all stand on the target. When the completion disk
    holds a swarm of ``swarm_size`` two radii apart, the slots are a sunflower pattern inside
    it, far enough apart for robots not to jam there (ids beyond the pattern's length share
    slots); when it cannot (:func:`arrival.crowded`), every robot has a slot of its own on a
    lattice about the target (:func:`arrival.lattice_slot`). The target itself for point
    robots.
    """
    if radius <= 0.0:
        return target
    if crowded(completion_radius, swarm_size, radius):
        dx, dy = lattice_slot(swarm_size, radius, robot_id)
        return (target[0] + dx, target[1] + dy)
    offsets = _slot_offsets(completion_radius, radius)
    dx, dy = offsets[robot_id % len(offsets)]
    return (target[0] + dx, target[1] + dy)
