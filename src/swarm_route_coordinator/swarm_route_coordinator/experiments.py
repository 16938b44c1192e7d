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

Every cell (robot count, drift angle) runs seeds ``1..S``, so all cells see the same obstacle
layouts and start positions. Each finished run is appended to ``DIR/runs.csv`` at once
(flushed per row). ``DIR/experiment.json`` records what a run means there: the scenario
(without robots, seed and drift, which are per row) and the mode (headless, or ROS in
processes or in one process). A rerun into the same ``DIR`` with the same scenario and mode
resumes: it skips every (robots, angle, seed) already in ``runs.csv``, so it may also widen the
grid (more seeds, more robot counts). A rerun with another scenario or mode refuses, naming
what differs: use another ``--out`` or remove the folder.
"""

import argparse
from dataclasses import dataclass, replace
import json
import math
import multiprocessing
import os
import signal
import sys
import time
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, TextIO, Tuple

from swarm_route_world.scenario import (load_scenario, resolve, Scenario, scenario_summary,
                                        ScenarioError)

from .report import (angle_key, angle_text, format_row, NO_DRIFT, parse_row,
                     report_markdown, RUN_COLUMNS, run_key, run_row)

RUNS_FILE = 'runs.csv'
MANIFEST_FILE = 'experiment.json'
REPORT_FILE = 'report.md'
MANIFEST_FORMAT = 1
PAPER_ROBOTS = (6, 8, 9, 10, 12)
PAPER_ANGLES = (60.0, 90.0)
EXIT_OK = 0
EXIT_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130


class ExperimentError(ValueError):
    """Experiments that cannot run as asked (bad input, or a DIR of other settings)."""


@dataclass(frozen=True)
class ExperimentPlan:
    """
    What to run and where.

    ``angles`` holds drift angles in degrees and :data:`NO_DRIFT` for the baseline; ``base``
    is the scenario every run derives from (robots, seed and drift are set per run).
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

    @property
    def mode(self) -> str:
        """Return how runs are made: ``headless``, ``ros-processes`` or ``ros-one-process``."""
        if not self.ros:
            return 'headless'
        return 'ros-one-process' if self.single_process else 'ros-processes'

    def cells(self) -> List[Tuple[int, Any]]:
        """Return the cells ``(robots, angle key)``, angle by angle, robots ascending."""
        return [(robots, angle_key(angle)) for angle in self.angles
                for robots in sorted(self.robots)]

    def scenario_for(self, robots: int, angle: Any, seed: int) -> Scenario:
        """Return the scenario of one run."""
        key = angle_key(angle)
        if key == NO_DRIFT:
            return replace(self.base, robots=robots, seed=seed, drift_enabled=False)
        return replace(self.base, robots=robots, seed=seed, drift_enabled=True,
                       drift_angle_deg=key)


def is_paper_scenario(scenario: Scenario) -> bool:
    """Return True if ``scenario`` is the paper's setup, whatever its robots, seed and drift."""
    default = Scenario()
    return replace(scenario, robots=default.robots, seed=default.seed,
                   drift_enabled=default.drift_enabled, drift_angle_deg=default.drift_angle_deg,
                   max_iterations=default.max_iterations) == default


def manifest(plan: ExperimentPlan) -> Dict[str, Any]:
    """Return what the rows of ``plan.out`` depend on, as JSON data."""
    scenario = scenario_summary(plan.base)
    for per_run in ('robots', 'seed', 'drift_enabled', 'drift_angle_deg', 'source'):
        scenario.pop(per_run)
    return json.loads(json.dumps({'format': MANIFEST_FORMAT, 'mode': plan.mode,
                                  'columns': list(RUN_COLUMNS), 'scenario': scenario}))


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
        if found != wanted:
            differing = sorted(_differences(found, wanted))
            raise ExperimentError(
                f'{plan.out} holds runs made with other settings ({", ".join(differing)} '
                'differ); use another --out or remove the folder')
        _drop_partial_line(runs_path)
        rows = read_rows(runs_path)
        stream = open(runs_path, 'a', encoding='utf-8', newline='')
    else:
        with open(manifest_path, 'w', encoding='utf-8') as out:
            json.dump(wanted, out, indent=1)
            out.write('\n')
        stream = open(runs_path, 'w', encoding='utf-8', newline='')
        stream.write(_csv_line(RUN_COLUMNS))
        stream.flush()
    return stream, rows


