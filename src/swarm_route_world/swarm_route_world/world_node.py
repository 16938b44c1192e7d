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

Serves ``/world/sense`` and, for each robot, ``/robot_<id>/sense`` (robots learn obstacles
only through sensing and each other) and
publishes the ground-truth obstacles latched on ``/world/obstacles`` (for visualisation and
checking, never read by robots). A robot senses once at every position it takes, so the
requests tell the world where each robot is: from them it counts ground-truth violations,
refuses a second robot sensing under an id already sensed elsewhere for that iteration, and
draws the run: the scene on ``/world/markers`` and each robot's route on
``/robot_<id>/path``, both latched, republished at most every :data:`DRAW_PERIOD_S` while
requests come in (so the last state is out within that period of the last request). It
follows ``/swarm/status`` to draw the current goal: its target, each route from where the
goal began, the routes at most every :data:`PATH_PERIOD_S` while the goal runs. A reset
(``/world/reset``, from the coordinator) begins a new episode: the world holds the new
scenario and forgets every position, route and count.
"""

import math
from typing import Dict, List, NoReturn, Optional, Set

from nav_msgs.msg import Path
from rclpy.node import Node
from std_msgs.msg import Header
from swarm_route_core.scenario import (IDEAL_BASE, load_scenario, resolve, ResolvedScenario,
                                       SCAN, Scenario, ScenarioError)
from swarm_route_core.world.geometry import Point, Rectangle
from swarm_route_core.world.moving import sightings_at
from swarm_route_core.world.swept import obstacles_met
from swarm_route_msgs.msg import ObstacleArray, SwarmStatus
from swarm_route_msgs.srv import Sense
from swarm_route_util.conversions import msg_to_point, obstacles_to_msgs
from swarm_route_util.episode_service import serve_episode_reset
from swarm_route_util.interfaces import (FRAME_ID, LATCHED_QOS, MARKERS_TOPIC, OBSTACLES_TOPIC,
                                         robot_path_topic, robot_sense_service, SENSE_QOS,
                                         SENSE_SERVICE, STATUS_TOPIC, WORLD_NODE,
                                         WORLD_PRESENCE_TOPIC, WORLD_RESET_SERVICE)
from swarm_route_util.node_main import run_node
from swarm_route_util.parameters import declare, ParameterError
from swarm_route_util.presence import announce_presence
from swarm_route_util.process_end import end_process
from visualization_msgs.msg import MarkerArray

from .markers import route_path, route_pose, scene_markers
from .scan_source import ScanSource

# Markers and paths are redrawn at most this often while requests arrive [s]: a redraw per
# request would cost O(robots x iterations) per message for the paths alone.
DRAW_PERIOD_S = 0.1
# While a goal runs, the paths are redrawn at most this often [s], and at once when it ends:
# each redraw converts every pose of the goal's routes, so at DRAW_PERIOD_S a long goal spent
# most of the world's time (and the host's) redrawing them (docs/performance.md).
PATH_PERIOD_S = 1.0


def declare_scenario(node: Node) -> ResolvedScenario:
    """
    Declare the scenario's parameters and return the resolved scenario.

    ``scenario_file``, ``seed`` and ``robots``; and what the robots' sensors need beyond the
    file: ``sensing`` and ``peer_radius`` (the command line's ``--sensing`` and profile).
    """
    path = declare(node, 'scenario_file', '',
                   "scenario YAML file; empty for the paper's setup [path]")
    seed = declare(node, 'seed', -1, "scenario seed; -1 keeps the scenario's [-]", -1)
    robots = declare(node, 'robots', 0, "robot count; 0 keeps the scenario's [robots]", 0)
    sensing = declare(node, 'sensing', '',
                      "corners or scan (the world plays the LiDARs); '' keeps the scenario's "
                      '[-]')
    radius = declare(node, 'peer_radius', -1.0,
                     "the robots' radius, as a LiDAR sees a peer; -1 keeps the scenario's "
                     '[units]', -1.0)
    try:
        scenario = load_scenario(path) if path else Scenario()
        scenario = scenario.with_overrides(seed=seed if seed >= 0 else None,
                                           robots=robots or None, sensing=sensing or None,
                                           robot_radius=radius if radius >= 0 else None)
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
        self.violations = {'inside_obstacle': 0, 'segment_crossings': 0, 'moving_contacts': 0}
        self._last_position: Dict[int, Point] = {}
        self._iteration = 0             # the latest iteration sensed (moving obstacles)
        self._truth_changed = False
        self._discovered: Set[int] = set()
        # Per robot: positions and poses by iteration as they arrive, the contiguous route.
        self._positions: Dict[int, Dict[int, Point]] = {r: {} for r in range(self.scenario.robots)}
        self._poses: Dict[int, dict] = {r: {} for r in range(self.scenario.robots)}
        self._routes: Dict[int, List] = {r: [] for r in range(self.scenario.robots)}
        self._changed_routes: Set[int] = set(self._routes)
        self._target: Point = self.scenario.target   # the current goal's
        self._goal = (0, 0)        # the episode's goal drawn (status goal, iteration it began)
        self._running = False      # a goal runs (the last status said RUNNING)
        self._paths_drawn = self.get_clock().now()
        self._scene_changed = True
        self._obstacles_pub = self.create_publisher(ObstacleArray, OBSTACLES_TOPIC,
                                                    LATCHED_QOS)
        self._markers_pub = self.create_publisher(MarkerArray, MARKERS_TOPIC, LATCHED_QOS)
        announce_presence(self, WORLD_PRESENCE_TOPIC)   # its liveliness: see presence
        self._path_pubs = {r: self.create_publisher(Path, robot_path_topic(r), LATCHED_QOS)
                           for r in range(self.scenario.robots)}
        self.create_service(Sense, SENSE_SERVICE, self.sense_callback, qos_profile=SENSE_QOS)
        for robot in range(self.scenario.robots):
            self.create_service(
                Sense, robot_sense_service(robot),
                lambda request, response, robot=robot: self.sense_callback(request, response,
                                                                           robot),
                qos_profile=SENSE_QOS)
        serve_episode_reset(self, WORLD_RESET_SERVICE, self.scenario.robots, self.begin_episode,
                            base=None, sensing=self.scenario.sensing,
                            sensors=self.scenario)
        # Scans: the robots ask for no corners; the world plays their LiDARs (ideal bases;
        # the stand-in bases do for driven ones) and learns where they are from the statuses.
        cast = declare(self, 'cast_scans', True,
                       "sensing: scan on ideal bases: play every robot's LiDAR (false: another "
                       'node does, as the stand-in or IR-SIM for driven bases) [-]')
        self.scans = (ScanSource(self, self.resolved, ideal=True)
                      if cast and self.scenario.sensing == SCAN
                      and self.scenario.base == IDEAL_BASE else None)
        self.create_subscription(SwarmStatus, STATUS_TOPIC, self.status_callback, LATCHED_QOS)
        self._publish_truth()
        self.draw_callback()
        self.create_timer(DRAW_PERIOD_S, self.draw_callback)
        self.get_logger().info(
            f'world ready: {self.scenario.source}, seed {self.scenario.seed}, '
            f'{len(self.resolved.obstacles)} obstacles, {self.scenario.robots} robots, '
            f'sensor range {self.scenario.sensor_range:g}, sensing {self.scenario.sensing}, '
            f'digest {self.resolved.digest()}')

    def begin_episode(self, resolved: ResolvedScenario) -> None:
        """Hold ``resolved`` from now on: no robot has sensed, nothing is drawn yet."""
        self.resolved, self.scenario = resolved, resolved.scenario
        self.violations = dict.fromkeys(self.violations, 0)
        self._last_position.clear()
        self._discovered.clear()
        self._iteration, self._goal, self._target = 0, (0, 0), self.scenario.target
        for robot in self._routes:
            self._positions[robot].clear()
            self._poses[robot].clear()
            self._routes[robot].clear()
        self._changed_routes.update(self._routes)
        self._scene_changed = self._truth_changed = True
        if self.scans is not None:
            self.scans.begin_episode(resolved)
        self.get_logger().info(f'world: new episode, seed {self.scenario.seed}, '
                               f'{len(resolved.obstacles)} obstacles, digest {resolved.digest()}')

    def status_callback(self, msg: SwarmStatus) -> None:
        """Draw the current goal: its target, and each route from where the goal began."""
        target = msg_to_point(msg.target)
        self._running = msg.phase == SwarmStatus.PHASE_RUNNING
        if msg.phase == SwarmStatus.PHASE_RUNNING and msg.goal != self._goal[0]:
            # A goal's route starts at the iteration before its first step; what came before
            # is not drawn again (redrawing every goal's route made each redraw longer).
            self._goal = (msg.goal, max(int(msg.iteration) - 1, 0))
            for robot, route in self._routes.items():
                begin = self._goal[1]
                self._positions[robot] = {k: p for k, p in self._positions[robot].items()
                                          if k >= begin - 1}
                self._poses[robot] = {k: p for k, p in self._poses[robot].items()
                                      if k >= begin}
                route[:] = []
                self._extend_route(robot)
                self._changed_routes.add(robot)
        if target != self._target:
            self._target, self._scene_changed = target, True
        if self.scenario.sensing == SCAN and msg.phase == SwarmStatus.PHASE_RUNNING:
            self._rested(msg)

    def _rested(self, msg: SwarmStatus) -> None:
        """Note where the status says each robot came to rest (scans); cast the scans there."""
        iteration = int(msg.iteration) - 1
        for robot, x, y in zip(msg.active_robots, msg.positions_x, msg.positions_y):
            if 0 <= robot < self.scenario.robots and iteration not in self._positions[robot]:
                self._note_position(int(robot), iteration, (float(x), float(y)), [])
        if self.scans is not None:
            self.scans.status(msg)

    def _extend_route(self, robot: int) -> None:
        poses, route = self._poses[robot], self._routes[robot]
        while self._goal[1] + len(route) in poses:
            route.append(poses[self._goal[1] + len(route)])
            self._changed_routes.add(robot)

    def _header(self) -> Header:
        return Header(stamp=self.get_clock().now().to_msg(), frame_id=FRAME_ID)

    def _publish_truth(self) -> None:
        """Publish the ground truth: static obstacles, moving ones where they are now."""
        sightings = sightings_at(self.resolved.moving, self._iteration, self.scenario.world)
        self._obstacles_pub.publish(ObstacleArray(
            header=self._header(),
            obstacles=obstacles_to_msgs(self.resolved.obstacles, sightings)))

    def sense_callback(self, request: Sense.Request, response: Sense.Response,
                       robot_service: Optional[int] = None):
        """Report the obstacles within sensor range of the request's position."""
        error = self._request_error(request, robot_service)
        if error is None and self.scenario.sensing == SCAN:
            error = (Sense.Response.ERROR_MALFORMED,
                     f'{self.scenario.source} senses by scans (sensing: scan): the world tells '
                     "no corners; read the robot's scan topic")
        if error is not None:
            response.error_code, response.error_msg = error
            return response
        position = msg_to_point(request.position)
        robot, iteration = request.robot_id, request.iteration
        before = self._positions[robot].get(iteration)
        if before is not None and before != position:
            response.error_code = Sense.Response.ERROR_ID_CLASH
            response.error_msg = (
                f'another robot uses id {robot}: it sensed iteration {iteration} at '
                f'({before[0]:.3f}, {before[1]:.3f}), this request is from '
                f'({position[0]:.3f}, {position[1]:.3f}); robot ids must be unique')
            return response
        static, sightings = self.resolved.sense(position, iteration)
        if before is None:   # not a retry of a lost answer
            self._note_position(robot, iteration, position,
                                static + [s.rect for s in sightings])
        response.error_code = Sense.Response.ERROR_NONE
        response.obstacles = obstacles_to_msgs(static, sightings)
        return response

    def _request_error(self, request: Sense.Request,
                       robot_service: Optional[int]) -> Optional[tuple]:
        x, y = request.position.x, request.position.y
        if request.robot_id >= self.scenario.robots:
            return (Sense.Response.ERROR_UNKNOWN_ROBOT,
                    f'robot {request.robot_id} is not in this scenario '
                    f'(robots 0..{self.scenario.robots - 1})')
        if robot_service is not None and request.robot_id != robot_service:
            return (Sense.Response.ERROR_MALFORMED,
                    f'robot {request.robot_id} asked on {robot_sense_service(robot_service)}, '
                    f'the service of robot {robot_service}')
        if not (math.isfinite(x) and math.isfinite(y)):
            return (Sense.Response.ERROR_MALFORMED,
                    f'position ({x}, {y}) is not a finite point')
        if not self.scenario.world.contains((x, y)):
            return (Sense.Response.ERROR_OUTSIDE_WORLD,
                    f'position ({x:g}, {y:g}) lies outside the world '
                    f'[0, {self.scenario.width:g}] x [0, {self.scenario.height:g}]')
        return None

    def _note_position(self, robot: int, iteration: int, position: Point,
                       sensed: List[Rectangle]) -> None:
        """Count the ground-truth violations of a robot's new position and draw it."""
        self._positions[robot][iteration] = position
        if iteration > self._iteration and self.resolved.moving:
            self._iteration = iteration
            self._scene_changed = self._truth_changed = True
        obstacles = self.resolved.obstacles_at(iteration)
        inside = [r.id for r in obstacles if r.contains(position)]
        if inside:
            self.violations['inside_obstacle'] += 1
            self.get_logger().warning(
                f'robot {robot} at iteration {iteration} stands inside obstacle '
                f'{inside[0]} at ({position[0]:.3f}, {position[1]:.3f})')
        previous = self._positions[robot].get(iteration - 1)
        if previous is not None:
            crossed = [r.id for r in obstacles if r.crossed_by(previous, position)]
            if crossed:
                self.violations['segment_crossings'] += 1
                self.get_logger().warning(
                    f'robot {robot} crossed obstacle {crossed[0]} in step {iteration}')
            met = obstacles_met(previous, position, iteration, self.resolved.moving,
                                self.scenario.world, self.scenario.robot_radius)
            if met:
                self.violations['moving_contacts'] += 1
                self.get_logger().warning(
                    f'robot {robot} met moving obstacle {met[0]} on the way in step '
                    f'{iteration}')
        self._last_position[robot] = position
        self._discovered.update(rect.id for rect in sensed)
        self._scene_changed = True
        poses = self._poses[robot]
        poses[iteration] = route_pose(position, self.get_clock().now().to_msg())
        self._extend_route(robot)

    def draw_callback(self):
        """Publish the scene, and every route that changed (while a goal runs: each second)."""
        now = self.get_clock().now()
        stamp = now.to_msg()
        if not self._running or (now - self._paths_drawn).nanoseconds * 1e-9 >= PATH_PERIOD_S:
            for robot in sorted(self._changed_routes):
                self._path_pubs[robot].publish(route_path(self._routes[robot], stamp))
            self._changed_routes.clear()
            self._paths_drawn = now
        if self._truth_changed:
            self._publish_truth()
            self._truth_changed = False
        if self._scene_changed:
            self._markers_pub.publish(scene_markers(
                self.resolved, self._discovered, self._last_position, stamp,
                self.resolved.obstacles_at(self._iteration), self._target))
            self._scene_changed = False


def main(args=None) -> NoReturn:
    """Run the world node until shutdown."""
    end_process(run_node(WorldNode, WORLD_NODE, args))


if __name__ == '__main__':
    main()
