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
The bench's worker process: one measurement, printed as one JSON line.

``python3 -m swarm_route_tools.benchmarks.bench --worker run|deliveries|pingpong ...`` runs
:func:`worker_main` in a fresh process on a domain id of its own: a swarm through
``launcher.run_swarm`` (its timing, memory and CPU), the deliveries of one in-process swarm
per iteration, or the ping-pong round trip (:mod:`pingpong`).
"""

import argparse
import json
import os
import resource
import statistics
import tempfile
import time
from typing import Any, Dict, List

from .process_usage import ChildUsage, cpu_per_iteration_ms
from .startup_split import startup_split

WORKER_TIMEOUT_S = 240.0


def worker_run(robots: int, single_process: bool, seed: int, max_iterations: int,
               domain_id: int) -> Dict[str, Any]:
    """Run one swarm through ``launcher.run_swarm``; return its timing and memory."""
    from ..running.node_forks import prestart_fork_server
    if not single_process:
        prestart_fork_server()   # as ``run`` does, before its own imports
    from swarm_route_core.scenario import resolve, Scenario
    from swarm_route_core.simulator import simulate

    from ..running.launcher import run_swarm
    from ..running.node_specs import Deadlines
    resolved = resolve(Scenario(robots=robots, seed=seed, max_iterations=max_iterations))
    os.environ['ROS_DOMAIN_ID'] = str(domain_id)   # the node processes' domain
    usage = None if single_process else ChildUsage()
    began = time.monotonic()
    began_epoch = time.time()
    with tempfile.TemporaryDirectory(prefix='swarm-route-bench-') as log_dir:
        try:
            record = run_swarm(resolved, '', single_process, log_dir,
                               Deadlines(startup_s=120.0, step_s=30.0), domain_id=domain_id)
        finally:
            peaks = usage.stop() if usage else {}
        split = startup_split(log_dir, began_epoch, record.timing or {})
    own_kib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    robot_kib = [p['kib'] for p in peaks.values() if p['label'] == 'robot']
    result = {'robots': robots, 'seed': seed, 'iterations': record.iterations,
              'complete': record.complete, 'reason': record.reason, 'timing': record.timing,
              'routes_equal_headless': record.routes == simulate(resolved).routes,
              'startup_split': split, 'spawn': os.environ.get('SWARM_ROUTE_SPAWN', '')}
    if single_process:
        result['memory_total_kib'] = own_kib
        result['memory_per_robot_kib'] = own_kib / robots
    else:
        result['memory_total_kib'] = own_kib + sum(p['kib'] for p in peaks.values())
        result['memory_per_robot_kib'] = (statistics.median(robot_kib) if robot_kib
                                          else None)
        result['robot_processes_sampled'] = len(robot_kib)
        timing = record.timing or {}
        running = began + timing.get('startup_s', 0.0)
        result['cpu_per_iteration_ms'] = cpu_per_iteration_ms(
            peaks, running, record.iterations, running + timing.get('iterations_s', 0.0)
            if timing else None)
    return result


def worker_deliveries(robots: int, iterations: int, domain_id: int) -> Dict[str, Any]:
    """
    Count the messages delivered to callbacks per iteration, all nodes in one process.

    Counts subscription callbacks (status, broadcasts) and service requests; each request
    also delivers one response to its client, counted as well.
    """
    import rclpy
    from rclpy.signals import SignalHandlerOptions
    from swarm_route_core.scenario import resolve, Scenario
    from swarm_route_util.node_main import create_executor

    from ..running.node_specs import create_nodes, swarm_nodes
    resolved = resolve(Scenario(robots=robots, seed=3, max_iterations=iterations))
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain_id,
               signal_handler_options=SignalHandlerOptions.NO)
    counts = {'subscription': 0, 'service': 0}
    counting = [False]

    def counted(kind, callback):
        def wrapper(*args):
            if counting[0]:
                counts[kind] += 1
            return callback(*args)
        return wrapper

    executor = create_executor(context)
    nodes = []
    try:
        nodes = create_nodes(swarm_nodes(resolved, ''), context)
        for node in nodes:
            for subscription in node.subscriptions:
                subscription.callback = counted('subscription', subscription.callback)
            for service in node.services:
                service.callback = counted('service', service.callback)
            executor.add_node(node)
        coordinator = next(n for n in nodes if n.get_name() == 'coordinator')
        deadline = time.monotonic() + WORKER_TIMEOUT_S / 2
        while coordinator.iteration < 1 and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        counting[0] = True
        first = coordinator.iteration
        while not coordinator.finished and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        done = coordinator.iteration - first + 1
    finally:
        for node in nodes:
            executor.remove_node(node)
            node.destroy_node()
        executor.shutdown()
        rclpy.try_shutdown(context=context)
    total = counts['subscription'] + 2 * counts['service']
    return {'robots': robots, 'iterations': done,
            'per_iteration': total / done,
            'subscription_per_iteration': counts['subscription'] / done,
            'sense_calls_per_iteration': counts['service'] / done}


def worker_main(argv: List[str]) -> int:
    """Run one measurement and print it as one JSON line (the bench's worker process)."""
    parser = argparse.ArgumentParser(prog='bench --worker')
    parser.add_argument('kind', choices=('run', 'deliveries', 'pingpong'))
    parser.add_argument('--robots', type=int, default=9)
    parser.add_argument('--single-process', action='store_true')
    parser.add_argument('--seed', type=int, default=1)
    parser.add_argument('--max-iterations', type=int, default=40)
    parser.add_argument('--rounds', type=int, default=1000)
    parser.add_argument('--across', action='store_true')
    parser.add_argument('--domain', type=int, required=True)
    parser.add_argument('--spawn', choices=('fork', 'exec'), default=None,
                        help='how the node processes are started (SWARM_ROUTE_SPAWN)')
    args = parser.parse_args(argv)
    if args.spawn:
        os.environ['SWARM_ROUTE_SPAWN'] = args.spawn
    if args.kind == 'run':
        result = worker_run(args.robots, args.single_process, args.seed,
                            args.max_iterations, args.domain)
    elif args.kind == 'deliveries':
        result = worker_deliveries(args.robots, args.max_iterations, args.domain)
    else:
        from .pingpong import measure_rtt
        result = measure_rtt(args.rounds, args.across, args.domain)
    print(json.dumps(result), flush=True)
    return 0
