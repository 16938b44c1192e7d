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
- scans: a robot's scan (360 beams) and its perception per robot-step, replayed along
  the paper scenario's routes with scans (:mod:`scans`; ``--scans-only`` alone);
- scale: headless paper and safe runs of 25, 50, 100 and 200 robots in a 60 x 60 world
  (:mod:`scale`): cost per robot-step, whole-command time and the growth exponent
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
import statistics
import subprocess
import sys
import time
from typing import Any, Dict, List, Optional

from .bench_table import startup_table, table
from .process_usage import median_known, NODE_LABELS
from .scale import run_scale, scale_load_table, SCALE_SCENARIO, scale_table
from .scans import run_scans, scans_table
from .startup_split import PARTS
from .workers import worker_main, WORKER_TIMEOUT_S


# An iteration's critical path in hops (one-way deliveries), which no robot can shorten:
# status k -> robot, robot -> world (sense request), world -> robot (sense response),
# robot's broadcast k -> coordinator, which then publishes status k + 1 (relaying what the
# robots discovered).
CRITICAL_PATH_HOPS = 4
CRITICAL_PATH = ('status -> robot', 'robot -> world (sense request)',
                 'world -> robot (sense response)', 'robot broadcast -> coordinator')

FIRST_DOMAIN = 150    # the bench's ROS domain ids: 150, 151, ... (valid up to 232)

PROFILES = {
    'quick': {'headless_repeats': 1, 'pingpong_repeats': 1, 'pingpong_rounds': 500,
              'repeats': 1, 'max_iterations': 15, 'big_max_iterations': 8,
              'delivery_iterations': 3,
              'one_process': [6, 12, 24, 48, 100], 'processes': [6, 12, 24],
              'processes_exec': [12], 'startup': [12, 48]},
    'full': {'headless_repeats': 5, 'pingpong_repeats': 3, 'pingpong_rounds': 2000,
             'repeats': 3, 'max_iterations': 40, 'big_max_iterations': 20,
             'delivery_iterations': 5,
             'one_process': [6, 12, 24, 48, 100], 'processes': [6, 12, 24, 48],
             'processes_exec': [12], 'startup': [12, 48]},
}
BIG_SWARM = 48   # from this many robots on, runs are capped at big_max_iterations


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
    bench.add_argument('--startup-only', action='store_true',
                       help='only the start-up section: 12 and 48 robots as processes, '
                            'forked and run anew, split into imports, init and discovery')
    bench.add_argument('--scans-only', action='store_true',
                       help='only the scans section: scan and perception per robot-step')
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


