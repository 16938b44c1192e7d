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

"""A soak: 50 runs back to back, headless and through the nodes, leak no process, fd or memory."""

import os
from pathlib import Path
import resource

import pytest
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.simulator import simulate
from swarm_route_tools.running import node_forks
from swarm_route_tools.running.launcher import run_swarm

pytestmark = pytest.mark.ros

RUNS = 50
# Bounds, stated: after a warm-up run, 49 more may leave at most this many extra open files
# and grow the peak resident memory by at most this much.
FD_SLACK = 4
RSS_GROWTH_KIB = 60 * 1024


def open_fds():
    return len(os.listdir('/proc/self/fd'))


def child_processes():
    me = str(os.getpid())
    children = []
    for entry in Path('/proc').iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / 'stat').read_text()
            except OSError:
                continue
            if stat.rsplit(')', 1)[1].split()[1] == me:
                children.append(int(entry.name))
    return children


def kept_fork_server():
    """Return the pid of the fork server run_swarm keeps for this process's later runs."""
    pid = node_forks.kept_server_pid()   # one, started once and reused: not a leak
    return {pid} if pid is not None else set()


def _outcome(record):
    return (record.complete, record.iterations, record.reason, record.routes,
            record.avoidance)


def test_fifty_runs_leak_nothing(ros_domain_id, tmp_path, monkeypatch):
    sizes = [3, 6, 4, 9, 5]
    # run_swarm's domain_id alone puts the node processes on this test's domain too.
    monkeypatch.delenv('ROS_DOMAIN_ID')
    before = set(child_processes())   # earlier tests' children are not this test's leak
    fds_after_warmup = rss_after_warmup = None
    # The first headless outcome of each (robots, seed): every later run of it, headless in
    # the same process or through the nodes, must give exactly that (nothing carries over
    # from one run to the next).
    expected = {}
    for run in range(RUNS):
        robots, seed = sizes[run % len(sizes)], 1 + run % 7
        resolved = resolve(Scenario(robots=robots, seed=seed, max_iterations=40))
        reference = expected.setdefault((robots, seed), _outcome(simulate(resolved)))
        if run % 2:
            record = simulate(resolved)
        else:
            record = run_swarm(resolved, '', single_process=run % 10 != 4,
                               log_dir=str(tmp_path / f'run{run}'), domain_id=ros_domain_id)
        assert _outcome(record) == reference, f'run {run} ({robots} robots, seed {seed})'
        left = set(child_processes()) - before - kept_fork_server()
        assert not left, f'run {run} left processes behind: {sorted(left)}'
        if run == 0:
            fds_after_warmup = open_fds()
            rss_after_warmup = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    # Both outcomes came up: some runs complete within 40 iterations, some do not.
    assert {outcome[0] for outcome in expected.values()} == {True, False}
    assert open_fds() <= fds_after_warmup + FD_SLACK
    growth = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - rss_after_warmup
    assert growth <= RSS_GROWTH_KIB, f'peak memory grew by {growth} KiB over {RUNS} runs'
