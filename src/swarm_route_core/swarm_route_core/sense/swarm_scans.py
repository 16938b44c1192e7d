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
A swarm that sees: every robot's scan and perception in one lock-step iteration.

Pure module: numpy. The headless twin of the nodes in ``sensing: scan``. At iteration
``k`` every robot scans at the position its step reached, seeing the obstacles where they
are at ``k`` and its peers where their steps of ``k`` took them (the scans of a step are
taken once the whole swarm has moved, in lock-step); it perceives against the belief of
step ``k`` (every estimate made up to ``k - 1``) and backs its estimates off every robot's
position (:meth:`perception.Perception.perceive`), and the estimates it makes join the
belief of step ``k + 1``, exactly as a robot's broadcast of ``k`` reaches its peers through
the status of ``k + 1``.
"""

import math
from typing import Dict, List, Optional, Sequence

from .obstacle_map import ObstacleMap
from .perception import ESTIMATE_ID_BLOCK, Perception, uncovered
from ..world.geometry import Point, Rectangle
from ..world.raycast import cast, Pose, Scan, Sensor, sensor_generator


def heading_after(before: Point, after: Point, heading: float) -> float:
    """
    Return an ideal base's heading [rad] after moving from ``before`` to ``after``.

    It faces the way it moved; a robot that stayed put keeps ``heading``.
    """
    dx, dy = after[0] - before[0], after[1] - before[1]
    return math.atan2(dy, dx) if (dx or dy) else heading


class SwarmScans:
    """Every robot's sensor stream and perception, and the estimates the swarm shares."""

    def __init__(self, sensor: Sensor, robots: int, seed: int, robot_radius: float):
        """Give each robot its own sensor stream and perception; the belief is empty."""
        self.sensor = sensor
        self.robot_radius = robot_radius
        noisy = sensor.noise_sigma > 0.0 or sensor.dropout > 0.0
        self.generators = [sensor_generator(seed, i) if noisy else None
                           for i in range(robots)]
        self.perceptions = [Perception(i, sensor.noise_sigma) for i in range(robots)]
        self.estimates = ObstacleMap()
        self._belief: List[Rectangle] = []

    def scan(self, robot: int, pose: Pose, peers: Sequence[Point],
             obstacles: Sequence[Rectangle]) -> Scan:
        """Return robot ``robot``'s scan at ``pose`` of ``obstacles`` and ``peers``."""
        return cast(self.sensor, pose, obstacles, peers, self.robot_radius,
                    self.generators[robot])

    def sense(self, poses: Sequence[Pose], peers_at: Sequence[Point],
              obstacles: Sequence[Rectangle],
              robots: Optional[Sequence[int]] = None) -> Dict[int, List[Rectangle]]:
        """
        Scan and perceive for every robot of ``robots`` (default all), then share.

        ``poses[i]`` is robot ``i``'s pose now, ``peers_at`` every robot's position the
        peers are seen at. Return each robot's new estimates; they join the belief after
        every robot has perceived.
        """
        robots = range(len(poses)) if robots is None else robots
        belief = self._belief
        made = {}
        for i in robots:
            peers = [p for j, p in enumerate(peers_at) if j != i]
            scan = self.scan(i, poses[i], peers, obstacles)
            made[i] = self.perceptions[i].perceive(scan, poses[i], peers, self.robot_radius,
                                                   belief)
        self.share([rect for i in robots for rect in made[i]])
        return made

    def share(self, estimates: Sequence[Rectangle]) -> None:
        """Add ``estimates`` to the belief (what the status of the next step relays)."""
        if self.estimates.add(estimates):
            self._belief = uncovered(self.estimates.known)

    @property
    def belief(self) -> List[Rectangle]:
        """Return the swarm's belief: every estimate made but those another covers, by id."""
        return self._belief

    def believed_by(self, robot: int) -> List[Rectangle]:
        """Return the estimates of ``robot``'s making in the belief."""
        return [rect for rect in self._belief if rect.id // ESTIMATE_ID_BLOCK == robot]
