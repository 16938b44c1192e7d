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

Every node of the swarm spins on :func:`create_executor`'s executor, in its own process or
all together in one.
"""

import os
from typing import Callable, List, Optional

import rclpy
from rclpy.duration import Duration
from rclpy.executors import Executor, ExternalShutdownException, SingleThreadedExecutor
from rclpy.logging import get_logger
from rclpy.node import Node

from .parameters import ParameterError

EXIT_BAD_PARAMETERS = 2
FLUSH_TIMEOUT = Duration(seconds=2.0)

# Which executor the nodes spin on: 'events' (rclpy.experimental.EventsExecutor, the
# default) or 'single' (rclpy's SingleThreadedExecutor), e.g. to compare the two.
EXECUTOR_VARIABLE = 'SWARM_ROUTE_EXECUTOR'
EXECUTORS = ('events', 'single')


def executor_kind() -> str:
    """Return the executor chosen by ``SWARM_ROUTE_EXECUTOR`` (default ``events``)."""
    kind = os.environ.get(EXECUTOR_VARIABLE, '') or EXECUTORS[0]
    if kind not in EXECUTORS:
        raise ValueError(f'{EXECUTOR_VARIABLE} must be one of {", ".join(EXECUTORS)} '
                         f'(got {kind!r})')
    return kind


def create_executor(context=None) -> Executor:
    """
    Return the executor the swarm's nodes spin on, bound to ``context``.

    rclpy's EventsExecutor (C++, no wait set rebuilt per callback) delivers a message in
    about a tenth of SingleThreadedExecutor's time in one process and in half across
    processes (``./swarm-route bench``). It is driven with ``spin_once`` loops, as
    everywhere here: its ``spin()`` busy-looped without delivering in our trials.
    """
    if executor_kind() == 'events':
        from rclpy.experimental import EventsExecutor
        return EventsExecutor(context=context)
    return SingleThreadedExecutor(context=context)


def run_node(factory: Callable[[], Node], name: str,
             args: Optional[List[str]] = None) -> int:
    """
    Create the node with ``factory`` and spin it; return the process exit status.

    rclpy's own handlers turn SIGINT and SIGTERM into a shutdown of the context, which ends
    the loop cleanly (no KeyboardInterrupt raised in the middle of a C++ call).
    """
    rclpy.init(args=args)
    node = None
    executor = create_executor()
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
