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
The bag recorder node: every swarm topic into a rosbag2 bag in MCAP storage.

Subscriptions are raw: the serialized CDR bytes are written as they came off the wire, never
re-encoded, stamped with their receive time. The message definitions go into the bag (the
``ros2msg`` text that ``ros2 bag record`` stores), so that any rosbag2 reader decodes it
without our packages; the resolved scenario goes into the bag's ``custom_data`` (keys
:data:`SCENARIO_KEY`, :data:`DIGEST_KEY`), from which ``inspect`` rebuilds the JSON result.

The file is written by a thread of its own: Ctrl-C and SIGTERM raise KeyboardInterrupt in the
main thread only, so they can never interrupt a half-written record; :meth:`close` hands
the thread its last message and waits until the bag's index and ``metadata.yaml`` are out.
"""

import functools
import glob
import json
import os
import queue
import threading
import time
from typing import Dict, Iterable, List, Optional, Tuple

from ament_index_python.packages import get_package_share_directory
from nav_msgs.msg import Path
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness, QosReliability,
                                QosTime)
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import get_types_from_msg, get_typestore, Stores
from swarm_route_core.scenario import ResolvedScenario
from swarm_route_msgs.msg import Fault, ObstacleArray, RobotState, SwarmStatus
from swarm_route_util.interfaces import (BROADCAST_QOS, BROADCAST_TOPIC, every_message, FAULT_QOS,
                                         FAULT_TOPIC, LATCHED_QOS, MARKERS_TOPIC, OBSTACLES_TOPIC,
                                         robot_path_topic, STATUS_TOPIC)
from visualization_msgs.msg import MarkerArray

from .monitor import when_matched
from .replay import DIGEST_KEY, SCENARIO_KEY

MSGS_PACKAGE = 'swarm_route_msgs'
# How long close() waits for the writer thread to finish the file [s].
CLOSE_TIMEOUT_S = 30.0

_INFINITE = QosTime(9223372036, 854775807)   # RMW_DURATION_INFINITE, as rosbag2 writes it


def swarm_typestore():
    """Return a rosbags typestore of ROS 2 Jazzy's messages plus ``swarm_route_msgs``."""
    typestore = get_typestore(Stores.ROS2_JAZZY)
    folder = os.path.join(get_package_share_directory(MSGS_PACKAGE), 'msg')
    types = {}
    for path in sorted(glob.glob(os.path.join(folder, '*.msg'))):
        name = f'{MSGS_PACKAGE}/msg/{os.path.splitext(os.path.basename(path))[0]}'
        with open(path, encoding='utf-8') as stream:
            types.update(get_types_from_msg(stream.read(), name))
    typestore.register(types)
    return typestore


def msgtype_name(msg_class) -> str:
    """Return the ROS 2 type name of a generated message class, e.g. ``nav_msgs/msg/Path``."""
    package = msg_class.__module__.split('.')[0]
    return f'{package}/msg/{msg_class.__name__}'


def bag_qos(profile: QoSProfile) -> Qos:
    """Return ``profile`` in the form rosbag2 stores as a topic's offered QoS."""
    history = {HistoryPolicy.KEEP_LAST: QosHistory.KEEP_LAST,
               HistoryPolicy.KEEP_ALL: QosHistory.KEEP_ALL}[profile.history]
    reliability = {ReliabilityPolicy.RELIABLE: QosReliability.RELIABLE,
                   ReliabilityPolicy.BEST_EFFORT: QosReliability.BEST_EFFORT}[profile.reliability]
    durability = {DurabilityPolicy.TRANSIENT_LOCAL: QosDurability.TRANSIENT_LOCAL,
                  DurabilityPolicy.VOLATILE: QosDurability.VOLATILE}[profile.durability]
    return Qos(history, profile.depth, reliability, durability, _INFINITE, _INFINITE,
               QosLiveliness.AUTOMATIC, _INFINITE, False)


def swarm_topics(robot_count: int) -> List[Tuple[str, type, QoSProfile]]:
    """Return every swarm topic with its type and the QoS its publishers use."""
    topics = [(BROADCAST_TOPIC, RobotState, BROADCAST_QOS),
              (STATUS_TOPIC, SwarmStatus, LATCHED_QOS),
              (OBSTACLES_TOPIC, ObstacleArray, LATCHED_QOS),
              (MARKERS_TOPIC, MarkerArray, LATCHED_QOS),
              (FAULT_TOPIC, Fault, FAULT_QOS)]
    topics += [(robot_path_topic(r), Path, LATCHED_QOS) for r in range(robot_count)]
    return topics


