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
``swarm-route experiments``: the paper's grid of runs, its tables and its figures.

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
differs: use another ``--out`` or remove the folder.
"""

import argparse
from dataclasses import dataclass, field, replace
import glob
import json
import math
import multiprocessing
import os
import signal
import sys
import time
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, TextIO, Tuple

from swarm_route_core.method.readings import OPEN_CHOICES, READING_KEYS
from swarm_route_core.planners import PLANNERS, PSO_PLANNERS, run_planner
from swarm_route_core.scenario import (load_scenario, resolve, Scenario, scenario_summary,
                                       ScenarioError)

from .cluster import ClusterError
from .report import (angle_key, angle_text, DEFAULT_SCENARIO, format_row, NO_DRIFT, parse_row,
                     planner_order, report_markdown, RUN_COLUMNS, run_key, run_row)

RUNS_FILE = 'runs.csv'
MANIFEST_FILE = 'experiment.json'
REPORT_FILE = 'report.md'
PAPER_SETUP = ("the paper's setup (20 x 20 world, four random 2 x 2 obstacles, target "
               '(18, 18), start region [0, 2] x [0, 2])')
MANIFEST_FORMAT = 2
PAPER_ROBOTS = (6, 8, 9, 10, 12)
PAPER_ANGLES = (60.0, 90.0)
EXIT_OK = 0
EXIT_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130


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


def _summary(scenario: Scenario) -> Dict[str, Any]:
    summary = scenario_summary(scenario)
    for per_run in ('robots', 'seed', 'drift_enabled', 'drift_angle_deg', 'source'):
        summary.pop(per_run)
    if scenario.is_default_reading:
        # The default reading: a folder of runs made before the readings resumes as it did.
        for choice in READING_KEYS:
            summary.pop(choice)
    return summary


def manifest(plan: ExperimentPlan) -> Dict[str, Any]:
    """Return what the rows of ``plan.out`` depend on, as JSON data."""
    scenarios = {named.name: _summary(named.scenario) for named in plan.named}
    return json.loads(json.dumps({'format': MANIFEST_FORMAT, 'mode': plan.mode,
                                  'columns': list(RUN_COLUMNS), 'scenarios': scenarios}))


def merged_manifest(found: Dict[str, Any], wanted: Dict[str, Any]) -> Dict[str, Any]:
    """
    Return the manifest of a folder holding ``found`` that also takes the runs of ``wanted``.

    Raises ExperimentError naming the keys that differ: the format, mode or columns, or the
    content of a scenario both name. Scenarios only one of them names are all kept.
    """
    differing = sorted(key for key in ('format', 'mode', 'columns')
                       if found.get(key) != wanted[key])
    theirs = found.get('scenarios')
    if not isinstance(theirs, dict):
        differing.append('scenarios')
        theirs = {}
    for name in sorted(set(theirs) & set(wanted['scenarios'])):
        differing += sorted(_differences(theirs[name], wanted['scenarios'][name],
                                         f'scenarios.{name}.'))
    if differing:
        raise ExperimentError(f'holds runs made with other settings ({", ".join(differing)} '
                              'differ)')
    return {**wanted, 'scenarios': {**theirs, **wanted['scenarios']}}


# ---------------------------------------------------------------- runs.csv

def _csv_line(fields: Sequence[str]) -> str:
    return ','.join(fields) + '\n'


def read_rows(path: str) -> List[Dict[str, Any]]:
    """
    Return the typed rows of a runs.csv, first occurrence of each run only.

    A last line without its newline (the writer was killed mid-row) is ignored; the caller
    truncates it before appending.
    """
    import csv
    with open(path, encoding='utf-8', newline='') as stream:
        text = stream.read()
    lines = text.splitlines(keepends=True)
    if lines and not lines[-1].endswith('\n'):
        lines = lines[:-1]
    reader = csv.reader(lines)
    header = next(reader, None)
    if header != list(RUN_COLUMNS):
        raise ExperimentError(f'{path}: unexpected header {header!r}; expected the columns '
                              f'{",".join(RUN_COLUMNS)}')
    rows, seen = [], set()
    for number, fields in enumerate(reader, start=2):
        try:
            row = parse_row(dict(zip(RUN_COLUMNS, fields)))
        except ValueError as error:
            raise ExperimentError(f'{path}:{number}: {error}') from None
        if run_key(row) not in seen:
            seen.add(run_key(row))
            rows.append(row)
    return rows


def _drop_partial_line(path: str) -> None:
    with open(path, 'rb+') as stream:
        data = stream.read()
        if data and not data.endswith(b'\n'):
            stream.truncate(data.rfind(b'\n') + 1)


def open_runs(plan: ExperimentPlan) -> Tuple[TextIO, List[Dict[str, Any]]]:
    """
    Open ``runs.csv`` of ``plan.out`` for appending; return it and the rows it already holds.

    Refuses (ExperimentError) a folder whose runs were made with another scenario or mode.
    """
    try:
        os.makedirs(plan.out, exist_ok=True)
    except OSError as error:
        raise ExperimentError(f'cannot create {plan.out}: {error.strerror}') from None
    runs_path = os.path.join(plan.out, RUNS_FILE)
    manifest_path = os.path.join(plan.out, MANIFEST_FILE)
    wanted = manifest(plan)
    rows: List[Dict[str, Any]] = []
    if os.path.exists(runs_path):
        try:
            with open(manifest_path, encoding='utf-8') as stream:
                found = json.load(stream)
        except (OSError, ValueError):
            raise ExperimentError(
                f'{runs_path} exists but {manifest_path} is missing or unreadable, so its runs '
                'cannot be matched to these settings; use another --out or remove '
                f'{plan.out}') from None
        try:
            merged = merged_manifest(found, wanted) if isinstance(found, dict) else None
        except ExperimentError as error:
            raise ExperimentError(f'{plan.out} {error}; use another --out or remove the '
                                  'folder') from None
        if merged is None:
            raise ExperimentError(f'{manifest_path} is not a manifest; use another --out or '
                                  f'remove {plan.out}')
        if merged != found:
            _write_manifest(manifest_path, merged)
        _drop_partial_line(runs_path)
        rows = read_rows(runs_path)
        stream = open(runs_path, 'a', encoding='utf-8', newline='')
    else:
        _write_manifest(manifest_path, wanted)
        stream = open(runs_path, 'w', encoding='utf-8', newline='')
        stream.write(_csv_line(RUN_COLUMNS))
        stream.flush()
    return stream, rows


def _write_manifest(path: str, data: Dict[str, Any]) -> None:
    with open(path, 'w', encoding='utf-8') as out:
        json.dump(data, out, indent=1)
        out.write('\n')


def _differences(found: Any, wanted: Any, prefix: str = '') -> Iterable[str]:
    if isinstance(found, dict) and isinstance(wanted, dict):
        for key in set(found) | set(wanted):
            yield from _differences(found.get(key), wanted.get(key), f'{prefix}{key}.')
    elif found != wanted:
        yield prefix.rstrip('.') or 'manifest'


# ---------------------------------------------------------------- one run

def headless_row(scenario: Scenario, planner: str = 'paper',
                 name: str = DEFAULT_SCENARIO) -> Dict[str, Any]:
    """Run one scenario headless with ``planner`` and return its runs.csv row."""
    from swarm_route_core.result import result_dict
    return run_row(result_dict(run_planner(planner, scenario)), planner, name)


# One run to make: (scenario name, planner, the run's scenario).
Task = Tuple[str, str, Scenario]


def _task_row(task: Task) -> Dict[str, Any]:
    name, planner, scenario = task
    return headless_row(scenario, planner, name)


def _worker_init() -> None:
    # The parent alone handles Ctrl-C and SIGTERM and then terminates the pool.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _headless_rows(tasks: List[Task], jobs: int, scheduler: Optional[str] = None,
                   row: Callable[[Task], Dict[str, Any]] = _task_row
                   ) -> Iterable[Dict[str, Any]]:
    if scheduler is not None:
        from .cluster import cluster_rows
        yield from cluster_rows(row, tasks, scheduler)
        return
    if jobs <= 1 or len(tasks) <= 1:
        for task in tasks:
            yield row(task)
        return
    pool = multiprocessing.get_context('spawn').Pool(min(jobs, len(tasks)),
                                                     initializer=_worker_init)
    try:
        yield from pool.imap_unordered(row, tasks, chunksize=1)
        pool.close()
    finally:
        pool.terminate()
        pool.join()


def _refuse_planners_without_nodes(planners: Sequence[str]) -> None:
    """Refuse, in one line, planners that have no ROS nodes (only the PSO profiles do)."""
    refused = [p for p in planners if p not in PSO_PLANNERS]
    if refused:
        raise ExperimentError(f'--planner {",".join(refused)} cannot run with --ros: only '
                              f'{" and ".join(PSO_PLANNERS)} have ROS nodes; run the others '
                              'headless (without --ros)')


def _ros_rows(plan: ExperimentPlan, tasks: List[Task],
              failures: List[str]) -> Iterable[Dict[str, Any]]:
    """
    Run ``tasks`` through the nodes: one swarm per robot count, every run an episode of it.

    The runs go robot count by robot count (so one swarm is up at a time); a run that fails
    is recorded in ``failures`` and its swarm started afresh for the next.
    """
    from swarm_route_core.result import result_dict
    from swarm_route_util.parameters import ParameterError

    from ..running.episodes import EpisodeSwarm
    from ..running.launcher import LaunchError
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


# ---------------------------------------------------------------- progress

class Progress:
    """A one-line progress bar on a stream: cells and runs done, and the time left."""

    WIDTH = 24

    def __init__(self, cells: Dict[Any, int], done: Dict[Any, int], stream: TextIO):
        """Track ``cells`` (cell -> runs it needs) of which ``done`` are finished already."""
        self.needed = dict(cells)
        self.done = {cell: min(done.get(cell, 0), need) for cell, need in cells.items()}
        self.total = sum(cells.values())
        self.start_done = sum(self.done.values())
        self.stream = stream
        self.began = time.monotonic()
        self.tty = hasattr(stream, 'isatty') and stream.isatty()
        self._last_line = 0.0

    def cells_done(self) -> int:
        """Return how many cells have all their runs."""
        return sum(1 for cell, need in self.needed.items() if self.done[cell] >= need)

    def runs_done(self) -> int:
        """Return how many runs of the grid are finished."""
        return sum(self.done.values())

    def advance(self, cell: Any) -> None:
        """Count one finished run of ``cell`` and redraw."""
        self.done[cell] = self.done.get(cell, 0) + 1
        self.show()

    def text(self) -> str:
        """Return the bar's text."""
        done = self.runs_done()
        fraction = done / self.total if self.total else 1.0
        filled = int(round(self.WIDTH * fraction))
        elapsed = time.monotonic() - self.began
        now = done - self.start_done
        if done >= self.total:
            eta = 'done'
        elif now:
            eta = f'ETA {_clock(elapsed / now * (self.total - done))}'
        else:
            eta = 'ETA --:--'
        return (f"[{'#' * filled}{'.' * (self.WIDTH - filled)}] cells "
                f'{self.cells_done()}/{len(self.needed)}, runs {done}/{self.total}, '
                f'{_clock(elapsed)} elapsed, {eta}')

    def show(self, final: bool = False) -> None:
        """Redraw in place on a terminal; elsewhere print a line every 5 s and at the end."""
        now = time.monotonic()
        if self.tty:
            self.stream.write('\r' + self.text() + ('\n' if final else ''))
        elif final or now - self._last_line >= 5.0:
            self.stream.write(self.text() + '\n')
            self._last_line = now
        self.stream.flush()


