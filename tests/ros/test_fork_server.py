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
A forked node process ends, logs and reports as one started from its script.

``start_processes`` forks the nodes from the fork server by default (``SWARM_ROUTE_SPAWN``
``fork``) and runs each script anew with ``exec``; the swarm tests (teardown, faults, runs)
use the default. These compare the two on what the launcher reads of a process: its exit
status, its log, its name, and what becomes of it when the process that started it dies.
"""

import os
import signal
import time

import pytest
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_tools.running import node_forks
from swarm_route_tools.running.node_specs import Deadlines, swarm_nodes
from swarm_route_tools.running.processes import start_processes, stop_processes
from swarm_route_util.node_main import EXIT_BAD_PARAMETERS

pytestmark = pytest.mark.ros

EXIT_S = 30.0   # a node that refuses its parameters exits within this, even under load [s]


def _specs(robots=1):
    return {spec.label: spec for spec in swarm_nodes(
        resolve(Scenario(robots=robots)), '', Deadlines(startup_s=30.0, step_s=3.0))}


def _wait(process, timeout=EXIT_S):
    deadline = time.monotonic() + timeout
    while process.poll() is None:
        assert time.monotonic() < deadline, f'{process.pid} still running after {timeout} s'
        time.sleep(0.05)
    return process.returncode


def _log(child):
    with open(child.log_path, encoding='utf-8') as log:
        return log.read()


@pytest.mark.node_log_errors(r'robot_id: must be below robot_count 1')
def test_a_refused_parameter_gives_status_2_and_its_line_both_ways(tmp_path, monkeypatch):
    statuses, lines = {}, {}
    for kind in node_forks.SPAWNS:
        monkeypatch.setenv(node_forks.SPAWN_VARIABLE, kind)
        spec = _specs()['robot_0']
        spec.parameters['robot_id'] = 5
        spec.namespace = 'robot_5'
        child, = start_processes([spec], str(tmp_path / kind))
        try:
            statuses[kind] = _wait(child.process)
        finally:
            stop_processes([child])
        lines[kind] = [line.split(']: ', 1)[-1] for line in _log(child).splitlines()
                       if 'ERROR' in line]
    assert statuses == {'fork': EXIT_BAD_PARAMETERS, 'exec': EXIT_BAD_PARAMETERS}
    assert lines['fork'] == lines['exec'] and len(lines['fork']) == 1, lines
    assert 'robot_id: must be below robot_count 1' in lines['fork'][0]


def test_a_forked_node_is_named_by_its_label_and_ends_by_sigkill_as_minus_9(
        tmp_path, monkeypatch):
    monkeypatch.setenv(node_forks.SPAWN_VARIABLE, 'fork')
    specs = _specs()
    children = start_processes([specs['world']], str(tmp_path))
    try:
        world, = children
        deadline = time.monotonic() + EXIT_S
        while 'start-up [s since the epoch]' not in _log(world):
            assert time.monotonic() < deadline, _log(world)
            time.sleep(0.05)
        # What ps, pgrep -f and /proc show: the name, command line and environment it would
        # have run from its script with.
        with open(f'/proc/{world.process.pid}/comm') as comm:
            assert comm.read().strip() == 'world'
        with open(f'/proc/{world.process.pid}/cmdline', 'rb') as cmdline:
            assert cmdline.read().rstrip(b'\0').decode().split('\0') == specs['world'].command()
        with open(f'/proc/{world.process.pid}/environ', 'rb') as environ:
            shown = environ.read().rstrip(b'\0').decode().split('\0')
        assert shown == [f'{k}={v}' for k, v in node_forks.node_environment().items()]
        world.process.send_signal(signal.SIGKILL)
        assert _wait(world.process) == -signal.SIGKILL
    finally:
        stop_processes(children)


def test_the_nodes_of_a_dead_fork_server_end_by_their_death_signal(tmp_path, monkeypatch):
    monkeypatch.setenv(node_forks.SPAWN_VARIABLE, 'fork')
    specs = _specs()
    children = start_processes([specs['world']], str(tmp_path))
    try:
        world, = children
        server = node_forks.fork_server([], node_forks.node_environment())
        os.kill(server.process.pid, signal.SIGKILL)
        # The world heard SIGTERM (PR_SET_PDEATHSIG) and ended; the launcher says so.
        assert _wait(world.process) == -signal.SIGTERM
        deadline = time.monotonic() + EXIT_S
        while True:
            try:
                os.kill(world.process.pid, 0)
            except ProcessLookupError:
                break
            assert time.monotonic() < deadline, 'the world outlived its fork server'
            time.sleep(0.05)
        # The next start gets a new server.
        assert not server.alive()
        assert node_forks.fork_server([], node_forks.node_environment()) is not server
    finally:
        stop_processes(children)
