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
The pure algorithm of swarm_route (no ROS): the paper's PSO route planner and beyond.

The public API is here; the rooms below hold the parts (docs/architecture.md):
``world`` < ``sense`` < ``safe`` < ``method`` < ``drive``, ``judge`` < this root, which
composes them (scenario, simulator, episodes, results, planners, the command line).

    from swarm_route_core import load_scenario, resolve, simulate, result_dict
    record = simulate(resolve(load_scenario('scenarios/paper.yaml'), seed=3))

Names are imported on first use (PEP 562), so a node that needs one module of the core does
not pay for the simulator's imports.
"""

import importlib

# The public names and the module each lives in.
_PUBLIC = {
    'Scenario': 'scenario', 'ScenarioError': 'scenario', 'ResolvedScenario': 'scenario',
    'load_scenario': 'scenario', 'parse_scenario': 'scenario',
    'scenario_from_dict': 'scenario', 'resolve': 'scenario',
    'simulate': 'simulator', 'simulate_goals': 'simulator', 'GoalOutcome': 'simulator',
    'RunRecord': 'result', 'result_dict': 'result', 'summary_text': 'result',
    'run_planner': 'planners', 'episode_scenario': 'episode',
}
__all__ = sorted(_PUBLIC)


def __getattr__(name):
    """Import a public name from its module on first use."""
    if name not in _PUBLIC:
        raise AttributeError(f'module {__name__!r} has no attribute {name!r}')
    value = getattr(importlib.import_module(f'.{_PUBLIC[name]}', __name__), name)
    globals()[name] = value
    return value


def __dir__():
    """List the public names beside the module's own."""
    return sorted(set(globals()) | set(_PUBLIC))
