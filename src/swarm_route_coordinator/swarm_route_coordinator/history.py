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
The coordinator's history: every broadcast it accepted, served on ``/swarm/history``.

The coordinator checks every broadcast before it believes it, so it holds each robot's every
iteration of the run. A run monitor (or anything else that writes a result) that missed some
asks for them (``swarm_route_msgs/srv/History``) rather than write a route with a gap. A
finished coordinator keeps serving for a while (:meth:`BroadcastHistory.lingers`), until a
second after it answered a request that came after the outcome, or ``linger_s`` has passed:
the readers' last requests come after the final status.
"""

import time
from typing import Callable, Dict, Optional, Tuple

from rclpy.node import Node
from swarm_route_msgs.msg import RobotState
from swarm_route_msgs.srv import History
from swarm_route_util.interfaces import HISTORY_SERVICE

# After answering a request that came after the end, go on serving this long [s].
REPLY_S = 1.0


class BroadcastHistory:
    """The accepted broadcasts of the episode under way, by (robot, iteration)."""

    def __init__(self, node: Node, digest: Callable[[], str], linger_s: float):
        """Serve the history of ``node``'s run; ``digest()`` names the run's scenario."""
        self._states: Dict[Tuple[int, int], RobotState] = {}
        self._digest = digest
        self.linger_s = linger_s
        self._ended: Optional[float] = None     # when the run ended [s, monotonic]
        self._answered: Optional[float] = None  # the last answer after the end [s, monotonic]
        self._service = node.create_service(History, HISTORY_SERVICE, self.history_callback)

    def keep(self, msg: RobotState) -> None:
        """Keep an accepted broadcast."""
        self._states[(int(msg.robot_id), int(msg.iteration))] = msg

    def forget(self) -> None:
        """Start afresh: a new episode."""
        self._states = {}

    def history_callback(self, request, response):
        """Answer with the accepted broadcasts asked for that are kept."""
        if len(request.robot_ids) != len(request.iterations):
            response.error_code = History.Response.ERROR_MALFORMED
            response.error_msg = (f'robot_ids ({len(request.robot_ids)}) and iterations '
                                  f'({len(request.iterations)}) differ in length')
            return response
        response.scenario_digest = self._digest()
        response.states = [self._states[key] for key in
                           zip(map(int, request.robot_ids), map(int, request.iterations))
                           if key in self._states]
        if self._ended is not None:
            self._answered = time.monotonic()
        return response

    def end(self) -> None:
        """Note the run's end: from now on, :meth:`lingers` counts."""
        self._ended = time.monotonic()

    def lingers(self) -> bool:
        """
        Tell whether a finished coordinator should still serve the history.

        Until ``linger_s`` after the end; once asked, only ``REPLY_S`` more: the answer is on
        its way, and a service's reply writer, unlike a publisher, is not flushed when the
        node goes (an answer given just before the exit was lost so).
        """
        now = time.monotonic()
        if self._ended is None or now - self._ended >= self.linger_s:
            return False
        return self._answered is None or now - self._answered < REPLY_S
