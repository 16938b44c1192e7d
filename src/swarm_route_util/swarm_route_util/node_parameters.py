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
The method's and the swarm's node parameters, declared alike by robots and the coordinator.

Both must agree on the method (world, target, speed, drift); the coordinator judges every
broadcast by it.
"""

from typing import List, Optional, Tuple

from rclpy.node import Node
from rclpy.parameter import Parameter
from swarm_route_core.drive.follower import FollowerLimits, planning_radius
from swarm_route_core.judge.broadcast_check import BroadcastCheck, profile_moves_of
from swarm_route_core.method.particle import MethodParameters
from swarm_route_core.method.pso import CLAMP_COMPONENT, CLAMP_NORM, CONSTRICTION, CONVERGENCE_NONE
from swarm_route_core.scenario import BASES, IDEAL_BASE, Scenario
from swarm_route_core.scenario_checks import drive_limits
from swarm_route_core.world.geometry import World

from .parameters import declare, ParameterError, require


def declare_method(node: Node) -> MethodParameters:
    """Declare the method's parameters (the paper's defaults) and return them."""
    target = declare(node, 'target', [18.0, 18.0], 'target point [units]')
    world = declare(node, 'world_size', [20.0, 20.0], 'world width and height [units]')
    sensor_range = declare(node, 'sensor_range', 2.0,
                           'sensing radius [units]; v_max is half of it', 1e-6)
    inertia = declare(node, 'inertia', 1.0, 'PSO inertia weight w [-]', -10.0, 10.0)
    correction = declare(node, 'correction_factor', 2.0, 'PSO correction factor cf [-]',
                         0.0, 100.0)
    clamp = declare(node, 'velocity_clamp', CLAMP_NORM,
                    f'speed limit: {CLAMP_NORM} (vector length) or {CLAMP_COMPONENT} [-]')
    drift = declare(node, 'drift_enabled', True, 'circular drift around obstacles [-]')
    angle = declare(node, 'drift_angle_deg', 60.0, 'circular drift angle, in (0, 180) [deg]',
                    0.0, 180.0)
    require(len(target) == 2, 'target', 'must be [x, y]', list(target))
    require(len(world) == 2 and min(world) > 0, 'world_size', 'must be [width, height] > 0',
            list(world))
    world = World(float(world[0]), float(world[1]))
    require(world.contains(tuple(target)), 'target', 'must lie inside the world',
            list(target))
    require(clamp in (CLAMP_NORM, CLAMP_COMPONENT), 'velocity_clamp',
            f'must be {CLAMP_NORM} or {CLAMP_COMPONENT}', clamp)
    require(0.0 < angle < 180.0, 'drift_angle_deg', 'must lie strictly between 0 and 180',
            angle)
    # The safe profile's options (all off: the paper's method).
    safe = {
        'swept_check': declare(node, 'swept_check', False,
                               'safe: a step whose segment crosses a known obstacle drifts '
                               'too [-]'),
        'drift_fallback': declare(node, 'drift_fallback', False,
                                  'safe: no move longer than v_max; narrower angles and '
                                  'shorter steps before staying put [-]'),
        'robot_radius': declare(node, 'robot_radius', 0.0,
                                'safe: robot radius; 0 is a point robot [units]', 0.0, 100.0),
        'convergence': declare(node, 'convergence', CONVERGENCE_NONE,
                               f'safe: {CONVERGENCE_NONE} (inertia and correction factor) or '
                               f'{CONSTRICTION} (Clerc-Kennedy) [-]'),
        'stagnation_escape': declare(node, 'stagnation_escape', False,
                                     'safe: a stalled robot follows the known obstacles '
                                     'towards the target [-]'),
        'target_attraction': declare(node, 'target_attraction', False,
                                     'safe: the social pull goes to the known target [-]'),
    }
    require(safe['convergence'] in (CONVERGENCE_NONE, CONSTRICTION), 'convergence',
            f'must be {CONVERGENCE_NONE} or {CONSTRICTION}', safe['convergence'])
    _, limits = declare_base(node, 0.5 * sensor_range)
    # A driven base plans with its radius grown by the follower's bound, in fixed cells.
    safe['robot_radius'] = planning_radius(safe['robot_radius'], safe['swept_check'], limits)
    return MethodParameters(target=(float(target[0]), float(target[1])), world=world,
                            v_max=0.5 * sensor_range, inertia=inertia,
                            drive_tolerance=0.0 if limits is None else limits.goal_tolerance,
                            correction_factor=correction, velocity_clamp=clamp,
                            drift_enabled=drift, drift_angle_deg=angle,
                            swarm_size=declare_robot_count(node), **safe)


# The section drive's keys, each a parameter drive.<key> with the scenario's default.
DRIVE_DESCRIPTIONS = {
    'rate_hz': 'control and integration rate [Hz]',
    'max_linear_speed': 'linear speed limit [units/s]',
    'max_angular_speed': 'angular speed limit [rad/s]',
    'heading_tolerance_deg': 'driving stops to turn beyond this heading error [deg]',
    'goal_tolerance': 'a step is done this near its waypoint [units]',
    'step_timeout_s': 'a step ends where the base is after this [s, simulated]',
}


def declare_base(node: Node, v_max: float) -> Tuple[str, Optional[FollowerLimits]]:
    """
    Declare ``base`` and, for a driven one, ``drive.*``; return the base and its limits.

    The limits are None for the ideal base. Bad limits raise ParameterError naming the
    parameter. Declared once: a second call returns the values of the first.
    """
    if not node.has_parameter('base'):
        declare(node, 'base', IDEAL_BASE,
                f'what moves the robots: {", ".join(BASES)} (see docs/driving.md) [-]')
    base = node.get_parameter('base').value
    require(base in BASES, 'base', f'must be one of {", ".join(BASES)}', base)
    if base == IDEAL_BASE:
        return base, None
    defaults = Scenario().drive_options
    options = {}
    for key, description in DRIVE_DESCRIPTIONS.items():
        name = f'drive.{key}'
        options[key] = (node.get_parameter(name).value if node.has_parameter(name)
                        else declare(node, name, float(defaults[key]), description))
    try:
        return base, drive_limits(options, v_max)
    except ValueError as error:
        raise ParameterError(f'parameter {error}') from None


def declare_scenario_digest(node: Node) -> str:
    """Declare ``scenario_digest``: the resolved scenario's hash, '' when unknown."""
    return declare(node, 'scenario_digest', '',
                   'hash of the resolved scenario (ResolvedScenario.digest()); robots and '
                   "the coordinator must agree on it; '' skips the check [-]")


