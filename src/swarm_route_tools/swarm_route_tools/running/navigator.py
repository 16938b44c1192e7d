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
SwarmNavigator: a plain Python API for a live swarm, as Nav2's BasicNavigator is for Nav2.

It owns its ROS context, node and executor; the caller never spins anything. Every wait is
bounded, and every call that waits spins the navigator's own executor meanwhile::

    with SwarmNavigator() as swarm:
        swarm.wait_until_ready(timeout=30.0)
        swarm.go_to(18.0, 18.0)
        while not swarm.is_task_complete():
            print(swarm.get_feedback())
        print(swarm.get_result())

``./swarm-route goto`` is built on it (:func:`goto.goto`).
"""

import math
import os
import time
from typing import Callable, Optional, Union

from action_msgs.msg import GoalStatus
import rclpy
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from swarm_route_core.episode import scenario_text
from swarm_route_core.scenario import Scenario
from swarm_route_msgs.action import NavigateSwarm
from swarm_route_msgs.msg import SwarmStatus
from swarm_route_msgs.srv import Reset
from swarm_route_util.interfaces import (every_message, LATCHED_QOS, NAVIGATE_ACTION,
                                         RESET_SERVICE, STATUS_TOPIC)
from swarm_route_util.node_main import create_executor

from .goal_client import GoalClient, Result

SPIN_S = 0.05   # the longest one turn of the navigator's executor blocks [s]


class SwarmError(RuntimeError):
    """The swarm did not do what was asked: not found, a goal or a reset refused."""


class NoSwarm(SwarmError):
    """No swarm serves ``/swarm/navigate`` (or it did not gather) within the timeout."""


class GoalRefused(SwarmError):
    """The swarm refused a goal (e.g. outside the world); ``result`` holds its answer."""

    def __init__(self, result: Result):
        """Keep the REJECTED result; the message is its reason."""
        super().__init__(f'the swarm refused the goal: {result.reason}')
        self.result = result


class ResetRefused(SwarmError):
    """The swarm refused a reset (a broken scenario, another robot count, a goal running)."""


class SwarmNavigator:
    """Goals and episodes for the swarm served on ``/swarm/navigate`` (``./swarm-route serve``)."""

    def __init__(self, domain_id: Optional[int] = None, node_name: str = 'swarm_navigator',
                 feedback: Optional[Callable[[NavigateSwarm.Feedback], None]] = None,
                 signal_handlers: bool = True, check: Optional[Callable[[], None]] = None):
        """
        Join ROS domain ``domain_id`` (None: ``ROS_DOMAIN_ID``) as node ``node_name``.

        ``feedback`` is called with every NavigateSwarm feedback as it arrives. Without
        ``signal_handlers``, rclpy installs none (the caller handles Ctrl-C itself); then
        ``check`` (e.g. a DeferredInterrupt's) is called after every turn of the executor
        and may raise to end a wait.
        """
        self.check = check
        self._context = rclpy.Context()
        rclpy.init(context=self._context, domain_id=domain_id,
                   signal_handler_options=(SignalHandlerOptions.ALL if signal_handlers
                                           else SignalHandlerOptions.NO))
        self._executor = create_executor(self._context)
        self._node = Node(node_name, context=self._context)
        self._executor.add_node(self._node)
        self._on_feedback = feedback
        self._feedback: Optional[NavigateSwarm.Feedback] = None
        self._goal = GoalClient(self._node, self._feedback_callback)
        self._reset = self._node.create_client(Reset, RESET_SERVICE)
        self.status: Optional[SwarmStatus] = None   # the swarm's latest status
        self._rewound = False   # a WAITING status came since the last reset was asked
        self._node.create_subscription(SwarmStatus, STATUS_TOPIC, self._status_callback,
                                       every_message(LATCHED_QOS))
        self._sent = False
        self._closed = False

    def __enter__(self) -> 'SwarmNavigator':
        """Return the navigator; :meth:`close` runs on the way out."""
        return self

    def __exit__(self, *exc) -> None:
        """Cancel a running goal and close."""
        self.close()

    def _feedback_callback(self, message: NavigateSwarm.Feedback) -> None:
        self._feedback = message
        if self._on_feedback is not None:
            self._on_feedback(message)

    def _status_callback(self, msg: SwarmStatus) -> None:
        self.status = msg
        self._rewound = self._rewound or msg.phase == SwarmStatus.PHASE_WAITING

    def spin(self, timeout: float = SPIN_S) -> None:
        """Let the navigator's node take what arrived, blocking at most ``timeout`` [s]."""
        self._executor.spin_once(timeout_sec=timeout)
        if self.check is not None:
            self.check()

    def _spin_until(self, condition: Callable[[], bool], timeout: float) -> bool:
        deadline = time.monotonic() + timeout
        while not condition():
            if time.monotonic() > deadline:
                return False
            self.spin(min(SPIN_S, max(0.0, deadline - time.monotonic())))
        return True

    def _idle(self) -> bool:
        return self.status is not None and self.status.phase == SwarmStatus.PHASE_IDLE

    def wait_until_ready(self, timeout: float = 30.0) -> None:
        """
        Wait until a swarm serves goals and is IDLE (or running a goal) [s].

        Raises NoSwarm naming what did not come within ``timeout``.
        """
        if not self._spin_until(self._goal.ready, timeout):
            raise NoSwarm(f'no swarm serves {NAVIGATE_ACTION} (waited {timeout:g} s; start '
                          'one with ./swarm-route serve)')
        gathered = (SwarmStatus.PHASE_IDLE, SwarmStatus.PHASE_RUNNING)
        if not self._spin_until(lambda: self.status is not None
                                and self.status.phase in gathered, timeout):
            phase = 'no status' if self.status is None else f'phase {self.status.phase}'
            raise NoSwarm(f'the swarm on {NAVIGATE_ACTION} did not gather within '
                          f'{timeout:g} s ({phase}: {getattr(self.status, "reason", "")})')

    def go_to(self, x: float, y: float, max_iterations: int = 0,
              timeout: float = 30.0) -> None:
        """
        Send the swarm to ``(x, y)`` [units]; return once the goal has begun.

        ``max_iterations`` 0 keeps the scenario's limit. A goal sent while one runs preempts
        it. Raises ValueError for coordinates that are not finite or a negative limit
        (nothing is sent), GoalRefused if the swarm refuses the goal, NoSwarm if no swarm
        serves goals or the goal neither began nor ended within ``timeout`` [s].
        """
        for name, value in (('x', x), ('y', y)):
            if not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f'{name} must be a finite number, not {value!r}')
        if not isinstance(max_iterations, int) or max_iterations < 0:
            raise ValueError(f'max_iterations must be an int >= 0, not {max_iterations!r}')
        if not self._goal.ready():
            self.wait_until_ready(timeout)
        self._feedback = None
        self._goal.send((x, y), max_iterations)
        self._sent = True
        # A refused goal ends at once; one that began sends feedback after its first step.
        if not self._spin_until(lambda: self._goal.done or self._feedback is not None,
                                timeout):
            raise NoSwarm(f'the goal to ({x:g}, {y:g}) neither began nor ended within '
                          f'{timeout:g} s')
        if self._goal.done and self._goal.result.outcome == Result.OUTCOME_REJECTED:
            raise GoalRefused(self._goal.result)

    def is_task_complete(self, timeout: float = SPIN_S) -> bool:
        """Spin once (at most ``timeout`` [s]); return True once the goal has a result."""
        if not self._sent:
            raise SwarmError('no goal was sent (call go_to first)')
        if not self._goal.done:
            self.spin(timeout)
        return self._goal.done

    def get_feedback(self) -> Optional[NavigateSwarm.Feedback]:
        """Return the goal's latest feedback (iteration, robots arrived, global best)."""
        return self._feedback

    def cancel(self, timeout: float = 30.0) -> Optional[Result]:
        """Cancel the running goal; return its result (None if it did not come in time)."""
        if not self._sent or self._goal.done:
            return self._goal.result
        self._goal.cancel()
        self._spin_until(lambda: self._goal.done, timeout)
        return self._goal.result

    def get_result(self) -> Optional[Result]:
        """Return the goal's result (outcome, iterations, robots arrived, reason), or None."""
        return self._goal.result

    @property
    def goal_sent(self) -> bool:
        """Return True once go_to has sent a goal (since the last reset)."""
        return self._sent

    @property
    def goal_status(self) -> int:
        """Return the last goal's final action status (action_msgs GoalStatus)."""
        return self._goal.status if self._goal.done else GoalStatus.STATUS_UNKNOWN

    def reset(self, seed: int = -1, scenario: Union[None, str, os.PathLike, Scenario] = None,
              options: str = '', timeout: float = 60.0) -> str:
        """
        Begin a new episode of the swarm; return once it is IDLE again with the new digest.

        ``scenario`` is a Scenario, a YAML file's path, or YAML text (None: the paper's
        setup); ``seed`` -1 keeps the scenario's; ``options`` are YAML overrides (see
        swarm_route_msgs/srv/Reset). Returns the scenario's digest. Raises ResetRefused with
        the swarm's reason, NoSwarm if the swarm does not answer within ``timeout`` [s].
        """
        if isinstance(scenario, Scenario):
            text = scenario_text(scenario)
        elif isinstance(scenario, os.PathLike):
            with open(scenario, encoding='utf-8') as stream:
                text = stream.read()
        else:
            text = scenario or ''
        if not self._spin_until(self._reset.service_is_ready, timeout):
            raise NoSwarm(f'no swarm serves {RESET_SERVICE} (waited {timeout:g} s)')
        self._rewound = False
        future = self._reset.call_async(Reset.Request(scenario=text, seed=int(seed),
                                                      options=options))
        if not self._spin_until(future.done, timeout):
            raise NoSwarm(f'{RESET_SERVICE} did not answer within {timeout:g} s')
        answer = future.result()
        if not answer.success:
            raise ResetRefused(f'{RESET_SERVICE} refused: {answer.reason}')
        self._sent = False
        # The episode begins WAITING at iteration 0; it is ready once IDLE after that.
        if not self._spin_until(lambda: self._rewound and self._idle()
                                and self.status.scenario_digest == answer.digest, timeout):
            raise NoSwarm(f'the swarm did not gather for the new episode within {timeout:g} s')
        return answer.digest

    def close(self) -> None:
        """Cancel a running goal, then destroy the node and leave the ROS context."""
        if self._closed:
            return
        self._closed = True
        try:
            if self._sent and not self._goal.done and self._context.ok():
                self.cancel(timeout=5.0)
            self._goal.destroy()
            self._executor.remove_node(self._node)
            self._node.destroy_node()
        finally:
            self._executor.shutdown()
            rclpy.try_shutdown(context=self._context)
