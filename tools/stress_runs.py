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
Runs under load, each against the headless simulator: ``run``, ``serve`` + a goal, per host.

Run in the project's environment: ``eval "$(./swarm-route env)"; python3 tools/stress_runs.py
[--runs 20] [--kinds run,serve,hosts] [--load 4] [--out DIR] [--domain 110]``. Beside the
runs, ``--load`` busy loops (``while :; do :; done``) keep the cores busy. Run ``i`` of a kind
has ``3 + i % 3`` robots and seed ``1 + i % 11`` (at most 100 iterations):

- ``run``: ``./swarm-route run --json``; the JSON's routes;
- ``serve``: ``./swarm-route serve``, a monitor node here, the scenario's target as a goal on
  ``/swarm/navigate``, then SIGINT to ``serve``; the monitor's routes;
- ``hosts``: the per-host commands (``world``, ``coordinator --observers 1``, one ``robot
  --id`` each), each its own process as on its own computer, and a monitor node here.

Each result is compared with :func:`simulate` of the same scenario: the outcome and every
route must be equal. Counted: differences, results with a gap (a reason saying so), hangs
(no end within the time limit; for ``serve`` also the command not out within 10 s of SIGINT,
its nodes stopped first),
and noisy logs (a FATAL, ERROR or traceback line in any node's output,
:mod:`swarm_route_tools.running.node_logs`). Prints a line per run and the counts per kind;
exits 1 if any count is not 0.
"""

import argparse
import collections
import json
import os
from pathlib import Path
import signal
import subprocess
import sys
import time
from typing import Dict, List, Optional

import rclpy
from rclpy.executors import SingleThreadedExecutor
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.simulator import simulate
from swarm_route_tools.running.goal_client import GoalClient
from swarm_route_tools.running.monitor import RunMonitor
from swarm_route_tools.running.node_logs import problems, problems_in_folder
from swarm_route_tools.running.run_end import FINAL_GRACE_S
from swarm_route_tools.running.run_log import broadcast_check_for

KINDS = ('run', 'serve', 'hosts')
RUN_TIMEOUT_S = 240.0
STOP_WITHIN_S = 5.0     # a node must be out this soon after SIGINT [s]
# ``serve`` stops its nodes (SIGTERM, up to 2 s, then SIGKILL) before it exits itself [s].
COMMAND_STOP_S = 10.0
CLI = [sys.executable, '-m', 'swarm_route_tools.cli']
GAP = 'the result has a gap'


def scenario_of(index: int) -> Scenario:
    """Return run ``index``'s scenario."""
    return Scenario(robots=3 + index % 3, seed=1 + index % 11, max_iterations=100)


def options_of(s: Scenario) -> List[str]:
    """Return the command-line options of scenario ``s``."""
    return ['--robots', str(s.robots), '--seed', str(s.seed),
            '--max-iterations', str(s.max_iterations), '--profile', 'paper']


def compare(routes, complete: bool, expected) -> Optional[str]:
    """Return how a result differs from the headless ``expected`` (None: equal)."""
    if complete != expected.complete:
        return f'complete {complete}, headless {expected.complete}'
    if [[tuple(p) for p in route] for route in routes] != expected.routes:
        differing = [r for r, (a, b) in enumerate(zip(routes, expected.routes))
                     if [tuple(p) for p in a] != b]
        return f'routes of robots {differing} differ from headless'
    return None


class Watcher:
    """A node of this process on the runs' domain: a monitor, and a goal client."""

    def __init__(self, domain: int):
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.monitor = None
        self.goal = None

    def watch(self, resolved, gate: bool) -> RunMonitor:
        """Start a fresh monitor (and goal client) for ``resolved``."""
        self.close_monitor()
        self.monitor = RunMonitor(resolved.scenario.robots, gate=gate,
                                  check=broadcast_check_for(resolved), context=self.context)
        self.goal = GoalClient(self.monitor)
        self.executor.add_node(self.monitor)
        return self.monitor

    def spin_until(self, condition, timeout_s: float) -> bool:
        """Spin until ``condition()``; return False if ``timeout_s`` passed first."""
        deadline = time.monotonic() + timeout_s
        while not condition():
            if time.monotonic() > deadline:
                return False
            self.executor.spin_once(timeout_sec=0.05)
        return True

    def close_monitor(self) -> None:
        if self.monitor is not None:
            self.goal.destroy()
            self.executor.remove_node(self.monitor)
            self.monitor.destroy_node()
            self.monitor = None

    def close(self) -> None:
        self.close_monitor()
        self.executor.shutdown()
        rclpy.try_shutdown(context=self.context)


