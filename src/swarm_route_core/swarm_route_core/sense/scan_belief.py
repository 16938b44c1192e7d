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
What one robot believes of the world from its scans and the estimates its peers share.

Pure module: numpy. A robot on ``sensing: scan``, node or headless, does exactly this at
each step ``k + 1``: it hears the estimates its peers made from their scans of ``k - 1``
(the coordinator's status of ``k + 1`` relays their broadcasts of ``k``), perceives its own
scan of ``k`` against that belief (so every robot of the swarm perceives against the same
one: every estimate made from the scans up to ``k - 1``), and plans step ``k + 1`` with the
belief that now holds its own new estimates too; those reach its peers with its broadcast of
``k + 1``. The belief is :func:`perception.uncovered` of every estimate made or heard of: it
depends on the set of estimates only, never on the order they came in.
"""

from typing import Iterable, List, Sequence

from .obstacle_map import ObstacleMap
from .perception import Perception, uncovered
from ..world.geometry import Point, Rectangle
from ..world.raycast import Pose, Scan


class ScanBelief:
    """One robot's perception and the estimates it knows of, its own and its peers'."""

    def __init__(self, robot_id: int, noise_sigma: float, robot_radius: float):
        """Know no estimate; peers are discs of ``robot_radius`` [units]."""
        self.perception = Perception(robot_id, noise_sigma)
        self.robot_radius = robot_radius
        self.estimates = ObstacleMap()
        self._belief: List[Rectangle] = []

    def hear(self, estimates: Iterable[Rectangle]) -> List[Rectangle]:
        """Learn the peers' ``estimates``; return those new to this robot."""
        new = self.estimates.add(estimates)
        if new:
            self._belief = uncovered(self.estimates.known)
        return new

    def perceive(self, scan: Scan, pose: Pose, peers: Sequence[Point]) -> List[Rectangle]:
        """
        Perceive ``scan``, taken at ``pose`` with ``peers`` where it saw them; learn it.

        Return the new estimates (ids of this robot's making), which the robot broadcasts.
        """
        made = self.perception.perceive(scan, pose, peers, self.robot_radius, self._belief)
        self.hear(made)
        return made

    @property
    def belief(self) -> List[Rectangle]:
        """Return what the robot plans with: every estimate known but those another covers."""
        return self._belief
