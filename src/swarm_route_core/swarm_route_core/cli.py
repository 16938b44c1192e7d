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
The core's own command line: ``python -m swarm_route_core simulate [options]``.

The headless simulator with the scenario options of ``./swarm-route simulate`` and the same
JSON result, in an environment without ROS (``pip install src/swarm_route_core``). The
``./swarm-route`` command builds on the parts here: the scenario options, the error
handling and the report.

Exit status: 0 complete, 1 not complete (``max_iterations`` ran out, or the run failed),
2 bad input (one line on stderr naming the problem, never a traceback), 130 interrupted.
"""

import argparse
import json
import math
import os
import sys
from typing import Any, Callable, Dict, List, Optional

import yaml

from .result import result_dict, RunRecord, summary_text
from .scenario import (BASES, load_scenario, PROFILES, resolve, Scenario, ScenarioError,
                       SENSING_MODES)
from .simulator import simulate

EXIT_COMPLETE = 0
EXIT_NOT_COMPLETE = 1
EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130
# The bases each command moves; every other command moves ideal bases only, so far (the
# nodes' cmd_vel / odom interfaces are yet to come; docs/driving.md). External bases are
# driven through ROS, never headless.
COMMAND_BASES = {'simulate': ('ideal', 'unicycle'), **{command: BASES for command in (
    'run', 'demo', 'serve', 'robot', 'world', 'coordinator', 'bases', 'irsim')}}


# The profile of a run whose scenario file has no safety section and no --profile is given:
# the paper's method where the paper is reproduced (ideal bases), the safe one where a user
# commands a swarm to arrive (serve, and every driven base).
SAFE_COMMANDS = ('serve',)
PROFILE_DEFAULT_TEXT = ("the scenario file's safety section, else safe on a driven base "
                        '(--base unicycle or external, --sim irsim) and paper on the ideal one')
PROFILE_DEFAULTS = {
    **{command: "the scenario file's safety section, else safe (a swarm commanded to arrive)"
       for command in SAFE_COMMANDS},
    'coordinator': (PROFILE_DEFAULT_TEXT + '; with --serve safe, as serve (give every host '
                    'of a serving swarm the same --profile)')}


def default_profile(command: Optional[str], scenario: Scenario) -> str:
    """Return the profile ``command`` runs ``scenario`` with when none is asked for."""
    return 'safe' if command in SAFE_COMMANDS or scenario.is_driven else 'paper'


def _names_profile(path: Optional[str]) -> bool:
    """Return True if the scenario file ``path`` (already loaded once) has a safety section."""
    if not path:
        return False
    with open(path, encoding='utf-8') as stream:
        data = yaml.safe_load(stream)
    return isinstance(data, dict) and 'safety' in data


class UsageError(Exception):
    """Bad command-line input: reported in one line, exit status 2."""


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line and exit with status 2."""

    def error(self, message):
        """Print ``prog: error: message`` alone and exit 2."""
        sys.stderr.write(f'{self.prog}: error: {message}\n')
        sys.exit(EXIT_BAD_INPUT)


def ranged(kind: Callable, low: float, high: float = math.inf, open_ends: bool = False,
           what: str = 'a number') -> Callable[[str], float]:
    """Return an argparse type accepting ``kind`` values in ``[low, high]`` (or open)."""
    def parse(text: str):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f'must be {what} (got {text!r})') from None
        inside = low < value < high if open_ends else low <= value <= high
        if not (inside and math.isfinite(value)):
            bounds = f'in ({low:g}, {high:g})' if open_ends else f'>= {low:g}'
            raise argparse.ArgumentTypeError(f'must be {what} {bounds} (got {text!r})')
        return value
    return parse


