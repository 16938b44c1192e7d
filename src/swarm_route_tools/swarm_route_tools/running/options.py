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

"""The command-line options of the commands that start ROS 2 nodes (run, demo, per host)."""

import argparse
from typing import Tuple

from swarm_route_core.cli import ranged


def add_ros_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of the commands that start the ROS 2 nodes."""
    parser.add_argument('--single-process', action='store_true',
                        help='all nodes on one executor in this process')
    add_deadline_options(parser)


def add_deadline_options(parser: argparse.ArgumentParser) -> None:
    """Add the swarm's deadlines (the same on every host)."""
    parser.add_argument('--startup-timeout', metavar='SEC', default=60.0,
                        type=ranged(float, 0.1, what='a number of seconds'),
                        help='FAILED if the swarm has not gathered by then (default 60)')
    parser.add_argument('--step-deadline', metavar='SEC', default=5.0,
                        type=ranged(float, 0.01, what='a number of seconds'),
                        help='drop a robot whose step takes longer (default 5)')


def add_discovery_server_option(parser: argparse.ArgumentParser) -> None:
    """Add ``--discovery-server`` of the commands that start the whole swarm (run, serve)."""
    parser.add_argument('--discovery-server', action='store_true',
                        help='start a Fast DDS discovery server and point every node at it '
                             '(ROS_DISCOVERY_SERVER) instead of multicast discovery')


def foxglove_address(text: str) -> Tuple[str, int]:
    """Return ``(host, port)`` of ``[HOST:]PORT`` (host default 127.0.0.1); port 0 to 65535."""
    host, _, port = text.rpartition(':')
    try:
        number = int(port)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f'{text!r}: PORT must be a number 0 to 65535, not {port!r}') from None
    if not 0 <= number <= 65535:
        raise argparse.ArgumentTypeError(f'{text!r}: PORT must be 0 to 65535, not {number}')
    return host.strip('[]') or '127.0.0.1', number


def add_foxglove_option(parser: argparse.ArgumentParser) -> None:
    """Add ``--foxglove`` of the commands that start the whole swarm (run, demo, serve)."""
    parser.add_argument('--foxglove', metavar='[HOST:]PORT', type=foxglove_address,
                        help='serve the live scene to the Foxglove app over WebSocket on '
                             'HOST (default 127.0.0.1) and PORT (0: any free one); see '
                             'docs/watching.md')


def add_observers_option(parser: argparse.ArgumentParser, help_text: str) -> None:
    """Add ``--observers N``: more /swarm/status subscribers to wait for (run, coordinator)."""
    parser.add_argument('--observers', metavar='N', default=0,
                        type=ranged(int, 0, what='an integer'), help=help_text)


def add_drive_options(parser: argparse.ArgumentParser) -> None:
    """Add how driven bases are commanded (run, demo, serve; docs/driving.md)."""
    parser.add_argument('--drive-mode', choices=('velocity', 'goal'), default='velocity',
                        help='driven bases: velocity (each robot runs the path follower and '
                             'publishes cmd_vel, default) or goal (each robot publishes its '
                             'waypoint on goal_pose and the base drives itself)')
    parser.add_argument('--cmd-vel-twist', action='store_true',
                        help='cmd_vel as plain geometry_msgs/Twist (older bases) instead of '
                             "TwistStamped (Jazzy's diff_drive_controller default)")
    parser.add_argument('--real-time-factor', metavar='F', default=0.0,
                        type=ranged(float, 0.0, 1000.0, what='a factor'),
                        help='the stand-in (base unicycle) ticks at F x real time, for '
                             'watching; 0 (default) runs in lock-step with the robots, as '
                             'fast as they keep up and exactly the headless ticks')
    parser.add_argument('--sim', choices=('stand-in', 'irsim'), default='stand-in',
                        help='what plays the unicycle bases: stand-in (default, the bases '
                             'node) or irsim (the world, bases and LiDARs in IR-SIM, with its '
                             'own collision check; implies --base unicycle, docs/irsim.md)')
    parser.add_argument('--render', metavar='FILE.gif', default='',
                        help='--sim irsim: IR-SIM draws the run into FILE.gif (a frame per '
                             'simulated second; slow)')


def driving_from(args: argparse.Namespace):
    """Return the :class:`launcher.Driving` the options ask for."""
    from .node_specs import Driving
    return Driving(args.drive_mode, not args.cmd_vel_twist, args.real_time_factor, args.sim,
                   args.render)


def sim_problem(args: argparse.Namespace):
    """
    Return what is wrong with ``--sim`` and ``--render`` together with ``--base``, or None.

    ``--sim irsim`` plays unicycle bases: it sets ``args.base`` to unicycle when no base was
    asked for.
    """
    if args.render and not args.render.endswith('.gif'):
        return f'--render must name a .gif file (got {args.render!r})'
    if args.sim == 'stand-in':
        return "--render draws IR-SIM's figure: it needs --sim irsim" if args.render else None
    if args.base is None:
        args.base = 'unicycle'
    if args.base != 'unicycle':
        return f'--sim {args.sim} plays unicycle bases (got --base {args.base})'
    return None
