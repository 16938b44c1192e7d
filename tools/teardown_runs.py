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
Run ``./swarm-route run`` many times, ending runs every way, and scan every node log.

Run in the project's environment: ``eval "$(./swarm-route env)"; python3
tools/teardown_runs.py [--runs 100] [--out DIR] [--domain 100]``. Run ``i`` has
``3 + i % 4`` robots and seed ``1 + i % 13`` (at most 60 iterations) and ends by itself
(COMPLETE or FAILED), by Ctrl-C or SIGTERM to the command while the swarm runs, or with one
robot killed (SIGKILL) mid-run, in turn. Every node log of every run goes through
:mod:`swarm_route_tools.node_logs`; prints the exit statuses per kind and every problem line,
and exits 1 if any log has one.
"""

import argparse
import collections
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

from swarm_route_tools.node_logs import problems_in_folder

KINDS = ('ends', 'ends', 'ctrl-c', 'sigterm', 'kill-robot')
RUN_TIMEOUT_S = 180.0


def node_pids(domain_id: int, fragment: bytes):
    """Return the pids of swarm node processes on ``domain_id`` whose command has ``fragment``."""
    found = []
    for entry in Path('/proc').iterdir():
        if not entry.name.isdigit():
            continue
        try:
            command = (entry / 'cmdline').read_bytes()
            environ = (entry / 'environ').read_bytes().split(b'\0')
        except OSError:
            continue
        if (b'/lib/swarm_route_' in command and fragment in command
                and f'ROS_DOMAIN_ID={domain_id}'.encode() in environ):
            found.append(int(entry.name))
    return found


def one_run(index: int, folder: Path, domain_id: int) -> int:
    """Make run ``index`` in ``folder``; return the command's exit status."""
    kind = KINDS[index % len(KINDS)]
    folder.mkdir(parents=True, exist_ok=True)
    command = [sys.executable, '-m', 'swarm_route_tools.cli', 'run', '--robots',
               str(3 + index % 4), '--seed', str(1 + index % 13), '--max-iterations', '60']
    environment = dict(os.environ, ROS_DOMAIN_ID=str(domain_id),
                       ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    process = subprocess.Popen(command, cwd=folder, env=environment, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT)
    try:
        if kind != 'ends':
            # Strike once the coordinator runs the lock-step (its log says so at the start).
            deadline = time.monotonic() + 60.0
            while process.poll() is None and time.monotonic() < deadline:
                logs = list(folder.glob('log/run/*/robot_0.log'))
                if logs and node_pids(domain_id, b'robot_0') and 'ready' in logs[0].read_text():
                    break
                time.sleep(0.1)
            time.sleep(0.5 + 0.1 * (index % 7))   # somewhere in the first iterations
            if process.poll() is None:
                if kind == 'kill-robot':
                    for pid in node_pids(domain_id, b'__ns:=/robot_1'):
                        os.kill(pid, signal.SIGKILL)
                else:
                    process.send_signal(signal.SIGINT if kind == 'ctrl-c' else signal.SIGTERM)
        process.communicate(timeout=RUN_TIMEOUT_S)
    finally:
        if process.poll() is None:
            process.kill()
            process.communicate()
    return process.returncode


def main(argv=None) -> int:
    """Make the runs and print what the logs hold."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--runs', type=int, default=100)
    parser.add_argument('--out', default='log/teardown_runs')
    parser.add_argument('--domain', type=int, default=100, help='ROS domain id of the runs')
    args = parser.parse_args(argv)
    statuses = collections.defaultdict(collections.Counter)
    found = {}
    began = time.monotonic()
    for index in range(args.runs):
        folder = Path(args.out) / f'run{index:03d}'
        status = one_run(index, folder, args.domain)
        statuses[KINDS[index % len(KINDS)]][status] += 1
        these = problems_in_folder(folder)
        found.update(these)
        print(f'run {index}: {KINDS[index % len(KINDS)]}, exit {status}, '
              f'{len(these)} logs with problems', flush=True)
    print(f'{args.runs} runs in {time.monotonic() - began:.0f} s; exit statuses by kind: '
          + '; '.join(f'{kind} {dict(counter)}' for kind, counter in statuses.items()))
    print(f'node logs with a FATAL, ERROR or traceback line: {len(found)}')
    for path, lines in found.items():
        print(f'  {path}: {lines[:3]}')
    return 1 if found else 0


if __name__ == '__main__':
    sys.exit(main())
