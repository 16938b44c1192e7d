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
Per-host start: ``./swarm-route robot --id N``, ``world``, ``coordinator`` and ``bases``.

What one computer of a distributed swarm runs: each command resolves the scenario itself
(file + seed + options, exactly as ``run`` does) and replaces itself by the one node
``run`` would have started, with the same parameters. So the start positions, the rules and
the seeds come from the scenario file and the options alone; only the file has to be copied
between hosts. The equivalent ``ros2 run`` command line is printed first (on stderr).
"""

import argparse
import os
import shlex
import sys
from typing import List

from swarm_route_core.cli import (add_base_option, add_scenario_options, EXIT_BAD_INPUT, ranged,
                                  scenario_from_arguments)
from swarm_route_core.scenario import resolve, ScenarioError, UNICYCLE_BASE

from .options import (add_deadline_options, add_drive_options, add_observers_option,
                      driving_from, sim_problem)


def add_host_parsers(commands) -> None:
    """Add ``robot``, ``world``, ``coordinator``, ``bases`` and ``irsim`` to the subcommands."""
    def common(parser: argparse.ArgumentParser) -> None:
        add_scenario_options(parser)
        add_base_option(parser)
        add_drive_options(parser)
        add_deadline_options(parser)
        parser.add_argument('--dry-run', action='store_true',
                            help='print the ros2 run command line and exit')

    robot = commands.add_parser(
        'robot', help='start one robot node alone (what a robot computer runs)',
        description="Start robot ID of the scenario as this host's only node.")
    robot.add_argument('--id', metavar='ID', type=ranged(int, 0, what='an integer'),
                       required=True, dest='robot_id', help='robot id, 0 .. robots-1')
    common(robot)
    robot.set_defaults(handler=host_command, node='robot')
    world = commands.add_parser('world', help='start the world node alone')
    common(world)
    world.set_defaults(handler=host_command, node='world')
    coordinator = commands.add_parser('coordinator', help='start the coordinator node alone')
    common(coordinator)
    add_observers_option(coordinator, 'monitors (status subscribers besides the robots) to '
                                      'wait for before the first step (default 0)')
    coordinator.add_argument('--serve', action='store_true',
                             help='keep the swarm up and serve /swarm/navigate (goals from '
                                  '`./swarm-route goto`) instead of running the target once')
    coordinator.set_defaults(handler=host_command, node='coordinator')
    bases = commands.add_parser(
        'bases', help='start the stand-in bases alone (base unicycle: odom and /clock)')
    common(bases)
    bases.set_defaults(handler=host_command, node='bases')
    irsim = commands.add_parser(
        'irsim', help='start the IR-SIM bridge alone (the world, bases and LiDARs in IR-SIM: '
                      'odom, scan and /clock; docs/irsim.md)')
    common(irsim)
    irsim.set_defaults(handler=host_command, node='irsim', sim='irsim')
    server = commands.add_parser(
        'discovery-server', help='start a Fast DDS discovery server (for large swarms)',
        description='Run a Fast DDS discovery server in the foreground. On every host, '
                    'export ROS_DISCOVERY_SERVER=ADDRESS:PORT before starting its node.')
    server.add_argument('--listen', metavar='ADDRESS', default='0.0.0.0',
                        help="this host's address the nodes reach it at (default: all)")
    server.add_argument('--port', metavar='PORT', default=11811,
                        type=ranged(int, 1, 65535, what='a port'), help='UDP port (11811)')
    server.add_argument('--dry-run', action='store_true',
                        help='print the command and the variable, and exit')
    server.set_defaults(handler=discovery_server_command)


def host_label(args: argparse.Namespace) -> str:
    """Return the launcher's label of the node ``args`` asks for."""
    return f'robot_{args.robot_id}' if args.node == 'robot' else args.node


def ros2_run_line(spec) -> str:
    """Return the ``ros2 run`` command line equivalent to ``spec.command()``."""
    arguments = spec.command()[1:]
    # An empty scenario_file is the world's default (the paper's setup): leave it out
    # rather than print shell-quoted quotes.
    if "scenario_file:=''" in arguments:
        at = arguments.index("scenario_file:=''")
        del arguments[at - 1:at + 1]
    return shlex.join(['ros2', 'run', spec.package, spec.executable] + arguments)


def node_command(args: argparse.Namespace):
    """Resolve the scenario of ``args``; return the NodeSpec of the requested node."""
    from .node_specs import Deadlines, swarm_nodes
    if args.node == 'irsim':
        args.sim = 'irsim'
    problem = sim_problem(args)
    if problem:
        raise ScenarioError(problem)
    resolved = resolve(scenario_from_arguments(args))
    robots = resolved.scenario.robots
    if args.node == 'robot' and args.robot_id >= robots:
        raise ScenarioError(f'--id {args.robot_id} is not a robot of this scenario '
                            f'(ids 0..{robots - 1})')
    if args.node == 'bases' and resolved.scenario.base != UNICYCLE_BASE:
        raise ScenarioError(f'{resolved.scenario.source}: base: the stand-in bases drive base '
                            f'{UNICYCLE_BASE} only (got {resolved.scenario.base!r})')
    specs = swarm_nodes(resolved, args.scenario or '',
                        Deadlines(args.startup_timeout, args.step_deadline),
                        observers=getattr(args, 'observers', 0),
                        serve=getattr(args, 'serve', False), driving=driving_from(args))
    label = host_label(args)
    return next(spec for spec in specs if spec.label == label), resolved


def host_command(args: argparse.Namespace) -> int:
    """Print the node's ``ros2 run`` line, then exec the node (never returns on success)."""
    from .processes import use_discovery_profile
    try:
        spec, resolved = node_command(args)
    except ScenarioError as error:
        sys.stderr.write(f'swarm-route {args.command}: error: {error}\n')
        return EXIT_BAD_INPUT
    sys.stderr.write(f'# scenario {resolved.digest()[:12]}: {ros2_run_line(spec)}\n')
    sys.stderr.flush()
    if args.dry_run:
        return 0
    use_discovery_profile()
    # As ./swarm-route run starts its nodes (see launcher.start_processes).
    os.environ.setdefault('PYTHONOPTIMIZE', '1')
    command: List[str] = spec.command()
    sys.stdout.flush()
    os.execv(command[0], command)
    return 1   # not reached


def discovery_server_command(args: argparse.Namespace) -> int:
    """Print the ROS_DISCOVERY_SERVER line, then exec ``fast-discovery-server``."""
    from .discovery import server_command, server_variable
    try:
        command = server_command(args.listen, int(args.port))
    except FileNotFoundError as error:
        sys.stderr.write(f'swarm-route {args.command}: error: {error}\n')
        return EXIT_BAD_INPUT
    shown = args.listen if args.listen != '0.0.0.0' else '<this host>'
    sys.stderr.write(f'# on every host: export ROS_DISCOVERY_SERVER='
                     f'{server_variable(shown, int(args.port))}; {shlex.join(command)}\n')
    sys.stderr.flush()
    if args.dry_run:
        return 0
    os.execv(command[0], command)
    return 1   # not reached