def _differences(found: Any, wanted: Any, prefix: str = '') -> Iterable[str]:
    if isinstance(found, dict) and isinstance(wanted, dict):
        for key in set(found) | set(wanted):
            yield from _differences(found.get(key), wanted.get(key), f'{prefix}{key}.')
    elif found != wanted:
        yield prefix.rstrip('.') or 'manifest'


# ---------------------------------------------------------------- one run

def headless_row(scenario: Scenario) -> Dict[str, Any]:
    """Run one scenario headless and return its runs.csv row."""
    from .result import result_dict
    from .simulator import simulate
    return run_row(result_dict(simulate(resolve(scenario))))


def _worker_init() -> None:
    # The parent alone handles Ctrl-C and SIGTERM and then terminates the pool.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _headless_rows(scenarios: List[Scenario], jobs: int) -> Iterable[Dict[str, Any]]:
    if jobs <= 1 or len(scenarios) <= 1:
        for scenario in scenarios:
            yield headless_row(scenario)
        return
    pool = multiprocessing.get_context('spawn').Pool(min(jobs, len(scenarios)),
                                                     initializer=_worker_init)
    try:
        yield from pool.imap_unordered(headless_row, scenarios, chunksize=1)
        pool.close()
    finally:
        pool.terminate()
        pool.join()


def _ros_rows(plan: ExperimentPlan, scenarios: List[Scenario],
              failures: List[str]) -> Iterable[Dict[str, Any]]:
    from swarm_route_world.parameters import ParameterError
    from .launcher import LaunchError, run_swarm
    from .result import result_dict
    for scenario in scenarios:
        label = f'{scenario.robots}_{_angle_of(scenario)}_{scenario.seed}'
        log_dir = os.path.join(plan.out, 'ros_logs', label)
        try:
            record = run_swarm(resolve(scenario), plan.scenario_file, plan.single_process,
                               log_dir, domain_id=plan.domain_id)
        except ParameterError as error:
            raise ExperimentError(str(error)) from None
        except LaunchError as error:
            failures.append(f'{label}: {error}')
            continue
        yield run_row(result_dict(record))


def _angle_of(scenario: Scenario) -> str:
    return angle_text(scenario.drift_angle_deg if scenario.drift_enabled else NO_DRIFT)


# ---------------------------------------------------------------- progress

class Progress:
    """A one-line progress bar on a stream: cells and runs done, and the time left."""

    WIDTH = 24

    def __init__(self, cells: Dict[Tuple[int, str], int], done: Dict[Tuple[int, str], int],
                 stream: TextIO):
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

    def advance(self, cell: Tuple[int, str]) -> None:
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


def run_experiments(plan: ExperimentPlan, stderr: TextIO = sys.stderr) -> Outcome:
    """Run every missing run of ``plan``, then write report.md and the figures."""
    began = time.monotonic()
    stream, rows = open_runs(plan)
    have = {run_key(row) for row in rows}
    todo = []
    cells: Dict[Tuple[int, str], int] = {}
    done: Dict[Tuple[int, str], int] = {}
    for robots, angle in plan.cells():
        cell = (robots, angle_text(angle))
        cells[cell] = plan.seeds
        for seed in range(1, plan.seeds + 1):
            if (robots, cell[1], seed) in have:
                done[cell] = done.get(cell, 0) + 1
            else:
                todo.append(plan.scenario_for(robots, angle, seed))
    reused = sum(done.values())
    progress = Progress(cells, done, stderr)
    if reused:
        stderr.write(f'resuming: {reused} runs already in {stream.name}, {len(todo)} to go\n')
    progress.show()
    failures: List[str] = []
    runs_now = 0
    interrupted = False
    produced = (_ros_rows(plan, todo, failures) if plan.ros
                else _headless_rows(todo, plan.jobs))
    try:
        for row in produced:
            stream.write(_csv_line(format_row(row)))
            stream.flush()
            rows.append(row)
            runs_now += 1
            progress.advance((row['robots'], row['angle_deg']))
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
    files = write_outputs(plan, rows, time.monotonic() - began, runs_now)
    return Outcome(runs_now, reused, failures, False, files)


