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
The ``main()`` shared by the swarm's node executables.

Spins a node until it reports ``finished`` (robots and the coordinator end with the run; the
world runs until shutdown), turns bad parameters into one error line and exit status 2,
and shuts down cleanly on Ctrl-C or SIGTERM.
"""

from typing import Callable, List, Optional

import rclpy
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.logging import get_logger
from rclpy.node import Node

from .parameters import ParameterError
from .signals import interrupt_on_sigterm

EXIT_BAD_PARAMETERS = 2
FLUSH_TIMEOUT = Duration(seconds=2.0)


def run_node(factory: Callable[[], Node], name: str,
             args: Optional[List[str]] = None) -> int:
    """Create the node with ``factory`` and spin it; return the process exit status."""
    interrupt_on_sigterm()
    rclpy.init(args=args)
    node = None
    executor = SingleThreadedExecutor()
    try:
        node = factory()
        executor.add_node(node)
        while rclpy.ok() and not getattr(node, 'finished', False):
            executor.spin_once(timeout_sec=0.25)
        # The last messages (a final status, a final state) must reach the others before
        # this process takes its writers away.
        for publisher in node.publishers:
            publisher.wait_for_all_acked(FLUSH_TIMEOUT)
        return getattr(node, 'exit_code', 0)
    except ParameterError as error:
        get_logger(name).error(str(error))
        return EXIT_BAD_PARAMETERS
    except (KeyboardInterrupt, ExternalShutdownException):
        return 0
    finally:
        executor.shutdown()
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
