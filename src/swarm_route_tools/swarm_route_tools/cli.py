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
Command-line front end of ``./swarm-route``: ``simulate``, ``run``, ``serve``, ``goto``, ...

Exit status: 0 complete, 1 not complete (``max_iterations`` ran out, or the run failed),
2 bad input (one line on stderr naming the problem, never a traceback).
"""

import argparse
import os
import shutil
import sys
from typing import List, Optional

from swarm_route_core.cli import (add_base_option, add_scenario_options, add_sensing_option,
                                  add_simulate_arguments, dispatch, EXIT_BAD_INPUT,
                                  EXIT_INTERRUPTED,
                                  EXIT_NOT_COMPLETE, exit_status, finite,
                                  make_folder, Parser, ranged, report as core_report,
                                  scenario_from_arguments, UsageError)
from swarm_route_core.scenario import resolve, UNICYCLE_BASE
from swarm_route_util.process_end import end_process
from swarm_route_util.signals import interrupt_on_sigterm

from .benchmarks.bench import add_bench_parser
from .running.hosts import add_host_parsers
from .running.log_folder import new_log_folder
from .running.options import (add_discovery_server_option, add_drive_options,
                              add_foxglove_option, add_observers_option, add_ros_arguments,
                              driving_from, sim_problem)
from .running.soak import add_soak_parser
from .running.watch import add_watch_parser
from .studies.experiments_cli import add_experiments_parser


def add_scenario_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options shared by every command that runs a scenario, and its outputs."""
    add_simulate_arguments(parser)
    parser.add_argument('--plot', metavar='FILE', help='draw the routes into a PNG file')


def _check_new_bag(path: str) -> str:
    """Return ``path`` if a bag can be created there; rosbag2 never overwrites one."""
    if os.path.exists(path):
        raise UsageError(f'{path} exists already; a bag is never overwritten')
    return path


# What a bag folder written by our recorder holds; demo replaces such a folder only.
_BAG_FILES = ('metadata.yaml', '.mcap')


def _replace_old_bag(path: str) -> None:
    """Remove the bag of an earlier demo at ``path``, refusing a folder that is not one."""
    if not os.path.exists(path):
        return
    names = os.listdir(path) if os.path.isdir(path) else None
    if names is None or not all(n.endswith(_BAG_FILES) for n in names):
        raise UsageError(f'{path} exists and is not a bag; move it away or pass --no-record')
    shutil.rmtree(path)


def report(record, json_path: Optional[str], plot_path: Optional[str],
           animate_path: Optional[str] = None) -> int:
    """Print the summary, write the JSON, the plot and the animation; return the exit status."""
    result = core_report(record, json_path)
    if plot_path:
        from .studies.plots import plot_routes, scenario_label
        make_folder(plot_path)
        plot_routes(result, plot_path, name=scenario_label(record.resolved.scenario.source))
    if animate_path:
        from .studies.animation import animate_routes
        make_folder(animate_path)
        frames = animate_routes(result, animate_path)
        print(f'wrote {animate_path} ({frames} frames)', flush=True)
    return exit_status(record)


def file_ending(ending: str):
    """Return an argparse type: a file name that ends in ``ending`` (as ``.gif``)."""
    def checked(text: str) -> str:
        if not text.lower().endswith(ending):
            raise argparse.ArgumentTypeError(f'{text!r}: the file name must end in {ending}')
        return text
    return checked


def add_animate_option(parser: argparse.ArgumentParser) -> None:
    """Add ``--animate FILE.gif`` (simulate, inspect)."""
    parser.add_argument('--animate', metavar='FILE.gif', type=file_ending('.gif'),
                        help='write the run as an animated GIF: robots moving, obstacles '
                             'appearing as they are discovered')


def simulate_command(args: argparse.Namespace) -> int:
    """Run the headless simulator and report."""
    from swarm_route_core.simulator import simulate
    return report(simulate(resolve(scenario_from_arguments(args))), args.json, args.plot,
                  args.animate)


def _swarm_text(scenario, single_process: bool, sim: str = 'stand-in') -> str:
    """Return which nodes a swarm of ``scenario`` has, and in how many processes."""
    stand_in = scenario.base == UNICYCLE_BASE
    nodes = scenario.robots + 2 + stand_in
    bases = ', stand-in bases' if sim == 'stand-in' else ', the IR-SIM bridge'
    return (f'world, coordinator{bases if stand_in else ""} and '
            f'{scenario.robots} robots '
            f'({"one process" if single_process else f"{nodes} processes"})')


