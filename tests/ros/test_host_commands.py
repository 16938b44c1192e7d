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

"""The per-host commands (robot, world, coordinator): what each computer of a swarm runs."""

import math
import subprocess

from host_harness import host_command, Hosts
import pytest
from rclpy.executors import SingleThreadedExecutor
from ros_support import spin_until, trace_difference
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.simulator import simulate
from swarm_route_tools.running.discovery import server_tool
from swarm_route_tools.running.monitor import RunMonitor
from swarm_route_tools.running.node_specs import swarm_nodes
from swarm_route_tools.running.processes import use_discovery_profile
from swarm_route_tools.running.run_log import broadcast_check_for

pytestmark = pytest.mark.ros

# 3 robots, seed 2: COMPLETE after 26 iterations headless.
ROBOTS, SEED = 3, 2
SCENARIO_ARGS = ['--robots', str(ROBOTS), '--seed', str(SEED), '--max-iterations', '150',
                 '--startup-timeout', '30', '--step-deadline', '2']


@pytest.fixture
def hosts(ros_domain_id, tmp_path):
    started = Hosts(tmp_path / 'logs')
    yield started
    started.close()
    assert all(p.poll() is not None for p in started.processes.values())


def test_each_command_prints_and_runs_exactly_the_launchers_node():
    resolved = resolve(Scenario(robots=ROBOTS, seed=SEED, max_iterations=150))
    specs = {s.label: s for s in swarm_nodes(resolved, '')}
    for node, label in (('world', 'world'), ('coordinator', 'coordinator'),
                        ('robot', 'robot_2')):
        extra = ['--id', '2'] if node == 'robot' else []
        done = subprocess.run(host_command(node, *extra, '--robots', str(ROBOTS), '--seed',
                                           str(SEED), '--max-iterations', '150', '--dry-run'),
                              capture_output=True, text=True, timeout=60)
        assert done.returncode == 0, done.stderr
        line = done.stderr.strip()
        assert len(line.splitlines()) == 1
        spec = specs[label]
        assert f'ros2 run {spec.package} {spec.executable} --ros-args' in line
        assert f'scenario {resolved.digest()[:12]}' in line
        for name in spec.parameters:
            if name != 'scenario_file':
                assert f'{name}:=' in line


@pytest.mark.parametrize('arguments, message', [
    (['--id', '3', '--robots', '3'], 'not a robot of this scenario (ids 0..2)'),
    (['--id', '9'], 'not a robot of this scenario (ids 0..8)'),
    (['--id', '-1'], 'must be an integer >= 0'),
    ([], 'the following arguments are required: --id'),
    (['--id', '0', '--scenario', '/no/such.yaml'], 'no/such.yaml'),
])
def test_a_bad_robot_command_is_refused_in_one_line(arguments, message):
    done = subprocess.run(host_command('robot', *arguments, '--dry-run'), capture_output=True,
                          text=True, timeout=60)
    assert done.returncode == 2
    assert len(done.stderr.strip().splitlines()) == 1 and message in done.stderr, done.stderr
    assert 'Traceback' not in done.stderr


# Unicycle bases, seed 1: COMPLETE after 28 iterations headless, of the safe profile, the
# default on a driven base (issue 33; the paper's took 30, its seed 2 does not complete).
@pytest.mark.parametrize('base, seed', [('ideal', SEED), ('unicycle', 1)])
def test_per_host_commands_run_the_swarm_equal_to_headless(base, seed, ros_context, hosts):
    scenario = Scenario(robots=ROBOTS, seed=seed, max_iterations=150, base=base)
    resolved = resolve(scenario.with_profile('safe') if scenario.is_driven else scenario)
    headless = simulate(resolved)
    use_discovery_profile()
    driven = base == 'unicycle'
    monitor = RunMonitor(ROBOTS, gate=True, check=broadcast_check_for(resolved),
                         period_ns=resolved.scenario.drive_limits.period_ns if driven else 0,
                         context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(monitor)
    arguments = SCENARIO_ARGS + ['--base', base, '--seed', str(seed)]
    try:
        hosts.start('world', host_command('world', *arguments))
        hosts.start('coordinator',
                    host_command('coordinator', *arguments, '--observers', '1'))
        if driven:
            hosts.start('bases', host_command('bases', *arguments))
        for robot in range(ROBOTS):
            hosts.start(f'robot_{robot}',
                        host_command('robot', '--id', str(robot), *arguments))
        spin_until(executor, lambda: monitor.finished, timeout=90.0, what='the end of the run')
        record = monitor.record(resolved, 0.0)
    finally:
        executor.shutdown()
        monitor.destroy_node()
    assert record.complete == headless.complete and record.complete
    assert record.iterations == headless.iterations
    assert len(record.routes) == len(headless.routes)
    for ours, theirs in zip(record.routes, headless.routes):
        assert len(ours) == len(theirs)
        assert all(math.dist(p, q) <= 1e-9 for p, q in zip(ours, theirs))
    if driven:
        # Every tick of every base, as the stand-in's odometry gave it.
        difference = trace_difference(record.drive, headless.drive)
        assert difference is None, difference
    # The coordinator ends itself after the outcome, status 0 when COMPLETE.
    assert hosts.wait('coordinator', 30.0) == 0
    assert 'ros2 run swarm_route_coordinator coordinator' in hosts.log('coordinator')


@pytest.mark.node_log_errors(r'refused: scenario digest [0-9a-f]+ differs from the')
def test_a_robot_of_another_seed_is_refused_with_the_reason(hosts):
    # The startup timeout is far beyond the run: the coordinator ends on the robot's fault
    # report, not on a clock (a 4 s timeout once ended the run before the report came).
    common = ['--robots', '1', '--startup-timeout', '60', '--step-deadline', '1']
    hosts.start('world', host_command('world', *common, '--seed', '1'))
    hosts.start('coordinator', host_command('coordinator', *common, '--seed', '1'))
    hosts.start('robot_0', host_command('robot', '--id', '0', *common, '--seed', '2'))
    assert hosts.wait('coordinator', 60.0) != 0
    log = hosts.log('coordinator')
    # The robot sees that its scenario is not the coordinator's, says so on /swarm/faults
    # and stops; the coordinator fails at once with its reason. (Had its initial state gone
    # out first, the coordinator would have refused it: not at robot 0's start.)
    assert 'FAILED at iteration 0: robot 0 gave up before the start: refused: scenario ' \
        'digest' in log and 'differs from the' in log, log
    assert hosts.wait('robot_0', 30.0) == 1
    assert 'refused: scenario digest' in hosts.log('robot_0')


def test_the_discovery_server_command_names_the_variable_to_set():
    if server_tool() is None:
        pytest.skip('fast-discovery-server is not installed')
    done = subprocess.run(host_command('discovery-server', '--listen', '10.1.2.3', '--port',
                                       '11900', '--dry-run'),
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert 'export ROS_DISCOVERY_SERVER=10.1.2.3:11900' in done.stderr
    assert '-i 0 -l 10.1.2.3 -p 11900' in done.stderr
