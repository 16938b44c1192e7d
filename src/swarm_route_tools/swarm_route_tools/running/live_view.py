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
``--foxglove [HOST:]PORT``: the live swarm served to the Foxglove app over WebSocket.

:class:`LiveView` is a node that follows the swarm (``/world/obstacles``, ``/swarm/broadcast``,
``/swarm/status``), turns what it hears into scene entities with :class:`scene.LiveScene`,
and logs them to a Foxglove SDK WebSocket server (subprotocol ``foxglove.sdk.v1``) on three
channels: :data:`SCENE_TOPIC` (robots and routes), :data:`STATIC_TOPIC` (obstacles, target,
completion disk) as ``foxglove.SceneUpdate`` in protobuf, and :data:`STATUS_JSON_TOPIC`, the
swarm's status as JSON. The SDK keeps no latest message for a late subscriber, so the static
layer is re-sent whenever a client subscribes to its channel, and every route so far when
one subscribes to the scene; while no client listens, nothing is drawn.
"""

import json
import threading
from typing import Optional, Tuple

import foxglove
from foxglove.channels import SceneUpdateChannel
from foxglove.websocket import ServerListener
from rclpy.node import Node
from swarm_route_msgs.msg import ObstacleArray, RobotState, SwarmStatus
from swarm_route_util.conversions import msg_to_rectangle
from swarm_route_util.interfaces import (BROADCAST_QOS, BROADCAST_TOPIC, every_message,
                                         LATCHED_QOS, OBSTACLES_TOPIC, STATUS_TOPIC)

from .monitor import PHASE_NAMES
from .scene import LiveScene

SCENE_TOPIC = '/swarm/scene'
STATIC_TOPIC = '/swarm/scene/static'
STATUS_JSON_TOPIC = '/swarm/status_json'
RESEND_POLL_S = 0.02   # how often the node looks for late subscribers to re-send to [s]
MIN_DRAWN_RADIUS = 0.25   # point robots (robot_radius 0) are drawn this big [units]
STATUS_SCHEMA = {
    'type': 'object', 'title': 'swarm_route.Status',
    'properties': {
        'iteration': {'type': 'integer'}, 'phase': {'type': 'string'},
        'goal': {'type': 'integer'}, 'robots_reached': {'type': 'integer'},
        'robots_active': {'type': 'integer'}, 'global_best_fitness': {'type': 'number'},
        'global_best': {'type': 'object', 'properties': {'x': {'type': 'number'},
                                                         'y': {'type': 'number'}}},
        'target': {'type': 'object', 'properties': {'x': {'type': 'number'},
                                                    'y': {'type': 'number'}}},
        'reason': {'type': 'string'}, 'scenario_digest': {'type': 'string'}}}


class FoxgloveAddressError(ValueError):
    """A ``--foxglove`` address that cannot be served (the port in use, no such host)."""


class _Subscriptions(ServerListener):
    """The SDK's server listener: notes which channels a client subscribed to since asked."""

    def __init__(self):
        """Nothing subscribed yet."""
        self._lock = threading.Lock()
        self._topics = set()

    def on_subscribe(self, client, channel) -> None:
        """Note a subscription (called on the SDK's thread)."""
        with self._lock:
            self._topics.add(channel.topic)

    def take(self) -> set:
        """Return the topics subscribed to since the last call."""
        with self._lock:
            topics, self._topics = self._topics, set()
        return topics