def _driven_scenario(args: argparse.Namespace):
    """Return the resolved scenario of ``run``, ``demo`` or ``serve`` (``--sim``: its base)."""
    problem = sim_problem(args)
    if problem:
        raise UsageError(problem)
    return resolve(scenario_from_arguments(args))


def _prestart(args: argparse.Namespace) -> None:
    """Start the fork server of the node processes now: its imports overlap this command's."""
    if not args.single_process and getattr(args, 'sim', None) != 'irsim':
        from .running.node_forks import prestart_fork_server
        prestart_fork_server()


def run_command(args: argparse.Namespace) -> int:
    """Run the swarm through the real ROS 2 nodes and report."""
    _prestart(args)
    from swarm_route_util.parameters import ParameterError
    from .running.launcher import run_swarm
    from .running.live_view import FoxgloveAddressError
    from .running.node_specs import Deadlines
    from .running.run_end import LaunchError, RunInterrupted
    resolved = _driven_scenario(args)
    if args.record:
        _check_new_bag(args.record)
    log_dir = new_log_folder('run')
    print(f'starting {_swarm_text(resolved.scenario, args.single_process, args.sim)}'
          + ('' if args.single_process else f', node logs in {log_dir}'), flush=True)
    try:
        record = run_swarm(resolved, args.scenario, args.single_process, log_dir,
                           Deadlines(args.startup_timeout, args.step_deadline),
                           record_dir=args.record,
                           discovery_server=getattr(args, 'discovery_server', False),
                           driving=driving_from(args), foxglove=args.foxglove,
                           observers=getattr(args, 'observers', 0))
    except (ParameterError, FoxgloveAddressError) as error:
        raise UsageError(str(error)) from None
    except LaunchError as error:
        sys.stderr.write(f'swarm-route {args.command}: FAILED: {error}\n')
        if error.record is not None:
            report(error.record, args.json, args.plot)   # what it gathered, and why it failed
        return EXIT_NOT_COMPLETE
    except RunInterrupted as stop:
        sys.stderr.write(f'swarm-route {args.command}: interrupted; every node is stopped\n')
        if stop.record is not None:
            report(stop.record, args.json, args.plot)   # the partial result, so marked
        return EXIT_INTERRUPTED
    finally:
        if args.record and os.path.exists(os.path.join(args.record, 'metadata.yaml')):
            print(f'recorded the run into {args.record}', flush=True)
    return report(record, args.json, args.plot)


def serve_command(args: argparse.Namespace) -> int:
    """Start the swarm and keep it up, serving /swarm/navigate, until Ctrl-C."""
    _prestart(args)
    from swarm_route_util.parameters import ParameterError
    from .running.launcher import serve_swarm
    from .running.live_view import FoxgloveAddressError
    from .running.node_specs import Deadlines
    from .running.run_end import LaunchError
    resolved = _driven_scenario(args)
    log_dir = new_log_folder('serve')
    nodes = _swarm_text(resolved.scenario, args.single_process, args.sim)
    profile = 'paper' if resolved.scenario.is_paper else (
        'safe' if resolved.scenario.with_profile('safe') == resolved.scenario else 'own')
    print(f'serving /swarm/navigate ({profile} profile): {nodes}'
          + ('' if args.single_process else f', node logs in {log_dir}')
          + '; send goals with ./swarm-route goto X Y, stop with Ctrl-C', flush=True)

    def say(line: str) -> None:
        print(line, flush=True)
    try:
        status = serve_swarm(resolved, args.scenario, args.single_process, log_dir,
                             Deadlines(args.startup_timeout, args.step_deadline),
                             discovery_server=args.discovery_server, say=say,
                             driving=driving_from(args), foxglove=args.foxglove)
    except (ParameterError, FoxgloveAddressError) as error:
        raise UsageError(str(error)) from None
    except LaunchError as error:
        sys.stderr.write(f'swarm-route serve: FAILED: {error}\n')
        return EXIT_NOT_COMPLETE
    print('stopped: every node is stopped', flush=True)
    return status


def goto_command(args: argparse.Namespace) -> int:
    """Send the serving swarm to (X, Y); show the progress; print the result."""
    from .running.goto import goto
    return goto((args.x, args.y), args.max_iterations, args.timeout)


