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
The safe profile's view of moving obstacles in continuous time: the space each one sweeps.

Pure module: standard library only. Points are ``(x, y)`` tuples in world units, times in
iterations. Step ``k`` runs from time ``k - 1`` to ``k``, robot and obstacles moving at once;
a robot that knows an obstacle's sighting knows its motion exactly (constant velocity,
bouncing off the world's edges), so it can tell whether a move meets the obstacle on the way
(:func:`swept.contact_intervals`, the very test the ground truth counts with), and for how
long a point where it stops stays clear afterwards. :class:`Sweeps` holds both, for every
sighting, over the step and the look-ahead after it; the flight plan and the step's last
check (:func:`dodge`) take them.
"""

import functools
import math
from typing import Callable, List, Sequence, Tuple

from ..world.geometry import Point, Rectangle, World
from ..world.moving import Knot, Sighting
from ..world.swept import contact_intervals

# The safe profile keeps this much [units] beyond its planning radius from a moving
# obstacle, so that no rounding turns a move that just passes into a contact.
SWEEP_MARGIN = 1e-7
# How much [units] the quick box test of a path grows it by beyond the radius.
_BOX_MARGIN = 1e-6
# Directions and fractions of v_max a dodge tries.
DODGE_HEADINGS = 24
DODGE_REACHES = (1.0, 0.75, 0.5, 0.25)


class Sweeps:
    """
    The known moving obstacles over step ``iteration`` and the ``horizon`` iterations after.

    Built alike by every robot from what all know (the sightings), so the flight plan that
    takes it is the same for all; equal sweeps compare equal and hash alike.
    """

    def __init__(self, sightings: Sequence[Sighting], iteration: int, world: World,
                 radius: float, horizon: int):
        """Take each sighting's path over the step and over the look-ahead after it."""
        self.key = (tuple(sightings), iteration, world, radius, horizon)
        self.ids = frozenset(s.id for s in sightings)
        self.radius = radius + SWEEP_MARGIN
        self.horizon = horizon
        self.step_paths: Tuple[Tuple[Knot, ...], ...] = tuple(
            s.knots(iteration - 1, iteration, world) for s in sightings)
        self.ahead_paths: Tuple[Tuple[Knot, ...], ...] = tuple(
            s.knots(iteration, iteration + horizon, world) for s in sightings)
        # What each path covers, grown by the radius (and a little more, for rounding): a
        # move outside it meets nothing.
        self._step_boxes = [_box(path, self.radius + _BOX_MARGIN) for path in self.step_paths]
        self._ahead_boxes = [_box(path, self.radius + _BOX_MARGIN) for path in self.ahead_paths]

    def __eq__(self, other) -> bool:
        """Return True for the sweeps of the same sightings, step, world and radius."""
        return isinstance(other, Sweeps) and self.key == other.key

    def __hash__(self) -> int:
        """Hash as the sightings, step, world and radius do."""
        return hash(self.key)

    def __bool__(self) -> bool:
        """Return True if any moving obstacle is known."""
        return bool(self.step_paths)

    def step_clear(self, start: Point, end: Point) -> bool:
        """Return True if the move from ``start`` to ``end`` meets no moving obstacle."""
        low_x, high_x = min(start[0], end[0]), max(start[0], end[0])
        low_y, high_y = min(start[1], end[1]), max(start[1], end[1])
        return not any(box[0] < high_x and low_x < box[2] and box[1] < high_y
                       and low_y < box[3] and contact_intervals(start, end, path, self.radius)
                       for path, box in zip(self.step_paths, self._step_boxes))

    def clear_for(self, point: Point) -> float:
        """Return how long [iterations] a robot standing at ``point`` after the step is clear."""
        first = self.horizon
        x, y = point
        for path, box in zip(self.ahead_paths, self._ahead_boxes):
            if not (box[0] < x < box[2] and box[1] < y < box[3]):
                continue
            met = contact_intervals(point, point, path, self.radius)
            if met:
                first = min(first, met[0][0] * self.horizon)
        return first


def unseen_reach(v_max: float, radius: float) -> float:
    """
    Return how far [units] a step may go without meeting a moving obstacle nobody has seen.

    The robots sense ``2 v_max`` far (the paper's sensor range, twice its completion
    distance ``v_max``), so an obstacle no robot saw at iteration ``k - 1`` was farther than
    that from every robot; if it is no faster than the robots, it closes in by at most
    ``v_max`` during step ``k``, and a robot of radius ``radius`` that moves at most
    ``v_max - radius`` cannot meet it. Once the swarm knows that obstacles move, its
    ordinary steps keep to this (a flight or a dodge from a known one may take ``v_max``).
    A robot as wide as its step is long gets no such guarantee: it keeps ``v_max``.
    """
    return v_max - radius if radius < v_max else v_max


