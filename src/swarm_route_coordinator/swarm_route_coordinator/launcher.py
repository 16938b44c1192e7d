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
from typing import Any, Dict, List, Optional

from ament_index_python.packages import get_package_prefix, get_package_share_directory
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions
from swarm_route_world.interfaces import robot_namespace
from swarm_route_world.parameters import ParameterError
from swarm_route_world.scenario import ResolvedScenario

from .monitor import RunMonitor
from .result import RunRecord

# After the outcome, how long the monitor may wait for the last broadcasts [s].
FINAL_GRACE_S = 2.0
# Ctrl-C, then SIGTERM, then SIGKILL: each gets this long to end a child [s].
STOP_GRACE_S = 3.0


class LaunchError(RuntimeError):
    """The swarm could not be started or lost an essential node."""


@dataclass
class NodeSpec:
    """One node of the swarm: where its executable is and how it is configured."""

    package: str
    executable: str
    label: str
    parameters: Dict[str, Any]
    namespace: Optional[str] = None
    essential: bool = True   # the run cannot go on without it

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


def swarm_nodes(resolved: ResolvedScenario, scenario_file: str,
                deadlines: Optional[Deadlines] = None, observers: int = 0) -> List[NodeSpec]:
    """
    Return the world, the coordinator and every robot configured for ``resolved``.

    ``observers`` is the number of monitors the coordinator waits for before the first step.
    """
    s = resolved.scenario
    deadlines = deadlines or Deadlines()
    nodes = [
        NodeSpec('swarm_route_world', 'world', 'world', {
            'scenario_file': os.path.abspath(scenario_file) if scenario_file else '',
            'seed': s.seed, 'robots': s.robots}),
        NodeSpec('swarm_route_coordinator', 'coordinator', 'coordinator', {
            'robot_count': s.robots, 'completion_radius': s.completion_radius,
            'max_iterations': s.max_iterations, 'startup_timeout_s': deadlines.startup_s,
            'step_deadline_s': deadlines.step_s, 'observers': observers}),
    ]
    for robot, start in enumerate(resolved.starts):
        nodes.append(NodeSpec('swarm_route_robot', 'robot', f'robot_{robot}', {
            'robot_id': robot, 'start': list(start), 'target': list(s.target),
            'world_size': [s.width, s.height], 'sensor_range': s.sensor_range,
            'inertia': s.inertia, 'correction_factor': s.correction_factor,
            'velocity_clamp': s.velocity_clamp, 'drift_enabled': s.drift_enabled,
            'drift_angle_deg': s.drift_angle_deg, 'seed': s.seed,
            'startup_timeout_s': deadlines.startup_s}, robot_namespace(robot), essential=False))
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


def start_processes(nodes: List[NodeSpec], log_dir: str) -> List[Child]:
    """Start every node as its own process, its output in ``log_dir/<label>.log``."""
    os.makedirs(log_dir, exist_ok=True)
    children = []
    try:
        for spec in nodes:
            log_path = os.path.join(log_dir, f'{spec.label}.log')
            with open(log_path, 'wb') as log:
                process = subprocess.Popen(
                    _die_with_parent(spec.command()), stdin=subprocess.DEVNULL, stdout=log,
                    stderr=subprocess.STDOUT, start_new_session=True)
            children.append(Child(spec, process, log_path))
    except BaseException:
        stop_processes(children)
        raise
    return children


def stop_processes(children: List[Child]) -> None:
    """Stop every child still running: SIGINT, then SIGTERM, then SIGKILL."""
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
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
    from swarm_route_world.world_node import WorldNode
    classes = {'world': WorldNode, 'coordinator': CoordinatorNode, 'robot': RobotNode}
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
    path = os.path.join(get_package_share_directory('swarm_route_world'), 'config',
                        'fastdds_discovery.xml')
    for name in PROFILES_VARIABLES:
        os.environ[name] = path


def run_swarm(resolved: ResolvedScenario, scenario_file: str, single_process: bool,
              log_dir: str, deadlines: Optional[Deadlines] = None,
              domain_id: Optional[int] = None) -> RunRecord:
    """
    Run the swarm until COMPLETE or FAILED and return what the monitor recorded.

    Raises LaunchError if an essential node (world, coordinator) exits before the end,
    ParameterError if a node refuses its parameters.
    """
    deadlines = deadlines or Deadlines()
    nodes = swarm_nodes(resolved, scenario_file, deadlines, observers=1)
    use_discovery_profile()
    began = time.monotonic()
    context = rclpy.Context()
    # Ctrl-C stays a KeyboardInterrupt here, so the finally below stops the children.
    rclpy.init(context=context, domain_id=domain_id,
               signal_handler_options=SignalHandlerOptions.NO)
    executor = SingleThreadedExecutor(context=context)
    children: List[Child] = []
    created = []
    monitor = None
    try:
        monitor = RunMonitor(resolved.scenario.robots, context=context)
        executor.add_node(monitor)
        if single_process:
            created = create_nodes(nodes, context)
            for node in created:
                executor.add_node(node)
        else:
            children = start_processes(nodes, log_dir)
        limit = began + deadlines.startup_s + deadlines.step_s * (
            resolved.scenario.max_iterations + 2)
        while not monitor.finished:
            executor.spin_once(timeout_sec=0.05)
            now = time.monotonic()
            if monitor.final_since is not None and now - monitor.final_since > FINAL_GRACE_S:
                break
            if now > limit:
                raise LaunchError(f'the run did not end within {limit - began:.0f} s')
            if monitor.final is None:
                _check_children(children, executor, monitor)
        record = monitor.record(resolved, time.monotonic() - began)
        record.timing = _timing(monitor, began)
        return record
    finally:
        stop_processes(children)
        for node in created + ([monitor] if monitor else []):
            executor.remove_node(node)
            node.destroy_node()
        executor.shutdown()
        rclpy.try_shutdown(context=context)


def _check_children(children: List[Child], executor, monitor: RunMonitor) -> None:
    for child in children:
        code = child.process.poll()
        if code is not None and child.spec.essential:
            # The coordinator ends itself after the outcome; give its last status the time
            # to arrive before calling the exit a crash.
            deadline = time.monotonic() + FINAL_GRACE_S
            while monitor.final is None and time.monotonic() < deadline:
                executor.spin_once(timeout_sec=0.05)
            if monitor.final is not None:
                return
            raise LaunchError(f'{child.spec.label} exited with status {code} before the run '
                              f'ended; see {child.log_path}')
        if code == 2:
            raise ParameterError(f'{child.spec.label} refused its parameters; see '
                                 f'{child.log_path}')


def _timing(monitor: RunMonitor, began: float) -> Dict[str, float]:
    if monitor.running_since is None or monitor.final_since is None:
        return {}
    iterations = max(monitor.final.iteration, 1)
    loop = monitor.final_since - monitor.running_since
    return {'startup_s': monitor.running_since - began, 'iterations_s': loop,
            'per_iteration_s': loop / iterations}
