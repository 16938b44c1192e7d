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
Starting the swarm: world, coordinator and N robots, as processes or in one process.

:func:`run_swarm` runs one goal and returns what the monitor recorded; :func:`serve_swarm`
keeps the swarm up, serving goals. The nodes are those of :func:`node_specs.swarm_nodes`,
started by :func:`launch_nodes`. Whatever happens (completion, failure, Ctrl-C, SIGTERM, a
crashed child), every process started here is stopped before they return.
"""

import os
import time
from typing import Callable, List, Optional, Tuple

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions
from swarm_route_core.result import RunRecord
from swarm_route_core.scenario import ResolvedScenario, UNICYCLE_BASE
from swarm_route_msgs.action import NavigateSwarm
from swarm_route_msgs.msg import SwarmStatus
from swarm_route_util.node_main import create_executor
from swarm_route_util.parameters import ParameterError
from swarm_route_util.signals import DeferredInterrupt

from .goal_client import GoalClient
from .live_view import open_live_view
from .monitor import RunMonitor, StatusWatcher
from .node_specs import create_nodes, Deadlines, Driving, IRSIM, NodeSpec, swarm_nodes
from .processes import (Child, exit_text, prestart, start_discovery_server, start_processes,
                        stop_processes, use_discovery_profile)
from .run_end import (await_final_drawing, await_own_exits, check_children, FINAL_GRACE_S,
                      import_ahead,
                      interrupted_record, keep_failed_record, LaunchError, RunInterrupted)
from .run_log import broadcast_check_for


def run_swarm(resolved: ResolvedScenario, scenario_file: str, single_process: bool,
              log_dir: str, deadlines: Optional[Deadlines] = None,
              domain_id: Optional[int] = None, record_dir: Optional[str] = None,
              discovery_server: bool = False, driving: Optional[Driving] = None,
              foxglove: Optional[Tuple[str, int]] = None, observers: int = 0) -> RunRecord:
    """
    Run the swarm until COMPLETE or FAILED and return what the monitor recorded.

    The swarm is served for one goal (``serve``, ``goals`` 1), the scenario's target, sent
    through ``/swarm/navigate`` once it is IDLE, and ends with it as before; its routes are
    exactly those of a swarm that runs its target by itself, and of the headless simulator.
    A node process that dies before the first step ends the run at once (LaunchError naming
    it and its signal).

    With ``record_dir``, a :class:`BagRecorder` in this process writes every swarm topic
    into a new bag there; it is closed on every way out, so the bag is readable after an
    interruption too. With ``foxglove`` ``(host, port)``, a :class:`LiveView` serves the run
    to the Foxglove app. Raises LaunchError if an essential node (world, coordinator) exits
    before the end, ParameterError if a node refuses its parameters, FoxgloveAddressError if
    the live view cannot listen on ``foxglove``. The coordinator waits for ``observers``
    more /swarm/status subscribers (a ``watch``) before the first step.
    """
    deadlines = deadlines or Deadlines()
    observers += 1 + (record_dir is not None)   # and the monitor (and recorder)
    nodes = swarm_nodes(resolved, scenario_file, deadlines, observers=observers, serve=True,
                        goals=1, driving=driving)
    use_discovery_profile()
    if not single_process:
        prestart(nodes)   # its imports overlap this process's start below
    import_ahead()   # and the result's too, done when it comes (after Ctrl-C as well)
    server = start_discovery_server(log_dir) if discovery_server else None
    began = time.monotonic()
    context = rclpy.Context()
    # No rclpy signal handlers: Ctrl-C and SIGTERM are deferred to the loop below, which
    # turns them into a KeyboardInterrupt at a safe point, so the finally stops the children.
    rclpy.init(context=context, domain_id=domain_id,
               signal_handler_options=SignalHandlerOptions.NO)
    interrupt = DeferredInterrupt().arm()
    # rclpy's EventsExecutor fails on the recorder's raw subscriptions ("SystemError: null
    # argument to internal routine" from spin_once), so a recording run uses the classic one.
    executor = create_executor(context) if record_dir is None else \
        SingleThreadedExecutor(context=context)
    children: List[Child] = []
    created = []
    monitor = None
    recorder = None
    goal = None
    views: list = []
    try:
        views = open_live_view(foxglove, resolved, context, executor)
        monitor = _run_monitor(resolved, driving, context)
        executor.add_node(monitor)
        if record_dir is not None:
            from .recorder import BagRecorder
            recorder = BagRecorder(record_dir, resolved, context=context)
            executor.add_node(recorder)
        created, children = launch_nodes(nodes, single_process, context, executor, log_dir,
                                         domain_id)
        if server is not None:
            children.append(server)   # essential: without it no node finds another
        goal = GoalClient(monitor)
        limit = began + deadlines.startup_s + deadlines.step_s * (
            resolved.scenario.max_iterations + 2)
        _run_goal(executor, interrupt, monitor, goal, children, resolved, began, limit)
        record = monitor.record(resolved, time.monotonic() - began)
        record.timing = monitor.timing(began)
        if recorder is not None:
            await_final_drawing(executor, recorder, record, monitor.final_active_robots)
        await_own_exits(children, executor, interrupt)
        interrupt.check()
        return record
    except KeyboardInterrupt:
        # Keep what was gathered: the caller writes it as a partial result.
        raise RunInterrupted(interrupted_record(monitor, resolved, began)) from None
    except LaunchError as error:
        keep_failed_record(error, monitor, resolved, began)
        raise
    finally:
        _close_run(executor, context, interrupt, children, server, goal,
                   created + views + ([monitor] if monitor else []), recorder)


def _run_monitor(resolved: ResolvedScenario, driving: Optional[Driving], context) -> RunMonitor:
    """Return the run's monitor: gated, checking broadcasts, sampling driven bases."""
    s = resolved.scenario
    return RunMonitor(s.robots, gate=True, check=broadcast_check_for(resolved),
                      period_ns=s.drive_limits.period_ns if s.base == UNICYCLE_BASE else 0,
                      simulator=(driving or Driving()).sim == IRSIM, context=context)


