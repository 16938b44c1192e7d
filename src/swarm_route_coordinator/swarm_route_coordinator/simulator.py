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
The headless simulator: the lock-step iteration in one loop over the pure functions.

Pure module: standard library and numpy. What a robot knows at step ``k`` is what was
sensed or broadcast up to step ``k - 1``, exactly as in the distributed system.
"""

import time
from typing import List

from swarm_route_robot.obstacle_map import ObstacleMap
from swarm_route_robot.particle import (initial_state, MethodParameters, ParticleState,
                                        robot_generator, step)
from swarm_route_world.geometry import sense
from swarm_route_world.scenario import ResolvedScenario, Scenario

from .result import RunRecord
from .swarm import global_best, is_complete


def method_parameters(scenario: Scenario) -> MethodParameters:
    """Return the robots' method parameters for ``scenario``."""
    return MethodParameters(
        target=scenario.target, world=scenario.world, v_max=scenario.v_max,
        inertia=scenario.inertia, correction_factor=scenario.correction_factor,
        velocity_clamp=scenario.velocity_clamp, drift_enabled=scenario.drift_enabled,
        drift_angle_deg=scenario.drift_angle_deg)


def completion_reason(complete: bool, iterations: int, max_iterations: int) -> str:
    """Return the one-line reason a run ended."""
    if complete:
        return f'every robot within the completion distance after {iterations} iterations'
    return f'max_iterations ({max_iterations}) reached before every robot arrived'


def simulate(resolved: ResolvedScenario) -> RunRecord:
    """Run the scenario to completion or ``max_iterations`` and record every route."""
    began = time.perf_counter()
    scenario = resolved.scenario
    params = method_parameters(scenario)
    radius = scenario.completion_radius
    generators = [robot_generator(scenario.seed, i) for i in range(scenario.robots)]
    states: List[ParticleState] = [initial_state(i, start, params, generators[i])
                                   for i, start in enumerate(resolved.starts)]
    known = ObstacleMap()
    for state in states:
        known.add(sense(state.position, resolved.obstacles, scenario.sensor_range))
    routes = [[state.position] for state in states]
    avoidance: List[List[int]] = [[] for _ in states]
    iteration = 0
    complete = is_complete(states, radius)
    while not complete and iteration < scenario.max_iterations:
        iteration += 1
        best, _, _ = global_best(states)
        obstacles = known.known
        states = [step(state, best, obstacles, params, generators[i])[0]
                  for i, state in enumerate(states)]
        for state in states:
            known.add(sense(state.position, resolved.obstacles, scenario.sensor_range))
            routes[state.robot_id].append(state.position)
            avoidance[state.robot_id].append(int(state.avoidance))
        complete = is_complete(states, radius)
    return RunRecord(resolved, complete, iteration,
                     completion_reason(complete, iteration, scenario.max_iterations),
                     routes, avoidance, wall_time_s=time.perf_counter() - began)