def _clock(seconds: float) -> str:
    seconds = max(0, int(math.ceil(seconds)))
    return f'{seconds // 60:d}:{seconds % 60:02d}'


# ---------------------------------------------------------------- the whole experiment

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
        _refuse_planners_without_nodes(plan.planners)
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
        row_of = _task_row
    produced = (_ros_rows(plan, todo, failures) if plan.ros
                else _headless_rows(todo, plan.jobs, plan.scheduler, row_of))
    try:
        for row in produced:
            stream.write(_csv_line(format_row(row)))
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


# ---------------------------------------------------------------- command line

def _comma_list(kind: Callable, what: str, allowed: Callable[[Any], bool], rule: str,
                descending: bool = False) -> Callable[[str], tuple]:
    """Return an argparse type for a comma-separated list of ``kind`` values, sorted."""
    def parse(text: str) -> tuple:
        values = []
        for part in text.split(','):
            try:
                value = kind(part)
            except ValueError:
                raise argparse.ArgumentTypeError(
                    f'must be a comma-separated list of {what} (got {text!r})') from None
            if not allowed(value):
                raise argparse.ArgumentTypeError(f'{rule} (got {part!r})')
            values.append(value)
        return tuple(sorted(set(values), reverse=descending))
    return parse


_int_list = _comma_list(int, 'integers', lambda v: v >= 1, 'robot counts must be >= 1')
_angle_list = _comma_list(float, 'angles in degrees', lambda v: 0.0 < v < 180.0,
                          'angles must lie in (0, 180)', descending=True)