def ros_runs(bench: Bench, robots: int, single_process: bool, profile: Dict[str, Any],
             progress, spawn: str = '') -> Dict[str, Any]:
    """
    Return the medians over ``profile['repeats']`` runs at ``robots`` robots.

    ``spawn`` (``fork`` or ``exec``, :data:`node_forks.SPAWNS`) says how node processes are
    started; empty: the default.
    """
    cap = profile['big_max_iterations'] if robots >= BIG_SWARM else profile['max_iterations']
    runs = []
    for repeat in range(profile['repeats']):
        args = ['run', '--robots', str(robots), '--seed', str(repeat + 1),
                '--max-iterations', str(cap)]
        if single_process:
            args.append('--single-process')
        if spawn:
            args += ['--spawn', spawn]
        result = bench.worker(*args)
        if result is not None and result.get('timing'):
            runs.append(result)
        elif result is not None:
            bench.failures.append(f'{" ".join(args)}: no iterations timed after '
                                  f'{result["iterations"]} iterations: {result.get("reason")}')
        progress(f'{"one process" if single_process else "processes"} {robots} robots'
                 f'{f" ({spawn})" if spawn else ""}, run {repeat + 1}: '
                 + (f'{result["timing"]["per_iteration_s"] * 1e3:.2f} ms/iteration, start-up '
                    f'{result["timing"]["startup_s"]:.2f} s (load {os.getloadavg()[0]:.1f})'
                    if runs and result is runs[-1] else 'failed'))
    return {
        'robots': robots, 'runs': len(runs), 'max_iterations': cap, 'spawn': spawn,
        'startup_split': {key: median_known([r.get('startup_split', {}).get(key)
                                             for r in runs]) for key, _ in PARTS},
        'per_iteration_s': median_known([r['timing']['per_iteration_s'] for r in runs]),
        'startup_s': median_known([r['timing']['startup_s'] for r in runs]),
        'memory_per_robot_kib': median_known([r['memory_per_robot_kib'] for r in runs]),
        'memory_total_kib': median_known([r['memory_total_kib'] for r in runs]),
        'cpu_per_iteration_ms': {
            label: median_known([r.get('cpu_per_iteration_ms', {}).get(label) for r in runs])
            for label in NODE_LABELS + ('all_processes',)},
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
    progress('scans ...')
    result['scans'] = run_scans(profile['headless_repeats'])
    floor = {}
    for label, across in (('one_process', False), ('processes', True)):
        rtts = []
        for _ in range(profile['pingpong_repeats']):
            args = ['pingpong', '--rounds', str(profile['pingpong_rounds'])]
            done = bench.worker(*(args + ['--across'] if across else args))
            if done:
                rtts.append(done['rtt_s'])
        floor[label] = {'rtt_s': median_known(rtts), 'repeats': len(rtts)}
        progress(f'ping-pong {label}: ' + (f'{floor[label]["rtt_s"] * 1e6:.0f} us round trip'
                                           if rtts else 'failed'))
    result['floor'] = floor
    result['critical_path'] = {'hops': CRITICAL_PATH_HOPS, 'path': list(CRITICAL_PATH)}
    for label, counts, single, spawn in (
            ('one_process', profile['one_process'], True, ''),
            ('processes', profile['processes'], False, ''),
            # Each node its script run anew, as before the fork server: side by side.
            ('processes_exec', profile['processes_exec'], False, 'exec')):
        rows = [ros_runs(bench, n, single, profile, progress, spawn) for n in counts]
        rtt = floor['one_process' if single else 'processes']['rtt_s']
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


def run_startup(quick: bool, progress=print) -> Dict[str, Any]:
    """
    Return the start-up section: swarms as processes, forked and exec'd, side by side.

    For each robot count of the profile's ``startup``, a forked run and an exec'd one in
    turn (so that both meet the same load), with the floor of the same minute.
    """
    profile = PROFILES['quick' if quick else 'full']
    began = time.monotonic()
    bench = Bench()
    floor = bench.worker('pingpong', '--rounds', str(profile['pingpong_rounds']), '--across')
    rtt = floor['rtt_s'] if floor else None
    rows = []
    for robots in profile['startup']:
        for spawn in ('fork', 'exec'):
            row = ros_runs(bench, robots, False, profile, progress, spawn)
            if row['per_iteration_s'] and rtt:
                row['floor_s'] = CRITICAL_PATH_HOPS * rtt / 2
                row['ratio_to_floor'] = row['per_iteration_s'] / row['floor_s']
            row['load_average'] = os.getloadavg()[0]
            rows.append(row)
    return {'floor_rtt_s': rtt, 'rows': rows, 'failures': bench.failures,
            'bench_s': time.monotonic() - began}


def bench_command(args) -> int:
    """Run the bench, print the table, write the JSON; return the exit status."""
    def progress(text):
        print(f'  {text}', file=sys.stderr, flush=True)

    if args.startup_only:
        result = {'startup': run_startup(args.quick, progress)}
        result['bench_s'] = result['startup']['bench_s']
        print(startup_table(result['startup']))
    elif args.scans_only:
        began = time.monotonic()
        result = {'scans': run_scans(1 if args.quick else PROFILES['full']['headless_repeats'])}
        result['bench_s'] = time.monotonic() - began
        print(scans_table(result['scans']))
    elif args.scale_only:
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
