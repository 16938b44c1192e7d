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
The world simulator node: ground truth, obstacle sensing, violation accounting.

Serves ``/world/sense`` (robots learn obstacles only through it and each other), publishes
the ground-truth obstacles latched on ``/world/obstacles`` (for visualisation and checking,
never read by robots) and watches ``/swarm/broadcast`` to count ground-truth violations.
"""

import math
import sys
from typing import Dict, Optional

from rclpy.node import Node
from std_msgs.msg import Header
from swarm_route_msgs.msg import ObstacleArray, RobotState
from swarm_route_msgs.srv import Sense

from .conversions import msg_to_point, rectangles_to_msgs
from .geometry import Point, sense
from .interfaces import (BROADCAST_QOS, BROADCAST_TOPIC, FRAME_ID, LATCHED_QOS,
                         OBSTACLES_TOPIC, SENSE_QOS, SENSE_SERVICE, WORLD_NODE)
from .node_main import run_node
from .parameters import declare, ParameterError
from .scenario import load_scenario, resolve, ResolvedScenario, Scenario, ScenarioError


def declare_scenario(node: Node) -> ResolvedScenario:
    """Declare ``scenario_file``, ``seed`` and ``robots`` and return the resolved scenario."""
    path = declare(node, 'scenario_file', '',
                   "scenario YAML file; empty for the paper's setup [path]")
    seed = declare(node, 'seed', -1, "scenario seed; -1 keeps the scenario's [-]", -1)
    robots = declare(node, 'robots', 0, "robot count; 0 keeps the scenario's [robots]", 0)
    try:
        scenario = load_scenario(path) if path else Scenario()
        scenario = scenario.with_overrides(seed=seed if seed >= 0 else None,
                                           robots=robots or None)
        return resolve(scenario)
    except ScenarioError as error:
        raise ParameterError(str(error)) from None


class WorldNode(Node):
    """Holds the real obstacles and answers what a robot senses where."""

    def __init__(self, **kwargs):
        """Load the scenario, then serve sensing and publish the ground truth."""
        super().__init__(WORLD_NODE, **kwargs)
        self.resolved = declare_scenario(self)
        self.scenario = self.resolved.scenario
        self.violations = {'inside_obstacle': 0, 'segment_crossings': 0}
        self._last_position: Dict[int, Point] = {}
        self._obstacles_pub = self.create_publisher(ObstacleArray, OBSTACLES_TOPIC,
                                                    LATCHED_QOS)
        self.create_subscription(RobotState, BROADCAST_TOPIC, self.broadcast_callback,
                                 BROADCAST_QOS)
        self.create_service(Sense, SENSE_SERVICE, self.sense_callback, qos_profile=SENSE_QOS)
        self._obstacles_pub.publish(ObstacleArray(
            header=self._header(), obstacles=rectangles_to_msgs(self.resolved.obstacles)))
        self.get_logger().info(
            f'world ready: {self.scenario.source}, seed {self.scenario.seed}, '
            f'{len(self.resolved.obstacles)} obstacles, {self.scenario.robots} robots, '
            f'sensor range {self.scenario.sensor_range:g}, digest {self.resolved.digest()}')

    def _header(self) -> Header:
        return Header(stamp=self.get_clock().now().to_msg(), frame_id=FRAME_ID)

    def sense_callback(self, request: Sense.Request, response: Sense.Response):
        """Report the obstacles within sensor range of the request's position."""
        error = self._request_error(request)
        if error is not None:
            response.error_code, response.error_msg = error
            return response
        position = msg_to_point(request.position)
        response.error_code = Sense.Response.ERROR_NONE
        response.obstacles = rectangles_to_msgs(
            sense(position, self.resolved.obstacles, self.scenario.sensor_range))
        return response

    def _request_error(self, request: Sense.Request) -> Optional[tuple]:
        x, y = request.position.x, request.position.y
        if request.robot_id >= self.scenario.robots:
            return (Sense.Response.ERROR_UNKNOWN_ROBOT,
                    f'robot {request.robot_id} is not in this scenario '
                    f'(robots 0..{self.scenario.robots - 1})')
        if not (math.isfinite(x) and math.isfinite(y)):
            return (Sense.Response.ERROR_MALFORMED,
                    f'position ({x}, {y}) is not a finite point')
        if not self.scenario.world.contains((x, y)):
            return (Sense.Response.ERROR_OUTSIDE_WORLD,
                    f'position ({x:g}, {y:g}) lies outside the world '
                    f'[0, {self.scenario.width:g}] x [0, {self.scenario.height:g}]')
        return None

    def broadcast_callback(self, msg: RobotState):
        """Count ground-truth violations of the broadcast positions and moves."""
        position = msg_to_point(msg.position)
        obstacles = self.resolved.obstacles
        inside = [r.id for r in obstacles if r.contains(position)]
        if inside:
            self.violations['inside_obstacle'] += 1
            self.get_logger().warning(
                f'robot {msg.robot_id} at iteration {msg.iteration} stands inside obstacle '
                f'{inside[0]} at ({position[0]:.3f}, {position[1]:.3f})')
        previous = self._last_position.get(msg.robot_id)
        if previous is not None and msg.iteration > 0:
            crossed = [r.id for r in obstacles if r.crossed_by(previous, position)]
            if crossed:
                self.violations['segment_crossings'] += 1
                self.get_logger().warning(
                    f'robot {msg.robot_id} crossed obstacle {crossed[0]} in step '
                    f'{msg.iteration}')
        self._last_position[msg.robot_id] = position


def main(args=None):
    """Run the world node until shutdown."""
    return run_node(WorldNode, WORLD_NODE, args)


if __name__ == '__main__':
    sys.exit(main())