def _box(path: Sequence[Knot], radius: float) -> Tuple[float, float, float, float]:
    # The bounds of every rectangle of a path (it moves straight between them), grown.
    rects = [rect for _, rect in path]
    return (min(r.min_x for r in rects) - radius, min(r.min_y for r in rects) - radius,
            max(r.max_x for r in rects) + radius, max(r.max_y for r in rects) + radius)


def within_seen(position: Point, end: Point, peers: Sequence[Point], reach: float) -> Point:
    """
    Return how far towards ``end`` a move stays where no unseen obstacle can come.

    Every point within ``reach`` (:func:`unseen_reach`) of some robot's position before the
    step is out of reach of an obstacle nobody saw; the move is kept to the part of its
    segment from ``position`` that such discs about ``position`` and ``peers`` cover without
    a gap (all of it for a robot moving among its peers; at least ``reach`` of it).
    """
    dx, dy = end[0] - position[0], end[1] - position[1]
    length = math.hypot(dx, dy)
    if length <= reach:
        return end
    # Each disc covers an interval of the segment's parameter u in [0, 1].
    covered = reach / length
    intervals = []
    for px, py in peers:
        fx, fy = position[0] - px, position[1] - py
        b = (fx * dx + fy * dy) / (length * length)
        c = (fx * fx + fy * fy - reach * reach) / (length * length)
        disc = b * b - c
        if disc > 0.0:
            root = math.sqrt(disc)
            intervals.append((-b - root, -b + root))
    for low, high in sorted(intervals):
        if low > covered:
            break
        covered = max(covered, high)
    if covered >= 1.0:
        return end
    return (position[0] + covered * dx, position[1] + covered * dy)


@functools.lru_cache(maxsize=8)
def sweeps(sightings: Tuple[Sighting, ...], iteration: int, world: World, radius: float,
           horizon: int) -> Sweeps:
    """Return the :class:`Sweeps` of ``sightings`` (cached: every robot of a step asks)."""
    return Sweeps(sightings, iteration, world, radius, horizon)


def dodge(position: Point, intended: Point, sweep: Sweeps, static: Sequence[Rectangle],
          allowed: Callable[[Point], bool], world: World, v_max: float) -> Point:
    """
    Return where to move instead of ``intended``, whose move meets a moving obstacle.

    The candidates are standing still, the intended move cut short, and a fan of headings
    and reaches within ``v_max``; each must be in the world, ``allowed`` (the robot's cell
    among its peers) and reached on a segment through none of the ``static`` (grown)
    obstacles. Of those whose move meets no moving obstacle, the one that stays clear
    longest afterwards is taken, then the one nearest ``intended``; if none, the move that
    meets one latest. Standing still is taken when nothing else is.
    """
    x, y = position
    candidates = [position] + [(x + f * (intended[0] - x), y + f * (intended[1] - y))
                               for f in (0.75, 0.5, 0.25)]
    for k in range(DODGE_HEADINGS):
        heading = 2.0 * math.pi * k / DODGE_HEADINGS
        candidates += [(x + f * v_max * math.cos(heading), y + f * v_max * math.sin(heading))
                       for f in DODGE_REACHES]
    best, best_key = position, None
    for end in candidates:
        if end != position and not (world.contains(end) and allowed(end) and not any(
                rect.contains(end) or rect.crossed_by(position, end) for rect in static)):
            continue
        key = _dodge_key(position, end, intended, sweep)
        if best_key is None or key > best_key:
            best, best_key = end, key
    return best


def _dodge_key(position: Point, end: Point, intended: Point,
               sweep: Sweeps) -> Tuple[float, float, float]:
    # Clear all the step (then the longest clear after it), or else the latest contact.
    entries: List[float] = []
    for path in sweep.step_paths:
        met = contact_intervals(position, end, path, sweep.radius)
        if met:
            entries.append(met[0][0])
    if entries:
        return (min(entries) - 1.0, 0.0, -math.dist(end, intended))
    return (0.0, sweep.clear_for(end), -math.dist(end, intended))
