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
Measure how soon every node process exits after a stop signal sent to each, mid-run.

Run in the project's environment: ``eval "$(./swarm-route env)"; python3
tools/measure_teardown.py [--tries 10] [--load 4] [--signal INT|TERM] [--domain 130]``. As
``tests/ros/test_teardown.py`` does (and Ctrl-C in a terminal): world, coordinator and three
robots (seed 4, not complete within 500 iterations) run as processes; once ``/swarm/status``
says iteration 5, every one of them gets the signal at once (with ``--kill robot_1``, that
one is SIGKILLed 2 s before). Printed per try: each node's
time from the signal to its exit [s], its exit status, and whether its log says ``stopping
on``; a node still running after 5 s gets its threads' stacks written beside its log (gdb)
before the wait goes on, up to 20 s. Then the slowest exit per node over all tries. Exits 1
if any node took 5 s or more, exited with a status other than 0, or logged a problem line.
"""

import argparse
import collections
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

from stress_runs import busy_loops
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_tools.running.launcher import (Deadlines, start_processes, stop_processes,
                                                swarm_nodes, use_discovery_profile)
from swarm_route_tools.running.node_logs import problems
from teardown_runs import StatusWatch

WITHIN_S = 5.0
WAIT_S = 20.0


def stacks(pid: int, path: Path) -> None:
    """Write every thread's stack of process ``pid`` to ``path`` (gdb, batch mode)."""
    with open(path, 'w') as out:
        subprocess.run(['gdb', '-p', str(pid), '-batch', '-ex', 'thread apply all bt'],
                       stdout=out, stderr=subprocess.STDOUT, timeout=60)


def one_try(folder: Path, watch: StatusWatch, sig: int, kill: str = '',
            dump_after_s: float = WITHIN_S):
    """Make one try; return {label: (seconds or None, exit status, said stopping, problems)}."""
    resolved = resolve(Scenario(robots=3, seed=4))
    children = start_processes(swarm_nodes(resolved, '', Deadlines(30.0, 3.0)), str(folder))
    watch.begin()
    try:
        deadline = time.monotonic() + 120.0
        while not watch.running_at(5) and time.monotonic() < deadline:
            watch.spin(0.01)
        if kill:
            # A peer gone without a word first (SIGKILL), as when a robot was killed.
            victim = next(c for c in children if c.spec.label == kill)
            victim.process.kill()
            end = time.monotonic() + 2.0
            while time.monotonic() < end:
                watch.spin(0.05)
            children = [c for c in children if c is not victim]
        began = time.monotonic()
        for child in children:
            child.process.send_signal(sig)
        took, dumped = {}, set()
        while len(took) < len(children) and time.monotonic() - began < WAIT_S:
            for child in children:
                label = child.spec.label
                if label not in took and child.process.poll() is not None:
                    took[label] = time.monotonic() - began
                elif (label not in took and label not in dumped
                      and time.monotonic() - began > dump_after_s):
                    dumped.add(label)
                    stacks(child.process.pid, folder / f'{label}.stacks.txt')
            time.sleep(0.01)
    finally:
        stop_processes(children)
    found = {}
    for child in children:
        text = Path(child.log_path).read_text(errors='replace')
        found[child.spec.label] = (took.get(child.spec.label), child.process.returncode,
                                   'stopping on' in text, problems(text))
    return found


def main(argv=None) -> int:
    """Make the tries and print the exit times."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--tries', type=int, default=10)
    parser.add_argument('--load', type=int, default=4, help='busy loops beside the runs')
    parser.add_argument('--signal', choices=('INT', 'TERM'), default='INT')
    parser.add_argument('--kill', default='', metavar='LABEL',
                        help='SIGKILL this node (e.g. robot_1) 2 s before the signal')
    parser.add_argument('--dump-after', type=float, default=WITHIN_S, metavar='S',
                        help='write the stacks of a node still running this long after [s]')
    parser.add_argument('--out', default='log/measure_teardown')
    parser.add_argument('--domain', type=int, default=130)
    args = parser.parse_args(argv)
    os.environ.update(ROS_DOMAIN_ID=str(args.domain), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    use_discovery_profile()
    sig = signal.Signals[f'SIG{args.signal}']
    loops = busy_loops(args.load)
    watch = StatusWatch(args.domain)
    slowest = collections.defaultdict(float)
    bad = 0
    try:
        for index in range(args.tries):
            found = one_try(Path(args.out) / f'try{index:02d}', watch, sig, args.kill,
                            args.dump_after)
            parts = []
            for label, (took, status, said, lines) in found.items():
                ok = took is not None and took < WITHIN_S and status == 0 and said and not lines
                bad += not ok
                slowest[label] = max(slowest[label], WAIT_S if took is None else took)
                parts.append(f'{label} ' + ('not out' if took is None else f'{took:.2f} s')
                             + f' status {status}' + ('' if said else ' (no "stopping on")')
                             + (f' {lines[:2]}' if lines else ''))
            print(f'try {index}: ' + ', '.join(parts), flush=True)
    finally:
        watch.close()
        for loop in loops:
            loop.kill()
            loop.wait()
    print(f'{args.tries} tries, SIG{args.signal}, {args.load} busy loops; slowest exit: '
          + ', '.join(f'{label} {s:.2f} s' for label, s in slowest.items()))
    return 1 if bad else 0


if __name__ == '__main__':
    sys.exit(main())