def demo_command(args: argparse.Namespace) -> int:
    """Run the paper's setup through the real nodes; write the picture, JSON and bag."""
    args.json = os.path.join(args.out, 'result.json')
    args.plot = os.path.join(args.out, 'routes.png')
    args.record = None if args.no_record else os.path.join(args.out, 'bag')
    if args.record:
        _replace_old_bag(args.record)
    status = run_command(args)
    if os.path.exists(args.plot):
        print(f'wrote {args.plot} and {args.json}')
    return status


def _bag_folder(path: str) -> str:
    """Return the bag folder ``path`` names: itself, or the ``bag`` a demo folder holds."""
    if not os.path.isdir(path):
        raise UsageError(f'{path}: no such bag folder')
    if os.path.exists(os.path.join(path, 'metadata.yaml')):
        return path
    inner = os.path.join(path, 'bag')
    if os.path.exists(os.path.join(inner, 'metadata.yaml')):
        print(f'{path} is a demo folder: inspecting its bag {inner}', flush=True)
        return inner
    raise UsageError(f'{path} is not a bag folder (no metadata.yaml): pass the bag itself, '
                     'e.g. demo/bag, or a folder ros2 bag record wrote')


def inspect_command(args: argparse.Namespace) -> int:
    """Rebuild a recorded run from its bag and report it like ``run``."""
    from .running.replay import BagError, read_run
    if args.scene and os.path.exists(args.scene):
        raise UsageError(f'{args.scene} exists already; the scene is never written over a file')

    def scenario_for(robot_count: int):
        if args.robots is None:
            args.robots = robot_count
        return resolve(scenario_from_arguments(args))

    args.bag = _bag_folder(args.bag)
    try:
        run = read_run(args.bag, scenario_for)
    except BagError as error:
        raise UsageError(str(error)) from None
    counts = ', '.join(f'{n} on {topic}' for topic, n in sorted(run.message_counts.items()))
    print(f'{args.bag}: {counts}; scenario from {run.scenario_source}')
    if args.scene:
        from .running.scene_mcap import write_scene
        make_folder(args.scene)
        try:
            fed = write_scene(args.bag, args.scene, run.record.resolved)
        except BagError as error:
            raise UsageError(str(error)) from None
        print(f'wrote the scene of {sum(fed.values())} messages into {args.scene}', flush=True)
    return report(run.record, args.json, args.plot, args.animate)


def _add_goto_parser(commands) -> None:
    """Add ``goto X Y``: a goal to the serving swarm."""
    goto = commands.add_parser(
        'goto', help='send the serving swarm to X Y; show the progress, print the result',
        description='Send a NavigateSwarm goal to /swarm/navigate and follow it: wait for a '
                    'serving swarm (--timeout), show the robots arrived, print the result. '
                    'Exit status: 0 complete, 1 not complete (or no swarm serving), 2 refused '
                    "(bad input, or the swarm's reason, printed), 130 interrupted (the goal is "
                    'canceled first).')
    goto.add_argument('x', type=finite, metavar='X', help='target x [units]')
    goto.add_argument('y', type=finite, metavar='Y', help='target y [units]')
    goto.add_argument('--max-iterations', metavar='K', default=0,
                      type=ranged(int, 0, what='an integer'),
                      help="the goal's iteration limit (default 0: the swarm's max_iterations)")
    goto.add_argument('--timeout', metavar='SEC', default=30.0,
                      type=ranged(float, 0.1, what='a number of seconds'),
                      help='wait this long for a serving swarm (default 30)')
    goto.set_defaults(handler=goto_command)


