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

The command line: its options, the :class:`ExperimentPlan` they ask for (bad input refused
in one line before any run starts) and the exit status. What the runs are, and how a rerun
resumes, is :mod:`experiments`.
"""

import argparse
from dataclasses import replace
import glob
import os
import sys
from typing import Any, Callable, List, Sequence, Tuple

from swarm_route_core.method.readings import OPEN_CHOICES
from swarm_route_core.planners import PLANNERS
from swarm_route_core.scenario import load_scenario, resolve, Scenario, ScenarioError

from .cluster import ClusterError
from .experiment_plan import ExperimentError, ExperimentPlan, NamedScenario
from .experiments import run_experiments
from .node_runs import refuse_planners_without_nodes
from .report_stats import planner_order
from .run_rows import DEFAULT_SCENARIO, NO_DRIFT

PAPER_ROBOTS = (6, 8, 9, 10, 12)
PAPER_ANGLES = (60.0, 90.0)
EXIT_OK = 0
EXIT_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130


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
        description="The paper's grid of runs (robot counts x drift angles x seeds, for each "
                    'planner and scenario), its tables and its figures: runs.csv, report.md '
                    'and PNGs in --out; a rerun resumes there. Exit status: 0 done, 1 some ROS '
                    'runs failed to launch, 2 bad input, 130 interrupted.')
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
                        help='planners to run side by side: paper, safe (PSO profiles), apf '
                        '(potential field); default paper, or safe when every scenario runs '
                        'on a driven base (--base unicycle)')
    parser.add_argument('--base', choices=('ideal', 'unicycle'),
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


def _planners(args: argparse.Namespace, named: Sequence[NamedScenario]) -> Tuple[str, ...]:
    """Return the planners asked for: the paper's where it is reproduced, else safe."""
    # Safe when every run drives a base (issue 33); the readings are of the paper's method.
    driven = all(n.scenario.is_driven for n in named) and args.readings is None
    planners = planner_order(args.planner or (('safe',) if driven else ('paper',)))
    if args.ros:
        refuse_planners_without_nodes(planners)
    return planners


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
        if args.ros or args.planner not in (None, ('paper',)):
            raise ExperimentError("--readings runs the paper's method headless: it takes "
                                  'neither --ros nor --planner')
        if args.scenario and len(scenario_files(args.scenario)) > 1:
            raise ExperimentError('--readings takes one --scenario (the base of every '
                                  'reading)')
    out = args.out or ('readings' if readings else 'experiments')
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
    planners = _planners(args, named)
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