def finite(text: str) -> float:
    """Return ``text`` as a float; refuse (argparse's one line) what is no finite number."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'must be a number (got {text!r})') from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f'must be a finite number (got {text!r})')
    return value


def add_scenario_options(parser: argparse.ArgumentParser) -> None:
    """Add the options that pick and change the scenario (the same on every host)."""
    parser.add_argument('--scenario', metavar='FILE',
                        help="scenario YAML file (default: the paper's setup)")
    paper = Scenario()
    parser.add_argument('--robots', metavar='N', type=ranged(int, 1, what='an integer'),
                        help="number of robots (default: the scenario's; the paper's setup: "
                             f'{paper.robots})')
    parser.add_argument('--seed', metavar='S', type=ranged(int, 0, what='an integer'),
                        help='scenario seed: obstacles, starts and every robot stream '
                             f"(default: the scenario's; the paper's setup: {paper.seed})")
    drift = parser.add_mutually_exclusive_group()
    drift.add_argument('--drift-angle', metavar='DEG',
                       type=ranged(float, 0.0, 180.0, open_ends=True, what='an angle'),
                       help='circular drift angle in degrees (the paper uses 60 and 90; '
                            f"default: the scenario's, the paper's setup: "
                            f'{paper.drift_angle_deg:g})')
    drift.add_argument('--no-drift', action='store_true',
                       help="turn the circular drift off (the paper's Fig. 3)")
    parser.add_argument('--max-iterations', metavar='K',
                        type=ranged(int, 1, what='an integer'),
                        help="give up after K iterations (default: the scenario's; the "
                             f"paper's setup: {paper.max_iterations})")
    parser.add_argument('--profile', choices=PROFILES,
                        help="the method's options: paper (the paper's method exactly) or safe "
                             '(swept check, drift fallback, robot radius, constriction, '
                             'stagnation escape, target attraction); default: '
                             + PROFILE_DEFAULTS.get(parser.prog.split()[-1], PROFILE_DEFAULT_TEXT))


def scenario_from_arguments(args: argparse.Namespace) -> Scenario:
    """
    Load the scenario file (or the paper's defaults) and apply the options.

    A base the command does not move (:data:`COMMAND_BASES`) is refused: never silently
    run another. Without ``--profile`` and a safety section in the file the profile is
    :func:`default_profile`'s.
    """
    scenario = load_scenario(args.scenario) if args.scenario else Scenario()
    scenario = scenario.with_overrides(
        robots=args.robots, seed=args.seed, max_iterations=args.max_iterations,
        base=getattr(args, 'base', None), sensing=getattr(args, 'sensing', None),
        drift_enabled=False if args.no_drift else (True if args.drift_angle else None),
        drift_angle_deg=args.drift_angle)
    command = getattr(args, 'command', None)
    profile = getattr(args, 'profile', None)
    if profile is None and hasattr(args, 'profile') and not _names_profile(args.scenario):
        serving = command == 'coordinator' and getattr(args, 'serve', False)
        profile = default_profile('serve' if serving else command, scenario)
    if profile:
        scenario = scenario.with_profile(profile)
    bases = COMMAND_BASES.get(command, BASES[:1])
    if scenario.base not in bases:
        raise ScenarioError(f'{scenario.source}: base: {command} moves only {" and ".join(bases)} '
                            f'bases so far (got {scenario.base!r})')
    return scenario


def write_json(path: str, result: dict) -> None:
    """Write ``result`` to ``path``, creating its folder; OSError becomes a UsageError."""
    make_folder(path)
    try:
        with open(path, 'w', encoding='utf-8') as stream:
            json.dump(result, stream, indent=1, allow_nan=False)
            stream.write('\n')
    except OSError as error:
        raise UsageError(f'cannot write {path}: {error.strerror}') from None


def make_folder(path: str) -> None:
    """Create the folder of ``path`` if it has one; OSError becomes a UsageError."""
    folder = os.path.dirname(path)
    if folder:
        try:
            os.makedirs(folder, exist_ok=True)
        except OSError as error:
            raise UsageError(f'cannot create {folder}: {error.strerror}') from None


def report(record: RunRecord, json_path: Optional[str]) -> Dict[str, Any]:
    """Print the run's summary, write its JSON result to ``json_path``; return the result."""
    result = result_dict(record)
    print(summary_text(result))
    if json_path:
        write_json(json_path, result)
    return result


def exit_status(record: RunRecord) -> int:
    """Return the exit status of a finished run: complete or not."""
    return EXIT_COMPLETE if record.complete else EXIT_NOT_COMPLETE


# What each base is, for --help.
BASE_HELP = {'ideal': 'ideal (at once to each PSO position, the paper)',
             'unicycle': 'unicycle (the follower drives a kinematic stand-in, docs/driving.md)',
             'external': 'external (bases outside swarm_route, on cmd_vel/goal_pose and odom)'}


def add_base_option(parser: argparse.ArgumentParser) -> None:
    """Add ``--base``: what moves the robots, offering only the bases the command moves."""
    bases = COMMAND_BASES.get(parser.prog.split()[-1], BASES[:1])
    parser.add_argument('--base', choices=bases,
                        help='what moves the robots: ' + ', '.join(BASE_HELP[b] for b in bases)
                             + "; default: the scenario's own (ideal)")


def add_simulate_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``simulate``: the scenario's, the base and the JSON result file."""
    add_scenario_options(parser)
    add_base_option(parser)
    add_sensing_option(parser)
    parser.add_argument('--json', metavar='FILE', help='write the JSON result to FILE')


def add_sensing_option(parser: argparse.ArgumentParser) -> None:
    """Add ``--sensing``: how the robots learn obstacles (docs/sensing.md)."""
    parser.add_argument('--sensing', choices=SENSING_MODES,
                        help='how robots learn obstacles: corners (the world tells every corner '
                             "within range, the paper) or scan (each robot's range scans and "
                             "perception, docs/sensing.md); default: the scenario's own (corners)")


def simulate_command(args: argparse.Namespace) -> int:
    """Run the headless simulator and report."""
    record = simulate(resolve(scenario_from_arguments(args)))
    report(record, args.json)
    return exit_status(record)


def dispatch(args: argparse.Namespace, prog: str) -> int:
    """Run the parsed subcommand's handler; turn bad input and Ctrl-C into exit statuses."""
    try:
        return args.handler(args)
    except (ScenarioError, UsageError) as error:
        sys.stderr.write(f'{prog} {args.command}: error: {error}\n')
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        sys.stderr.write(f'{prog} {args.command}: interrupted\n')
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        # The reader (say `| head`) went away: not an error of ours.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_COMPLETE


def build_parser() -> argparse.ArgumentParser:
    """Return the parser of the core's subcommands."""
    parser = Parser(prog='python -m swarm_route_core',
                    description='The swarm_route method headless, without ROS.')
    commands = parser.add_subparsers(dest='command', metavar='COMMAND', parser_class=Parser)
    commands.required = True
    simulate_parser = commands.add_parser(
        'simulate', help="run the paper's method headless (no ROS), print a summary")
    add_simulate_arguments(simulate_parser)
    simulate_parser.set_defaults(handler=simulate_command)
    return parser


def main(argv: Optional[List[str]] = None) -> int:
    """Parse ``argv`` and run the subcommand; return the exit status."""
    return dispatch(build_parser().parse_args(argv), 'python -m swarm_route_core')
