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
Our simulation's LiDARs: every robot's scan of an iteration on ``/robot_<i>/scan``.

For a scenario on ``sensing: scan`` the world node (ideal bases) or the stand-in bases
(driven ones) play every robot's range sensor (:class:`sensors.SwarmSensors`, the headless
twin's own): when ``/swarm/status`` says RUNNING at ``k + 1``, every robot has come to rest
at ``k``, and each active robot's scan of ``k`` is cast where it stands, seeing its peers
where they stand, and published once (``sensor_msgs/LaserScan``, frame
``robot_<i>/base_link``, reliable and transient local). An ideal base faces the way it last
moved (:class:`sensors.IdealHeadings`, from the statuses' positions); a driven base's pose
is the stand-in's own. The scans of an ideal base are stamped with the status's stamp (a
moment every robot stood at ``k``), a driven base's with the stand-in's clock.
"""

from typing import Dict, Optional

from builtin_interfaces.msg import Time
from rclpy.node import Node
from sensor_msgs.msg import LaserScan
from swarm_route_core.scenario import ResolvedScenario
from swarm_route_core.world.raycast import Pose
from swarm_route_core.world.sensors import IdealHeadings, SwarmSensors
from swarm_route_msgs.msg import SwarmStatus
from swarm_route_util.interfaces import (BASE_FRAME, robot_namespace, robot_topic, SCAN_QOS,
                                         SCAN_TOPIC)
from swarm_route_util.laser_scan import scan_to_msg


def rested_iteration(msg: SwarmStatus, last: int) -> Optional[int]:
    """
    Return ``k`` if ``msg`` is the RUNNING status of ``k + 1`` and ``k`` is past ``last``.

    The swarm has come to rest after step ``k`` then: the moment its scans are taken, once
    (a status may come twice, and a late one after a newer).
    """
    iteration = int(msg.iteration) - 1
    if msg.phase != SwarmStatus.PHASE_RUNNING or iteration <= last:
        return None
    return iteration


class ScanSource:
    """Every robot's simulated LiDAR, cast in lock-step as the swarm goes on."""

    def __init__(self, node: Node, resolved: ResolvedScenario, ideal: bool):
        """Publish a scan topic per robot of ``resolved``; ``ideal`` bases face their moves."""
        self._publishers = [node.create_publisher(LaserScan, robot_topic(r, SCAN_TOPIC),
                                                  SCAN_QOS)
                            for r in range(resolved.scenario.robots)]
        self._ideal = ideal
        self.begin_episode(resolved)

    def begin_episode(self, resolved: ResolvedScenario) -> None:
        """Start ``resolved`` afresh: new sensor streams, every base at its start heading."""
        s = resolved.scenario
        self.resolved = resolved
        self.sensors = SwarmSensors(s.sensor, s.robots, s.seed, s.robot_radius)
        self._headings = IdealHeadings() if self._ideal else None
        self.cast = -1        # the iteration scanned last

    def status(self, msg: SwarmStatus, poses: Optional[Dict[int, Pose]] = None,
               stamp: Optional[Time] = None) -> None:
        """
        Publish the scans of ``k`` when ``msg`` is the RUNNING status of ``k + 1``, once.

        ``poses`` are the driven bases' (by robot id; None for ideal bases, whose poses come
        from the status), ``stamp`` their clock's (None: the status's stamp).
        """
        iteration = rested_iteration(msg, self.cast)
        if iteration is None:
            return
        self.cast = iteration
        active = [int(r) for r in msg.active_robots]
        if poses is None:
            poses = self._headings.poses({r: (float(x), float(y)) for r, x, y in zip(
                active, msg.positions_x, msg.positions_y)})
        else:
            poses = {r: poses[r] for r in active}
        scans = self.sensors.scans(iteration, poses, self.resolved.obstacles_at(iteration))
        stamp = msg.header.stamp if stamp is None else stamp
        for robot, scan in scans.items():
            self._publishers[robot].publish(scan_to_msg(
                scan, f'{robot_namespace(robot)}/{BASE_FRAME}', stamp))
