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
Liveliness: each essential node announces its presence; the coordinator watches it.

A node's process that dies (SIGKILL, a crash, its host switched off) sends nothing more, and
in lock-step its silence looks like slowness until the step deadline ends it. DDS tells the
difference itself: a writer declares a liveliness lease (AUTOMATIC, ``LIVELINESS_LEASE_S``),
the DDS participant asserts it for as long as the process lives, and a reader hears the
lease lapse. Each node the swarm cannot do without keeps a writer on a presence topic of its
own (:data:`PRESENCE_QOS`), so that the reader's ``liveliness_changed`` event (rclpy's
``SubscriptionEventCallbacks``) names the node whose process is gone.
"""

from typing import Callable, Dict, Iterable, Tuple

from rclpy.clock import Clock, ClockType
from rclpy.event_handler import QoSLivelinessChangedInfo, SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.publisher import Publisher
from std_msgs.msg import Header

from .interfaces import PRESENCE_QOS
from .signals import stop_requested

# A writer gone (lapsed or unmatched) counts as a loss once it is still gone this long
# after [s].
CONFIRM_S = 0.3
# The bytes of a DDS GUID that name its participant (the GUID prefix) [-].
PREFIX = 12


def announce_presence(node: Node, topic: str) -> Publisher:
    """Publish ``node``'s presence on ``topic`` once (latched); its writer holds the lease."""
    publisher = node.create_publisher(Header, topic, PRESENCE_QOS)
    publisher.publish(Header(stamp=node.get_clock().now().to_msg(),
                             frame_id=node.get_fully_qualified_name()))
    return publisher


class PresenceWatch:
    """
    Watch the presence of named nodes; call ``lost(name)`` when one's process is gone.

    A node counts once its presence writer has been alive; ``lost`` is called once each
    time that writer is gone, lapsed or unmatched, and stays gone for ``CONFIRM_S`` (a node
    whose writer comes back, e.g. restarted, counts again).
    """

    def __init__(self, node: Node, watched: Iterable[Tuple[str, str]],
                 lost: Callable[[str], None]):
        """Subscribe to each ``(name, presence topic)`` of ``watched``."""
        self._lost = lost
        self._node = node
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.alive: Dict[str, bool] = {}
        self._local: Dict[str, bool] = {}    # its writer is in this very process
        self._subscriptions = []
        self._topics = dict(watched)
        for name, topic in self._topics.items():
            events = SubscriptionEventCallbacks(
                liveliness=lambda info, name=name: self.liveliness_callback(name, info))
            self._subscriptions.append(node.create_subscription(
                Header, topic, lambda _: None, PRESENCE_QOS, event_callbacks=events))

    def liveliness_callback(self, name: str, info: QoSLivelinessChangedInfo) -> None:
        """
        Note a node alive; report one whose presence writer is gone without a word.

        A killed process's writer goes one of two ways, and both count: its lease lapses
        (still matched, not alive), or Fast DDS drops the dead participant first, which
        unmatches the writer without raising the not-alive count (seen 0.8 s after a
        SIGKILL, before the lease ran out; then no lapse ever comes). A node that exits
        cleanly unmatches the same way: only on a stop signal to the whole swarm, which
        reaches this process too, and the confirmation then reports nothing.
        """
        if info.alive_count > 0:
            if not self.alive.get(name):
                # Asked once a writer comes alive (the graph holds it by then), not on
                # every event: a stalled one-process swarm has many, all at once.
                self._local[name] = self._in_this_process(name)
            self.alive[name] = True
        elif self.alive.get(name) and not self._local.get(name):
            self.alive[name] = False
            # A live process starved of CPU (a host loaded far beyond its cores) can miss
            # an assertion and assert again a moment later: only a writer still not alive
            # after CONFIRM_S is a loss.
            self._confirm(name)
        else:
            self.alive[name] = False

    def _in_this_process(self, name: str) -> bool:
        """
        Tell whether ``name``'s presence writer lives in this very process (one-process swarm).

        A process that can tell cannot have lost it; yet a busy one-process swarm saw its
        own writers' leases lapse. A writer's GUID begins with its participant's prefix
        (12 bytes), as does that of this node's ``/rosout`` writer.
        """
        node = self._node
        own = [bytes(i.endpoint_gid[:PREFIX]) for i in node.get_publishers_info_by_topic(
            '/rosout') if i.node_name == node.get_name()
            and i.node_namespace == node.get_namespace()]
        theirs = [bytes(i.endpoint_gid[:PREFIX])
                  for i in node.get_publishers_info_by_topic(self._topics[name])]
        return bool(own and theirs) and all(t in own for t in theirs)

    def _confirm(self, name: str) -> None:
        def confirm_callback():
            self._node.destroy_timer(timer)
            if self.alive.get(name) is False and not stop_requested():
                self._lost(name)
        timer = self._node.create_timer(CONFIRM_S, confirm_callback, clock=self._steady)

    def close(self, node: Node) -> None:
        """Stop watching."""
        for subscription in self._subscriptions:
            node.destroy_subscription(subscription)
        self._subscriptions = []