_planner_list = _comma_list(str, 'planner names', lambda v: v in PLANNERS,
                            f'planners must be among {", ".join(PLANNERS)}')


def scenario_files(text: str) -> List[str]:
    """
    Return the scenario files a ``--scenario`` value names, in the order given.

    The value is a comma-separated list of YAML files and folders; a folder stands for its
    ``*.yaml`` files (not its subfolders), by name. A file named twice counts once.
    """
    files: List[str] = []
    for part in text.split(','):
        if not part:
            raise ExperimentError(f'--scenario: empty name in {text!r}')
        if os.path.isdir(part):
            found = sorted(glob.glob(os.path.join(part, '*.yaml')))
            if not found:
                raise ExperimentError(f'--scenario: folder {part} holds no *.yaml file')
        else:
            found = [part]
        files += [path for path in found if os.path.normpath(path) not in
                  {os.path.normpath(f) for f in files}]
    return files


def scenario_names(files: Sequence[str]) -> List[str]:
    """
    Return a short, distinct runs.csv name for each file: its name without ``.yaml``.

    Files of the same name are told apart by as many parent folders as it takes
    (``hard/open`` beside ``open``).
    """
    parts = [os.path.normpath(os.path.splitext(path)[0]).split(os.sep) for path in files]
    depth = [1] * len(files)
    while True:
        names = ['/'.join(p[-d:]) for p, d in zip(parts, depth)]
        clash = [i for i, name in enumerate(names) if names.count(name) > 1
                 and depth[i] < len(parts[i])]
        if not clash:
            break
        for i in clash:
            depth[i] += 1
    for name, path in zip(names, files):
        if names.count(name) > 1 or ',' in name:
            raise ExperimentError(f'--scenario: cannot name {path} apart from the others')
    return names


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'must be an integer (got {text!r})') from None
    if value < 1:
        raise argparse.ArgumentTypeError(f'must be an integer >= 1 (got {text!r})')
    return value


