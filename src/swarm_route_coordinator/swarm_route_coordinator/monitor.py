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
The run monitor node: listens to the swarm and rebuilds the run from its messages.

It reads only ``/swarm/broadcast`` and ``/swarm/status``, exactly what ``ros2 topic echo``
or a bag would show, and turns them into the same :class:`RunRecord` as the headless
simulator.
"""

import time
from typing import Dict, List, Optional, Tuple

from rclpy.node import Node
from swarm_route_msgs.msg import RobotState, SwarmStatus
from swarm_route_world.conversions import msg_to_point
from swarm_route_world.geometry import Point
from swarm_route_world.interfaces import (BROADCAST_QOS, BROADCAST_TOPIC, LATCHED_QOS,
                                          STATUS_TOPIC)
from swarm_route_world.scenario import ResolvedScenario

from .result import RunRecord

FINAL_PHASES = (SwarmStatus.PHASE_COMPLETE, SwarmStatus.PHASE_FAILED)


class RunMonitor(Node):
    """Gathers every robot's route and the coordinator's statuses."""

    def __init__(self, robot_count: int, **kwargs):
        """Subscribe to the swarm's broadcast and status."""
        super().__init__('run_monitor', **kwargs)
        self.robot_count = robot_count
        self.positions: Dict[int, Dict[int, Point]] = {r: {} for r in range(robot_count)}
        self.avoidance: Dict[int, Dict[int, int]] = {r: {} for r in range(robot_count)}
        self.broadcasts: Dict[Tuple[int, int], int] = {}   # (robot, iteration) -> count
        self.statuses: List[Tuple[int, int]] = []          # (iteration, phase) as received
        self.lost: Dict[int, Tuple[int, str]] = {}
        self.final: Optional[SwarmStatus] = None
        self.running_since: Optional[float] = None
        self.final_since: Optional[float] = None
        self._active: Optional[List[int]] = None
        self._iteration = 0
        self.create_subscription(RobotState, BROADCAST_TOPIC, self.broadcast_callback,
                                 BROADCAST_QOS)
        self.create_subscription(SwarmStatus, STATUS_TOPIC, self.status_callback, LATCHED_QOS)

    def broadcast_callback(self, msg: RobotState):
        """Record a robot's position at an iteration."""
        if msg.robot_id >= self.robot_count:
            return
        key = (msg.robot_id, msg.iteration)
        self.broadcasts[key] = self.broadcasts.get(key, 0) + 1
        self.positions[msg.robot_id][msg.iteration] = msg_to_point(msg.position)
        if msg.iteration > 0:
            self.avoidance[msg.robot_id][msg.iteration] = msg.avoidance

    def status_callback(self, msg: SwarmStatus):
        """Record the lock-step's progress, the robots it dropped and the outcome."""
        self.statuses.append((msg.iteration, msg.phase))
        if msg.phase == SwarmStatus.PHASE_RUNNING and self.running_since is None:
            self.running_since = time.monotonic()
        if self._active is not None:
            for robot in self._active:
                if robot not in msg.active_robots and robot not in self.lost:
                    self.lost[robot] = (self._iteration, msg.reason)
        self._active = list(msg.active_robots)
        self._iteration = msg.iteration
        if msg.phase in FINAL_PHASES and self.final is None:
            self.final = msg
            self.final_since = time.monotonic()

    @property
    def finished(self) -> bool:
        """Return True once the outcome and every active robot's last state are in."""
        if self.final is None:
            return False
        last = self.final.iteration
        return all(last in self.positions[r] for r in self.final.active_robots)

    def record(self, resolved: ResolvedScenario, wall_time_s: float) -> RunRecord:
        """Return the run as the headless simulator would have recorded it."""
        routes, avoidance = [], []
        for robot in range(self.robot_count):
            positions = self.positions[robot]
            last = 0
            while last + 1 in positions:
                last += 1
            routes.append([positions[k] for k in range(last + 1)] if 0 in positions else [])
            avoidance.append([self.avoidance[robot][k] for k in range(1, last + 1)])
        final = self.final
        complete = final is not None and final.phase == SwarmStatus.PHASE_COMPLETE
        return RunRecord(
            resolved, complete, final.iteration if final else self._iteration,
            final.reason if final else 'the run was interrupted before it ended',
            routes, avoidance, dict(self.lost), wall_time_s)
