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
Across machines: world, coordinator, each robot and the monitor in their own network namespace.

The namespaces are joined by a bridge; Fast DDS may use UDP only (no shared memory), and
discovery must cross the bridge (``ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET``), so the run is a
run over a network. The routes must equal the headless simulator's.
"""

import math
import shutil
import subprocess

import host_harness
from host_harness import (host_command, Hosts, NamespaceError, NamespaceNet, read_watch,
                          watcher_command)
import pytest
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.simulator import simulate
from swarm_route_tools.running.discovery import server_tool

pytestmark = pytest.mark.ros

# The paper's setup with 6 robots; seed 2 is COMPLETE after 36 iterations headless.
ROBOTS, SEED, MAX_ITERATIONS = 6, 2, 150
RUN_TIMEOUT = 50.0   # [s]
# The namespaces are a network of their own, so any domain id is free there: no test
# domain id is taken from the other tests.
UDP_ONLY = {'FASTDDS_BUILTIN_TRANSPORTS': 'UDPv4', 'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SUBNET',
            'ROS_DOMAIN_ID': '7'}


SERVER_HOST = ROBOTS + 3   # the namespace of the discovery server
SERVER_PORT = 11811


@pytest.fixture
def net():
    try:
        made = NamespaceNet(hosts=ROBOTS + 4)
    except NamespaceError as error:
        pytest.skip(f'cannot make network namespaces: {error}')
    try:
        yield made
    finally:
        made.close()
    listed = subprocess.run(['ip', 'netns', 'list'], capture_output=True, text=True).stdout
    assert made.tag not in listed


def run_across_namespaces(net, log_dir, discovery_server=False):
    """Start every node in its own namespace; return the watcher's JSON and the packets."""
    environment = dict(UDP_ONLY)
    if discovery_server:
        environment['ROS_DISCOVERY_SERVER'] = f'{net.address(SERVER_HOST)}:{SERVER_PORT}'
    arguments = ['--robots', str(ROBOTS), '--seed', str(SEED), '--max-iterations',
                 str(MAX_ITERATIONS), '--startup-timeout', '30', '--step-deadline', '3']
    hosts = Hosts(log_dir, environment)
    out = log_dir / 'watch.json'
    packets_before = net.bridge_packets()
    try:
        if discovery_server:
            hosts.start('discovery_server', host_command(
                'discovery-server', '--listen', net.address(SERVER_HOST), '--port',
                str(SERVER_PORT)), net.prefix(SERVER_HOST))
        hosts.start('watcher', watcher_command(
            out, '--robots', str(ROBOTS), '--seed', str(SEED), '--max-iterations',
            str(MAX_ITERATIONS), '--timeout', str(RUN_TIMEOUT)), net.prefix(0))
        hosts.start('world', host_command('world', *arguments), net.prefix(1))
        hosts.start('coordinator', host_command('coordinator', *arguments, '--observers', '1'),
                    net.prefix(2))
        for robot in range(ROBOTS):
            hosts.start(f'robot_{robot}', host_command('robot', '--id', str(robot), *arguments),
                        net.prefix(3 + robot))
        status = hosts.wait('watcher', RUN_TIMEOUT + 10.0)
        assert status == 0, hosts.log('watcher') + hosts.log('coordinator')
        return read_watch(out), net.bridge_packets() - packets_before
    finally:
        hosts.close()
        assert all(p.poll() is not None for p in hosts.processes.values())


@pytest.mark.parametrize('discovery', ['multicast', 'server'])
def test_a_swarm_across_namespaces_equals_the_headless_simulator(net, tmp_path, discovery):
    if discovery == 'server' and server_tool() is None:
        pytest.skip('fast-discovery-server is not on PATH (it ships in the Fast DDS wheels)')
    headless = simulate(resolve(Scenario(robots=ROBOTS, seed=SEED,
                                         max_iterations=MAX_ITERATIONS)))
    result, packets = run_across_namespaces(net, tmp_path, discovery == 'server')
    assert result['complete'] == headless.complete and headless.complete
    assert result['iterations'] == headless.iterations
    # Every robot's broadcast of every iteration crossed the bridge (no shared memory).
    assert packets >= ROBOTS * result['iterations']
    routes = [robot['route'] for robot in result['robots']]
    assert len(routes) == len(headless.routes)
    for ours, theirs in zip(routes, headless.routes):
        assert len(ours) == len(theirs)
        assert all(math.dist(p, q) <= 1e-9 for p, q in zip(ours, theirs))
    print(f"across namespaces ({discovery}): discovery {result['discovery_s']:.2f} s, "
          f"{result['timing']['per_iteration_s'] * 1e3:.1f} ms per iteration, "
          f'{packets} packets on the bridge')


def test_without_root_no_namespace_is_made_and_the_reason_is_clear(monkeypatch):
    monkeypatch.setattr(host_harness.os, 'geteuid', lambda: 1000)
    with pytest.raises(NamespaceError, match='network namespaces need root'):
        NamespaceNet(hosts=2)


def test_a_failure_while_making_the_net_removes_what_was_made(monkeypatch):
    if host_harness.os.geteuid() != 0 or shutil.which('ip') is None:
        pytest.skip('network namespaces need root and iproute2')
    real_ip, calls = host_harness._ip, []

    def failing_ip(*arguments, namespace=None):
        calls.append(arguments)
        if arguments[:2] == ('addr', 'add'):
            raise NamespaceError('made to fail')
        real_ip(*arguments, namespace=namespace)
    monkeypatch.setattr(host_harness, '_ip', failing_ip)
    before = subprocess.run(['ip', 'netns', 'list'], capture_output=True, text=True).stdout
    with pytest.raises(NamespaceError, match='made to fail'):
        NamespaceNet(hosts=2)
    after = subprocess.run(['ip', 'netns', 'list'], capture_output=True, text=True).stdout
    assert ('netns', 'add') in [c[:2] for c in calls] and after == before