class BagRecorder(Node):
    """Writes every message of the swarm's topics, as received, into one MCAP bag."""

    def __init__(self, path: str, resolved: ResolvedScenario, **kwargs):
        """Create the bag at ``path`` (which must not exist) and subscribe to every topic."""
        super().__init__('bag_recorder', **kwargs)
        self.path = path
        self.counts: Dict[str, int] = {}
        self.received = 0
        self._latest: Dict[str, bytes] = {}
        self._writer = Writer(path, version=Writer.VERSION_LATEST,
                              storage_plugin=StoragePlugin.MCAP)
        self._writer.set_custom_data(SCENARIO_KEY, json.dumps(resolved.to_dict()))
        self._writer.set_custom_data(DIGEST_KEY, resolved.digest())
        self._writer.open()
        self._queue: 'queue.SimpleQueue' = queue.SimpleQueue()
        self._error: Optional[BaseException] = None
        typestore = swarm_typestore()
        subscriptions = {}
        for topic, msg_class, qos in swarm_topics(resolved.scenario.robots):
            connection = self._writer.add_connection(
                topic, msgtype_name(msg_class), typestore=typestore,
                offered_qos_profiles=[bag_qos(qos)])
            self.counts[topic] = 0
            subscriptions[topic] = functools.partial(
                self.create_subscription, msg_class, topic,
                self._callback(topic, connection), every_message(qos), raw=True)
        # The coordinator waits for this status subscriber: it comes once every robot's
        # broadcast writer and the world's ground truth have matched, so neither the robots'
        # states nor the world's drawing can be missed (a short run may end within a second).
        status = subscriptions.pop(STATUS_TOPIC)
        broadcasts = subscriptions.pop(BROADCAST_TOPIC)()
        started = {topic: subscribe() for topic, subscribe in subscriptions.items()}
        when_matched(self, broadcasts, resolved.scenario.robots, status,
                     also=[(started[topic], 1) for topic in started if topic != FAULT_TOPIC])
        # Not a daemon: even a second Ctrl-C leaves the interpreter waiting for the bag.
        self._thread = threading.Thread(target=self._write_loop, name='bag_writer')
        self._thread.start()
        self._closed = False
        # Debug only: it runs in the command's own process, which says where it recorded.
        self.get_logger().debug(f'recording {len(self.counts)} topics into {path}')

    def _callback(self, topic: str, connection):
        def message_callback(raw: bytes, info: dict):
            stamp = info.get('received_timestamp') or time.time_ns()
            self._queue.put((connection, stamp, raw))
            self.counts[topic] += 1
            self.received += 1
            self._latest[topic] = raw
        return message_callback

    def _write_loop(self) -> None:
        try:
            while True:
                item = self._queue.get()
                if item is None:
                    break
                self._writer.write(*item)
        except BaseException as error:   # noqa: B902, reported by close()
            self._error = error
        finally:
            self._writer.close()

    def take_held(self) -> int:
        """
        Take every message the readers already hold, as an executor would; return how many.

        No executor and no clock decide when to stop: each reader is taken until it is
        empty. (A drain that stopped after ``idle_s`` without a delivery lost ten statuses
        of a bag on a loaded host: its first turn of a fresh executor took longer than that.)
        """
        taken = 0
        for subscription in list(self.subscriptions):
            while True:
                with subscription.handle:
                    held = subscription.handle.take_message(subscription.msg_type,
                                                            subscription.raw)
                if held is None:
                    break
                subscription.callback(*held)
                taken += 1
        return taken

    def drain(self, idle_s: float = 0.2, limit_s: float = 2.0) -> None:
        """
        Take what the readers hold, then what still arrives (bounded by ``limit_s``).

        First :meth:`take_held`; then spin until nothing arrived for ``idle_s``. Uses an
        executor of its own: the run's executor may hold a task that Ctrl-C broke off. Best
        effort: a failure here is logged, and :meth:`close` still writes the bag.
        """
        executor = SingleThreadedExecutor(context=self.context)
        executor.add_node(self)
        deadline = time.monotonic() + limit_s
        try:
            self.take_held()
            quiet_since = time.monotonic()
            while time.monotonic() < deadline and time.monotonic() - quiet_since < idle_s:
                before = self.received
                executor.spin_once(timeout_sec=0.02)
                if self.received != before:
                    quiet_since = time.monotonic()
        except Exception as error:   # noqa: B902, the bag matters more than the last message
            self.get_logger().warning(f'stopped taking the last messages: {error}')
        finally:
            executor.remove_node(self)
            executor.shutdown()

    def close(self) -> None:
        """Write what is queued, then the bag's index and metadata; idempotent."""
        if self._closed:
            return
        self._closed = True
        self._queue.put(None)
        self._thread.join(CLOSE_TIMEOUT_S)
        if self._thread.is_alive():
            raise RuntimeError(f'the bag {self.path} was not closed within '
                               f'{CLOSE_TIMEOUT_S:g} s')
        if self._error is not None:
            raise RuntimeError(f'writing the bag {self.path} failed: {self._error}')

    def holds_final_drawing(self, routes: Dict[int, Iterable]) -> bool:
        """
        Return True once the world's latest paths and markers show exactly ``routes``.

        ``routes`` maps each robot still active at the end to its route; the world redraws a
        moment after the last broadcast, and the bag should end with that last drawing.
        """
        markers = self._latest.get(MARKERS_TOPIC)
        if markers is None:
            return False
        drawn = {m.id: (m.pose.position.x, m.pose.position.y)
                 for m in deserialize_message(markers, MarkerArray).markers if m.ns == 'robots'}
        for robot, route in routes.items():
            route = list(route)
            raw = self._latest.get(robot_path_topic(robot))
            if raw is None or not route or drawn.get(robot) != tuple(route[-1]):
                return False
            poses = deserialize_message(raw, Path).poses
            if len(poses) != len(route) or (
                    poses[-1].pose.position.x, poses[-1].pose.position.y) != tuple(route[-1]):
                return False
        return True
