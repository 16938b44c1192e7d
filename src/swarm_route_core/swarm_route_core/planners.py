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
The planners the experiments compare, each a function ``Scenario -> RunRecord``.

Pure module: standard library (and the pure core). ``paper`` and ``safe`` are the PSO
method under those profiles (:meth:`Scenario.with_profile`), run by the headless simulator;
``apf`` is the artificial-potential-field baseline (:mod:`potential_field`)
run by :func:`simulate_potential_field` with the PSO simulator's knowledge model, completion
rule and iteration limit, so the three fill the very same :class:`RunRecord`.
"""

import time
from typing import Callable, Dict, List

from .method.particle import Avoidance
from .method.potential_field import field_step, FieldParameters
from .result import RunRecord
from .scenario import resolve, ResolvedScenario, Scenario
from .sense.obstacle_map import ObstacleMap
from .simulator import completion_reason, simulate
from .world.geometry import distance, Point

# The planners a run of the PSO method can be made through the ROS 2 nodes.
PSO_PLANNERS = ('paper', 'safe')


def field_parameters(scenario: Scenario) -> FieldParameters:
    """Return the APF robots' parameters for ``scenario``: its target, world, ``v_max``."""
    return FieldParameters(target=scenario.target, world=scenario.world, v_max=scenario.v_max)


def simulate_potential_field(resolved: ResolvedScenario) -> RunRecord:
    """
    Run every robot down the potential field until all arrive or ``max_iterations``.

    At step ``k`` a robot knows the obstacles any robot sensed (``geometry.sense`` within the
    sensor range) at iterations ``0..k-1`` and the other robots' positions after step
    ``k - 1``; all robots move at once. Complete when every robot is within the completion
    radius of the target, as for the PSO swarm. Deterministic: no random draws at all.
    """
    began = time.perf_counter()
    scenario = resolved.scenario
    params = field_parameters(scenario)
    radius = scenario.arrival_radius
    target = scenario.target
    positions: List[Point] = [(float(p[0]), float(p[1])) for p in resolved.starts]
    known = ObstacleMap()
    for position in positions:
        known.learn(*resolved.sense(position, 0))
    routes = [[position] for position in positions]
    avoidance: List[List[int]] = [[] for _ in positions]
    iteration = 0
    complete = all(distance(p, target) <= radius for p in positions)
    while not complete and iteration < scenario.max_iterations:
        iteration += 1
        obstacles = known.known   # moving ones where last seen: APF predicts nothing
        positions = [field_step(position, obstacles, positions[:i] + positions[i + 1:],
                                params).position
                     for i, position in enumerate(positions)]
        for i, position in enumerate(positions):
            known.learn(*resolved.sense(position, iteration))
            routes[i].append(position)
            avoidance[i].append(int(Avoidance.NONE))
        complete = all(distance(p, target) <= radius for p in positions)
    return RunRecord(resolved, complete, iteration,
                     completion_reason(complete, iteration, scenario.max_iterations),
                     routes, avoidance, wall_time_s=time.perf_counter() - began)


def _profiled(name: str) -> Callable[[Scenario], RunRecord]:
    def run(scenario: Scenario) -> RunRecord:
        return simulate(resolve(scenario.with_profile(name)))
    run.__doc__ = f'Run the PSO method with the {name!r} profile headless.'
    return run


def _apf(scenario: Scenario) -> RunRecord:
    """Run the potential-field baseline headless."""
    return simulate_potential_field(resolve(scenario))


# Planner name -> how a scenario is run headless.
PLANNERS: Dict[str, Callable[[Scenario], RunRecord]] = {
    'paper': _profiled('paper'),
    'safe': _profiled('safe'),
    'apf': _apf,
}


def run_planner(name: str, scenario: Scenario) -> RunRecord:
    """Run ``scenario`` with the planner ``name``; ValueError names an unknown planner."""
    if name not in PLANNERS:
        raise ValueError(f'unknown planner {name!r}; known: {", ".join(PLANNERS)}')
    return PLANNERS[name](scenario)
