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

Pure module: standard library only.
"""

from typing import Dict, Iterable, List

from swarm_route_world.geometry import Rectangle


class ObstacleMap:
    """The obstacles a robot (or the swarm) knows, from sensing and broadcasts, by id."""

    def __init__(self):
        """Start knowing nothing: the space is unknown."""
        self._known: Dict[int, Rectangle] = {}
        self._snapshot: List[Rectangle] = []

    def add(self, obstacles: Iterable[Rectangle]) -> List[Rectangle]:
        """Learn ``obstacles``; return the ones that were new."""
        new = []
        for rect in obstacles:
            if rect.id not in self._known:
                self._known[rect.id] = rect
                new.append(rect)
        if new:
            self._snapshot = sorted(self._known.values(), key=lambda rect: rect.id)
        return new

    @property
    def known(self) -> List[Rectangle]:
        """Return the known obstacles by id (a list shared until the next change)."""
        return self._snapshot

    def __len__(self) -> int:
        """Return how many obstacles are known."""
        return len(self._known)