def declare_robot_count(node: Node) -> int:
    """Declare ``robot_count``: the swarm's size (its value if declared already)."""
    if node.has_parameter('robot_count'):
        return node.get_parameter('robot_count').value
    return declare(node, 'robot_count', 9, 'robots in the swarm; ids 0..count-1 [-]', 1)


def declare_swarm_check(node: Node, params: MethodParameters) -> BroadcastCheck:
    """Declare ``robot_count`` and ``robot_starts``; return the check of broadcasts."""
    robot_count = declare_robot_count(node)
    flat: Optional[List[float]] = declare(
        node, 'robot_starts', Parameter.Type.DOUBLE_ARRAY,
        "every robot's start as [x0, y0, x1, y1, ...]; unset skips the start check [units]")
    starts = None
    if flat is not None:
        require(len(flat) == 2 * robot_count, 'robot_starts',
                f'must hold 2 x robot_count = {2 * robot_count} numbers', list(flat))
        starts = [(flat[2 * i], flat[2 * i + 1]) for i in range(robot_count)]
    _, limits = declare_base(node, params.v_max)
    resized = declare(node, 'resized_sightings', False,
                      "moving obstacles are the robots' estimates (scans): a sighting may "
                      'change size under its id [-]')
    return BroadcastCheck(robot_count, params.world, params.target, params.v_max,
                          params.velocity_clamp, params.drift_angle_deg, starts,
                          profile_moves_of(params), limits.goal_tolerance if limits else 0.0,
                          bool(resized))
