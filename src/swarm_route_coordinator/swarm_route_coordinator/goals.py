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
The coordinator's goals: the ``NavigateSwarm`` action it serves on ``/swarm/navigate``.

A goal is accepted, then started at once (IDLE), after the step in progress (it preempts the
running one) or refused with the reason; :class:`GoalServing` holds the action's callbacks
for :class:`~swarm_route_coordinator.coordinator_node.CoordinatorNode`.
"""

from dataclasses import dataclass, field
import math
from typing import Optional

from rclpy.action import CancelResponse, GoalResponse
from rclpy.task import Future
from swarm_route_core.world.geometry import first_containing, Point
from swarm_route_msgs.action import NavigateSwarm
from swarm_route_msgs.msg import SwarmStatus

Result = NavigateSwarm.Result


@dataclass
class Goal:
    """A goal of the swarm: its target, its iteration limit and how it ends."""

    number: int
    target: Point
    limit: int                        # the most steps it may take [iterations]
    handle: object = None             # the action's goal handle; None for the scenario's goal
    start: int = 0                    # the lock-step iteration it starts from [iterations]
    done: Future = field(default_factory=Future)   # its NavigateSwarm.Result
    stop: Optional[str] = None        # why it is to end after the step in progress

    def describe(self) -> str:
        """Return e.g. ``goal 2 to (18, 3)`` (``the goal to (18, 3)`` before it starts)."""
        name = f'goal {self.number}' if self.number else 'the goal'
        return f'{name} to ({self.target[0]:g}, {self.target[1]:g})'


class GoalServing:
    """The action's callbacks, mixed into the coordinator node (its state is the node's)."""

    def goal_callback(self, request) -> GoalResponse:
        """Accept every goal: one the swarm cannot take ends at once, with the reason."""
        return GoalResponse.ACCEPT

    def accepted_callback(self, handle):
        """Start a goal now (IDLE), after the step in progress (preempting), or refuse it."""
        request = handle.request
        target = (float(request.target.x), float(request.target.y))
        goal = Goal(0, target, request.max_iterations or self.max_iterations, handle)
        self._accepted[bytes(handle.goal_id.uuid)] = goal
        # The action's execute callback runs once the goal has ended, and reports it: a
        # coroutine awaiting the end keeps rclpy's EventsExecutor resuming it without pause,
        # a core's worth of CPU for as long as the goal runs (the swarm's own steps got the
        # other core of two: 30 ms an iteration against 17 ms without the action).
        goal.done.add_done_callback(lambda _: handle.execute())
        refusal = self._refusal(target)
        if refusal is not None:
            self.get_logger().warning(f'refused a goal to ({request.target.x:g}, '
                                      f'{request.target.y:g}): {refusal}')
            goal.done.set_result(Result(outcome=Result.OUTCOME_REJECTED, reason=refusal))
        elif self.goal is None:
            self._start(goal)
        else:
            if self._next is not None:
                self._next.done.set_result(Result(
                    outcome=Result.OUTCOME_CANCELED,
                    reason=f'preempted by {goal.describe()} before it started'))
            self._next = goal
            self.goal.stop = f'preempted by {goal.describe()}'

    def cancel_callback(self, handle) -> CancelResponse:
        """End the running goal after the step in progress; a waiting one at once."""
        if self.goal is not None and self.goal.handle == handle:
            self.goal.stop = self.goal.stop or 'canceled by the client'
        elif self._next is not None and self._next.handle == handle:
            self._next.done.set_result(Result(outcome=Result.OUTCOME_CANCELED,
                                              reason='canceled by the client before it started'))
            self._next = None
        return CancelResponse.ACCEPT

    def execute_callback(self, handle):
        """Report the goal's end: called once it has ended (see :meth:`accepted_callback`)."""
        goal = self._accepted.pop(bytes(handle.goal_id.uuid))
        result = goal.done.result()
        if handle.is_cancel_requested and result.outcome == Result.OUTCOME_CANCELED:
            handle.canceled()
        elif result.outcome == Result.OUTCOME_COMPLETE:
            handle.succeed()
        else:
            handle.abort()
        return result

    def _refusal(self, target: Point) -> Optional[str]:
        """Return why the swarm cannot take a goal to ``target`` now (None: it can)."""
        world = self.params.world
        if not all(math.isfinite(v) for v in target):
            return f'malformed goal: the target ({target[0]}, {target[1]}) is not a finite point'
        if self.finished:
            return 'the swarm has ended'
        if self._reset is not None and self._reset.pending is not None:
            return 'a reset of the swarm (/swarm/reset) is under way'
        if self.phase == SwarmStatus.PHASE_WAITING:
            missing = [r for r in self.active if r not in self._pending]
            return ('the swarm has not gathered yet: waiting for '
                    + (f'robots {missing}' if missing else 'its status subscribers'))
        if not self.active:
            return 'no robot is left in the swarm'
        if not world.contains(target):
            return (f'the target ({target[0]:g}, {target[1]:g}) lies outside the world '
                    f'[0, {world.width:g}] x [0, {world.height:g}]')
        inside = first_containing(self.known.believed(self.iteration, world, False), target)
        if inside is not None:
            return (f'the target ({target[0]:g}, {target[1]:g}) lies inside known obstacle '
                    f'{inside.id} [{inside.min_x:g}, {inside.max_x:g}] x '
                    f'[{inside.min_y:g}, {inside.max_y:g}]')
        return None
