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
never read by robots) and watches ``/swarm/broadcast`` to count ground-truth violations and
to draw the run: the scene on ``/world/markers`` and each robot's route on
``/robot_<id>/path``, both latched, republished at most every :data:`DRAW_PERIOD_S` while
broadcasts come in (so the last state is out within that period of the last broadcast).
"""

import math
import sys
from typing import Dict, List, Optional, Set

from nav_msgs.msg import Path
from rclpy.node import Node
from std_msgs.msg import Header
from swarm_route_msgs.msg import ObstacleArray, RobotState
from swarm_route_msgs.srv import Sense
from visualization_msgs.msg import MarkerArray

from .conversions import msg_to_point, rectangles_to_msgs
from .geometry import Point, sense
from .interfaces import (BROADCAST_QOS, BROADCAST_TOPIC, FRAME_ID, LATCHED_QOS,
                         MARKERS_TOPIC, OBSTACLES_TOPIC, robot_path_topic, SENSE_QOS,
                         SENSE_SERVICE, WORLD_NODE)
from .markers import route_path, route_pose, scene_markers
from .node_main import run_node
from .parameters import declare, ParameterError
from .scenario import load_scenario, resolve, ResolvedScenario, Scenario, ScenarioError

# Markers and paths are redrawn at most this often while broadcasts arrive [s]: a redraw per
# broadcast would cost O(robots x iterations) per message for the paths alone.
DRAW_PERIOD_S = 0.1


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
        self._discovered: Set[int] = set()
        # Per robot: poses by iteration as they arrive, and the contiguous route from 0.
        self._poses: Dict[int, dict] = {r: {} for r in range(self.scenario.robots)}
        self._routes: Dict[int, List] = {r: [] for r in range(self.scenario.robots)}
        self._changed_routes: Set[int] = set(self._routes)
        self._scene_changed = True
        self._obstacles_pub = self.create_publisher(ObstacleArray, OBSTACLES_TOPIC,
                                                    LATCHED_QOS)
        self._markers_pub = self.create_publisher(MarkerArray, MARKERS_TOPIC, LATCHED_QOS)
        self._path_pubs = {r: self.create_publisher(Path, robot_path_topic(r), LATCHED_QOS)
                           for r in range(self.scenario.robots)}
        self.create_subscription(RobotState, BROADCAST_TOPIC, self.broadcast_callback,
                                 BROADCAST_QOS)
        self.create_service(Sense, SENSE_SERVICE, self.sense_callback, qos_profile=SENSE_QOS)
        self._obstacles_pub.publish(ObstacleArray(
            header=self._header(), obstacles=rectangles_to_msgs(self.resolved.obstacles)))
        self.draw_callback()
        self.create_timer(DRAW_PERIOD_S, self.draw_callback)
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
        """Count ground-truth violations of the broadcast positions and moves; draw them."""
        position = msg_to_point(msg.position)
        self._note_for_drawing(msg, position)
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

    def _note_for_drawing(self, msg: RobotState, position: Point) -> None:
        new = {o.id for o in msg.discovered_obstacles} - self._discovered
        self._discovered |= new
        self._scene_changed = True
        poses = self._poses.get(msg.robot_id)
        if poses is None:
            return   # not a robot of this scenario: no path topic
        poses[msg.iteration] = route_pose(position, msg.header.stamp)
        route = self._routes[msg.robot_id]
        while len(route) in poses:
            route.append(poses[len(route)])
            self._changed_routes.add(msg.robot_id)

    def draw_callback(self):
        """Publish the scene and every route that changed since the last call."""
        stamp = self.get_clock().now().to_msg()
        for robot in sorted(self._changed_routes):
            self._path_pubs[robot].publish(route_path(self._routes[robot], stamp))
        self._changed_routes.clear()
        if self._scene_changed:
            self._markers_pub.publish(scene_markers(
                self.resolved, self._discovered, self._last_position, stamp))
            self._scene_changed = False


def main(args=None):
    """Run the world node until shutdown."""
    return run_node(WorldNode, WORLD_NODE, args)


if __name__ == '__main__':
    sys.exit(main())
