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
``./swarm-route watch [HOST:]PORT``: join a running swarm as a node and serve it to Foxglove.

The swarm may be any in this ROS domain (``run``, ``serve``, the per-host commands on other
machines): the node subscribes to the swarm's shared topics only and serves the scene as
``--foxglove`` does (docs/watching.md). The scenario options matter only for the sizes drawn
(the robots' radius, the completion disk); give those of the swarm watched.
"""

import argparse
import sys

from swarm_route_core.cli import add_scenario_options, scenario_from_arguments, UsageError
from swarm_route_core.scenario import resolve

from .options import foxglove_address


def add_watch_parser(commands) -> None:
    """Add ``watch [HOST:]PORT`` to the CLI's subcommands."""
    watch = commands.add_parser(
        'watch', help='join a running swarm as a node and serve it to the Foxglove app',
        description='Join the swarm running in this ROS domain as a node (its shared topics '
                    'only) and serve its scene to the Foxglove app over WebSocket, as '
                    '--foxglove does, until Ctrl-C. The scenario options set only the sizes '
                    'drawn. Exit status: 0 after Ctrl-C, 2 bad input (a port in use).')
    watch.add_argument('address', metavar='[HOST:]PORT', type=foxglove_address,
                       help='serve on HOST (default 127.0.0.1) and PORT (0: any free one)')
    add_scenario_options(watch)
    watch.set_defaults(handler=watch_command)


def watch_command(args: argparse.Namespace) -> int:
    """Serve the running swarm on the address until Ctrl-C."""
    from .live_view import FoxgloveAddressError, watch
    resolved = resolve(scenario_from_arguments(args))
    try:
        return watch(args.address, resolved)
    except FoxgloveAddressError as error:
        raise UsageError(str(error)) from None
    finally:
        sys.stdout.flush()