def _run_goal(executor, interrupt: DeferredInterrupt, monitor: RunMonitor, goal: GoalClient,
              children: List[Child], resolved: ResolvedScenario, began: float,
              limit: float) -> None:
    """
    Spin until the monitor has the run's end; send the target once the swarm is IDLE.

    Raises LaunchError when the run outlives ``limit`` (a ``time.monotonic()`` time), the
    coordinator refuses the goal, or a node process ends the run (:func:`check_children`).
    """
    sent = False
    while not monitor.finished:
        executor.spin_once(timeout_sec=0.05)
        interrupt.check()
        now = time.monotonic()
        if monitor.final_since is not None and now - monitor.final_since > FINAL_GRACE_S:
            break
        if now > limit:
            raise LaunchError(f'the run did not end within {limit - began:.0f} s')
        if not sent and _idle(monitor) and goal.ready():
            goal.send(resolved.scenario.target)
            sent = True
        if goal.done and goal.result.outcome == NavigateSwarm.Result.OUTCOME_REJECTED:
            raise LaunchError(f'the coordinator refused the goal: {goal.result.reason}')
        if monitor.final is None:
            check_children(children, executor, monitor)


def _close_run(executor, context, interrupt: DeferredInterrupt, children: List[Child],
               server: Optional[Child], goal: Optional[GoalClient], nodes: list,
               recorder) -> None:
    """Stop the children, destroy the goal client and ``nodes``, finish the recording."""
    try:
        stop_processes(children + ([server] if server and server not in children else []))
        if server is not None:
            os.environ.pop('ROS_DISCOVERY_SERVER', None)
        if goal is not None:
            goal.destroy()
        for node in nodes:
            executor.remove_node(node)
            node.destroy_node()
        if recorder is not None:
            # Take what the stopped nodes sent before they went, then finish the file.
            executor.remove_node(recorder)
            recorder.drain()
    finally:
        if recorder is not None:
            recorder.close()
            recorder.destroy_node()
        executor.shutdown()
        rclpy.try_shutdown(context=context)
        interrupt.disarm()


