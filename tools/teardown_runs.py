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
robot killed (SIGKILL) mid-run, in turn. The strike comes when ``/swarm/status`` says the
swarm runs iteration ``2 + i % 7`` (a subscription on the runs' domain, not a guess of time:
a run killed before its swarm gathered fails by its start-up rules, not by the kind under
test). Every node log of every run goes through :mod:`swarm_route_tools.running.node_logs`; prints
the exit statuses per kind, how many strikes landed while the swarm ran, and every problem
line, and exits 1 if any log has one.
"""

import argparse
import collections
import os
from pathlib import Path
import signal
import subprocess
import sys
import time
from typing import Tuple

import rclpy
from rclpy.executors import SingleThreadedExecutor
from swarm_route_msgs.msg import SwarmStatus
from swarm_route_tools.running.node_logs import problems_in_folder
from swarm_route_util.interfaces import every_message, LATCHED_QOS, STATUS_TOPIC

KINDS = ('ends', 'ends', 'ctrl-c', 'sigterm', 'kill-robot')
RUN_TIMEOUT_S = 180.0


def node_pids(domain_id: int, fragment: bytes):
    """
    Return the pids of swarm node processes on ``domain_id`` whose command has ``fragment``.

    Only those of this network namespace: another swarm in a namespace of its own may use
    the same domain id.
    """
    found = []
    here = os.stat('/proc/self/ns/net').st_ino
    for entry in Path('/proc').iterdir():
        if not entry.name.isdigit():
            continue
        try:
            command = (entry / 'cmdline').read_bytes()
            environ = (entry / 'environ').read_bytes().split(b'\0')
            elsewhere = (entry / 'ns' / 'net').stat().st_ino != here
        except OSError:
            continue
        if (b'/lib/swarm_route_' in command and fragment in command and not elsewhere
                and f'ROS_DOMAIN_ID={domain_id}'.encode() in environ):
            found.append(int(entry.name))
    return found


class StatusWatch:
    """The latest ``/swarm/status`` of the runs' domain, heard by a node of this process."""

    def __init__(self, domain_id: int):
        self.domain_id = domain_id
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node('teardown_runs_watch', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.status = None
        self.subscription = None

    def begin(self) -> None:
        """Listen afresh: nothing of an earlier run (queued, unread) counts for this one."""
        if self.subscription is not None:
            self.node.destroy_subscription(self.subscription)
        self.status = None
        self.subscription = self.node.create_subscription(
            SwarmStatus, STATUS_TOPIC, self._heard, every_message(LATCHED_QOS))

    def _heard(self, msg: SwarmStatus) -> None:
        self.status = msg

    def running_at(self, iteration: int) -> bool:
        """Tell whether the swarm runs ``iteration`` or a later one."""
        s = self.status
        return s is not None and s.phase == SwarmStatus.PHASE_RUNNING and s.iteration >= iteration

    def spin(self, seconds: float) -> None:
        self.executor.spin_once(timeout_sec=seconds)

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def one_run(index: int, folder: Path, watch: StatusWatch) -> Tuple[int, bool]:
    """Make run ``index`` in ``folder``; return its exit status and whether a strike landed."""
    kind = KINDS[index % len(KINDS)]
    folder.mkdir(parents=True, exist_ok=True)
    command = [sys.executable, '-m', 'swarm_route_tools.cli', 'run', '--robots',
               str(3 + index % 4), '--seed', str(1 + index % 13), '--max-iterations', '60']
    process = subprocess.Popen(command, cwd=folder, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT)
    watch.begin()
    struck = False
    try:
        if kind != 'ends':
            strike_at = 2 + index % 7
            deadline = time.monotonic() + RUN_TIMEOUT_S
            while (process.poll() is None and time.monotonic() < deadline
                   and not watch.running_at(strike_at)):
                watch.spin(0.01)
            if process.poll() is None and watch.running_at(strike_at):
                struck = True
                if kind == 'kill-robot':
                    for pid in node_pids(watch.domain_id, b'__ns:=/robot_1'):
                        os.kill(pid, signal.SIGKILL)
                else:
                    process.send_signal(signal.SIGINT if kind == 'ctrl-c' else signal.SIGTERM)
        process.communicate(timeout=RUN_TIMEOUT_S)
    finally:
        if process.poll() is None:
            process.kill()
            process.communicate()
    return process.returncode, struck


def main(argv=None) -> int:
    """Make the runs and print what the logs hold."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--runs', type=int, default=100)
    parser.add_argument('--out', default='log/teardown_runs')
    parser.add_argument('--domain', type=int, default=100, help='ROS domain id of the runs')
    args = parser.parse_args(argv)
    os.environ.update(ROS_DOMAIN_ID=str(args.domain), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    statuses = collections.defaultdict(collections.Counter)
    strikes = collections.Counter()
    found = {}
    began = time.monotonic()
    watch = StatusWatch(args.domain)
    try:
        for index in range(args.runs):
            folder = Path(args.out) / f'run{index:03d}'
            kind = KINDS[index % len(KINDS)]
            status, struck = one_run(index, folder, watch)
            statuses[kind][status] += 1
            strikes[kind] += struck
            these = problems_in_folder(folder)
            found.update(these)
            print(f'run {index}: {kind}, exit {status}'
                  + (', struck while running' if struck else '')
                  + f', {len(these)} logs with problems', flush=True)
    finally:
        watch.close()
    print(f'{args.runs} runs in {time.monotonic() - began:.0f} s; exit statuses by kind: '
          + '; '.join(f'{kind} {dict(counter)}' for kind, counter in statuses.items()))
    print('strikes that landed while the swarm ran: '
          + '; '.join(f'{kind} {strikes[kind]}' for kind in statuses if kind != 'ends'))
    print(f'node logs with a FATAL, ERROR or traceback line: {len(found)}')
    for path, lines in found.items():
        print(f'  {path}: {lines[:3]}')
    return 1 if found else 0


if __name__ == '__main__':
    sys.exit(main())