def build_parser() -> argparse.ArgumentParser:
    """Return the parser of every subcommand."""
    parser = Parser(prog='swarm-route', description=__doc__.strip().splitlines()[0])
    commands = parser.add_subparsers(dest='command', metavar='COMMAND', parser_class=Parser)
    commands.required = True
    simulate = commands.add_parser(
        'simulate', help="run the paper's method headless (no ROS), print a summary",
        description='Run a scenario headless, without ROS: the same method and the same JSON '
                    'as run, in milliseconds. Exit status: 0 complete, 1 not complete, 2 bad '
                    'input.')
    add_scenario_arguments(simulate)
    add_animate_option(simulate)
    simulate.set_defaults(handler=simulate_command)
    run = commands.add_parser(
        'run', help='run the swarm through the real ROS 2 nodes (world, coordinator, robots)',
        description='Start the world, the coordinator and every robot as ROS 2 nodes (separate '
                    "processes, or --single-process), send the scenario's target as one goal, "
                    'print the summary and stop every node. Exit status: 0 complete, 1 not '
                    'complete or FAILED, 2 bad input, 130 interrupted.')
    add_scenario_arguments(run)
    add_ros_arguments(run)
    add_drive_options(run)
    run.add_argument('--record', metavar='DIR',
                     help='record every swarm topic into a new rosbag2 bag (MCAP) in DIR')
    add_discovery_server_option(run)
    add_foxglove_option(run)
    add_observers_option(run, 'wait for N more /swarm/status subscribers than its own (a '
                              '`./swarm-route watch`, a recorder of yours) before the first '
                              'step, so they see the run from its start (default 0)')
    run.set_defaults(handler=run_command)
    serve = commands.add_parser(
        'serve', help='start the swarm and keep it up, serving goals on /swarm/navigate, '
                      'until Ctrl-C',
        description='Start the swarm and keep it up until Ctrl-C: IDLE between goals, goals '
                    'on the action /swarm/navigate (./swarm-route goto X Y), episodes on '
                    '/swarm/reset. Exit status: 0 after Ctrl-C, 1 if a node died or the swarm '
                    'never gathered, 2 bad input.')
    add_scenario_options(serve)
    add_base_option(serve)
    add_sensing_option(serve)
    add_ros_arguments(serve)
    add_drive_options(serve)
    add_discovery_server_option(serve)
    add_foxglove_option(serve)
    serve.set_defaults(handler=serve_command)
    _add_goto_parser(commands)
    demo = commands.add_parser(
        'demo', help="the paper's setup (9 robots, 60 deg drift) through the real nodes",
        description="Run the paper's setup (9 robots, 60 deg drift, seed 1) as run does and "
                    'write DIR/routes.png, DIR/result.json and the bag DIR/bag. Exit status '
                    'as run.')
    add_scenario_arguments(demo)
    add_ros_arguments(demo)
    add_drive_options(demo)
    add_foxglove_option(demo)
    demo.add_argument('--out', metavar='DIR', default='demo',
                      help='folder for routes.png, result.json and the bag (default: demo)')
    demo.add_argument('--no-record', action='store_true',
                      help='do not record the bag DIR/bag (replaced on every demo)')
    demo.set_defaults(handler=demo_command)
    inspect = commands.add_parser(
        'inspect', help='rebuild a recorded run from its bag: summary, JSON, plot',
        description='Rebuild a recorded run from its bag. The scenario options matter only '
                    'for a bag without swarm_route metadata (say one of ros2 bag record): '
                    "give those of the recorded run; the bag's obstacles and starts must match.")
    inspect.add_argument('bag', metavar='DIR', help='the bag folder (ours or ros2 bag record)')
    add_scenario_arguments(inspect)
    add_animate_option(inspect)
    inspect.add_argument('--scene', metavar='FILE.mcap', type=file_ending('.mcap'),
                         help='write the live scene of the run (the channels of --foxglove) '
                              'into a new MCAP file for the Foxglove app; docs/watching.md')
    inspect.set_defaults(handler=inspect_command)
    add_experiments_parser(commands)
    add_bench_parser(commands)
    add_soak_parser(commands)
    add_watch_parser(commands)
    add_host_parsers(commands)
    return parser


# The commands ./swarm-route runs itself, not through this module.
SHELL_COMMANDS = ('test', 'bootstrap', 'env', 'help')


def main(argv: Optional[List[str]] = None) -> int:
    """Parse ``argv`` and run the subcommand; return the exit status."""
    interrupt_on_sigterm()
    parser = build_parser()
    argv = sys.argv[1:] if argv is None else argv
    commands = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    if argv and not argv[0].startswith('-') and argv[0] not in commands.choices:
        known = ', '.join(list(commands.choices) + list(SHELL_COMMANDS))
        sys.stderr.write(f'swarm-route: error: unknown command {argv[0]!r}; the commands: '
                         f'{known} (./swarm-route help says what each does)\n')
        return EXIT_BAD_INPUT
    return dispatch(parser.parse_args(argv), 'swarm-route')


if __name__ == '__main__':
    end_process(main())