def add_experiments_parser(commands) -> argparse.ArgumentParser:
    """Add the ``experiments`` subcommand to the subparsers object ``commands``."""
    parser = commands.add_parser(
        'experiments', help="the paper's grid of runs: runs.csv, report.md, figures",
        description=__doc__.strip().splitlines()[0])
    parser.add_argument('--robots', metavar='N,N,...', type=_int_list, default=PAPER_ROBOTS,
                        help="robot counts (default 6,8,9,10,12, the paper's)")
    parser.add_argument('--angles', metavar='DEG,DEG,...', type=_angle_list,
                        default=(90.0, 60.0), help='drift angles in degrees (default 60,90)')
    parser.add_argument('--no-drift-baseline', action='store_true',
                        help='also run every robot count without drift')
    parser.add_argument('--seeds', metavar='S', type=_positive_int, default=20,
                        help='seeds 1..S in every cell (default 20, the paper\'s "best of 20")')
    parser.add_argument('--scenario', metavar='FILE,...',
                        help='scenario YAML files or folders of them, comma-separated '
                        "(default: the paper's setup)")
    parser.add_argument('--planner', metavar='NAME,...', type=_planner_list,
                        default=('paper',),
                        help='planners to run side by side: paper, safe (PSO profiles), apf '
                        '(potential field); default paper')
    parser.add_argument('--base', choices=('ideal', 'unicycle', 'external'),
                        help='what moves the robots: ideal (the paper) or unicycle (the '
                             "stand-in's bases, headless or with --ros; docs/driving.md); "
                             "default: each scenario's own")
    parser.add_argument('--max-iterations', metavar='K', type=_positive_int,
                        help="give up a run after K iterations (default: the scenario's)")
    parser.add_argument('--ros', action='store_true',
                        help='run every run through the real ROS 2 nodes: one swarm per '
                        'robot count, every run an episode of it (/swarm/reset)')
    parser.add_argument('--single-process', action='store_true',
                        help='with --ros: all nodes of a run in this process')
    parser.add_argument('--jobs', metavar='N', type=_positive_int,
                        default=os.cpu_count() or 1,
                        help='parallel processes for headless runs (default: the CPU count)')
    parser.add_argument('--scheduler', metavar='ADDRESS',
                        help='send the headless runs to the workers of this dask.distributed '
                        'scheduler (tcp://host:8786) instead of --jobs local processes')
    parser.add_argument('--readings', metavar='CHOICE,...', nargs='?', const='all',
                        help="run the grid under every combination of the paper's open "
                        'choices (all, or the named ones: '
                        + ', '.join(choice.field for choice in OPEN_CHOICES)
                        + '); writes readings.md, readings.csv and a figure')
    parser.add_argument('--out', metavar='DIR',
                        help='output folder (default: experiments, or readings with '
                        '--readings); a rerun resumes there')
    parser.add_argument('--no-figures', action='store_true',
                        help='write runs.csv and report.md only')
    parser.set_defaults(handler=experiments_command)
    return parser


