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

``./swarm-route goto`` and ``run`` (serve plus the scenario's one goal) use it; the tests use
rclpy's ActionClient the same way. Everything happens in callbacks of the executor the
caller spins. :func:`goto` is ``./swarm-route goto``: its progress bar is tqdm's (pinned in
requirements.txt; on stderr, drawn by :class:`Progress`).
"""

import sys
import time
from typing import Callable, Optional, Sequence

from action_msgs.msg import GoalStatus
from geometry_msgs.msg import Point
import rclpy
from rclpy.action import ActionClient
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from swarm_route_msgs.action import NavigateSwarm
from swarm_route_util.interfaces import NAVIGATE_ACTION
from swarm_route_util.node_main import create_executor
from swarm_route_util.signals import DeferredInterrupt
from tqdm import tqdm

EXIT_COMPLETE, EXIT_NOT_COMPLETE, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130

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
        self.result: Optional[Result] = None    # the last goal's result, once it ended
        self.status = GoalStatus.STATUS_UNKNOWN  # the last goal's final action status

    def ready(self) -> bool:
        """Return True once a server of /swarm/navigate has been discovered."""
        return self._client.server_is_ready()

    def send(self, target, max_iterations: int = 0) -> None:
        """Send a goal to ``target`` ``(x, y)`` [units]; the result comes in ``result``."""
        self.handle, self.result = None, None
        goal = NavigateSwarm.Goal(target=Point(x=float(target[0]), y=float(target[1])),
                                  max_iterations=int(max_iterations))
        future = self._client.send_goal_async(goal, feedback_callback=self.feedback_callback)
        future.add_done_callback(self.sent_callback)

    def cancel(self) -> None:
        """Ask the server to cancel the goal (its result still comes in ``result``)."""
        if self.handle is not None and self.result is None:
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

    def result_callback(self, future) -> None:
        """Keep the result and the final status."""
        response = future.result()
        self.status = response.status
        self.result = response.result

    def destroy(self) -> None:
        """Destroy the action client."""
        self._client.destroy()


def result_line(result) -> str:
    """Return the one line ``goto`` prints for a goal's result."""
    return (f'{outcome_name(result)} after {result.iterations} iterations, '
            f'{result.robots_arrived} robots arrived: {result.reason}')


class Progress:
    """
    What ``goto`` shows on stderr: the wait for a swarm, then the goal's progress bar.

    "waiting for a serving swarm" with the time waited, until one is discovered; then
    the bar of robots arrived, created at the goal's first feedback (so it never shows
    ``0/0``) and brought to the result's numbers when it ends.
    """

    WAITING = f'waiting for a serving swarm on {NAVIGATE_ACTION}'

    def __init__(self, stream=None):
        """Show the wait on ``stream`` (default: stderr)."""
        self._stream = stream if stream is not None else sys.stderr
        self._wait = tqdm(desc=self.WAITING, bar_format='{desc} ({elapsed})',
                          file=self._stream, leave=False)
        self.bar = None

    def waiting(self) -> None:
        """Update the time waited (tqdm redraws at most every 0.1 s)."""
        if self._wait is not None:
            self._wait.update(0)

    def found(self) -> None:
        """End the wait: a swarm serves the action."""
        if self._wait is not None:
            self._wait.close()
            self._wait = None

    def feedback(self, message) -> None:
        """Show one feedback message of the goal."""
        self._show(message.robots_arrived, message.robots_active, message.iteration,
                   f', best fitness {message.global_best_fitness:.2f}')

    def _show(self, arrived: int, active: int, iteration: int, extra: str = '') -> None:
        text = f'iteration {iteration}{extra}'
        if self.bar is None:
            # Its first frame is the first feedback's, whole.
            self.bar = tqdm(total=active, initial=arrived, postfix=text, desc='robots arrived',
                            file=self._stream, leave=True,
                            bar_format='{desc}: {n}/{total} |{bar}| {elapsed}{postfix}')
            return
        self.bar.total = active
        self.bar.n = arrived
        self.bar.set_postfix_str(text)

    def close(self, result=None) -> None:
        """End the display; a result brings the bar to its numbers first."""
        self.found()
        if self.bar is not None:
            if result is not None:
                self._show(result.robots_arrived, self.bar.total, result.iterations)
            self.bar.close()


def goto(target: Sequence[float], max_iterations: int = 0, server_timeout_s: float = 30.0,
         cancel_timeout_s: float = 30.0, domain_id: Optional[int] = None) -> int:
    """
    Send the serving swarm to ``target``; show the progress; print the result.

    Return 0 if the goal is COMPLETE, 1 if it ended otherwise or no swarm serves
    ``/swarm/navigate`` within ``server_timeout_s``, 2 if the swarm refused the goal, 130
    if interrupted (the goal is canceled first, waiting at most ``cancel_timeout_s``).
    """
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain_id,
               signal_handler_options=SignalHandlerOptions.NO)
    interrupt = DeferredInterrupt().arm()
    executor = create_executor(context)
    node = Node('swarm_goto', context=context)
    executor.add_node(node)
    progress = Progress()
    client = GoalClient(node, progress.feedback)
    try:
        deadline = time.monotonic() + server_timeout_s
        while not client.ready():
            if time.monotonic() > deadline:
                progress.close()
                print(f'FAILED: no swarm serves {NAVIGATE_ACTION} (waited '
                      f'{server_timeout_s:g} s; start one with ./swarm-route serve)')
                return EXIT_NOT_COMPLETE
            executor.spin_once(timeout_sec=0.05)
            progress.waiting()
            interrupt.check()
        progress.found()
        client.send(target, max_iterations)
        try:
            while not client.done:
                executor.spin_once(timeout_sec=0.05)
                interrupt.check()
        except KeyboardInterrupt:
            client.cancel()
            deadline = time.monotonic() + cancel_timeout_s
            while not client.done and time.monotonic() < deadline:
                executor.spin_once(timeout_sec=0.05)
            progress.close(client.result)
            print(result_line(client.result) if client.done
                  else 'interrupted; the cancel was not answered')
            return EXIT_INTERRUPTED
        progress.close(client.result)
        print(result_line(client.result))
        if client.result.outcome == Result.OUTCOME_REJECTED:
            return EXIT_BAD_INPUT
        return EXIT_COMPLETE if client.result.outcome == Result.OUTCOME_COMPLETE \
            else EXIT_NOT_COMPLETE
    except KeyboardInterrupt:
        progress.close()
        return EXIT_INTERRUPTED
    finally:
        client.destroy()
        executor.remove_node(node)
        node.destroy_node()
        executor.shutdown()
        rclpy.try_shutdown(context=context)
        interrupt.disarm()
