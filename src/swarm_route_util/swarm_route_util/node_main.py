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
and shuts down cleanly on Ctrl-C or SIGTERM: the signal only sets a flag that the spin loop
reads between two ``spin_once`` calls, never an exception raised inside a callback or a
context shut down under one, and the node's timers, subscriptions, services and clients are
gone before its context is.

Every node of the swarm spins on :func:`create_executor`'s executor, in its own process or
all together in one. Once its node is created, a process logs when it began, entered
``main`` and was initialised (:mod:`startup_times`): the bench's start-up split.
"""

import faulthandler
import os
import signal
import time
from typing import Callable, List, Optional

import rclpy
from rclpy.duration import Duration
from rclpy.executors import Executor, ExternalShutdownException, SingleThreadedExecutor
from rclpy.logging import get_logger
from rclpy.node import Node
from rclpy.qos import qos_check_compatible, QoSCompatibility
from rclpy.signals import SignalHandlerOptions

from .parameters import ParameterError
from .signals import DeferredInterrupt
from .startup_times import process_began, startup_text

EXIT_BAD_PARAMETERS = 2
# How long a finished node waits for its last messages to be acknowledged [s], and how
# often it looks whether a stop signal came meanwhile [s].
FLUSH_TIMEOUT_S = 2.0
FLUSH_POLL = Duration(seconds=0.1)
# How long a finished node waits for a reader of a message that must be heard (a robot's
# fault, which only a coordinator reads) before it gives up on it [s].
MATCH_TIMEOUT_S = 10.0
# The longest a spin_once blocks, so a stop signal is acted on within this [s].
SPIN_PERIOD_S = 0.1
# A node stopped by a signal is out within this, whatever its teardown meets [s]: past it,
# every thread's stack goes to the log (where it hung) and the process ends with status 1.
TEARDOWN_LIMIT_S = 4.0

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

    The node's own exit code once it is finished (0 if it has none), 0 when Ctrl-C or
    SIGTERM stopped it first, :data:`EXIT_BAD_PARAMETERS` for a refused parameter. rclpy's
    signal handlers are not installed: they would raise KeyboardInterrupt wherever Python
    happens to be (inside a callback, or inside ``destroy_node``) and shut the context down
    from another thread while a callback still publishes or logs.
    """
    times = {'process': process_began(), 'main': time.time()}
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    times['initialised'] = time.time()
    interrupt = DeferredInterrupt().arm()
    node = None
    executor = create_executor()
    try:
        node = factory()
        executor.add_node(node)
        times['ready'] = time.time()
        node.get_logger().info(startup_text(times))
        while (interrupt.signal is None and rclpy.ok()
               and not getattr(node, 'finished', False)):
            executor.spin_once(timeout_sec=SPIN_PERIOD_S)
        # A finished node may go on serving a while (the coordinator's history, for readers
        # whose last requests come after the outcome); a stop signal cuts it short.
        lingers = getattr(node, 'lingers', None)
        while interrupt.signal is None and rclpy.ok() and lingers is not None and lingers():
            executor.spin_once(timeout_sec=SPIN_PERIOD_S)
        executor.remove_node(node)
        stop_callbacks(node)
        if interrupt.signal is not None:
            # Armed until the process ends: a teardown that hangs (DDS, the executor, the
            # interpreter's own exit) shows where, and cannot outlive the limit.
            faulthandler.dump_traceback_later(TEARDOWN_LIMIT_S, exit=True)
            node.get_logger().info(f'stopping on {signal.Signals(interrupt.signal).name}')
        if getattr(node, 'finished', False):
            # The last messages (a final status, a final state) must reach the others before
            # this process takes its writers away; a stop signal cuts the wait short.
            flush(node, interrupt)
            return getattr(node, 'exit_code', 0)
        return 0
    except ParameterError as error:
        get_logger(name).error(str(error))
        return EXIT_BAD_PARAMETERS
    except ExternalShutdownException:
        return 0
    finally:
        executor.shutdown()
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
        interrupt.disarm()


def stop_callbacks(node: Node) -> None:
    """Destroy the node's timers, subscriptions, services and clients: no callback is left."""
    for timer in list(node.timers):
        node.destroy_timer(timer)
    for subscription in list(node.subscriptions):
        node.destroy_subscription(subscription)
    for service in list(node.services):
        node.destroy_service(service)
    for client in list(node.clients):
        node.destroy_client(client)


def flush(node: Node, interrupt: DeferredInterrupt) -> None:
    """
    Wait until every reader acknowledged the node's messages, a timeout, or a signal.

    Every reader the graph shows (with a QoS that can match) counts, matched or not yet.

    A robot's last state may have reached the coordinator but not yet a monitor or a
    recorder: the writer must outlive the delivery (a reliable sample lost on the way is
    sent again only by a writer that is still there).
    """
    # A message that must be heard (``node.must_reach``): its writer may not have matched
    # the one reader yet, and a writer with no reader counts as acknowledged at once. A
    # refused robot exited so before the coordinator had matched its fault (under load).
    deadline = time.monotonic() + MATCH_TIMEOUT_S
    unheard = list(getattr(node, 'must_reach', ()))
    while unheard and interrupt.signal is None and time.monotonic() < deadline:
        unheard = [p for p in unheard if p.get_subscription_count() == 0]
        if unheard:
            time.sleep(FLUSH_POLL.nanoseconds * 1e-9)
    # A reader the graph already shows (a `watch` started beside a short run, found by
    # discovery a moment ago) may not have matched the writer yet: a writer gone before it
    # did took its kept history with it, and the watch lost the robots' last states.
    deadline = time.monotonic() + FLUSH_TIMEOUT_S
    pending = list(node.publishers)
    while pending and interrupt.signal is None and time.monotonic() < deadline:
        unmatched = [p for p in pending if unmatched_readers(node, p)]
        pending = unmatched + [p for p in pending if p not in unmatched
                               and not p.wait_for_all_acked(FLUSH_POLL)]
        if pending and len(unmatched) == len(pending):
            time.sleep(FLUSH_POLL.nanoseconds * 1e-9)


def unmatched_readers(node: Node, publisher) -> int:
    """Return how many readers of the publisher's topic in the graph it has not matched."""
    qos = publisher.qos_profile
    readers = sum(qos_check_compatible(qos, info.qos_profile)[0] != QoSCompatibility.ERROR
                  for info in node.get_subscriptions_info_by_topic(publisher.topic_name))
    return max(0, readers - publisher.get_subscription_count())