def plan_from_arguments(args: argparse.Namespace) -> ExperimentPlan:
    """Return the plan the parsed command line asks for."""
    if args.single_process and not args.ros:
        raise ExperimentError('--single-process needs --ros')
    if args.scheduler is not None and args.ros:
        raise ExperimentError('--scheduler sends headless runs; it cannot run with --ros')
    readings: Tuple[str, ...] = ()
    if args.readings is not None:
        from .readings import choice_fields
        try:
            readings = choice_fields(args.readings)
        except ValueError as error:
            raise ExperimentError(str(error)) from None
        if args.ros or tuple(args.planner) != ('paper',):
            raise ExperimentError("--readings runs the paper's method headless: it takes "
                                  'neither --ros nor --planner')
        if args.scenario and len(scenario_files(args.scenario)) > 1:
            raise ExperimentError('--readings takes one --scenario (the base of every '
                                  'reading)')
    out = args.out or ('readings' if readings else 'experiments')
    planners = planner_order(args.planner)
    if args.ros:
        _refuse_planners_without_nodes(planners)
    if args.scenario:
        files = scenario_files(args.scenario)
        named = [NamedScenario(name, load_scenario(path), path)
                 for name, path in zip(scenario_names(files), files)]
    else:
        named = [NamedScenario(DEFAULT_SCENARIO, Scenario())]
    named = [replace(n, scenario=n.scenario.with_overrides(max_iterations=args.max_iterations,
                                                           base=args.base))
             for n in named]
    refused = next((n for n in named if n.scenario.base not in ('ideal', 'unicycle')), None)
    if refused is not None:
        how = ("(episodes put only the stand-in world's robots back at their starts)"
               if args.ros else 'headless')
        raise ExperimentError(f'{refused.file or refused.name}: base: experiments moves only '
                              f'ideal and unicycle bases {how} (got {refused.scenario.base!r})')
    for n in named:
        # A layout that cannot be realised is bad input: say so before any run starts (the
        # largest swarm of the first seed; other seeds may still fail, and are reported
        # then).
        resolve(n.scenario.with_overrides(robots=max(args.robots), seed=1))
    if readings:
        from .readings import all_readings, reading_label
        first = named[0]
        if not first.scenario.is_paper:
            raise ExperimentError(f'--readings: {first.name} turns safe-profile options on; '
                                  "the readings are of the paper's method")
        named = [NamedScenario(reading_label(r), first.scenario.with_overrides(**r), first.file)
                 for r in all_readings(readings)]
    base = named[0].scenario
    angles = tuple(args.angles) + ((NO_DRIFT,) if args.no_drift_baseline else ())
    command = ['./swarm-route experiments', '--robots', ','.join(map(str, args.robots)),
               '--angles', ','.join(f'{a:g}' for a in sorted(args.angles)),
               '--seeds', str(args.seeds)]
    if planners != ('paper',):
        command += ['--planner', ','.join(planners)]
    if args.base:
        command += ['--base', args.base]
    for flag, value in (('--no-drift-baseline', args.no_drift_baseline), ('--ros', args.ros),
                        ('--single-process', args.single_process),
                        ('--no-figures', args.no_figures)):
        if value:
            command.append(flag)
    for flag, value in (('--scenario', args.scenario),
                        ('--max-iterations', args.max_iterations),
                        ('--readings', args.readings), ('--scheduler', args.scheduler)):
        if value is not None:
            command += [flag, str(value)]
    if not args.ros and args.scheduler is None:
        command += ['--jobs', str(args.jobs)]
    command += ['--out', out]
    return ExperimentPlan(base=base, robots=tuple(args.robots), angles=angles,
                          seeds=args.seeds, out=out, ros=args.ros,
                          single_process=args.single_process, jobs=args.jobs,
                          scenario_file=named[0].file, figures=not args.no_figures,
                          command=' '.join(command), planners=planners,
                          scenarios=tuple(named), scheduler=args.scheduler,
                          readings=readings)


def experiments_command(args: argparse.Namespace) -> int:
    """
    Run the experiments; return the exit status.

    0 all runs done and the outputs written, 1 some ROS runs failed to launch (rerun to
    retry them), 2 bad input (one line on stderr), 130 interrupted (finished runs kept).
    """
    try:
        plan = plan_from_arguments(args)
        outcome = run_experiments(plan)
    except (ExperimentError, ScenarioError, ClusterError) as error:
        sys.stderr.write(f'swarm-route experiments: error: {error}\n')
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        sys.stderr.write('swarm-route experiments: interrupted; finished runs are kept\n')
        return EXIT_INTERRUPTED
    if outcome.interrupted:
        return EXIT_INTERRUPTED
    for failure in outcome.failures:
        sys.stderr.write(f'swarm-route experiments: run failed to launch: {failure}\n')
    print(f'{outcome.runs_now} runs now, {outcome.runs_reused} reused; wrote '
          + ', '.join(outcome.files))
    return EXIT_FAILED if outcome.failures else EXIT_OK