def stop(process: subprocess.Popen, sig=signal.SIGINT,
         within_s: float = STOP_WITHIN_S) -> Optional[float]:
    """Signal ``process``; return how long it took to exit [s] (None: not within it)."""
    began = time.monotonic()
    if process.poll() is None:
        process.send_signal(sig)
    try:
        process.wait(timeout=within_s)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()
        return None
    return time.monotonic() - began


def run_kind(index: int, folder: Path, watcher: Watcher, expected) -> Dict:
    """``./swarm-route run``: compare its JSON with headless."""
    s = expected.resolved.scenario
    out = folder / 'result.json'
    with open(folder / 'run.out', 'w') as output:
        process = subprocess.Popen(CLI + ['run', '--json', str(out)] + options_of(s),
                                   cwd=folder, stdout=output, stderr=subprocess.STDOUT)
        try:
            process.wait(timeout=RUN_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            return {'hang': 'no end within the time limit'}
        finally:
            stop(process, within_s=COMMAND_STOP_S)   # if still running: it stops its nodes
    if not out.exists():
        return {'differ': f'no result (exit {process.returncode})'}
    result = json.loads(out.read_text())
    return {'exit': process.returncode, 'reason': result['reason'],
            'differ': compare([r['route'] for r in result['robots']], result['complete'],
                              expected)}


def serve_kind(index: int, folder: Path, watcher: Watcher, expected) -> Dict:
    """``./swarm-route serve``, a goal to the scenario's target; then SIGINT."""
    resolved = expected.resolved
    s = resolved.scenario
    with open(folder / 'serve.out', 'w') as output:
        process = subprocess.Popen(CLI + ['serve'] + options_of(s),
                                   cwd=folder, stdout=output, stderr=subprocess.STDOUT)
        try:
            monitor = watcher.watch(resolved, gate=False)
            ready = watcher.spin_until(lambda: watcher.goal.ready() and any(
                phase == 4 for _, phase in monitor.statuses), 60.0)
            if not ready:
                return {'hang': 'the serving swarm did not come up'}
            watcher.goal.send(s.target, s.max_iterations)
            ended = watcher.spin_until(lambda: watcher.goal.done and (
                monitor.final_since is not None and (
                    monitor.finished or time.monotonic() - monitor.final_since > FINAL_GRACE_S)),
                120.0)
            if not ended:
                return {'hang': 'the goal did not end'}
            record = monitor.record(resolved, 0.0)
        finally:
            took = stop(process, within_s=COMMAND_STOP_S)
    found = {'exit': process.returncode, 'reason': record.reason, 'stop': took,
             'differ': compare(record.routes, record.complete, expected)}
    if took is None:
        found['hang'] = f'serve not out within {COMMAND_STOP_S:g} s of SIGINT'
    return found


def hosts_kind(index: int, folder: Path, watcher: Watcher, expected) -> Dict:
    """Run the per-host commands, each its own process, with a monitor here."""
    resolved = expected.resolved
    s = resolved.scenario
    commands = {'world': ['world'], 'coordinator': ['coordinator', '--observers', '1']}
    commands.update({f'robot_{r}': ['robot', '--id', str(r)] for r in range(s.robots)})
    monitor = watcher.watch(resolved, gate=True)
    processes = {}
    try:
        for label, command in commands.items():
            with open(folder / f'{label}.log', 'w') as output:
                processes[label] = subprocess.Popen(
                    CLI + command + options_of(s), cwd=folder,
                    stdout=output, stderr=subprocess.STDOUT)
        ended = watcher.spin_until(lambda: monitor.finished or (
            monitor.final_since is not None
            and time.monotonic() - monitor.final_since > FINAL_GRACE_S),
            RUN_TIMEOUT_S)
        record = monitor.record(resolved, 0.0)
        own = [label for label in processes if label != 'world']
        watcher.spin_until(lambda: all(processes[p].poll() is not None for p in own), 15.0)
        hung = [label for label in own if processes[label].poll() is None]
    finally:
        took = {label: stop(p) for label, p in processes.items()}
    found = {'exit': processes['coordinator'].returncode, 'reason': record.reason,
             'stop': took['world'],
             'differ': compare(record.routes, record.complete, expected)}
    if not ended or hung:
        found['hang'] = 'no end' if not ended else f'{hung} did not exit by themselves'
    return found


RUNNERS = {'run': run_kind, 'serve': serve_kind, 'hosts': hosts_kind}


def busy_loops(count: int) -> List[subprocess.Popen]:
    """
    Start ``count`` busy loops (``while :; do :; done``) beside the runs.

    SIGTERM to this process then ends it through its ``finally`` blocks, which stop them.
    """
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(1))
    return [subprocess.Popen(['sh', '-c', 'while :; do :; done']) for _ in range(count)]


