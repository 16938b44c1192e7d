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
The experiments' statistics: per cell (robots, drift angle) and per planner, over the seeds.

Pure module: standard library only. A *cell* is one (robots, drift angle) of one scenario and
planner over seeds ``1..S``. Iteration statistics are over the runs that completed: a run
that hit ``max_iterations`` has no iteration count to speak of, and the success rate says
how many those were. Failures are counted by their classes (:mod:`failure_modes`).
"""

from dataclasses import dataclass
import statistics
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

from swarm_route_core.judge.failure_modes import CLASSES, parse_failure

from .run_rows import angle_key, angle_text

# The paper's Tables I (90 deg) and II (60 deg): robots -> (best-of-20 iterations, time [s]).
PAPER_TABLES: Dict[float, Dict[int, Tuple[int, float]]] = {
    90.0: {6: (44, 0.610527), 8: (38, 0.647956), 9: (37, 0.551106), 10: (33, 0.453307),
           12: (31, 0.436187)},
    60.0: {6: (60, 0.792262), 8: (39, 0.523014), 9: (35, 0.471768), 10: (32, 0.448400),
           12: (30, 0.426324)},
}
TABLE_NAMES = {90.0: 'Table I', 60.0: 'Table II'}


@dataclass(frozen=True)
class CellStats:
    """
    One cell's statistics over its runs; iteration figures over the complete runs only.

    Times are in seconds; ``None`` where there is nothing to compute (no complete run, or
    fewer than two for the standard deviation).
    """

    robots: int
    angle: Any
    runs: int
    complete: int
    best: Optional[int]
    best_seed: Optional[int]
    best_time_s: Optional[float]
    median: Optional[float]
    mean: Optional[float]
    std: Optional[float]
    median_time_s: Optional[float]
    median_path_ratio: Optional[float]
    median_lower_bound: Optional[float]
    runs_crossing: int
    runs_inside: int

    @property
    def success_rate(self) -> float:
        """Return the fraction of runs that completed (0 for a cell without runs)."""
        return self.complete / self.runs if self.runs else 0.0


def _median(values: Sequence[float]) -> Optional[float]:
    return statistics.median(values) if values else None


def cell_stats(rows: Iterable[Mapping[str, Any]], robots: int, angle: Any) -> CellStats:
    """Return the statistics of the cell ``(robots, angle)`` over the given rows."""
    angle = angle_text(angle)
    cell = [r for r in rows if int(r['robots']) == robots and angle_text(r['angle_deg']) == angle]
    done = [r for r in cell if int(r['complete'])]
    iterations = [int(r['iterations']) for r in done]
    best_row = min(done, key=lambda r: (int(r['iterations']), int(r['seed'])), default=None)
    ratios = [r['path_ratio'] for r in done if r['path_ratio'] is not None]
    return CellStats(
        robots=robots, angle=angle_key(angle), runs=len(cell), complete=len(done),
        best=min(iterations) if iterations else None,
        best_seed=int(best_row['seed']) if best_row else None,
        best_time_s=float(best_row['wall_time_s']) if best_row else None,
        median=_median(iterations),
        mean=statistics.fmean(iterations) if iterations else None,
        std=statistics.stdev(iterations) if len(iterations) > 1 else None,
        median_time_s=_median([float(r['wall_time_s']) for r in done]),
        median_path_ratio=_median(ratios),
        median_lower_bound=_median([int(r['lower_bound_iterations']) for r in cell]),
        runs_crossing=sum(1 for r in cell if int(r['segment_crossings']) > 0),
        runs_inside=sum(1 for r in cell if int(r['inside_obstacle']) > 0))


# The order planners are shown in, whatever order they were asked for.
PLANNER_ORDER = ('paper', 'safe', 'apf')


def planner_order(planners: Iterable[str]) -> Tuple[str, ...]:
    """Return ``planners`` in :data:`PLANNER_ORDER` (unknown names last, by name)."""
    ranks = {name: rank for rank, name in enumerate(PLANNER_ORDER)}
    return tuple(sorted(set(planners), key=lambda p: (ranks.get(p, len(ranks)), p)))


@dataclass(frozen=True)
class PlannerStats:
    """
    One (scenario, planner, drift angle) over every robot count and seed.

    Iterations and route lengths are over the complete runs; ``failures`` counts runs by
    class (a run may have several); distances in units.
    """

    scenario: str
    planner: str
    angle: Any
    runs: int
    complete: int
    median_iterations: Optional[float]
    median_lower_bound: Optional[float]
    median_path_ratio: Optional[float]
    runs_crossing: int
    segments_crossing: int
    runs_inside: int
    least_robot_distance: Optional[float]
    median_robot_distance: Optional[float]
    failures: Dict[str, int]


def select_rows(rows: Iterable[Mapping[str, Any]], scenario: Optional[str] = None,
                planner: Optional[str] = None) -> List[Mapping[str, Any]]:
    """Return the rows of ``scenario`` and ``planner`` (None: any)."""
    return [r for r in rows if (scenario is None or r['scenario'] == scenario)
            and (planner is None or r['planner'] == planner)]


def planner_stats(rows: Iterable[Mapping[str, Any]], scenario: str, planner: str,
                  angle: Any) -> PlannerStats:
    """Return the statistics of one scenario, planner and drift angle over the rows."""
    angle = angle_text(angle)
    runs = [r for r in select_rows(rows, scenario, planner)
            if angle_text(r['angle_deg']) == angle]
    done = [r for r in runs if int(r['complete'])]
    distances = [r['min_robot_distance'] for r in runs if r['min_robot_distance'] is not None]
    failures = {name: 0 for name in CLASSES}
    for r in runs:
        for name in parse_failure(r['failure']):
            failures[name] += 1
    return PlannerStats(
        scenario=scenario, planner=planner, angle=angle_key(angle), runs=len(runs),
        complete=len(done),
        median_iterations=_median([int(r['iterations']) for r in done]),
        median_lower_bound=_median([int(r['lower_bound_iterations']) for r in runs]),
        median_path_ratio=_median([r['path_ratio'] for r in done
                                   if r['path_ratio'] is not None]),
        runs_crossing=sum(1 for r in runs if int(r['segment_crossings']) > 0),
        segments_crossing=sum(int(r['segment_crossings']) for r in runs),
        runs_inside=sum(1 for r in runs if int(r['inside_obstacle']) > 0),
        least_robot_distance=min(distances) if distances else None,
        median_robot_distance=_median(distances), failures=failures)
