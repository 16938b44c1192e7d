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

:func:`swarm_nodes` says which nodes a scenario needs and with which parameters; the same
description starts them as ``ros2 run``-style processes or as nodes on one executor.
Whatever happens (completion, failure, Ctrl-C, SIGTERM, a crashed child), every process
started here is stopped before :func:`run_swarm` returns.
"""

from dataclasses import dataclass
import os
import shutil
import signal
import subprocess
import time
from typing import Any, Callable, Dict, List, Optional

from ament_index_python.packages import get_package_prefix, get_package_share_directory
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions
from swarm_route_core.result import RunRecord
from swarm_route_core.scenario import ResolvedScenario, UNICYCLE_BASE
from swarm_route_msgs.action import NavigateSwarm
from swarm_route_msgs.msg import SwarmStatus
from swarm_route_robot.robot_node import SENSE_RETRIES
from swarm_route_util.interfaces import robot_namespace
from swarm_route_util.node_main import create_executor, FLUSH_TIMEOUT_S
from swarm_route_util.parameters import ParameterError
from swarm_route_util.signals import DeferredInterrupt

from .goal_client import GoalClient
from .monitor import RunMonitor, StatusWatcher
from .run_log import broadcast_check_for

# After the outcome, how long the monitor may wait for the last broadcasts [s].
FINAL_GRACE_S = 2.0
# How long the outcome may take to reach the monitor after the coordinator ended itself
# (exit 0: it has published the outcome, which is on its way) [s]. Each wait ends as soon as
# the outcome is in; on a loaded host this process can be seconds behind the swarm, with a
# backlog of broadcasts to take before the last status.
CLEAN_EXIT_GRACE_S = 15.0
# SIGTERM, then SIGKILL: each gets this long to end a child [s].
STOP_GRACE_S = 2.0
# After the outcome, how long the robots and the coordinator may take to exit by themselves
# (they hear the final status, then wait up to node_main.FLUSH_TIMEOUT_S for their last
# messages to be acknowledged) before they are stopped like the world [s].
OWN_EXIT_GRACE_S = FLUSH_TIMEOUT_S + 1.0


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


@dataclass
class NodeSpec:
    """One node of the swarm: where its executable is and how it is configured."""

    package: str
    executable: str
    label: str
    parameters: Dict[str, Any]
    namespace: Optional[str] = None
    essential: bool = True   # the run cannot go on without it
    ends_with_run: bool = True   # exits by itself once the run is COMPLETE or FAILED

    def command(self) -> List[str]:
        """Return the command line ``ros2 run`` would execute for this node."""
        path = os.path.join(get_package_prefix(self.package), 'lib', self.package,
                            self.executable)
        args = [path, '--ros-args']
        if self.namespace:
            args += ['-r', f'__ns:=/{self.namespace}']
        for name, value in self.parameters.items():
            args += ['-p', f'{name}:={_param_text(value)}']
        return args


def _param_text(value: Any) -> str:
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, (list, tuple)):
        return '[' + ', '.join(_param_text(v) for v in value) + ']'
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, str):
        return value if value else "''"
    return str(value)


@dataclass
class Deadlines:
    """Timeouts of a run [s]."""

    startup_s: float = 60.0
    step_s: float = 5.0

    def __post_init__(self):
        """Store seconds as floats: the nodes declare them as double parameters."""
        self.startup_s, self.step_s = float(self.startup_s), float(self.step_s)


@dataclass(frozen=True)
class Driving:
    """How driven bases are commanded (docs/driving.md): ``run --drive-mode`` and friends."""

    mode: str = 'velocity'           # velocity (cmd_vel) or goal (goal_pose)
    cmd_vel_stamped: bool = True     # TwistStamped, or plain Twist for older bases
    real_time_factor: float = 0.0    # the stand-in: 0 lock-step, else this x real time


def swarm_nodes(resolved: ResolvedScenario, scenario_file: str,
                deadlines: Optional[Deadlines] = None, observers: int = 0,
                serve: bool = False, goals: int = 0,
                driving: Optional[Driving] = None) -> List[NodeSpec]:
    """
    Return the world, the coordinator, every robot (and the stand-in bases) for ``resolved``.

    A scenario on ``base: unicycle`` gets the stand-in ``bases`` node, and its robots follow
    its ``/clock`` (``use_sim_time``); ``base: external`` starts no base: the robots drive
    whatever serves their ``cmd_vel`` / ``goal_pose`` and publishes their ``odom``.

    ``observers`` is the number of monitors the coordinator waits for before the first step.
    With ``serve`` the coordinator keeps the swarm up and serves ``/swarm/navigate`` (until
    ``goals`` goals have ended, if not 0); without, it runs the scenario's target once and
    the swarm exits. A scenario of another reading than the default (:mod:`choices`) raises
    ParameterError: the nodes run the default reading only.
    """
    s = resolved.scenario
    if not s.is_default_reading:
        # The nodes take no reading parameters: refuse rather than run another method.
        raise ParameterError(f'{s.source}: reading: the open choices other than the defaults '
                             f'run headless only (got {s.reading!r}); use simulate or '
                             'experiments without --ros')
    deadlines = deadlines or Deadlines()
    # The method the robots run and the coordinator judges their broadcasts by.
    rules = {
        'target': list(s.target), 'world_size': [s.width, s.height],
        'sensor_range': s.sensor_range, 'inertia': s.inertia,
        'correction_factor': s.correction_factor, 'velocity_clamp': s.velocity_clamp,
        'drift_enabled': s.drift_enabled, 'drift_angle_deg': s.drift_angle_deg,
        'swept_check': s.swept_check, 'drift_fallback': s.drift_fallback,
        'robot_radius': s.robot_radius, 'convergence': s.convergence,
        'stagnation_escape': s.stagnation_escape, 'target_attraction': s.target_attraction,
        'robot_count': s.robots, 'scenario_digest': resolved.digest(), 'base': s.base}
    driving = driving or Driving()
    if s.is_driven:
        rules.update({f'drive.{key}': float(value) for key, value in s.drive_options.items()})
    starts = [float(v) for start in resolved.starts for v in start]
    nodes = [
        NodeSpec('swarm_route_world', 'world', 'world', {
            'scenario_file': os.path.abspath(scenario_file) if scenario_file else '',
            'seed': s.seed, 'robots': s.robots}, ends_with_run=False),
        NodeSpec('swarm_route_coordinator', 'coordinator', 'coordinator', {
            **rules, 'max_iterations': s.max_iterations,
            'robot_starts': starts,
            'startup_timeout_s': deadlines.startup_s, 'step_deadline_s': deadlines.step_s,
            'observers': observers, 'serve': serve, 'goals': goals}),
    ]
    for robot, start in enumerate(resolved.starts):
        nodes.append(NodeSpec('swarm_route_robot', 'robot', f'robot_{robot}', {
            **rules, 'robot_id': robot, 'start': list(start), 'seed': s.seed,
            'predict_motion': s.predict_motion,
            'startup_timeout_s': deadlines.startup_s,
            # A robot that cannot sense gives up (and says why) before its step is late.
            'sense_timeout_s': deadlines.step_s / (SENSE_RETRIES + 2),
            # The coordinator may wait a whole step deadline before its next status.
            'coordinator_timeout_s': 2.0 * deadlines.step_s + 1.0,
            **({} if not s.is_driven else {
                'drive_mode': driving.mode, 'cmd_vel_stamped': driving.cmd_vel_stamped,
                # A base that stops reporting is named before its step is late.
                'odom_timeout_s': 0.6 * deadlines.step_s,
                'use_sim_time': s.base == UNICYCLE_BASE})},
            robot_namespace(robot), essential=False))
    if s.base == UNICYCLE_BASE:
        nodes.append(NodeSpec('swarm_route_world', 'bases', 'bases', {
            'robot_count': s.robots, 'robot_starts': starts, 'sensor_range': s.sensor_range,
            'base': s.base, **{k: v for k, v in rules.items() if k.startswith('drive.')},
            'real_time_factor': float(driving.real_time_factor),
            'cmd_vel_stamped': driving.cmd_vel_stamped}, ends_with_run=False))
    return nodes


def _die_with_parent(command: List[str]) -> List[str]:
    """Prefix ``command`` so the child gets SIGTERM if this process dies, even by SIGKILL."""
    setpriv = shutil.which('setpriv')
    return [setpriv, '--pdeathsig', 'TERM', '--'] + command if setpriv else command


@dataclass
class Child:
    """A started node process and its log file."""

    spec: NodeSpec
    process: subprocess.Popen
    log_path: str


def start_processes(nodes: List[NodeSpec], log_dir: str,
                    domain_id: Optional[int] = None) -> List[Child]:
    """
    Start every node as its own process, its output in ``log_dir/<label>.log``.

    With ``domain_id``, the processes join that ROS domain whatever ``ROS_DOMAIN_ID`` this
    process has (the caller's own participants are on it), else they inherit the variable.
    """
    os.makedirs(log_dir, exist_ok=True)
    # Without -O, every field assignment of a generated message runs an import and a type
    # check: deserialising one RobotState costs 76 us, 23 us with it (./swarm-route bench).
    # The nodes have no asserts; the tests run them in-process without -O.
    environment = dict(os.environ, PYTHONOPTIMIZE='1')
    if domain_id is not None:
        environment['ROS_DOMAIN_ID'] = str(domain_id)
    children = []
    try:
        for spec in nodes:
            log_path = os.path.join(log_dir, f'{spec.label}.log')
            with open(log_path, 'wb') as log:
                process = subprocess.Popen(
                    _die_with_parent(spec.command()), stdin=subprocess.DEVNULL, stdout=log,
                    stderr=subprocess.STDOUT, start_new_session=True, env=environment)
            children.append(Child(spec, process, log_path))
    except BaseException:
        stop_processes(children)
        raise
    return children


def stop_processes(children: List[Child]) -> None:
    """
    Stop every child still running: SIGTERM, then SIGKILL.

    A node handles SIGTERM like Ctrl-C (``node_main.run_node``); one still starting, before
    its handlers are installed, just ends, where SIGINT would raise KeyboardInterrupt in the
    middle of its imports and print a traceback.
    """
    for sig in (signal.SIGTERM, signal.SIGKILL):
        alive = [c for c in children if c.process.poll() is None]
        if not alive:
            return
        for child in alive:
            try:
                child.process.send_signal(sig)
            except ProcessLookupError:
                pass
        deadline = time.monotonic() + STOP_GRACE_S
        for child in alive:
            try:
                child.process.wait(max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                pass


def create_nodes(nodes: List[NodeSpec], context) -> list:
    """Create every node in this process, bound to ``context``."""
    from swarm_route_coordinator.coordinator_node import CoordinatorNode
    from swarm_route_robot.robot_node import RobotNode
    from swarm_route_world.bases_node import BasesNode
    from swarm_route_world.world_node import WorldNode
    classes = {'world': WorldNode, 'coordinator': CoordinatorNode, 'robot': RobotNode,
               'bases': BasesNode}
    created = []
    for spec in nodes:
        overrides = [Parameter(name, value=value) for name, value in spec.parameters.items()]
        created.append(classes[spec.executable](
            context=context, namespace=spec.namespace, parameter_overrides=overrides))
    return created


PROFILES_VARIABLES = ('FASTRTPS_DEFAULT_PROFILES_FILE', 'FASTDDS_DEFAULT_PROFILES_FILE')


def use_discovery_profile() -> None:
    """
    Point Fast DDS at the swarm's discovery profile unless the user chose a profile.

    Set in this process's environment before its first participant, so that both this
    process and every node process it starts announce themselves quickly.
    """
    if any(os.environ.get(name) for name in PROFILES_VARIABLES):
        return
    path = os.path.join(get_package_share_directory('swarm_route_tools'), 'config',
                        'fastdds_discovery.xml')
    for name in PROFILES_VARIABLES:
        os.environ[name] = path


def start_discovery_server(log_dir: str) -> Child:
    """
    Start a Fast DDS discovery server on a free local port; point this process at it.

    Sets ``ROS_DISCOVERY_SERVER`` in this process's environment, so that the monitor and
    every node process started afterwards are its clients.
    """
    from .discovery import free_udp_port, server_command, server_variable
    os.makedirs(log_dir or '.', exist_ok=True)
    port = free_udp_port()
    log_path = os.path.join(log_dir, 'discovery_server.log')
    with open(log_path, 'wb') as log:
        process = subprocess.Popen(
            _die_with_parent(server_command('127.0.0.1', port)), stdin=subprocess.DEVNULL,
            stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    os.environ['ROS_DISCOVERY_SERVER'] = server_variable('127.0.0.1', port)
    return Child(NodeSpec('fastdds', 'fast-discovery-server', 'discovery_server', {},
                          ends_with_run=False), process, log_path)


def run_swarm(resolved: ResolvedScenario, scenario_file: str, single_process: bool,
              log_dir: str, deadlines: Optional[Deadlines] = None,
              domain_id: Optional[int] = None, record_dir: Optional[str] = None,
              discovery_server: bool = False, driving: Optional[Driving] = None) -> RunRecord:
    """
    Run the swarm until COMPLETE or FAILED and return what the monitor recorded.

    The swarm is served for one goal (``serve``, ``goals`` 1), the scenario's target, sent
    through ``/swarm/navigate`` once it is IDLE, and ends with it as before; its routes are
    exactly those of a swarm that runs its target by itself, and of the headless simulator.
    A node process that dies before the first step ends the run at once (LaunchError naming
    it and its signal).

    With ``record_dir``, a :class:`BagRecorder` in this process writes every swarm topic
    into a new bag there; it is closed on every way out, so the bag is readable after an
    interruption too. Raises LaunchError if an essential node (world, coordinator) exits
    before the end, ParameterError if a node refuses its parameters.
    """
    deadlines = deadlines or Deadlines()
    # The coordinator waits for these /swarm/status subscribers: the monitor (and recorder).
    observers = 1 + (record_dir is not None)
    nodes = swarm_nodes(resolved, scenario_file, deadlines, observers=observers, serve=True,
                        goals=1, driving=driving)
    s = resolved.scenario
    use_discovery_profile()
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
    try:
        monitor = RunMonitor(s.robots, gate=True, check=broadcast_check_for(resolved),
                             period_ns=(s.drive_limits.period_ns if s.base == UNICYCLE_BASE
                                        else 0),
                             context=context)
        executor.add_node(monitor)
        if record_dir is not None:
            from .recorder import BagRecorder
            recorder = BagRecorder(record_dir, resolved, context=context)
            executor.add_node(recorder)
        created, children = _launch(nodes, single_process, context, executor, log_dir,
                                    domain_id)
        if server is not None:
            children.append(server)   # essential: without it no node finds another
        goal = GoalClient(monitor)
        limit = began + deadlines.startup_s + deadlines.step_s * (
            resolved.scenario.max_iterations + 2)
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
                _check_children(children, executor, monitor)
        record = monitor.record(resolved, time.monotonic() - began)
        record.timing = monitor.timing(began)
        if recorder is not None:
            _await_final_drawing(executor, recorder, record, monitor.final_active_robots)
        _await_own_exits(children, executor, interrupt)
        interrupt.check()
        return record
    except KeyboardInterrupt:
        # Keep what was gathered: the caller writes it as a partial result.
        partial = None
        if monitor is not None:
            partial = monitor.record(resolved, time.monotonic() - began)
            partial.interrupted = True
        raise RunInterrupted(partial) from None
    except LaunchError as error:
        if monitor is not None and error.record is None:
            error.record = monitor.record(resolved, time.monotonic() - began)
            error.record.complete = False
            error.record.reason = str(error)
        raise
    finally:
        try:
            stop_processes(children + ([server] if server and server not in children else []))
            if server is not None:
                os.environ.pop('ROS_DISCOVERY_SERVER', None)
            if goal is not None:
                goal.destroy()
            for node in created + ([monitor] if monitor else []):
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


def _launch(nodes: List[NodeSpec], single_process: bool, context, executor,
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
                driving: Optional[Driving] = None) -> int:
    """
    Keep the swarm up, serving ``/swarm/navigate``, until Ctrl-C or SIGTERM; return 0.

    ``say`` gets one line at every change of phase or goal (IDLE, a goal running, its
    outcome) and for every robot process that ends. A ``driver`` (the soak benchmark) is
    given ``start(watcher, children)`` once the nodes are started, ``tick()`` on every turn
    of the loop (serving ends when it returns True) and ``stop()`` on the way out. Raises
    LaunchError if an essential node exits or the swarm cannot gather (the coordinator gives
    up after the startup timeout), ParameterError if a node refuses its parameters.
    """
    nodes = swarm_nodes(resolved, scenario_file, deadlines or Deadlines(), serve=True,
                        driving=driving)
    use_discovery_profile()
    server = start_discovery_server(log_dir) if discovery_server else None
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain_id,
               signal_handler_options=SignalHandlerOptions.NO)
    interrupt = DeferredInterrupt().arm()
    executor = create_executor(context)
    watcher = StatusWatcher(say, context=context)
    executor.add_node(watcher)
    created: list = []
    children: List[Child] = [server] if server is not None else []
    try:
        created, started = _launch(nodes, single_process, context, executor, log_dir,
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
            for node in created + [watcher]:
                executor.remove_node(node)
                node.destroy_node()
        finally:
            executor.shutdown()
            rclpy.try_shutdown(context=context)
            interrupt.disarm()


def _await_final_drawing(executor, recorder, record: RunRecord, active: List[int]) -> None:
    """Spin until the recorder holds the world's drawing of the final routes (bounded)."""
    routes = {r: record.routes[r] for r in active if r < len(record.routes)}
    deadline = time.monotonic() + FINAL_GRACE_S
    while not recorder.holds_final_drawing(routes) and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)


def _idle(monitor: RunMonitor) -> bool:
    """Return True once the monitor has seen the gathered swarm IDLE."""
    return any(phase == SwarmStatus.PHASE_IDLE for _, phase in monitor.statuses)


def exit_text(code: int) -> str:
    """Return how a process ended: ``exited with status -9 (SIGKILL)``, ``... status 1``."""
    if code < 0:
        try:
            return f'exited with status {code} ({signal.Signals(-code).name})'
        except ValueError:
            return f'exited with status {code} (signal {-code})'
    return f'exited with status {code}'


def _await_own_exits(children: List[Child], executor, interrupt: DeferredInterrupt) -> None:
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


def _check_children(children: List[Child], executor, monitor: RunMonitor) -> None:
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
            # to arrive before calling the exit a crash.
            deadline = time.monotonic() + (CLEAN_EXIT_GRACE_S if code == 0 else FINAL_GRACE_S)
            while monitor.final is None and time.monotonic() < deadline:
                executor.spin_once(timeout_sec=0.05)
            if monitor.final is not None:
                return
            raise LaunchError(f'{child.spec.label} {exit_text(code)} before the run '
                              f'ended; see {child.log_path}')
