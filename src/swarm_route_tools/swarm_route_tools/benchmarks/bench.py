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
``swarm-route bench``: where the time goes, headless and through the ROS 2 nodes.

It measures (medians of several repetitions, printed as a table and written as JSON):

- headless: the wall time of one paper run at 9 robots (seeds 1..20) and PSO steps per
  second (one robot's step is one PSO step);
- ROS, in one process and as separate processes: the time per iteration at 6, 12, 24 and
  48 robots (one process also at 100), the start-up time to a discovered swarm (start to
  the first RUNNING status), peak memory per robot process and in total, and (processes)
  the CPU time per iteration of the coordinator, the world and the median robot from the
  first step on (sampled from /proc every 0.1 s);
- the middleware's own floor in the same run: the round trip of a bare rclpy ping-pong in
  one process and across processes (same message type, QoS and executor as the swarm),
  and the ratio of our time per iteration to the hops on an iteration's critical path
  times the one-way time (half the round trip);
- the deliveries per iteration against the robot count (counted in one process);
- scale: headless paper and safe runs of 25, 50, 100 and 200 robots in a 60 x 60 world
  (:mod:`scale_bench`): cost per robot-step, whole-command time and the growth exponent
  (``--scale-only`` runs this section alone).

Every ROS measurement runs in a fresh worker process (``python3 -m
swarm_route_tools.benchmarks.bench --worker ...``) on a domain id of its own, on localhost only,
so runs neither share DDS state nor meet other runs on the machine. This is a benchmark,
not a test: it prints, it asserts nothing about times.
"""

import argparse
import json
import math
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from typing import Any, Dict, List, Optional, Tuple

from .scale import run_scale, scale_load_table, SCALE_SCENARIO, scale_table

# An iteration's critical path in hops (one-way deliveries), which no robot can shorten:
# status k -> robot, robot -> world (sense request), world -> robot (sense response),
# robot's broadcast k -> coordinator, which then publishes status k + 1 (relaying what the
# robots discovered).
CRITICAL_PATH_HOPS = 4
CRITICAL_PATH = ('status -> robot', 'robot -> world (sense request)',
                 'world -> robot (sense response)', 'robot broadcast -> coordinator')

FIRST_DOMAIN = 150    # the bench's ROS domain ids: 150, 151, ... (valid up to 232)
WORKER_TIMEOUT_S = 240.0

PROFILES = {
    'quick': {'headless_repeats': 1, 'pingpong_repeats': 1, 'pingpong_rounds': 500,
              'repeats': 1, 'max_iterations': 15, 'big_max_iterations': 8,
              'delivery_iterations': 3,
              'one_process': [6, 12, 24, 48, 100], 'processes': [6, 12, 24]},
    'full': {'headless_repeats': 5, 'pingpong_repeats': 3, 'pingpong_rounds': 2000,
             'repeats': 3, 'max_iterations': 40, 'big_max_iterations': 20,
             'delivery_iterations': 5,
             'one_process': [6, 12, 24, 48, 100], 'processes': [6, 12, 24, 48]},
}
BIG_SWARM = 48   # from this many robots on, runs are capped at big_max_iterations
NODE_LABELS = ('coordinator', 'world', 'robot')   # the node processes the bench tells apart


def add_bench_parser(commands) -> None:
    """Add ``bench [--quick] [--out FILE]`` to the CLI's subcommands."""
    bench = commands.add_parser(
        'bench', help='measure headless and ROS 2 speed against the middleware floor',
        description=__doc__.strip().splitlines()[0])
    bench.add_argument('--quick', action='store_true',
                       help='one repetition, shorter runs (under 2 minutes)')
    bench.add_argument('--out', metavar='FILE', default='bench.json',
                       help='where to write the measurements (default: bench.json)')
    bench.add_argument('--scale-only', action='store_true',
                       help='only the scale section (headless, no ROS)')
    bench.add_argument('--scale-scenario', metavar='FILE', default=SCALE_SCENARIO,
                       help=f'the world of the scale section (default: {SCALE_SCENARIO})')
    bench.set_defaults(handler=bench_command)


# ---------------------------------------------------------------- measurements

def headless(repeats: int) -> Dict[str, Any]:
    """Return the median wall time of a 9-robot paper run and PSO steps per second."""
    from swarm_route_core.scenario import resolve, Scenario
    from swarm_route_core.simulator import simulate
    times: List[float] = []
    steps = 0
    total = 0.0
    iterations = []
    for seed in range(1, 21):
        resolved = resolve(Scenario(seed=seed))
        for _ in range(repeats):
            began = time.perf_counter()
            record = simulate(resolved)
            elapsed = time.perf_counter() - began
            times.append(elapsed)
            total += elapsed
            steps += record.iterations * resolved.scenario.robots
        iterations.append(record.iterations)
    return {'robots': 9, 'seeds': '1..20', 'repeats': repeats,
            'median_run_s': statistics.median(times),
            'median_iterations': statistics.median(iterations),
            'pso_steps_per_s': steps / total}


class ChildUsage:
    """Sample this process's children while it runs: peak memory (VmHWM) and CPU time."""

    def __init__(self, period_s: float = 0.1):
        """Start sampling every ``period_s``."""
        self.peaks: Dict[int, Dict[str, Any]] = {}
        self._stop = threading.Event()
        self._period = period_s
        self._thread = threading.Thread(target=self._sample, daemon=True)
        self._thread.start()

    def stop(self) -> Dict[int, Dict[str, Any]]:
        """Stop sampling; return ``pid -> {'label', 'kib', 'cpu': [(time [s], CPU [s])]}``."""
        self._stop.set()
        self._thread.join()
        return self.peaks

    def _sample(self):
        while not self._stop.wait(self._period):
            now = time.monotonic()
            for pid in _children():
                peak, cpu = _vm_hwm_kib(pid), _cpu_s(pid)
                if peak is None or cpu is None:
                    continue
                entry = self.peaks.setdefault(pid, {'label': _label(pid), 'kib': 0, 'cpu': []})
                entry['kib'] = max(entry['kib'], peak)
                entry['cpu'].append((now, cpu))


def cpu_since(samples: List[Tuple[float, float]], since: float) -> Optional[float]:
    """
    Return the CPU time [s] a process used from ``since`` to its last sample.

    ``samples`` are ``(time, CPU time)`` pairs in time order; the count starts at the last
    sample taken by ``since`` (the first, if none was).
    """
    if not samples:
        return None
    before = [cpu for when, cpu in samples if when <= since]
    return samples[-1][1] - (before[-1] if before else samples[0][1])


def _children() -> List[int]:
    pids = []
    try:
        for task in os.listdir('/proc/self/task'):
            with open(f'/proc/self/task/{task}/children') as children:
                pids += [int(pid) for pid in children.read().split()]
    except OSError:
        pass
    return pids


def _vm_hwm_kib(pid: int) -> Optional[int]:
    try:
        with open(f'/proc/{pid}/status') as status:
            for line in status:
                if line.startswith('VmHWM:'):
                    return int(line.split()[1])
    except OSError:
        return None
    return None


def _cpu_s(pid: int) -> Optional[float]:
    """Return the user and system CPU time [s] of process ``pid`` so far."""
    try:
        with open(f'/proc/{pid}/stat') as stat:
            fields = stat.read().rsplit(')', 1)[1].split()
    except (OSError, IndexError):
        return None
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def _label(pid: int) -> str:
    try:
        with open(f'/proc/{pid}/cmdline', 'rb') as cmdline:
            args = cmdline.read().split(b'\0')
    except OSError:
        return '?'
    for arg in args:
        name = os.path.basename(arg.decode(errors='replace'))
        if name in NODE_LABELS:
            return name
    return 'other'


def worker_run(robots: int, single_process: bool, seed: int, max_iterations: int,
               domain_id: int) -> Dict[str, Any]:
    """Run one swarm through ``launcher.run_swarm``; return its timing and memory."""
    from swarm_route_core.scenario import resolve, Scenario
    from swarm_route_core.simulator import simulate

    from ..running.launcher import Deadlines, run_swarm
    resolved = resolve(Scenario(robots=robots, seed=seed, max_iterations=max_iterations))
    os.environ['ROS_DOMAIN_ID'] = str(domain_id)   # the node processes' domain
    usage = None if single_process else ChildUsage()
    began = time.monotonic()
    with tempfile.TemporaryDirectory(prefix='swarm-route-bench-') as log_dir:
        try:
            record = run_swarm(resolved, '', single_process, log_dir,
                               Deadlines(startup_s=120.0, step_s=30.0), domain_id=domain_id)
        finally:
            peaks = usage.stop() if usage else {}
    own_kib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    robot_kib = [p['kib'] for p in peaks.values() if p['label'] == 'robot']
    result = {'robots': robots, 'seed': seed, 'iterations': record.iterations,
              'complete': record.complete, 'reason': record.reason, 'timing': record.timing,
              'routes_equal_headless': record.routes == simulate(resolved).routes}
    if single_process:
        result['memory_total_kib'] = own_kib
        result['memory_per_robot_kib'] = own_kib / robots
    else:
        result['memory_total_kib'] = own_kib + sum(p['kib'] for p in peaks.values())
        result['memory_per_robot_kib'] = (statistics.median(robot_kib) if robot_kib
                                          else None)
        result['robot_processes_sampled'] = len(robot_kib)
        result['cpu_per_iteration_ms'] = cpu_per_iteration_ms(
            peaks, began + (record.timing or {}).get('startup_s', 0.0), record.iterations)
    return result


def cpu_per_iteration_ms(peaks: Dict[int, Dict[str, Any]], running_since: float,
                         iterations: int) -> Dict[str, Optional[float]]:
    """
    Return each node's CPU time per iteration [ms] from ``running_since`` (the first step).

    ``coordinator`` and ``world`` are their processes'; ``robot`` is the median robot's.
    The count ends at a process's last sample, at most a sampling period before it exited.
    """
    per: Dict[str, List[float]] = {label: [] for label in NODE_LABELS}
    for entry in peaks.values():
        used = cpu_since(entry['cpu'], running_since)
        if entry['label'] in per and used is not None and iterations:
            per[entry['label']].append(used / iterations * 1e3)
    return {label: _median(values) for label, values in per.items()}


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

    from ..running.launcher import create_nodes, swarm_nodes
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
    args = parser.parse_args(argv)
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


class Bench:
    """Runs the worker processes, each on a fresh domain id."""

    def __init__(self):
        """Start at the bench's first domain id."""
        self._domain = FIRST_DOMAIN
        self.failures: List[str] = []

    def worker(self, *args: str) -> Optional[Dict[str, Any]]:
        """Run one worker; return its JSON, or None (and note why) if it failed."""
        domain = self._domain
        self._domain = FIRST_DOMAIN + (self._domain - FIRST_DOMAIN + 1) % 80
        env = dict(os.environ, ROS_DOMAIN_ID=str(domain),
                   ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
        command = [sys.executable, '-m', 'swarm_route_tools.benchmarks.bench', '--worker',
                   *args, '--domain', str(domain)]
        try:
            done = subprocess.run(command, env=env, stdin=subprocess.DEVNULL,
                                  capture_output=True, text=True, timeout=WORKER_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            self.failures.append(f'{" ".join(args)}: no result within {WORKER_TIMEOUT_S:g} s')
            return None
        lines = [line for line in done.stdout.splitlines() if line.startswith('{')]
        if done.returncode != 0 or not lines:
            tail = (done.stderr.strip().splitlines() or ['no output'])[-1]
            self.failures.append(f'{" ".join(args)}: exit {done.returncode}: {tail}')
            return None
        return json.loads(lines[-1])


def _median(values: List[Optional[float]]) -> Optional[float]:
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else None


def ros_runs(bench: Bench, robots: int, single_process: bool, profile: Dict[str, Any],
             progress) -> Dict[str, Any]:
    """Return the medians over ``profile['repeats']`` runs at ``robots`` robots."""
    cap = profile['big_max_iterations'] if robots >= BIG_SWARM else profile['max_iterations']
    runs = []
    for repeat in range(profile['repeats']):
        args = ['run', '--robots', str(robots), '--seed', str(repeat + 1),
                '--max-iterations', str(cap)]
        if single_process:
            args.append('--single-process')
        result = bench.worker(*args)
        if result is not None and result.get('timing'):
            runs.append(result)
        elif result is not None:
            bench.failures.append(f'{" ".join(args)}: no iterations timed after '
                                  f'{result["iterations"]} iterations: {result.get("reason")}')
        progress(f'{"one process" if single_process else "processes"} {robots} robots, '
                 f'run {repeat + 1}: ' + (f'{result["timing"]["per_iteration_s"] * 1e3:.2f} '
                                          'ms/iteration' if runs and result is runs[-1]
                                          else 'failed'))
    return {
        'robots': robots, 'runs': len(runs), 'max_iterations': cap,
        'per_iteration_s': _median([r['timing']['per_iteration_s'] for r in runs]),
        'startup_s': _median([r['timing']['startup_s'] for r in runs]),
        'memory_per_robot_kib': _median([r['memory_per_robot_kib'] for r in runs]),
        'memory_total_kib': _median([r['memory_total_kib'] for r in runs]),
        'cpu_per_iteration_ms': {
            label: _median([r.get('cpu_per_iteration_ms', {}).get(label) for r in runs])
            for label in NODE_LABELS},
        'routes_equal_headless': all(r['routes_equal_headless'] for r in runs) if runs
        else None,
    }


def growth_exponent(points: List[Dict[str, Any]], key: str) -> Optional[float]:
    """Return the log-log slope of ``key`` against robots between the two largest swarms."""
    points = [p for p in points if p.get(key)]
    if len(points) < 2:
        return None
    a, b = sorted(points, key=lambda p: p['robots'])[-2:]
    return math.log(b[key] / a[key]) / math.log(b['robots'] / a['robots'])


def run_bench(quick: bool, progress=print,
              scale_scenario: str = SCALE_SCENARIO) -> Dict[str, Any]:
    """Run every measurement of the chosen profile; return the bench's JSON document."""
    from swarm_route_util.node_main import executor_kind
    profile = PROFILES['quick' if quick else 'full']
    began = time.monotonic()
    bench = Bench()
    progress('headless ...')
    result: Dict[str, Any] = {
        'profile': 'quick' if quick else 'full', 'cpus': os.cpu_count(),
        'load_average_at_start': os.getloadavg()[0], 'executor': executor_kind(),
        'python_optimize': os.environ.get('PYTHONOPTIMIZE', ''),
        'headless': headless(profile['headless_repeats'])}
    floor = {}
    for label, across in (('one_process', False), ('processes', True)):
        rtts = []
        for _ in range(profile['pingpong_repeats']):
            args = ['pingpong', '--rounds', str(profile['pingpong_rounds'])]
            done = bench.worker(*(args + ['--across'] if across else args))
            if done:
                rtts.append(done['rtt_s'])
        floor[label] = {'rtt_s': _median(rtts), 'repeats': len(rtts)}
        progress(f'ping-pong {label}: ' + (f'{floor[label]["rtt_s"] * 1e6:.0f} us round trip'
                                           if rtts else 'failed'))
    result['floor'] = floor
    result['critical_path'] = {'hops': CRITICAL_PATH_HOPS, 'path': list(CRITICAL_PATH)}
    for label, counts, single in (('one_process', profile['one_process'], True),
                                  ('processes', profile['processes'], False)):
        rows = [ros_runs(bench, n, single, profile, progress) for n in counts]
        rtt = floor[label]['rtt_s']
        for row in rows:
            if row['per_iteration_s'] and rtt:
                row['floor_s'] = CRITICAL_PATH_HOPS * rtt / 2
                row['ratio_to_floor'] = row['per_iteration_s'] / row['floor_s']
        result[label] = rows
    deliveries = []
    for n in profile['one_process']:
        done = bench.worker('deliveries', '--robots', str(n), '--max-iterations',
                            str(profile['delivery_iterations']))
        if done:
            deliveries.append(done)
            progress(f'deliveries {n} robots: {done["per_iteration"]:.0f} per iteration')
    result['deliveries'] = {
        'rows': deliveries, 'growth_exponent': growth_exponent(deliveries, 'per_iteration'),
        'time_growth_exponent_one_process': growth_exponent(result['one_process'],
                                                            'per_iteration_s')}
    rtt = floor['one_process']['rtt_s']
    for row in result['one_process']:
        match = next((d for d in deliveries if d['robots'] == row['robots']), None)
        if match and rtt and row['per_iteration_s']:
            # One thread handles every delivery in turn: a floor of its own.
            row['serial_floor_s'] = match['per_iteration'] * rtt / 2
            row['ratio_to_serial_floor'] = row['per_iteration_s'] / row['serial_floor_s']
    result['scale'] = run_scale(quick, progress, scale_scenario)
    result['failures'] = bench.failures
    result['bench_s'] = time.monotonic() - began
    return result


# ---------------------------------------------------------------- output

def _ms(value: Optional[float], digits: int = 2) -> str:
    return '-' if value is None else f'{value * 1e3:.{digits}f}'


def _num(value: Optional[float], fmt: str) -> str:
    return '-' if value is None else format(value, fmt)


def _mib(kib: Optional[float], fmt: str) -> str:
    return '-' if kib is None else format(kib / 1024, fmt)


def _cpu(per: Optional[Dict[str, Optional[float]]]) -> str:
    if not per:
        return '-'
    return ', '.join(_num(per.get(label), '.2f') for label in NODE_LABELS)


def table(result: Dict[str, Any]) -> str:
    """Return the bench's results as Markdown tables."""
    h = result['headless']
    floor = result['floor']
    lines = [
        f'headless paper run, 9 robots, seeds {h["seeds"]}: median {_ms(h["median_run_s"])} ms '
        f'({h["median_iterations"]:g} iterations), {h["pso_steps_per_s"]:,.0f} PSO steps/s',
        f'middleware floor (ping-pong round trip, RobotState, broadcast QoS, '
        f'{result["executor"]} executor): one process '
        f'{_num(floor["one_process"]["rtt_s"] and floor["one_process"]["rtt_s"] * 1e6, ".0f")}'
        f' us, across processes '
        f'{_num(floor["processes"]["rtt_s"] and floor["processes"]["rtt_s"] * 1e6, ".0f")} us',
        f'critical path: {result["critical_path"]["hops"]} hops '
        f'({"; ".join(result["critical_path"]["path"])}); floor = hops x round trip / 2',
        '',
        '| mode | robots | per iteration [ms] | floor [ms] | ratio | start-up [s] '
        '| memory per robot [MiB] | memory total [MiB] | CPU per iteration [ms]: '
        'coordinator, world, robot | routes = headless |',
        '|---|---|---|---|---|---|---|---|---|---|']
    for label, name in (('one_process', 'one process'), ('processes', 'processes')):
        for row in result[label]:
            lines.append(
                f'| {name} | {row["robots"]} | {_ms(row["per_iteration_s"])} | '
                f'{_ms(row.get("floor_s"), 3)} | {_num(row.get("ratio_to_floor"), ".1f")} | '
                f'{_num(row["startup_s"], ".2f")} | '
                f'{_mib(row["memory_per_robot_kib"], ".1f")} | '
                f'{_mib(row["memory_total_kib"], ".0f")} | '
                f'{_cpu(row.get("cpu_per_iteration_ms"))} | '
                f'{ {True: "yes", False: "NO", None: "-"}[row["routes_equal_headless"]]} |')
    d = result['deliveries']
    lines += ['', '| robots | deliveries per iteration | per robot^2 | one process: '
              'per iteration [ms] | per delivery [us] |', '|---|---|---|---|---|']
    times = {row['robots']: row['per_iteration_s'] for row in result['one_process']}
    for row in d['rows']:
        n, per = row['robots'], row['per_iteration']
        t = times.get(n)
        lines.append(f'| {n} | {per:.0f} | {per / n ** 2:.2f} | {_ms(t)} | '
                     f'{_num(t and t / per * 1e6, ".0f")} |')
    lines.append(f'growth between the two largest swarms: deliveries ~ robots^'
                 f'{_num(d["growth_exponent"], ".2f")}, one-process time ~ robots^'
                 f'{_num(d["time_growth_exponent_one_process"], ".2f")}')
    if 'scale' in result:
        lines += ['', scale_table(result['scale']), '', scale_load_table(result['scale'])]
    for failure in result['failures']:
        lines.append(f'failed: {failure}')
    return '\n'.join(lines)


def bench_command(args) -> int:
    """Run the bench, print the table, write the JSON; return the exit status."""
    def progress(text):
        print(f'  {text}', file=sys.stderr, flush=True)

    if args.scale_only:
        began = time.monotonic()
        result = {'scale': run_scale(args.quick, progress, args.scale_scenario)}
        result['bench_s'] = time.monotonic() - began
        print(scale_table(result['scale']))
        print()
        print(scale_load_table(result['scale']))
    else:
        result = run_bench(args.quick, progress, args.scale_scenario)
        print(table(result))
    folder = os.path.dirname(os.path.abspath(args.out))
    os.makedirs(folder, exist_ok=True)
    with open(args.out, 'w') as out:
        json.dump(result, out, indent=2)
        out.write('\n')
    print(f'wrote {args.out} in {result["bench_s"]:.0f} s')
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    """Run the bench (``--worker ...`` runs one measurement, for the bench itself)."""
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ['--worker']:
        return worker_main(argv[1:])
    parser = argparse.ArgumentParser(prog='bench')
    add_bench_parser(parser.add_subparsers(dest='command'))
    return bench_command(parser.parse_args(['bench'] + argv))


if __name__ == '__main__':
    sys.exit(main())