class LiveView(Node):
    """Follows the swarm and serves its scene to Foxglove on ``host:port``."""

    def __init__(self, address: Tuple[str, int], robot_radius: float,
                 completion_radius: float, **kwargs):
        """
        Start the WebSocket server, then subscribe to the swarm.

        Raises FoxgloveAddressError (one line) if the server cannot listen there, e.g. the
        port is in use.
        """
        super().__init__('live_view', **kwargs)
        host, port = address
        self.scene = LiveScene(max(robot_radius, MIN_DRAWN_RADIUS), completion_radius)
        self._foxglove = foxglove.Context()
        self._listener = _Subscriptions()
        try:
            self.server = foxglove.start_server(name='swarm_route', host=host, port=port,
                                                server_listener=self._listener,
                                                context=self._foxglove)
        except Exception as error:   # noqa: B902, the SDK raises its own error types
            self.destroy_node()
            raise FoxgloveAddressError(f'--foxglove {host}:{port}: cannot listen there: '
                                       f'{str(error).splitlines()[0]}') from None
        self.port = self.server.port
        self._scene_channel = SceneUpdateChannel(SCENE_TOPIC, context=self._foxglove)
        self._static_channel = SceneUpdateChannel(STATIC_TOPIC, context=self._foxglove)
        self._status_channel = foxglove.Channel(
            STATUS_JSON_TOPIC, message_encoding='json', context=self._foxglove,
            schema=foxglove.Schema(name=STATUS_SCHEMA['title'], encoding='jsonschema',
                                   data=json.dumps(STATUS_SCHEMA).encode()))
        self._last_goal: Optional[Tuple[int, str]] = None
        self.create_subscription(ObstacleArray, OBSTACLES_TOPIC, self.obstacles_callback,
                                 LATCHED_QOS)
        self.create_subscription(RobotState, BROADCAST_TOPIC, self.broadcast_callback,
                                 every_message(BROADCAST_QOS))
        self.create_subscription(SwarmStatus, STATUS_TOPIC, self.status_callback,
                                 every_message(LATCHED_QOS))
        self.create_timer(RESEND_POLL_S, self.resend_callback)
        self.get_logger().info(f'serving the live scene to Foxglove on ws://{host}:{self.port}')

    def _show_static(self, update) -> None:
        if update is not None:
            self._static_channel.log(update)

    def obstacles_callback(self, msg: ObstacleArray) -> None:
        """Show the world's true obstacles."""
        rectangles = [msg_to_rectangle(o) for o in msg.obstacles]
        self._show_static(self.scene.set_true_obstacles(
            [(r.min_x, r.min_y, r.max_x, r.max_y) for r in rectangles]))

    def broadcast_callback(self, msg: RobotState) -> None:
        """Show a robot where it is now, its route so far and what it discovered."""
        if msg.discovered_obstacles:
            rectangles = [msg_to_rectangle(o) for o in msg.discovered_obstacles]
            self._show_static(self.scene.discover(
                [(r.min_x, r.min_y, r.max_x, r.max_y) for r in rectangles]))
        # Nothing is drawn while no client listens; one that comes gets every route.
        update = self.scene.robot_moved(
            int(msg.robot_id), int(msg.iteration), (msg.position.x, msg.position.y),
            (msg.velocity.x, msg.velocity.y), draw=self._scene_channel.has_sinks())
        if update is not None:
            self._scene_channel.log(update)

    def status_callback(self, msg: SwarmStatus) -> None:
        """Log the status as JSON; show a new target; forget the last episode's drawing."""
        goal = (int(msg.goal), msg.scenario_digest)
        if self._last_goal is not None and goal[1] != self._last_goal[1]:
            self.scene.restart()
        self._last_goal = goal
        self._show_static(self.scene.set_target((msg.target.x, msg.target.y)))
        self._status_channel.log({
            'iteration': int(msg.iteration), 'phase': PHASE_NAMES.get(msg.phase, str(msg.phase)),
            'goal': int(msg.goal), 'robots_reached': int(msg.robots_reached),
            'robots_active': len(msg.active_robots),
            'global_best_fitness': float(msg.global_best_fitness),
            'global_best': {'x': msg.global_best.x, 'y': msg.global_best.y},
            'target': {'x': msg.target.x, 'y': msg.target.y}, 'reason': msg.reason,
            'scenario_digest': msg.scenario_digest})

    def resend_callback(self) -> None:
        """Re-send the static layer, or every route, to a client that subscribed since."""
        topics = self._listener.take()
        if STATIC_TOPIC in topics:
            self._static_channel.log(self.scene.static_layer())
        if SCENE_TOPIC in topics:
            self._scene_channel.log(self.scene.routes_layer())

    def destroy_node(self) -> None:
        """Stop the WebSocket server, then destroy the node."""
        server = getattr(self, 'server', None)
        if server is not None:
            server.stop()
            self.server = None
        super().destroy_node()


def open_live_view(address: Optional[Tuple[str, int]], resolved, context, executor) -> list:
    """
    Return ``[LiveView]`` on ``executor`` serving ``address`` for ``resolved``'s swarm.

    Return [] if ``address`` is None.
    """
    if address is None:
        return []
    s = resolved.scenario
    view = LiveView(address, s.robot_radius, s.arrival_radius, context=context)
    executor.add_node(view)
    return [view]
