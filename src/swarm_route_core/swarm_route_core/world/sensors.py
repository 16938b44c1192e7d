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
The swarm's range sensors in lock-step: each robot's scan of an iteration, cast once.

Pure module: numpy. What our simulation's world (ideal bases) or stand-in bases (driven
ones) runs as every robot's LiDAR, and the headless twin runs the same way. The scans of
iteration ``k`` are cast when the swarm goes on to ``k + 1`` (its status says every robot
has come to rest at ``k``): each robot at its pose of ``k``, seeing the obstacles where they
are at ``k`` and its peers where their steps of ``k`` took them. Each robot's noise and
dropouts come from its own stream, and a scan is cast once: asking for iteration ``k``
again gives the same scans and draws nothing more.
"""

import math
from typing import Dict, Mapping, Optional, Sequence

from .geometry import Point, Rectangle
from .raycast import cast, Pose, Scan, Sensor, sensor_generator

# The heading [rad] every base starts with, ideal or driven (ROS's convention: facing +x).
START_HEADING = 0.0


def heading_after(before: Point, after: Point, heading: float) -> float:
    """
    Return an ideal base's heading [rad] after moving from ``before`` to ``after``.

    It faces the way it moved; a robot that stayed put keeps ``heading``.
    """
    dx, dy = after[0] - before[0], after[1] - before[1]
    return math.atan2(dy, dx) if (dx or dy) else heading


class IdealHeadings:
    """The headings of ideal bases, from their positions iteration after iteration."""

    def __init__(self):
        """Know no robot yet: each starts at :data:`START_HEADING`."""
        self._last: Dict[int, Pose] = {}

    def poses(self, positions: Mapping[int, Point]) -> Dict[int, Pose]:
        """Return each robot's pose at ``positions``, the next iteration's; remember them."""
        poses = {}
        for robot, here in positions.items():
            x, y, heading = self._last.get(robot, (here[0], here[1], START_HEADING))
            poses[robot] = (here[0], here[1], heading_after((x, y), here, heading))
        self._last.update(poses)
        return poses


class SwarmSensors:
    """Every robot's range sensor: its own noise stream, one scan an iteration."""

    def __init__(self, sensor: Sensor, robots: int, seed: int, robot_radius: float):
        """Give each of ``robots`` its own sensor stream of ``seed``."""
        self.sensor = sensor
        self.robot_radius = robot_radius
        noisy = sensor.noise_sigma > 0.0 or sensor.dropout > 0.0
        self._generators = [sensor_generator(seed, i) if noisy else None
                            for i in range(robots)]
        self._cast: Optional[int] = None
        self._scans: Dict[int, Scan] = {}

    def scans(self, iteration: int, poses: Mapping[int, Pose],
              obstacles: Sequence[Rectangle]) -> Dict[int, Scan]:
        """
        Return the scan of every robot of ``poses`` at ``iteration``, cast once.

        ``poses`` are the robots' at ``iteration`` (each sees the others where they are);
        ``obstacles`` where they are then. The same iteration again returns the same scans.
        """
        if iteration != self._cast:
            at = {robot: (pose[0], pose[1]) for robot, pose in poses.items()}
            self._scans = {
                robot: cast(self.sensor, pose, obstacles,
                            [p for other, p in at.items() if other != robot],
                            self.robot_radius, self._generators[robot])
                for robot, pose in sorted(poses.items())}
            self._cast = iteration
        return self._scans
