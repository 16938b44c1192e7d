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
Measure how soon a robot SIGKILLed mid-run is dropped: from the kill to the status saying so.

Run in the project's environment: ``eval "$(./swarm-route env)"; python3
tools/measure_liveliness.py [--tries 10] [--modes run,hosts] [--load 0] [--domain 120]``.
``run`` is ``./swarm-route run`` (every node its own process), ``hosts`` the per-host
commands (``world``, ``coordinator``, ``robot --id``), each its own process as on its own
computer. Each try: 4 robots, seed 1, a 10 s step deadline (so a drop sooner than that comes
from the liveliness lease, not the deadline); robot 1 is killed once ``/swarm/status`` says
iteration 5 runs; printed is the time from the kill to the stamp of the first status without
it, and its reason. ``--load N`` runs N busy loops beside. Exits 1 if any try took 1.5 s or
more, or the robot was not dropped for its liveliness.
"""

import argparse
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

from measure_teardown import stacks
from stress_runs import busy_loops, CLI
from teardown_runs import node_pids, StatusWatch

ROBOTS, SEED, VICTIM, AT = 4, 1, 1, 5
WITHIN_S = 1.5
# A run long enough (the paper's method pins these robots: it runs all 1000 iterations) that
# the watch, a participant of its own, has discovered the swarm before the run ends: forked
# nodes start in about 2 s, and 150 iterations at 13 ms each ended before a loaded host's
# watch had heard one status.
OPTIONS = ['--robots', str(ROBOTS), '--seed', str(SEED), '--max-iterations', '1000',
           '--step-deadline', '10', '--profile', 'paper']


def start(mode: str, folder: Path):
    """Start the swarm; return its processes and the victim's pid getter."""
    folder.mkdir(parents=True, exist_ok=True)
    if mode == 'run':
        out = open(folder / 'run.out', 'w')
        return [subprocess.Popen(CLI + ['run'] + OPTIONS, cwd=folder, stdout=out,
                                 stderr=subprocess.STDOUT)]
    commands = [['world'], ['coordinator']] + [['robot', '--id', str(r)]
                                               for r in range(ROBOTS)]
    processes = []
    for command in commands:
        out = open(folder / f'{"_".join(command)}.log', 'w')
        processes.append(subprocess.Popen(CLI + command + OPTIONS, cwd=folder, stdout=out,
                                          stderr=subprocess.STDOUT))
    return processes


def one_try(mode: str, folder: Path, watch: StatusWatch, dump_after_s: float = 0.0):
    """Make one try; return (seconds from kill to drop, reason) or (None, why not)."""
    watch.begin()
    processes = start(mode, folder)
    try:
        deadline = time.monotonic() + 120.0
        while not watch.running_at(AT):
            if time.monotonic() > deadline:
                return None, 'the run did not reach iteration 5'
            watch.spin(0.01)
        pids = node_pids(watch.domain_id, f'__ns:=/robot_{VICTIM}'.encode())
        os.kill(pids[0], signal.SIGKILL)
        killed = time.time()
        while time.monotonic() < deadline:
            watch.spin(0.01)
            s = watch.status
            if s is not None and VICTIM not in s.active_robots:
                stamp = s.header.stamp.sec + s.header.stamp.nanosec * 1e-9
                return stamp - killed, s.reason
        return None, 'not dropped'
    finally:
        for process in processes:
            if process.poll() is None:
                process.send_signal(signal.SIGINT)
        if dump_after_s:
            end = time.monotonic() + dump_after_s
            while time.monotonic() < end and any(p.poll() is None for p in processes):
                time.sleep(0.05)
            for number, process in enumerate(processes):
                if process.poll() is None:
                    stacks(process.pid, folder / f'process{number}.stacks.txt')
        for process in processes:
            try:
                process.wait(timeout=10.0)
            except subprocess.TimeoutExpired:
                process.kill()


def main(argv=None) -> int:
    """Make the tries and print the times."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--tries', type=int, default=10)
    parser.add_argument('--modes', default='run,hosts')
    parser.add_argument('--load', type=int, default=0, help='busy loops beside the runs')
    parser.add_argument('--out', default='log/measure_liveliness')
    parser.add_argument('--domain', type=int, default=120)
    parser.add_argument('--dump-after', type=float, default=0.0, metavar='S',
                        help='after the SIGINT that ends a try, write the stacks of a process '
                             'still running this long after [s] (gdb); 0: never')
    args = parser.parse_args(argv)
    os.environ.update(ROS_DOMAIN_ID=str(args.domain), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    loops = busy_loops(args.load)
    watch = StatusWatch(args.domain)
    bad = 0
    try:
        for mode in args.modes.split(','):
            times = []
            for index in range(args.tries):
                took, reason = one_try(mode, Path(args.out) / f'{mode}{index:02d}', watch,
                                       args.dump_after)
                ok = took is not None and took < WITHIN_S and 'liveliness' in reason
                bad += not ok
                times.append(took)
                print(f'{mode} {index}: ' + ('not dropped' if took is None else
                                             f'dropped {took:.3f} s after the kill')
                      + f': {reason}', flush=True)
            got = [t for t in times if t is not None]
            print(f'{mode}: {sum(t < WITHIN_S for t in got)} of {len(times)} within '
                  f'{WITHIN_S:g} s' + (f'; min {min(got):.3f}, mean {sum(got) / len(got):.3f}, '
                                       f'max {max(got):.3f} s' if got else ''), flush=True)
    finally:
        watch.close()
        for loop in loops:
            loop.kill()
            loop.wait()
    return 1 if bad else 0


if __name__ == '__main__':
    sys.exit(main())
