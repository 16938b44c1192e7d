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
The swarm's messages made into the scene and logged on Foxglove channels: live or from a bag.

:class:`SceneFeed` owns the three channels on a Foxglove SDK context (:data:`SCENE_TOPIC`,
robots and what they do; :data:`STATIC_TOPIC`, obstacles, target, completion disk; both
``foxglove.SceneUpdate`` in protobuf; :data:`STATUS_JSON_TOPIC`, the status as JSON) and
turns each message of the swarm into :class:`scene.LiveScene` calls and the channel logs of
what they return. It reads messages by their fields only, so the live view's rclpy messages
and a bag's (``rosbags``) feed it alike: the context's sink is a WebSocket server
(:mod:`live_view`) or an MCAP file (:mod:`scene_mcap`), with the same calls. While no sink
listens, nothing is drawn (the scene only keeps what it hears).
"""

from collections import deque
import json
from typing import Deque, Dict, Optional, Set, Tuple

import foxglove
from foxglove.channels import SceneUpdateChannel
from swarm_route_core.world.rectangles import rectangle_from_corners
from swarm_route_msgs.msg import RobotState, SwarmStatus
from swarm_route_util.drive_messages import stamp_ns

from .monitor import PHASE_NAMES
from .scene import LiveScene

SCENE_TOPIC = '/swarm/scene'
STATIC_TOPIC = '/swarm/scene/static'
STATUS_JSON_TOPIC = '/swarm/status_json'
TOPICS = (SCENE_TOPIC, STATIC_TOPIC, STATUS_JSON_TOPIC)
STAMPS_KEPT = 64          # broadcasts a robot's waypoints are placed among [-]
MIN_DRAWN_RADIUS = 0.25   # point robots (robot_radius 0) are drawn this big [units]
_POINT = {'type': 'object', 'properties': {'x': {'type': 'number'}, 'y': {'type': 'number'}}}
STATUS_SCHEMA = {
    'type': 'object', 'title': 'swarm_route.Status',
    'properties': {
        'stamp': {'type': 'number', 'description': "the status's header stamp [s]"},
        'iteration': {'type': 'integer'}, 'phase': {'type': 'string'},
        'goal': {'type': 'integer'}, 'robots_reached': {'type': 'integer'},
        'robots_active': {'type': 'integer'}, 'global_best_fitness': {'type': 'number'},
        'global_best_robot': {'type': 'integer'}, 'global_best': _POINT, 'target': _POINT,
        'reason': {'type': 'string'}, 'scenario_digest': {'type': 'string'}}}


def _rectangles(obstacles) -> list:
    """Return ``(min_x, min_y, max_x, max_y)`` of each Obstacle message [units]."""
    rects = [rectangle_from_corners(o.id, [(c.x, c.y) for c in o.corners]) for o in obstacles]
    return [(r.min_x, r.min_y, r.max_x, r.max_y) for r in rects]


class SceneFeed:
    """The scene of the messages given, logged on three channels of a Foxglove context."""

    def __init__(self, context: foxglove.Context, robot_radius: float,
                 completion_radius: float):
        """Open the channels on ``context``; robots drawn at least MIN_DRAWN_RADIUS big."""
        self.scene = LiveScene(max(robot_radius, MIN_DRAWN_RADIUS), completion_radius)
        self.scene_channel = SceneUpdateChannel(SCENE_TOPIC, context=context)
        self.static_channel = SceneUpdateChannel(STATIC_TOPIC, context=context)
        self.status_channel = foxglove.Channel(
            STATUS_JSON_TOPIC, message_encoding='json', context=context,
            schema=foxglove.Schema(name=STATUS_SCHEMA['title'], encoding='jsonschema',
                                   data=json.dumps(STATUS_SCHEMA).encode()))
        self._digest: Optional[str] = None
        self._waypoints_heard: Set[int] = set()   # robots whose waypoints have a topic
        # Each robot's latest broadcasts heard: (stamp [ns], iteration), in the order they came.
        self._stamps: Dict[int, Deque[Tuple[int, int]]] = {}

    def _log(self, channel, update, log_time: Optional[int]) -> None:
        if update is not None:
            channel.log(update, log_time=log_time)

    def obstacles(self, msg, log_time: Optional[int] = None) -> None:
        """Show the world's true obstacles, from ``/world/obstacles``."""
        self._log(self.static_channel, self.scene.set_true_obstacles(_rectangles(msg.obstacles)),
                  log_time)

    def broadcast(self, msg, log_time: Optional[int] = None) -> None:
        """Show a robot's state (``/swarm/broadcast``): where it is, its route, its finds."""
        if len(msg.discovered_obstacles) > 0:
            self._log(self.static_channel,
                      self.scene.discover(_rectangles(msg.discovered_obstacles)), log_time)
        robot, iteration = int(msg.robot_id), int(msg.iteration)
        heard = self._stamps.setdefault(robot, deque(maxlen=STAMPS_KEPT))
        if heard and iteration < heard[-1][1]:
            heard.clear()   # a new episode
        heard.append((stamp_ns(msg.header.stamp), iteration))
        position = (msg.position.x, msg.position.y)
        # Until its waypoint topic speaks (a driven base), a step's waypoint is where it ended.
        self._log(self.scene_channel, self.scene.robot_moved(
            robot, iteration, position, (msg.velocity.x, msg.velocity.y),
            draw=self.scene_channel.has_sinks(),
            drifted=msg.avoidance == RobotState.AVOIDANCE_DRIFT,
            waypoint=robot not in self._waypoints_heard), log_time)

    def waypoint(self, robot: int, msg, log_time: Optional[int] = None) -> None:
        """Show a driven robot's waypoint, a PoseStamped from ``robot_<i>/waypoint``."""
        self._waypoints_heard.add(robot)
        # Its step: the one after the broadcast of the pose it set out from (a driven
        # base's broadcast is stamped with that odometry, the waypoint with the odometry
        # the leg began at). Not the step after the latest broadcast heard: a view held up
        # a whole step took the next broadcast first and put the waypoint a step late.
        stamp = stamp_ns(msg.header.stamp)
        before = [k for s, k in self._stamps.get(robot, ()) if s <= stamp]
        step = (max(before) if before else self.scene.iterations.get(robot, 0)) + 1
        self._log(self.scene_channel, self.scene.set_waypoint(
            robot, step, (msg.pose.position.x, msg.pose.position.y),
            self.scene_channel.has_sinks()), log_time)

    def odometry(self, robot: int, msg, log_time: Optional[int] = None) -> None:
        """Show where a driven base is (``robot_<i>/odom``): its trajectory grows."""
        p = msg.pose.pose.position
        self._log(self.scene_channel, self.scene.base_moved(
            robot, (p.x, p.y), self.scene_channel.has_sinks()), log_time)

    def status(self, msg, log_time: Optional[int] = None) -> None:
        """Log the status as JSON; show the target and global best; a new episode restarts."""
        if self._digest is not None and msg.scenario_digest != self._digest:
            self.scene.restart()
        self._digest = msg.scenario_digest
        self._log(self.static_channel, self.scene.set_target((msg.target.x, msg.target.y)),
                  log_time)
        # len(): a bag's (rosbags) arrays are numpy arrays, whose truth is ambiguous.
        if msg.phase != SwarmStatus.PHASE_WAITING and len(msg.active_robots) > 0:
            self._log(self.scene_channel, self.scene.set_global_best(
                (msg.global_best.x, msg.global_best.y), msg.global_best_fitness,
                msg.global_best_robot, msg.iteration, self.scene_channel.has_sinks()),
                log_time)
        stamp = msg.header.stamp
        self.status_channel.log({
            'stamp': stamp.sec + stamp.nanosec * 1e-9, 'iteration': int(msg.iteration),
            'phase': PHASE_NAMES.get(msg.phase, str(msg.phase)), 'goal': int(msg.goal),
            'robots_reached': int(msg.robots_reached),
            'robots_active': len(msg.active_robots),
            'global_best_fitness': float(msg.global_best_fitness),
            'global_best_robot': int(msg.global_best_robot),
            'global_best': {'x': msg.global_best.x, 'y': msg.global_best.y},
            'target': {'x': msg.target.x, 'y': msg.target.y}, 'reason': msg.reason,
            'scenario_digest': msg.scenario_digest}, log_time=log_time)

    def resend(self, topics) -> None:
        """Log the static layer again, or the moving layer so far, for ``topics``' new clients."""
        if STATIC_TOPIC in topics:
            self.static_channel.log(self.scene.static_layer())
        if SCENE_TOPIC in topics:
            self.scene_channel.log(self.scene.moving_layer())
