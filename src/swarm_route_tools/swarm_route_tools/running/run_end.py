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
How a run ends: its errors, the checks of its node processes, the waits for its last word.

A run ends COMPLETE or FAILED by the coordinator's outcome, or by :class:`LaunchError` (a
node process that dies, a goal refused, no end in time) or :class:`RunInterrupted`
(Ctrl-C, SIGTERM); either error carries what the run gathered until then. The waits give
the outcome, the recorder's last drawing and the nodes' own exits a bounded time to arrive.
"""

import threading
import time
from typing import List, Optional

from swarm_route_core.result import import_result_modules, RunRecord
from swarm_route_core.scenario import ResolvedScenario
from swarm_route_util.node_main import FLUSH_TIMEOUT_S
from swarm_route_util.parameters import ParameterError
from swarm_route_util.signals import DeferredInterrupt

from .monitor import RunMonitor
from .processes import Child, exit_text

# After the outcome, how long the monitor may wait for the last broadcasts, and for the
# coordinator's history to fill what it lacks [s]. The wait ends once they are in; 2 s was
# too short at load 8, where a history answer of 380 states came later (tools/stress_runs).
FINAL_GRACE_S = 6.0
# How long the outcome may take to reach the monitor after the coordinator ended itself
# (exit 0: it has published the outcome, which is on its way) [s]. Each wait ends as soon as
# the outcome is in; on a loaded host this process can be seconds behind the swarm, with a
# backlog of broadcasts to take before the last status.
CLEAN_EXIT_GRACE_S = 15.0
# After the outcome, how long the robots and the coordinator may take to exit by themselves
# (they hear the final status, then wait up to node_main.FLUSH_TIMEOUT_S for their last
# messages to be acknowledged) before they are stopped like the world [s].
OWN_EXIT_GRACE_S = FLUSH_TIMEOUT_S + 1.0


def import_ahead() -> None:
    """
    Import the result's modules in a thread of their own while the swarm starts and runs.

    The result of a run that ends, or is interrupted, is then written without some 1 s of
    imports' CPU (several seconds at load 8, which pushed Ctrl-C's answer past 5 s). A run
    that ends first waits for them in its own import, as it would have imported them anyway.
    """
    threading.Thread(target=import_result_modules, name='result-imports', daemon=True).start()


class LaunchError(RuntimeError):
    """
    The swarm could not be started or lost an essential node.

    ``record`` holds what the run gathered until then (None if nothing), so that ``run
    --json`` writes a result on this way out too.
    """

    def __init__(self, message: str, record: Optional[RunRecord] = None):
        """Carry the message and the partial record."""
        super().__init__(message)
        self.record = record


class RunInterrupted(KeyboardInterrupt):
    """Ctrl-C or SIGTERM during a run; ``record`` holds what was gathered until then."""

    def __init__(self, record: Optional[RunRecord]):
        """Carry the partial record (None if the run had not started)."""
        super().__init__('interrupted')
        self.record = record


def interrupted_record(monitor: Optional[RunMonitor], resolved: ResolvedScenario,
                       began: float) -> Optional[RunRecord]:
    """Return what the monitor gathered until an interruption (None without a monitor)."""
    partial = None
    if monitor is not None:
        partial = monitor.record(resolved, time.monotonic() - began)
        partial.interrupted = True
    return partial


def keep_failed_record(error: LaunchError, monitor: Optional[RunMonitor],
                       resolved: ResolvedScenario, began: float) -> None:
    """Give ``error`` what the monitor gathered, FAILED for the error's reason (if none yet)."""
    if monitor is not None and error.record is None:
        error.record = monitor.record(resolved, time.monotonic() - began)
        error.record.complete = False
        error.record.reason = str(error)


def await_final_drawing(executor, recorder, record: RunRecord, active: List[int]) -> None:
    """Spin until the recorder holds the world's drawing of the final routes (bounded)."""
    routes = {r: record.routes[r] for r in active if r < len(record.routes)}
    deadline = time.monotonic() + FINAL_GRACE_S
    while not recorder.holds_final_drawing(routes) and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)


def await_own_exits(children: List[Child], executor, interrupt: DeferredInterrupt) -> None:
    """
    Spin until every child that ends with the run has exited by itself (bounded).

    Signalled at once, a robot could be stopped before the final status reached it, or the
    coordinator while its last status is still being delivered.
    """
    deadline = time.monotonic() + OWN_EXIT_GRACE_S
    while (any(c.spec.ends_with_run and c.process.poll() is None for c in children)
           and time.monotonic() < deadline):
        executor.spin_once(timeout_sec=0.05)
        interrupt.check()


def check_children(children: List[Child], executor, monitor: RunMonitor) -> None:
    """
    Raise if a node process has ended the run: LaunchError naming it, or ParameterError.

    Before the first step any exit ends the run; after it, a robot's exit does not (the
    swarm goes on without it), an essential node's does unless its outcome arrives in time.
    """
    for child in children:
        code = child.process.poll()
        if code is None:
            continue
        if code == 2:
            raise ParameterError(f'{child.spec.label} refused its parameters; see '
                                 f'{child.log_path}')
        if monitor.running_since is None:
            # Before the first step every node is needed: the coordinator would wait for
            # the dead one until its startup timeout.
            raise LaunchError(f'{child.spec.label} {exit_text(code)} during start-up, before '
                              f'the first step; see {child.log_path}')
        if child.spec.essential:
            # The coordinator ends itself after the outcome; give its last status the time
            # to arrive before calling the exit a crash. One killed by a signal announced
            # none: its crash is the run's end at once. Another essential node's death is
            # the coordinator's to announce (it notices within its liveliness lease).
            grace = CLEAN_EXIT_GRACE_S if code == 0 else FINAL_GRACE_S
            if code < 0 and child.spec.announces_outcome:
                grace = 0.0
            deadline = time.monotonic() + grace
            while monitor.final is None and time.monotonic() < deadline:
                executor.spin_once(timeout_sec=0.05)
            if monitor.final is not None:
                return
            raise LaunchError(f'{child.spec.label} {exit_text(code)} before the run '
                              f'ended; see {child.log_path}')
