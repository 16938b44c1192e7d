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
Runs as episodes of one long-lived swarm: ``experiments --ros`` without a launch per run.

:class:`EpisodeSwarm` starts one serving swarm (processes, or one process) for a robot
count and runs scenario after scenario in it: each run is a reset
(``/swarm/reset`` with the run's scenario text and seed; every node resolves it and the
coordinator checks their digests; the first run too, as the world starts with the paper's
layout) and then the scenario's goal on ``/swarm/navigate``. The
monitor starts afresh with every episode, so each run's :class:`RunRecord` is what a swarm
started for that run alone records, and what the headless simulator computes.
"""

import time
from typing import List, Optional

import rclpy
from rclpy.signals import SignalHandlerOptions
from swarm_route_core.episode import broadcast_check_for, scenario_text
from swarm_route_core.result import RunRecord
from swarm_route_core.scenario import ResolvedScenario, UNICYCLE_BASE
from swarm_route_msgs.action import NavigateSwarm
from swarm_route_msgs.msg import SwarmStatus
from swarm_route_msgs.srv import Reset
from swarm_route_util.interfaces import RESET_SERVICE
from swarm_route_util.node_main import create_executor
from swarm_route_util.signals import DeferredInterrupt

from .goal_client import GoalClient
from .launcher import launch_nodes
from .monitor import RunMonitor
from .node_specs import Deadlines, swarm_nodes
from .processes import Child, prestart, stop_processes, use_discovery_profile
from .run_end import check_children, FINAL_GRACE_S, LaunchError

SPIN_S = 0.02   # the longest one turn of the loop blocks [s]


class EpisodeSwarm:
    """One serving swarm of one robot count; :meth:`run` makes one run of it an episode."""

    def __init__(self, first: ResolvedScenario, single_process: bool, log_dir: str,
                 deadlines: Optional[Deadlines] = None, domain_id: Optional[int] = None):
        """Start a swarm of ``first``'s robot count, its nodes' logs in ``log_dir``."""
        self.robots = first.scenario.robots
        self.deadlines = deadlines or Deadlines()
        self.episodes = 0
        nodes = swarm_nodes(first, '', self.deadlines, observers=1, serve=True)
        use_discovery_profile()
        if not single_process:
            prestart(nodes)   # its imports overlap this process's start below
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id,
                   signal_handler_options=SignalHandlerOptions.NO)
        self.interrupt = DeferredInterrupt().arm()
        self.executor = create_executor(self.context)
        self.children: List[Child] = []
        self.created: list = []
        s = first.scenario
        self.monitor = RunMonitor(self.robots, gate=True, check=broadcast_check_for(first),
                                  period_ns=(s.drive_limits.period_ns
                                             if s.base == UNICYCLE_BASE else 0),
                                  context=self.context)
        self.executor.add_node(self.monitor)
        self.goal = GoalClient(self.monitor)
        self.reset_client = self.monitor.create_client(Reset, RESET_SERVICE)
        try:
            self.created, self.children = launch_nodes(
                nodes, single_process, self.context, self.executor, log_dir, domain_id)
        except BaseException:
            self.close()
            raise

    def _spin_until(self, condition, what: str, timeout_s: float) -> None:
        deadline = time.monotonic() + timeout_s
        while not condition():
            if time.monotonic() > deadline:
                raise LaunchError(f'{what} did not come within {timeout_s:g} s')
            self.executor.spin_once(timeout_sec=SPIN_S)
            self.interrupt.check()
            if self.monitor.final is None:
                check_children(self.children, self.executor, self.monitor)

    def _idle(self) -> bool:
        phases = [phase for _, phase in self.monitor.statuses]
        return (SwarmStatus.PHASE_IDLE in phases
                and phases[-1] == SwarmStatus.PHASE_IDLE)

    def run(self, resolved: ResolvedScenario) -> RunRecord:
        """Run ``resolved`` as the swarm's next episode; return its record."""
        began = time.monotonic()
        if resolved.scenario.robots != self.robots:
            raise ValueError(f'a swarm of {self.robots} robots cannot run '
                             f'{resolved.scenario.robots}')
        # The first episode too: the world was started with the paper's layout of the seed.
        self._reset(resolved)
        self._spin_until(lambda: self._idle() and self.goal.ready(), 'the gathered swarm',
                         self.deadlines.startup_s)
        self.goal.send(resolved.scenario.target, resolved.scenario.max_iterations)
        limit = self.deadlines.step_s * (resolved.scenario.max_iterations + 2)
        self._spin_until(lambda: self.goal.done, 'the end of the goal', limit)
        if self.goal.result.outcome == NavigateSwarm.Result.OUTCOME_REJECTED:
            raise LaunchError(f'the coordinator refused the goal: {self.goal.result.reason}')
        self._spin_until(lambda: self.monitor.finished or (
            self.monitor.final_since is not None
            and time.monotonic() - self.monitor.final_since > FINAL_GRACE_S),
            'the last broadcasts', 2 * FINAL_GRACE_S)
        self.episodes += 1
        record = self.monitor.record(resolved, time.monotonic() - began)
        gap = self.monitor.gap_reason()
        if gap is not None:
            # A row from a route with a gap would differ from the headless one: a failure.
            raise LaunchError("the result has a gap the coordinator's history did not fill: "
                              f'{gap}')
        return record

    def _reset(self, resolved: ResolvedScenario) -> None:
        # The last episode's statuses end with IDLE: only then may the monitor start afresh.
        self._spin_until(lambda: self._idle() and self.reset_client.service_is_ready(),
                         'the idle swarm', self.deadlines.startup_s)
        idle = list(self.monitor.statuses)
        self.monitor.restart(broadcast_check_for(resolved))
        future = self.reset_client.call_async(Reset.Request(
            scenario=scenario_text(resolved.scenario), seed=resolved.scenario.seed))
        self._spin_until(future.done, f'the answer of {RESET_SERVICE}',
                         4 * self.deadlines.step_s)
        answer = future.result()
        if not answer.success:
            # Refused, the swarm stays IDLE and says nothing new: the next run's wait for
            # the idle swarm is answered by the statuses the monitor had.
            self.monitor.statuses[:0] = idle
            raise LaunchError(f'{RESET_SERVICE}: {answer.reason}')
        if answer.digest != resolved.digest():
            raise LaunchError(f'{RESET_SERVICE}: the swarm began scenario {answer.digest}, '
                              f'not {resolved.digest()}')

    def close(self) -> None:
        """Stop every node; leave nothing running."""
        try:
            stop_processes(self.children)
            self.goal.destroy()
            for node in self.created + [self.monitor]:
                self.executor.remove_node(node)
                node.destroy_node()
        finally:
            self.executor.shutdown()
            rclpy.try_shutdown(context=self.context)
            self.interrupt.disarm()