def main(argv=None) -> int:
    """Make the runs; print each against headless and the counts."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--runs', type=int, default=20, help='runs of each kind')
    parser.add_argument('--kinds', default=','.join(KINDS))
    parser.add_argument('--load', type=int, default=4, help='busy loops beside the runs')
    parser.add_argument('--out', default='log/stress_runs')
    parser.add_argument('--domain', type=int, default=110, help='ROS domain id of the runs')
    args = parser.parse_args(argv)
    kinds = [k for k in args.kinds.split(',') if k]
    unknown = [k for k in kinds if k not in RUNNERS]
    if unknown:
        parser.error(f'--kinds: unknown {unknown}; choose from {", ".join(KINDS)}')
    os.environ.update(ROS_DOMAIN_ID=str(args.domain), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    counts = {kind: collections.Counter() for kind in kinds}
    stops = collections.defaultdict(list)
    loops = busy_loops(args.load)
    watcher = Watcher(args.domain)
    began = time.monotonic()
    try:
        for index in range(args.runs):
            for kind in kinds:
                folder = Path(args.out).resolve() / f'{kind}{index:03d}'
                folder.mkdir(parents=True, exist_ok=True)
                expected = simulate(resolve(scenario_of(index)))
                found = RUNNERS[kind](index, folder, watcher, expected)
                noisy = problems_in_folder(folder)
                noisy.update({str(p): problems(p.read_text(errors='replace'))
                              for p in folder.glob('*.out') if problems(p.read_text(
                                  errors='replace'))})
                gap = GAP in (found.get('reason') or '')
                counts[kind].update(runs=1, differ=int(bool(found.get('differ'))),
                                    gap=int(gap), hang=int(bool(found.get('hang'))),
                                    noisy=int(bool(noisy)))
                if found.get('stop') is not None:
                    stops[kind].append(found['stop'])
                print(f'{kind} {index}: {scenario_of(index).robots} robots, seed '
                      f'{scenario_of(index).seed}: headless {expected.iterations} iterations '
                      f'({"COMPLETE" if expected.complete else "not complete"}); '
                      + ('; '.join(f'{key} {value:.2f}' if isinstance(value, float)
                                   else f'{key} {value}' for key, value in found.items()
                                   if key not in ('reason',) and value is not None))
                      + (f'; reason: {found.get("reason")}' if found.get('differ') or gap else '')
                      + (f'; noisy: {list(noisy.items())[:2]}' if noisy else ''), flush=True)
    finally:
        watcher.close()
        for loop in loops:
            loop.kill()
            loop.wait()
    print(f'{time.monotonic() - began:.0f} s, {args.load} busy loops beside the runs')
    bad = 0
    for kind, counter in counts.items():
        times = stops.get(kind, [])
        print(f'{kind}: {counter["runs"]} runs, {counter["differ"]} differ from headless, '
              f'{counter["gap"]} with a gap, {counter["hang"]} hangs, {counter["noisy"]} noisy'
              + (f'; out within {max(times):.2f} s of SIGINT (mean {sum(times) / len(times):.2f})'
                 if times else ''))
        bad += counter['differ'] + counter['gap'] + counter['hang'] + counter['noisy']
    return 1 if bad else 0


if __name__ == '__main__':
    sys.exit(main())
