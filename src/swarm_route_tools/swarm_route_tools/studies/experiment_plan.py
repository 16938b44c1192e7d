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
What an experiment runs and where: its plan, its named scenarios, its error.

An :class:`ExperimentPlan` holds the grid (scenarios, planners, robot counts, drift angles,
seeds 1..S) and how it runs (headless with ``--jobs`` or a dask scheduler, or through the
ROS nodes); :meth:`ExperimentPlan.cells` and :meth:`ExperimentPlan.scenario_for` spell the
grid out run by run.
"""

from dataclasses import dataclass, field, replace
from typing import Any, List, Optional, Tuple

from swarm_route_core.planners import PSO_PLANNERS
from swarm_route_core.scenario import Scenario

from .report_stats import planner_order
from .run_rows import angle_key, DEFAULT_SCENARIO, NO_DRIFT


class ExperimentError(ValueError):
    """Experiments that cannot run as asked (bad input, or a DIR of other settings)."""


@dataclass(frozen=True)
class NamedScenario:
    """A scenario of the experiments, its name in runs.csv and the file it came from."""

    name: str
    scenario: Scenario
    file: Optional[str] = None


@dataclass(frozen=True)
class ExperimentPlan:
    """
    What to run and where.

    ``angles`` holds drift angles in degrees and :data:`NO_DRIFT` for the baseline; ``base``
    is the scenario every run derives from (robots, seed and drift are set per run), named
    ``default`` and read from ``scenario_file``; ``scenarios``, when given, replaces it with
    several. ``planners`` are names in :data:`baselines.PLANNERS`. ``scheduler`` is the
    address of a dask.distributed scheduler to send the headless runs to (None: ``jobs``
    local processes). ``readings`` names the open choices of a readings study
    (:mod:`readings`; then ``scenarios`` holds one scenario per reading).
    """

    base: Scenario
    robots: Tuple[int, ...]
    angles: Tuple[Any, ...]
    seeds: int
    out: str
    ros: bool = False
    single_process: bool = False
    jobs: int = 1
    scenario_file: Optional[str] = None
    domain_id: Optional[int] = None
    figures: bool = True
    command: Optional[str] = None
    planners: Tuple[str, ...] = ('paper',)
    scenarios: Tuple[NamedScenario, ...] = field(default=())
    scheduler: Optional[str] = None
    readings: Tuple[str, ...] = ()

    @property
    def mode(self) -> str:
        """Return how runs are made: ``headless``, ``ros-processes`` or ``ros-one-process``."""
        if not self.ros:
            return 'headless'
        return 'ros-one-process' if self.single_process else 'ros-processes'

    @property
    def named(self) -> Tuple[NamedScenario, ...]:
        """Return the scenarios, in the order given (``base`` alone by default)."""
        return self.scenarios or (NamedScenario(DEFAULT_SCENARIO, self.base,
                                                self.scenario_file),)

    def planner_angles(self, planner: str) -> Tuple[Any, ...]:
        """Return the angle keys a planner runs: all for PSO, only no drift for ``apf``."""
        if planner in PSO_PLANNERS:
            return tuple(angle_key(angle) for angle in self.angles)
        return (NO_DRIFT,)

    def cells(self) -> List[Tuple[str, str, int, Any]]:
        """
        Return the cells ``(scenario, planner, robots, angle key)``.

        Scenario by scenario, planner by planner, angle by angle, robots ascending.
        """
        return [(named.name, planner, robots, angle) for named in self.named
                for planner in planner_order(self.planners)
                for angle in self.planner_angles(planner) for robots in sorted(self.robots)]

    def scenario_for(self, robots: int, angle: Any, seed: int,
                     base: Optional[Scenario] = None) -> Scenario:
        """Return the scenario of one run (of ``base``, default the plan's ``base``)."""
        base = self.base if base is None else base
        key = angle_key(angle)
        if key == NO_DRIFT:
            return replace(base, robots=robots, seed=seed, drift_enabled=False)
        return replace(base, robots=robots, seed=seed, drift_enabled=True,
                       drift_angle_deg=key)


def is_paper_scenario(scenario: Scenario) -> bool:
    """Return True if ``scenario`` is the paper's setup, whatever its robots, seed and drift."""
    default = Scenario()
    return replace(scenario, robots=default.robots, seed=default.seed,
                   drift_enabled=default.drift_enabled, drift_angle_deg=default.drift_angle_deg,
                   max_iterations=default.max_iterations) == default
