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
The paper's grid of runs: make every run still missing, then write report.md and the figures.

Every cell (scenario, planner, robot count, drift angle) runs seeds ``1..S``, so all cells
of a scenario see the same obstacle layouts and start positions, whatever the planner. The
planners are :data:`baselines.PLANNERS` (``--planner paper,safe,apf``; ``apf`` has no drift,
so it runs once per robot count and seed). ``--scenario`` takes several files, or folders of
``*.yaml``, each named by its file name. Each finished run is appended to ``DIR/runs.csv``
at once (flushed per row). ``DIR/experiment.json`` records what a run means there: each
scenario by name (without robots, seed and drift, which are per row) and the mode (headless,
or ROS in processes or in one process). A rerun into the same ``DIR`` with the same mode and
the same content under each scenario name resumes: it skips every run already in
``runs.csv``, so it may also widen the grid (more seeds, robot counts, planners, scenarios).
A rerun where a scenario of the same name differs, or the mode does, refuses, naming what
differs: use another ``--out`` or remove the folder. The command line is
:mod:`experiments_cli`.
"""

from dataclasses import dataclass
import os
import sys
import time
from typing import Any, Callable, Dict, List, Optional, TextIO, Tuple

from swarm_route_core.scenario import Scenario

from .experiment_folder import csv_line, open_runs
from .experiment_plan import ExperimentPlan, is_paper_scenario
from .headless_runs import headless_rows, Task, task_row
from .node_runs import refuse_planners_without_nodes, ros_rows
from .progress_bar import Progress
from .report import report_markdown
from .run_rows import angle_text, format_row, run_key

REPORT_FILE = 'report.md'
PAPER_SETUP = ("the paper's setup (20 x 20 world, four random 2 x 2 obstacles, target "
               '(18, 18), start region [0, 2] x [0, 2])')


@dataclass
class Outcome:
    """What :func:`run_experiments` did."""

    runs_now: int
    runs_reused: int
    failures: List[str]
    interrupted: bool
    files: List[str]


def run_experiments(plan: ExperimentPlan, stderr: Optional[TextIO] = None) -> Outcome:
    """
    Run every missing run of ``plan``, then write report.md and the figures.

    Progress goes to ``stderr`` (the process's standard error at the call, not at import).
    """
    stderr = stderr or sys.stderr
    began = time.monotonic()
    if plan.ros:
        refuse_planners_without_nodes(plan.planners)
    stream, rows = open_runs(plan)
    have = {run_key(row) for row in rows}
    todo: List[Task] = []
    cells: Dict[Tuple[str, str, int, str], int] = {}
    done: Dict[Tuple[str, str, int, str], int] = {}
    bases = {named.name: named.scenario for named in plan.named}
    for name, planner, robots, angle in plan.cells():
        cell = (name, planner, robots, angle_text(angle))
        cells[cell] = plan.seeds
        for seed in range(1, plan.seeds + 1):
            if (*cell, seed) in have:
                done[cell] = done.get(cell, 0) + 1
            else:
                todo.append((name, planner,
                             plan.scenario_for(robots, angle, seed, bases[name])))
    reused = sum(done.values())
    progress = Progress(cells, done, stderr)
    if reused:
        stderr.write(f'resuming: {reused} runs already in {stream.name}, {len(todo)} to go\n')
    progress.show()
    failures: List[str] = []
    runs_now = 0
    interrupted = False
    if plan.readings:
        from .readings import reading_row
        row_of: Callable[[Task], Dict[str, Any]] = reading_row
    else:
        row_of = task_row
    produced = (ros_rows(plan, todo, failures) if plan.ros
                else headless_rows(todo, plan.jobs, plan.scheduler, row_of))
    try:
        for row in produced:
            stream.write(csv_line(format_row(row)))
            stream.flush()
            rows.append(row)
            runs_now += 1
            progress.advance((row['scenario'], row['planner'], row['robots'],
                              row['angle_deg']))
    except KeyboardInterrupt:
        interrupted = True
    finally:
        produced.close()
        stream.close()
        progress.show(final=True)
    if interrupted:
        stderr.write(f'interrupted: {runs_now} new runs kept in {stream.name} '
                     f'({len(rows)} in all); rerun the same command to resume\n')
        return Outcome(runs_now, reused, failures, True, [])
    writer = write_readings_outputs if plan.readings else write_outputs
    files = writer(plan, rows, time.monotonic() - began, runs_now)
    return Outcome(runs_now, reused, failures, False, files)


def write_readings_outputs(plan: ExperimentPlan, rows: List[Dict[str, Any]],
                           duration_s: float, runs_now: int) -> List[str]:
    """Write a readings study's readings.md, readings.csv and figure; return the paths."""
    from .readings import score_readings, write_readings
    scenarios = {named.name: named.scenario for named in plan.named}
    scores = score_readings([r for r in rows if r['planner'] == 'paper'], scenarios,
                            plan.robots, plan.seeds)
    settings = {'command': plan.command, 'duration_s': duration_s, 'runs_now': runs_now}
    return write_readings(scores, plan.robots, plan.seeds, plan.out, settings, plan.figures)


def write_outputs(plan: ExperimentPlan, rows: List[Dict[str, Any]], duration_s: float,
                  runs_now: int) -> List[str]:
    """Write the figures (unless turned off) and report.md; return the paths written."""
    files = []
    figure_notes: List[Tuple[str, str]] = []
    failure_notes: List[Tuple[str, str]] = []
    first = plan.named[0]
    several = len(plan.named) > 1
    bases = {named.name: named.scenario for named in plan.named}
    if plan.figures:
        from .figures import draw_failure_figures, draw_figures, iterations_vs_robots
        where = f' (scenario `{first.name}`)' if several else ''
        if 'paper' in plan.planners:
            paper = is_paper_scenario(first.scenario)
            paper_rows = [r for r in rows
                          if r['scenario'] == first.name and r['planner'] == 'paper']
            path = os.path.join(plan.out, 'iterations_vs_robots.png')
            iterations_vs_robots(paper_rows, plan.robots, plan.angles, plan.seeds, path,
                                 paper)
            figure_notes.append((os.path.basename(path), 'best-of and median iterations '
                                 'against robot count' + where
                                 + (", the paper's points overlaid" if paper else '')))
            files.append(path)
            for name, note in draw_figures(first.scenario, plan.seeds, plan.out):
                figure_notes.append((name, note + where))
                files.append(os.path.join(plan.out, name))
        if _compares(plan):
            def scenario_of(row: Dict[str, Any]) -> Scenario:
                return plan.scenario_for(int(row['robots']), row['angle_deg'],
                                         int(row['seed']), bases[row['scenario']])
            chosen = [r for r in rows if r['scenario'] in bases and r['planner'] in plan.planners
                      and 1 <= int(r['seed']) <= plan.seeds]
            names = [named.name for named in plan.named]
            for name, note in draw_failure_figures(chosen, scenario_of, names, plan.planners,
                                                   plan.angles[0], plan.out):
                failure_notes.append((name, note))
                files.append(os.path.join(plan.out, name))
        if plan.ros:
            figure_notes.append(('note', 'the route figures are drawn from headless re-runs of '
                                 'the chosen seeds, which give the same routes as the nodes'))
    settings = {
        'mode': plan.mode,
        'scenarios': [(named.name, is_paper_scenario(named.scenario),
                       named.file or PAPER_SETUP, named.scenario.max_iterations)
                      for named in plan.named],
        'planners': plan.planners,
        'command': plan.command,
        'duration_s': duration_s,
        'runs_now': runs_now,
    }
    text = report_markdown(rows, plan.robots, plan.angles, plan.seeds, settings, figure_notes,
                           failure_notes)
    path = os.path.join(plan.out, REPORT_FILE)
    with open(path, 'w', encoding='utf-8') as out:
        out.write(text)
    files.insert(0, path)
    return files


def _compares(plan: ExperimentPlan) -> bool:
    """Return True if the report has the side-by-side section (and its pictures)."""
    return tuple(plan.planners) != ('paper',) or len(plan.named) > 1
