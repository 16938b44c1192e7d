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
``swarm-route soak``: many goals in a row to one serving swarm, and what grows meanwhile.

It starts a serving swarm (processes, or ``--single-process``), sends ``--goals`` goals one
after the other (the targets cycle through :data:`TARGETS`), prints each goal's outcome and
iterations beside the headless :func:`simulate_goals` of the same goals, and, every
``--every`` goals, the processes alive, their file descriptors, threads and resident memory
(this process and every node process, from ``/proc``), then the growth from the first
sample to the last. This is a benchmark, not a test: it prints and asserts nothing, but it
exits 1 if any goal's outcome or iterations differ from the headless ones.
"""

import argparse
import os
import time
from typing import Dict, List, Optional, Sequence, Tuple, TYPE_CHECKING

from swarm_route_core.cli import add_scenario_options, ranged, scenario_from_arguments
from swarm_route_core.scenario import resolve
from swarm_route_core.simulator import simulate_goals

from .log_folder import new_log_folder
from .options import add_ros_arguments

if TYPE_CHECKING:   # rclpy and the action client only once a soak runs
    from .goal_client import GoalClient, Result

# Ten targets that each complete, in this order, for the paper's 9 robots with seed 1
# (simulate_goals: 39, 92, 15, 18, 31, 16, 16, 18, 20 and 9 iterations).
TARGETS = [(18.0, 18.0), (18.0, 2.0), (10.0, 10.0), (3.0, 3.0), (15.0, 10.0), (10.0, 16.0),
           (5.0, 12.0), (16.0, 16.0), (12.0, 4.0), (6.0, 6.0)]


def add_soak_parser(commands) -> None:
    """Add ``soak`` to the CLI's subcommands."""
    soak = commands.add_parser(
        'soak', help='many goals in a row to one serving swarm: outcomes and resource growth',
        description=__doc__.strip().splitlines()[0])
    add_scenario_options(soak)
    add_ros_arguments(soak)
    soak.add_argument('--goals', metavar='N', default=100, type=ranged(int, 1, what='a count'),
                      help='goals to send (default 100)')
    soak.add_argument('--every', metavar='N', default=10, type=ranged(int, 1, what='a count'),
                      help='sample the resources every N goals (default 10)')
    soak.set_defaults(handler=soak_command)


def process_sample(pids: Sequence[int]) -> Dict[str, int]:
    """Return the processes alive among ``pids`` and their fds, threads and RSS [kB]."""
    sample = {'processes': 0, 'fds': 0, 'threads': 0, 'rss_kb': 0}
    for pid in pids:
        try:
            fds = len(os.listdir(f'/proc/{pid}/fd'))
            with open(f'/proc/{pid}/status', encoding='ascii') as stream:
                fields = dict(line.split(':', 1) for line in stream if ':' in line)
        except OSError:
            continue
        sample['processes'] += 1
        sample['fds'] += fds
        sample['threads'] += int(fields['Threads'])
        sample['rss_kb'] += int(fields['VmRSS'].split()[0])
    return sample


class GoalSoak:
    """The serve loop's driver: one goal after the other, sampling the resources."""

    def __init__(self, goals: Sequence[Tuple[float, float]], every: int):
        """Send ``goals`` in order; sample every ``every`` goals."""
        self.goals = list(goals)
        self.every = every
        self.results: List['Result'] = []
        self.samples: List[Tuple[int, Dict[str, int]]] = []
        self.began = time.monotonic()
        self._client: Optional['GoalClient'] = None
        self._watcher = None
        self._children = []
        self._sent = False

    def start(self, watcher, children) -> None:
        """Create the goal client on the serve loop's watcher node."""
        from swarm_route_msgs.msg import SwarmStatus
        from .goal_client import GoalClient
        self._idle = SwarmStatus.PHASE_IDLE
        self._watcher = watcher
        self._children = children
        self._client = GoalClient(watcher)

    def _pids(self) -> List[int]:
        return [os.getpid()] + [c.process.pid for c in self._children]

    def tick(self) -> bool:
        """Collect a finished goal, sample, send the next; return True after the last."""
        from .goal_client import outcome_name
        client = self._client
        if self._sent and client.done:
            self.results.append(client.result)
            self._sent = False
            done = len(self.results)
            result = client.result
            print(f'goal {done:3d} to ({self.goals[done - 1][0]:g}, '
                  f'{self.goals[done - 1][1]:g}): {outcome_name(result)} after '
                  f'{result.iterations} iterations', flush=True)
            if done == 1 or done % self.every == 0 or done == len(self.goals):
                self.samples.append((done, process_sample(self._pids())))
        if len(self.results) == len(self.goals):
            return True
        if not self._sent and self._watcher.phase == self._idle and client.ready():
            client.send(self.goals[len(self.results)])
            self._sent = True
        return False

    def stop(self) -> None:
        """Destroy the goal client."""
        if self._client is not None:
            self._client.destroy()


def soak_command(args: argparse.Namespace) -> int:
    """Run the soak; print the goals, the resource samples and the growth."""
    from .goal_client import Result
    from .launcher import serve_swarm
    from .node_specs import Deadlines
    resolved = resolve(scenario_from_arguments(args))
    goals = [TARGETS[k % len(TARGETS)] for k in range(args.goals)]
    _, expected = simulate_goals(resolved, [(g, resolved.scenario.max_iterations)
                                            for g in goals])
    log_dir = new_log_folder('soak')
    soak = GoalSoak(goals, args.every)
    began = time.monotonic()
    serve_swarm(resolved, args.scenario, args.single_process, log_dir,
                Deadlines(args.startup_timeout, args.step_deadline), say=lambda line: None,
                driver=soak)
    elapsed = time.monotonic() - began
    differ = [k + 1 for k, (r, e) in enumerate(zip(soak.results, expected))
              if (r.outcome == Result.OUTCOME_COMPLETE) != e.complete
              or r.iterations != e.iterations]
    complete = sum(r.outcome == Result.OUTCOME_COMPLETE for r in soak.results)
    print(f'{len(soak.results)} goals in {elapsed:.1f} s, {complete} COMPLETE; '
          f'{"every goal as headless" if not differ else f"goals {differ} differ from headless"}')
    print(f'{"after goal":>10} {"processes":>9} {"fds":>6} {"threads":>7} {"RSS MB":>8}')
    for done, sample in soak.samples:
        print(f'{done:10d} {sample["processes"]:9d} {sample["fds"]:6d} {sample["threads"]:7d} '
              f'{sample["rss_kb"] / 1024:8.1f}')
    if len(soak.samples) >= 2:
        first, last = soak.samples[0][1], soak.samples[-1][1]
        print('growth from the first sample to the last: '
              + ', '.join(f'{key} {last[key] - first[key]:+d}' for key in first))
    return 1 if differ or len(soak.results) < len(goals) else 0