def write_outputs(plan: ExperimentPlan, rows: List[Dict[str, Any]], duration_s: float,
                  runs_now: int) -> List[str]:
    """Write the figures (unless turned off) and report.md; return the paths written."""
    files = []
    figure_notes: List[Tuple[str, str]] = []
    if plan.figures:
        from .figures import draw_figures, iterations_vs_robots
        paper = is_paper_scenario(plan.base)
        path = os.path.join(plan.out, 'iterations_vs_robots.png')
        iterations_vs_robots(rows, plan.robots, plan.angles, plan.seeds, path, paper)
        figure_notes.append((os.path.basename(path), 'best-of and median iterations against '
                             'robot count' + (", the paper's points overlaid" if paper else '')))
        files.append(path)
        for name, note in draw_figures(plan.base, plan.seeds, plan.out):
            figure_notes.append((name, note))
            files.append(os.path.join(plan.out, name))
        if plan.ros:
            figure_notes.append(('note', 'the route figures are drawn from headless re-runs of '
                                 'the chosen seeds, which give the same routes as the nodes'))
    settings = {
        'mode': plan.mode, 'max_iterations': plan.base.max_iterations,
        'paper_scenario': is_paper_scenario(plan.base),
        'scenario': (plan.scenario_file or "the paper's setup (20 x 20 world, four random "
                     '2 x 2 obstacles, target (18, 18), start region [0, 2] x [0, 2])'),
        'command': plan.command,
        'duration_s': duration_s,
        'runs_now': runs_now,
    }
    text = report_markdown(rows, plan.robots, plan.angles, plan.seeds, settings, figure_notes)
    path = os.path.join(plan.out, REPORT_FILE)
    with open(path, 'w', encoding='utf-8') as out:
        out.write(text)
    files.insert(0, path)
    return files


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
    parser.add_argument('--scenario', metavar='FILE',
                        help="scenario YAML file (default: the paper's setup)")
    parser.add_argument('--max-iterations', metavar='K', type=_positive_int,
                        help="give up a run after K iterations (default: the scenario's)")
    parser.add_argument('--ros', action='store_true',
                        help='run every run through the real ROS 2 nodes (one at a time)')
    parser.add_argument('--single-process', action='store_true',
                        help='with --ros: all nodes of a run in this process')
    parser.add_argument('--jobs', metavar='N', type=_positive_int,
                        default=os.cpu_count() or 1,
                        help='parallel processes for headless runs (default: the CPU count)')
    parser.add_argument('--out', metavar='DIR', default='experiments',
                        help='output folder (default: experiments); a rerun resumes there')
    parser.add_argument('--no-figures', action='store_true',
                        help='write runs.csv and report.md only')
    parser.set_defaults(handler=experiments_command)
    return parser


def plan_from_arguments(args: argparse.Namespace) -> ExperimentPlan:
    """Return the plan the parsed command line asks for."""
    if args.single_process and not args.ros:
        raise ExperimentError('--single-process needs --ros')
    base = load_scenario(args.scenario) if args.scenario else Scenario()
    base = base.with_overrides(max_iterations=args.max_iterations)
    # A layout that cannot be realised is bad input: say so before any run starts (the
    # largest swarm of the first seed; other seeds may still fail, and are reported then).
    resolve(base.with_overrides(robots=max(args.robots), seed=1))
    angles = tuple(args.angles) + ((NO_DRIFT,) if args.no_drift_baseline else ())
    command = ['./swarm-route experiments', '--robots', ','.join(map(str, args.robots)),
               '--angles', ','.join(f'{a:g}' for a in sorted(args.angles)),
               '--seeds', str(args.seeds)]
    for flag, value in (('--no-drift-baseline', args.no_drift_baseline), ('--ros', args.ros),
                        ('--single-process', args.single_process),
                        ('--no-figures', args.no_figures)):
        if value:
            command.append(flag)
    for flag, value in (('--scenario', args.scenario),
                        ('--max-iterations', args.max_iterations)):
        if value is not None:
            command += [flag, str(value)]
    if not args.ros:
        command += ['--jobs', str(args.jobs)]
    command += ['--out', args.out]
    return ExperimentPlan(base=base, robots=tuple(args.robots), angles=angles,
                          seeds=args.seeds, out=args.out, ros=args.ros,
                          single_process=args.single_process, jobs=args.jobs,
                          scenario_file=args.scenario, figures=not args.no_figures,
                          command=' '.join(command))


def experiments_command(args: argparse.Namespace) -> int:
    """
    Run the experiments; return the exit status.

    0 all runs done and the outputs written, 1 some ROS runs failed to launch (rerun to
    retry them), 2 bad input (one line on stderr), 130 interrupted (finished runs kept).
    """
    try:
        plan = plan_from_arguments(args)
        outcome = run_experiments(plan)
    except (ExperimentError, ScenarioError) as error:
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
