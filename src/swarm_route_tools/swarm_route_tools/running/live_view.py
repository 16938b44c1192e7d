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
``--foxglove [HOST:]PORT`` and ``watch``: the live swarm served to the Foxglove app.

:class:`LiveView` is a node that follows the swarm on its shared topics (``/world/obstacles``,
``/swarm/broadcast``, ``/swarm/status``, and on driven bases each robot's ``waypoint`` and
``odom``, followed from the robot's first broadcast on), feeds what it hears to a
:class:`scene_feed.SceneFeed` and serves its channels from a Foxglove SDK WebSocket server
(subprotocol ``foxglove.sdk.v1``). The SDK keeps no latest message for a late subscriber, so
the static layer is re-sent whenever a client subscribes to its channel, and the moving layer
so far when one subscribes to the scene. ``run``, ``demo`` and ``serve`` add it to their
executor (:func:`open_live_view`); ``./swarm-route watch`` runs it alone in its own process,
beside any running swarm (:func:`watch`).
"""

import threading
from typing import Optional, Set, Tuple

import foxglove
from foxglove.websocket import ServerListener
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from swarm_route_msgs.msg import ObstacleArray, RobotState, SwarmStatus
from swarm_route_msgs.srv import History
from swarm_route_util.interfaces import (BROADCAST_QOS, BROADCAST_TOPIC, DRIVE_QOS,
                                         every_message, HISTORY_SERVICE, LATCHED_QOS,
                                         OBSTACLES_TOPIC, ODOM_TOPIC, robot_topic,
                                         STATUS_TOPIC, WAYPOINT_TOPIC)

from .monitor import ask_history
from .scene_feed import SceneFeed

RESEND_POLL_S = 0.02   # how often the node looks for late subscribers to re-send to [s]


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
        self.feed = SceneFeed(self._foxglove, robot_radius, completion_radius)
        self.scene = self.feed.scene
        self._followed: Set[int] = set()   # robots whose waypoint and odom are followed
        self.create_subscription(ObstacleArray, OBSTACLES_TOPIC, self.feed.obstacles,
                                 LATCHED_QOS)
        self.create_subscription(RobotState, BROADCAST_TOPIC, self.broadcast_callback,
                                 every_message(BROADCAST_QOS))
        self.create_subscription(SwarmStatus, STATUS_TOPIC, self.status_callback,
                                 every_message(LATCHED_QOS))
        self._history = self.create_client(History, HISTORY_SERVICE)
        self.create_timer(RESEND_POLL_S, self.resend_callback)
        self.get_logger().info(f'serving the live scene to Foxglove on ws://{host}:{self.port}')

    def broadcast_callback(self, msg: RobotState) -> None:
        """Show a robot's state; follow its waypoint and base from its first broadcast on."""
        robot = int(msg.robot_id)
        if robot not in self._followed:
            self._followed.add(robot)
            self.create_subscription(
                PoseStamped, robot_topic(robot, WAYPOINT_TOPIC),
                lambda m, r=robot: self.feed.waypoint(r, m), every_message(LATCHED_QOS))
            self.create_subscription(
                Odometry, robot_topic(robot, ODOM_TOPIC),
                lambda m, r=robot: self.feed.odometry(r, m), DRIVE_QOS)
        self.feed.broadcast(msg)

    def status_callback(self, msg: SwarmStatus) -> None:
        """Show the status; at a goal's end, fetch the robots' last states not heard."""
        self.feed.status(msg)
        if msg.phase not in (SwarmStatus.PHASE_COMPLETE, SwarmStatus.PHASE_FAILED):
            return
        # A watch found late by a short run's robots may never have matched one's writer
        # (it exited, its kept states with it): the coordinator's history has them all.
        pairs = [(robot, k) for robot in msg.active_robots
                 for k in range(self.scene.iterations.get(robot, -1) + 1, msg.iteration + 1)]
        if pairs:
            ask_history(self._history, pairs, self.take_recovered)

    def take_recovered(self, msg: RobotState) -> None:
        """Show a recovered state that still comes after what was shown."""
        if int(msg.iteration) > self.scene.iterations.get(int(msg.robot_id), -1):
            self.broadcast_callback(msg)

    def resend_callback(self) -> None:
        """Re-send the static layer, or the moving layer, to a client that subscribed since."""
        self.feed.resend(self._listener.take())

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


def watch(address: Tuple[str, int], resolved) -> int:
    """
    Serve the swarm running in this ROS domain on ``address`` until Ctrl-C; return 0.

    ``resolved`` gives only the sizes drawn (robot radius, completion disk). Raises
    FoxgloveAddressError if the server cannot listen there.
    """
    from swarm_route_util.node_main import run_node
    s = resolved.scenario
    return run_node(lambda: LiveView(address, s.robot_radius, s.arrival_radius), 'live_view')
