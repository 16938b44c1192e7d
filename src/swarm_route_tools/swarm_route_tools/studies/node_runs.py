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
The experiments' runs through the real ROS 2 nodes (``--ros``): every run an episode.

One swarm is up at a time, for one robot count (:class:`running.episodes.EpisodeSwarm`);
each run resets it to the run's scenario and sends the goal, so its row is what a swarm
started for that run alone records, and what the headless simulator computes.
"""

import os
from typing import Any, Dict, Iterable, List, Sequence

from swarm_route_core.planners import PSO_PLANNERS
from swarm_route_core.scenario import resolve, Scenario

from .experiment_plan import ExperimentError, ExperimentPlan
from .headless_runs import Task
from .run_rows import angle_text, NO_DRIFT, run_row


def refuse_planners_without_nodes(planners: Sequence[str]) -> None:
    """Refuse, in one line, planners that have no ROS nodes (only the PSO profiles do)."""
    refused = [p for p in planners if p not in PSO_PLANNERS]
    if refused:
        raise ExperimentError(f'--planner {",".join(refused)} cannot run with --ros: only '
                              f'{" and ".join(PSO_PLANNERS)} have ROS nodes; run the others '
                              'headless (without --ros)')


def ros_rows(plan: ExperimentPlan, tasks: List[Task],
             failures: List[str]) -> Iterable[Dict[str, Any]]:
    """
    Run ``tasks`` through the nodes: one swarm per robot count, every run an episode of it.

    The runs go robot count by robot count (so one swarm is up at a time); a run that fails
    is recorded in ``failures`` and its swarm started afresh for the next.
    """
    from swarm_route_core.result import result_dict
    from swarm_route_util.parameters import ParameterError

    from ..running.episodes import EpisodeSwarm
    from ..running.run_end import LaunchError
    several = len(plan.named) > 1
    swarm = None
    try:
        for name, planner, scenario in sorted(tasks, key=lambda task: task[2].robots):
            label = ((f'{name}_' if several else '') + f'{planner}_'
                     + f'{scenario.robots}_{_angle_of(scenario)}_{scenario.seed}')
            resolved = resolve(scenario.with_profile(planner))
            try:
                if swarm is not None and swarm.robots != scenario.robots:
                    swarm.close()
                    swarm = None
                if swarm is None:
                    swarm = EpisodeSwarm(resolved, plan.single_process,
                                         os.path.join(plan.out, 'ros_logs', label),
                                         domain_id=plan.domain_id)
                record = swarm.run(resolved)
            except ParameterError as error:
                raise ExperimentError(str(error)) from None
            except LaunchError as error:
                failures.append(f'{label}: {error}')
                if swarm is not None:
                    swarm.close()
                    swarm = None
                continue
            yield run_row(result_dict(record), planner, name)
    finally:
        if swarm is not None:
            swarm.close()


def _angle_of(scenario: Scenario) -> str:
    return angle_text(scenario.drift_angle_deg if scenario.drift_enabled else NO_DRIFT)
