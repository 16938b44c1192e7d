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
A NavigateSwarm client that never blocks: send a goal, follow its feedback, read its result.

``run`` (serve plus the scenario's one goal) and episodes use it; the tests use rclpy's
ActionClient the same way. Everything happens in callbacks of the executor the caller
spins. :class:`navigator.SwarmNavigator` wraps it with a node and executor of its own for
scripts, and ``./swarm-route goto`` (:mod:`goto`) is built on that.
"""

from typing import Callable, Optional

from action_msgs.msg import GoalStatus
from geometry_msgs.msg import Point
from rclpy.action import ActionClient
from rclpy.node import Node
from swarm_route_msgs.action import NavigateSwarm
from swarm_route_util.interfaces import NAVIGATE_ACTION

Result = NavigateSwarm.Result
OUTCOME_NAMES = {Result.OUTCOME_COMPLETE: 'COMPLETE',
                 Result.OUTCOME_MAX_ITERATIONS: 'MAX_ITERATIONS',
                 Result.OUTCOME_FAILED: 'FAILED', Result.OUTCOME_CANCELED: 'CANCELED',
                 Result.OUTCOME_REJECTED: 'REJECTED'}


def outcome_name(result) -> str:
    """Return the outcome of a NavigateSwarm result as its name, e.g. ``COMPLETE``."""
    return OUTCOME_NAMES.get(result.outcome, f'outcome {result.outcome}')


class GoalClient:
    """Sends NavigateSwarm goals from ``node`` to ``/swarm/navigate``, one at a time."""

    def __init__(self, node: Node,
                 feedback: Optional[Callable[[NavigateSwarm.Feedback], None]] = None):
        """Create the action client; ``feedback`` is called with every feedback message."""
        self._client = ActionClient(node, NavigateSwarm, NAVIGATE_ACTION)
        self._feedback = feedback
        self.handle = None
        self._cancel = False                    # a cancel asked for before the acceptance
        self.result: Optional[Result] = None    # the last goal's result, once it ended
        self.status = GoalStatus.STATUS_UNKNOWN  # the last goal's final action status

    def ready(self) -> bool:
        """Return True once a server of /swarm/navigate has been discovered."""
        return self._client.server_is_ready()

    def send(self, target, max_iterations: int = 0) -> None:
        """Send a goal to ``target`` ``(x, y)`` [units]; the result comes in ``result``."""
        self.handle, self.result, self._cancel = None, None, False
        goal = NavigateSwarm.Goal(target=Point(x=float(target[0]), y=float(target[1])),
                                  max_iterations=int(max_iterations))
        future = self._client.send_goal_async(goal, feedback_callback=self.feedback_callback)
        future.add_done_callback(self.sent_callback)

    def cancel(self) -> None:
        """
        Ask the server to cancel the goal (its result still comes in ``result``).

        A goal's first feedback can come in before the server's answer that accepted it (a
        topic and a service do not keep each other's order): a cancel asked for meanwhile
        is sent once the answer is in. It was dropped, and the goal ran on to its end.
        """
        if self.result is not None:
            return
        if self.handle is None:
            self._cancel = True
        else:
            self.handle.cancel_goal_async()

    @property
    def done(self) -> bool:
        """Return True once the goal has a result."""
        return self.result is not None

    def feedback_callback(self, message) -> None:
        """Hand a feedback message to the caller."""
        if self._feedback is not None:
            self._feedback(message.feedback)

    def sent_callback(self, future) -> None:
        """Ask for the result of an accepted goal."""
        handle = future.result()
        if not handle.accepted:
            self.result = Result(outcome=Result.OUTCOME_REJECTED,
                                 reason=f'{NAVIGATE_ACTION} refused the goal')
            return
        self.handle = handle
        handle.get_result_async().add_done_callback(self.result_callback)
        if self._cancel:
            handle.cancel_goal_async()

    def result_callback(self, future) -> None:
        """Keep the result and the final status."""
        response = future.result()
        self.status = response.status
        self.result = response.result

    def destroy(self) -> None:
        """Destroy the action client."""
        self._client.destroy()
