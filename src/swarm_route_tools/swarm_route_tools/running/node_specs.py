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
The nodes a swarm needs, with their parameters: started as processes or created here.

:func:`swarm_nodes` says which nodes a scenario needs (world, coordinator, every robot, the
stand-in bases) and with which parameters; the same :class:`NodeSpec` gives the command line
``ros2 run`` would execute (:meth:`NodeSpec.command`) or, by :func:`create_nodes`, the node
itself on an executor of this process.
"""

from dataclasses import dataclass
import os
from typing import Any, Dict, List, Optional

from ament_index_python.packages import get_package_prefix
from rclpy.parameter import Parameter
from swarm_route_core.drive.follower import driven_step_deadline
from swarm_route_core.scenario import IDEAL_BASE, ResolvedScenario, SCAN, UNICYCLE_BASE
from swarm_route_robot.robot_node import SENSE_RETRIES
from swarm_route_util.interfaces import robot_namespace
from swarm_route_util.parameters import ParameterError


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
    announces_outcome: bool = False   # publishes the run's outcome (the coordinator)
    stop_grace_s: float = 0.0    # time it needs after SIGTERM beyond the usual [s]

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


# What plays the unicycle bases: the stand-in (bases node) or IR-SIM (the irsim bridge).
STAND_IN, IRSIM = 'stand-in', 'irsim'
SIMS = (STAND_IN, IRSIM)
# How long the IR-SIM bridge may take to write its drawing once stopped [s].
RENDER_STOP_GRACE_S = 120.0


@dataclass(frozen=True)
class Driving:
    """How driven bases are commanded (docs/driving.md): ``run --drive-mode`` and friends."""

    mode: str = 'velocity'           # velocity (cmd_vel) or goal (goal_pose)
    cmd_vel_stamped: bool = True     # TwistStamped, or plain Twist for older bases
    real_time_factor: float = 0.0    # the stand-in: 0 lock-step, else this x real time
    sim: str = STAND_IN              # what plays the unicycle bases: one of SIMS
    render_file: str = ''            # the IR-SIM bridge: its drawing of the run (a GIF)


def swarm_nodes(resolved: ResolvedScenario, scenario_file: str,
                deadlines: Optional[Deadlines] = None, observers: int = 0,
                serve: bool = False, goals: int = 0,
                driving: Optional[Driving] = None) -> List[NodeSpec]:
    """
    Return the world, the coordinator, every robot (and the stand-in bases) for ``resolved``.

    A scenario on ``base: unicycle`` gets the stand-in ``bases`` node (or, with
    ``driving.sim`` irsim, the IR-SIM bridge ``irsim`` in its place), and its robots follow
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
    driving = driving or Driving()
    if s.sensing == SCAN and s.base == UNICYCLE_BASE and driving.real_time_factor > 0:
        raise ParameterError(f'{s.source}: sensing: scan on driven bases runs in lock-step '
                             f'only (got --real-time {driving.real_time_factor:g})')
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
    if s.is_driven:
        rules.update({f'drive.{key}': float(value) for key, value in s.drive_options.items()})
    starts = [float(v) for start in resolved.starts for v in start]
    nodes = [
        NodeSpec('swarm_route_world', 'world', 'world', {
            'scenario_file': os.path.abspath(scenario_file) if scenario_file else '',
            'seed': s.seed, 'robots': s.robots, 'sensing': s.sensing,
            'peer_radius': s.robot_radius,
            # Scans of driven bases come from the stand-in or IR-SIM, never from the world.
            'cast_scans': s.base == IDEAL_BASE}, ends_with_run=False),
        NodeSpec('swarm_route_coordinator', 'coordinator', 'coordinator', {
            **rules, 'max_iterations': s.max_iterations,
            'robot_starts': starts,
            'startup_timeout_s': deadlines.startup_s, 'step_deadline_s': deadlines.step_s,
            'observers': observers, 'serve': serve, 'goals': goals,
            'resized_sightings': s.sensing == SCAN}, announces_outcome=True),
    ]
    nodes += [_robot_spec(resolved, robot, rules, deadlines, driving)
              for robot in range(s.robots)]
    if s.base == UNICYCLE_BASE:
        nodes.append(_bases_spec(resolved, scenario_file, starts, rules, driving))
    elif driving.sim != STAND_IN:
        raise ParameterError(f'{s.source}: base: --sim {driving.sim} plays unicycle bases '
                             f'(got {s.base!r})')
    return nodes


