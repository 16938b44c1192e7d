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
Measure how soon ``swarm-route run`` itself ends after Ctrl-C, or after its coordinator dies.

Run in the project's environment, in a network namespace of its own: ``eval "$(./swarm-route
env)"; python3 tools/measure_run_stop.py [--tries 5] [--load 4] [--way sigint|coordinator]
[--domain 131]``. Each try starts ``run --robots 3 --seed 4 --json FILE`` (not complete
within 500 iterations). ``sigint``: SIGINT to the command as soon as its five node processes
are up (as ``tests/ros/test_run_command.py`` does); ``coordinator``: SIGKILL to the
coordinator once its log has the goal. Printed per try: the command's exit after the signal
[s], its exit status, when its last node process was gone [s], and whether the JSON says why
it ended; then the slowest. A benchmark: it asserts nothing, it prints.
"""

import argparse
import json
import os
from pathlib import Path
import signal
import subprocess
import sys
import tempfile
import time

from stress_runs import busy_loops
from teardown_runs import node_pids

COMMAND = [sys.executable, '-m', 'swarm_route_tools.cli', 'run', '--robots', '3', '--seed', '4']


def wait_for(condition, timeout: float) -> bool:
    """Poll ``condition`` every 20 ms until it holds (True) or ``timeout`` [s] ran out."""
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.02)
    return True


def one_try(folder: Path, domain: int, way: str):
    """Make one try; return (exit after the signal [s], status, nodes gone at [s], reason)."""
    result = folder / 'result.json'
    process = subprocess.Popen(COMMAND + ['--json', str(result)] + (
        ['--max-iterations', '100000'] if way == 'coordinator' else []), cwd=folder,
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        if way == 'sigint':
            wait_for(lambda: len(node_pids(domain, b'')) >= 5, 120.0)
        else:
            wait_for(lambda: any('goal 1 to' in log.read_text() for log in
                                 folder.glob('log/run/*/coordinator.log')), 120.0)
        nodes = set(node_pids(domain, b''))
        began = time.monotonic()
        if way == 'sigint':
            process.send_signal(signal.SIGINT)
        else:
            os.kill(node_pids(domain, b'swarm_route_coordinator')[0], signal.SIGKILL)
        gone = None
        while process.poll() is None:
            if gone is None and not nodes & set(node_pids(domain, b'')):
                gone = time.monotonic() - began
            time.sleep(0.02)
        took = time.monotonic() - began
    finally:
        if process.poll() is None:
            process.kill()
    reason = json.loads(result.read_text()).get('reason', '') if result.exists() else ''
    return took, process.returncode, gone if gone is not None else took, reason


def main(argv=None) -> int:
    """Make the tries and print each, then the slowest."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--tries', type=int, default=5)
    parser.add_argument('--load', type=int, default=4, help='busy loops beside the runs')
    parser.add_argument('--way', choices=('sigint', 'coordinator'), default='sigint')
    parser.add_argument('--domain', type=int, default=131)
    args = parser.parse_args(argv)
    os.environ['ROS_DOMAIN_ID'] = str(args.domain)
    loops = busy_loops(args.load)
    took = []
    try:
        for index in range(args.tries):
            with tempfile.TemporaryDirectory(prefix='run_stop_') as folder:
                exit_s, status, gone_s, reason = one_try(Path(folder), args.domain, args.way)
            took.append(exit_s)
            print(f'try {index + 1}: exit {exit_s:.2f} s after the signal, status {status}, '
                  f'nodes gone at {gone_s:.2f} s, load {os.getloadavg()[0]:.1f}; '
                  f'reason: {reason[:90]}', flush=True)
    finally:
        for loop in loops:
            loop.kill()
    print(f'slowest exit of {len(took)}: {max(took):.2f} s', flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
