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
What a robot knows of the unknown space: the obstacles it sensed or heard of.

Pure module: standard library only. A static
obstacle is learnt once, by id. A moving one is known by its latest sighting (where it was,
its velocity, and the iteration it was seen then): a newer sighting replaces an older one.
"""

from typing import Dict, Iterable, List, Tuple

from ..world.geometry import Rectangle, World
from ..world.moving import Sighting

# With prediction, a moving obstacle is avoided where it will be at the step's end and at
# the next LOOKAHEAD iterations: ending a step where one will come next would leave the
# robot a single step to flee, which its peers may not give it room for.
LOOKAHEAD = 4


class ObstacleMap:
    """The obstacles a robot (or the swarm) knows, from sensing and broadcasts, by id."""

    def __init__(self):
        """Start knowing nothing: the space is unknown."""
        self._known: Dict[int, Rectangle] = {}
        self._sightings: Dict[int, Sighting] = {}
        self._snapshot: List[Rectangle] = []

    def add(self, obstacles: Iterable[Rectangle]) -> List[Rectangle]:
        """Learn static ``obstacles``; return the ones that were new."""
        new = []
        for rect in obstacles:
            if rect.id not in self._known:
                self._known[rect.id] = rect
                new.append(rect)
        if new:
            self._refresh()
        return new

    def see(self, sightings: Iterable[Sighting]) -> List[Sighting]:
        """Learn moving obstacles' sightings; return those newer than what was known."""
        newer = []
        for sighting in sightings:
            known = self._sightings.get(sighting.id)
            if known is None or sighting.iteration > known.iteration:
                self._sightings[sighting.id] = sighting
                newer.append(sighting)
        if newer:
            self._refresh()
        return newer

    def learn(self, static: Iterable[Rectangle],
              sightings: Iterable[Sighting]) -> Tuple[List[Rectangle], List[Sighting]]:
        """Learn what one sensing (or one message) reported; return what was news."""
        return self.add(static), self.see(sightings)

    def _refresh(self) -> None:
        rects = list(self._known.values()) + [s.rect for s in self._sightings.values()]
        self._snapshot = sorted(rects, key=lambda rect: rect.id)

    @property
    def known(self) -> List[Rectangle]:
        """Return the known obstacles by id, moving ones where last seen (shared list)."""
        return self._snapshot

    @property
    def sightings(self) -> List[Sighting]:
        """Return the latest sighting of every moving obstacle known, by id."""
        return [self._sightings[i] for i in sorted(self._sightings)]

    def believed(self, iteration: int, world: World, predict: bool) -> List[Rectangle]:
        """
        Return the obstacles as a robot stepping to ``iteration`` takes them.

        Static ones are where they are; moving ones where last seen (the paper's robots
        know nothing of motion) or, with ``predict``, where their sightings say they will be
        at ``iteration`` (the step's end); :meth:`ahead` adds where they will be after it.
        """
        if not predict or not self._sightings:
            return self._snapshot
        moved = {s.id: s.predicted(iteration, world) for s in self._sightings.values()}
        return [moved.get(rect.id, rect) for rect in self._snapshot]

    def ahead(self, iteration: int, world: World, predict: bool) -> List[List[Rectangle]]:
        """
        Return where the moving obstacles will be in each of the LOOKAHEAD iterations after.

        Item ``j`` holds them at ``iteration + 1 + j``. A robot predicting motion keeps clear
        of these too, so that it does not end a step where an obstacle will come soon and
        then have a single step to flee; without ``predict``, or a moving obstacle, none.
        """
        if not predict or not self._sightings:
            return []
        sightings = self.sightings
        return [[s.predicted(iteration + ahead, world) for s in sightings]
                for ahead in range(1, LOOKAHEAD + 1)]

    def motions(self, predict: bool) -> Tuple[Sighting, ...]:
        """
        Return the moving obstacles' sightings a robot predicting motion plans with.

        Their motion is exact, so the step keeps clear of them in continuous time as well
        (``particle.step``'s ``sightings``); without ``predict``, none.
        """
        return tuple(self.sightings) if predict else ()

    def __len__(self) -> int:
        """Return how many obstacles are known."""
        return len(self._known) + len(self._sightings)