def _robot_spec(resolved: ResolvedScenario, robot: int, rules: Dict[str, Any],
                deadlines: Deadlines, driving: Driving) -> NodeSpec:
    """Return robot ``robot``'s node: the method's ``rules``, its start, its deadlines."""
    s = resolved.scenario
    start = resolved.starts[robot]
    return NodeSpec('swarm_route_robot', 'robot', f'robot_{robot}', {
        **rules, 'robot_id': robot, 'start': list(start), 'seed': s.seed,
        'predict_motion': s.predict_motion,
        'startup_timeout_s': deadlines.startup_s,
        # With scans: our simulated LiDARs publish reliably, once an iteration.
        'sensing': s.sensing, 'scan_noise_sigma': s.sensor.noise_sigma,
        'scan_qos': 'reliable', 'scan_timeout_s': 0.5 * deadlines.step_s,
        'scan_track_moving': s.sensing == SCAN and bool(s.moving_obstacles),
        # IR-SIM's robots are discs of the planning radius, as its LiDAR sees them.
        'scan_peer_radius': s.planning_radius if driving.sim != STAND_IN else -1.0,
        # A robot that cannot sense gives up (and says why) before its step is late.
        'sense_timeout_s': deadlines.step_s / (SENSE_RETRIES + 2),
        # The coordinator may wait a whole step deadline before its next status (on a
        # driven base it adds the drive's step timeout).
        'coordinator_timeout_s': 2.0 * driven_step_deadline(
            deadlines.step_s, s.drive_limits if s.is_driven else None) + 1.0,
        **({} if not s.is_driven else {
            'drive_mode': driving.mode, 'cmd_vel_stamped': driving.cmd_vel_stamped,
            # A base that stops reporting is named before its step is late.
            'odom_timeout_s': 0.6 * deadlines.step_s,
            # A base on its own clock may move on after the stop: the step ends where
            # it stands (only the lock-step stand-in or bridge stops at once).
            'settle_at_rest': s.base != UNICYCLE_BASE or driving.real_time_factor > 0,
            'use_sim_time': s.base == UNICYCLE_BASE})},
        robot_namespace(robot), essential=False)


def _bases_spec(resolved: ResolvedScenario, scenario_file: str, starts: List[float],
                rules: Dict[str, Any], driving: Driving) -> NodeSpec:
    """Return the stand-in bases, or the IR-SIM bridge in their place (``driving.sim``)."""
    s = resolved.scenario
    common = {'robot_starts': starts, 'base': s.base,
              **{k: v for k, v in rules.items() if k.startswith('drive.')},
              'real_time_factor': float(driving.real_time_factor),
              'cmd_vel_stamped': driving.cmd_vel_stamped}
    if driving.sim == STAND_IN:
        return NodeSpec('swarm_route_world', 'bases', 'bases', {
            'robot_count': s.robots, 'sensor_range': s.sensor_range, **common,
            **({} if s.sensing != SCAN else {
                # The stand-in plays the LiDARs: the world's obstacles and sensors.
                'cast_scans': True, 'seed': s.seed, 'robots': s.robots, 'sensing': s.sensing,
                'peer_radius': s.robot_radius,
                'scenario_file': os.path.abspath(scenario_file) if scenario_file else ''})},
            ends_with_run=False)
    # The world node's scenario (obstacles), the robots' starts and planning radius.
    return NodeSpec('swarm_route_world', 'irsim', 'irsim', {
        'scenario_file': os.path.abspath(scenario_file) if scenario_file else '',
        'seed': s.seed, 'robots': s.robots, 'robot_radius': s.planning_radius,
        **({'render_file': os.path.abspath(driving.render_file)} if driving.render_file
           else {}),
        # Robots that sense corners from the world node read no scan (a 360-beam cast costs
        # more than a tick of 9 robots).
        'publish_scans': s.sensing == SCAN,
        'scan_when': 'swarm' if s.sensing == SCAN else 'rest', **common},
        ends_with_run=False,
        # Writing the drawing: some 0.2 s a frame on the loaded 2-core machine.
        stop_grace_s=RENDER_STOP_GRACE_S if driving.render_file else 0.0)


def create_nodes(nodes: List[NodeSpec], context) -> list:
    """Create every node in this process, bound to ``context``."""
    from swarm_route_coordinator.coordinator_node import CoordinatorNode
    from swarm_route_robot.robot_node import RobotNode
    from swarm_route_world.bases_node import BasesNode
    from swarm_route_world.world_node import WorldNode
    classes = {'world': WorldNode, 'coordinator': CoordinatorNode, 'robot': RobotNode,
               'bases': BasesNode}
    if any(spec.executable == 'irsim' for spec in nodes):
        from swarm_route_world.irsim_node import IrsimNode   # IR-SIM only when asked for
        classes['irsim'] = IrsimNode
    created = []
    for spec in nodes:
        overrides = [Parameter(name, value=value) for name, value in spec.parameters.items()]
        created.append(classes[spec.executable](
            context=context, namespace=spec.namespace, parameter_overrides=overrides))
    return created
