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
        return not any(contact_intervals(start, end, path, self.radius)
                       for path in self.step_paths)

    def clear_for(self, point: Point) -> float:
        """Return how long [iterations] a robot standing at ``point`` after the step is clear."""
        first = self.horizon
        for path in self.ahead_paths:
            met = contact_intervals(point, point, path, self.radius)
            if met:
                first = min(first, met[0][0] * self.horizon)
        return first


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