def launch_nodes(nodes: List[NodeSpec], single_process: bool, context, executor,
                 log_dir: str, domain_id: Optional[int]):
    """Start ``nodes`` here on ``executor`` or as processes; return (created, children)."""
    if not single_process:
        return [], start_processes(nodes, log_dir, domain_id)
    created = create_nodes(nodes, context)
    for node in created:
        executor.add_node(node)
    return created, []


def serve_swarm(resolved: ResolvedScenario, scenario_file: str, single_process: bool,
                log_dir: str, deadlines: Optional[Deadlines] = None,
                domain_id: Optional[int] = None, discovery_server: bool = False,
                say: Callable[[str], None] = print, driver=None,
                driving: Optional[Driving] = None,
                foxglove: Optional[Tuple[str, int]] = None) -> int:
    """
    Keep the swarm up, serving ``/swarm/navigate``, until Ctrl-C or SIGTERM; return 0.

    ``say`` gets one line at every change of phase or goal (IDLE, a goal running, its
    outcome) and for every robot process that ends. A ``driver`` (the soak benchmark) is
    given ``start(watcher, children)`` once the nodes are started, ``tick()`` on every turn
    of the loop (serving ends when it returns True) and ``stop()`` on the way out. Raises
    LaunchError if an essential node exits or the swarm cannot gather (the coordinator gives
    up after the startup timeout), ParameterError if a node refuses its parameters. With
    ``foxglove`` ``(host, port)``, a :class:`LiveView` serves the swarm to the Foxglove app
    (FoxgloveAddressError if it cannot listen there).
    """
    nodes = swarm_nodes(resolved, scenario_file, deadlines or Deadlines(), serve=True,
                        driving=driving)
    use_discovery_profile()
    if not single_process:
        prestart(nodes)
    server = start_discovery_server(log_dir) if discovery_server else None
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain_id,
               signal_handler_options=SignalHandlerOptions.NO)
    interrupt = DeferredInterrupt().arm()
    executor = create_executor(context)
    watcher = StatusWatcher(say, context=context)
    executor.add_node(watcher)
    created: list = []
    views: list = []
    children: List[Child] = [server] if server is not None else []
    try:
        views = open_live_view(foxglove, resolved, context, executor)
        created, started = launch_nodes(nodes, single_process, context, executor, log_dir,
                                        domain_id)
        children += started
        if driver is not None:
            driver.start(watcher, children)
        ended = set()
        while driver is None or not driver.tick():
            executor.spin_once(timeout_sec=0.05 if driver else 0.1)
            interrupt.check()
            if watcher.failed is not None:
                raise LaunchError(f'the swarm could not gather: {watcher.failed}')
            for child in children:
                code = child.process.poll()
                if code is None or child.spec.label in ended:
                    continue
                if code == 2:
                    raise ParameterError(f'{child.spec.label} refused its parameters; see '
                                         f'{child.log_path}')
                if child.spec.essential:
                    raise LaunchError(f'{child.spec.label} {exit_text(code)}; see '
                                      f'{child.log_path}')
                ended.add(child.spec.label)
                say(f'{child.spec.label} {exit_text(code)}; the swarm goes on without it '
                    f'(see {child.log_path})')
        return 0
    except KeyboardInterrupt:
        return 0
    finally:
        try:
            stop_processes(children)
            if server is not None:
                os.environ.pop('ROS_DISCOVERY_SERVER', None)
            if driver is not None:
                driver.stop()
            for node in created + views + [watcher]:
                executor.remove_node(node)
                node.destroy_node()
        finally:
            executor.shutdown()
            rclpy.try_shutdown(context=context)
            interrupt.disarm()


def _idle(monitor: RunMonitor) -> bool:
    """Return True once the monitor has seen the gathered swarm IDLE."""
    return any(phase == SwarmStatus.PHASE_IDLE for _, phase in monitor.statuses)
