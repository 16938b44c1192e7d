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

"""``./swarm-route run`` as a user runs it: separate processes, equal to headless, no leftovers."""

import json
import math
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

import pytest

pytestmark = pytest.mark.ros

ROOT = Path(__file__).resolve().parents[2]
CLI = [sys.executable, '-m', 'swarm_route_tools.cli']
RUN_TIMEOUT = 120.0   # [s]


def swarm_processes(domain_id):
    """
    Return the pids of node processes (ours, by executable path) on ``domain_id``.

    Only those of this network namespace: another suite in a namespace of its own (its DDS
    apart, its domain ids the same) is not this test's swarm.
    """
    found = []
    here = os.stat('/proc/self/ns/net').st_ino
    for entry in Path('/proc').iterdir():
        if not entry.name.isdigit():
            continue
        try:
            command = (entry / 'cmdline').read_bytes().split(b'\0')
            environ = (entry / 'environ').read_bytes().split(b'\0')
            elsewhere = (entry / 'ns' / 'net').stat().st_ino != here
        except OSError:
            continue
        ours = any(b'/lib/swarm_route_' in part or b'fast-discovery-server' in part
                   for part in command)
        if ours and not elsewhere and f'ROS_DOMAIN_ID={domain_id}'.encode() in environ:
            found.append(int(entry.name))
    return found


def wait_until(condition, timeout, what):
    """Poll ``condition`` until it holds; fail after ``timeout`` seconds."""
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f'timed out after {timeout} s waiting for {what}')
        time.sleep(0.05)


def run(*args, cwd):
    return subprocess.run(CLI + ['run', *args], capture_output=True, text=True,
                          timeout=RUN_TIMEOUT, cwd=cwd)


def test_separate_processes_equal_the_headless_simulator(ros_domain_id, tmp_path):
    ros_json, headless_json = tmp_path / 'a.json', tmp_path / 'b.json'
    done = run('--robots', '12', '--seed', '3', '--json', str(ros_json), cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    assert '(14 processes)' in done.stdout and 'COMPLETE after' in done.stdout
    headless = subprocess.run(CLI + ['simulate', '--robots', '12', '--seed', '3', '--json',
                                     str(headless_json)], capture_output=True, timeout=60)
    assert headless.returncode == 0
    a, b = json.loads(ros_json.read_text()), json.loads(headless_json.read_text())
    assert a['iterations'] == b['iterations'] and a['complete'] and b['complete']
    for ra, rb in zip(a['robots'], b['robots'], strict=True):
        assert len(ra['route']) == len(rb['route'])
        assert all(math.dist(p, q) <= 1e-9 for p, q in zip(ra['route'], rb['route']))
        assert ra['drift_steps'] == rb['drift_steps']
    for key in ('violations', 'optimal_path_length', 'lower_bound_iterations', 'scenario'):
        assert a[key] == b[key]
    assert a['timing']['startup_s'] > 0 and a['timing']['per_iteration_s'] > 0
    assert swarm_processes(ros_domain_id) == []


def test_failed_run_exits_1_and_leaves_no_process(ros_domain_id, tmp_path):
    done = run('--robots', '3', '--max-iterations', '4', cwd=tmp_path)
    assert done.returncode == 1, done.stdout + done.stderr
    assert 'NOT COMPLETE after 4 iterations: max_iterations (4) reached' in done.stdout
    assert swarm_processes(ros_domain_id) == []


def test_interrupted_run_stops_every_process_and_keeps_a_partial_result(ros_domain_id,
                                                                        tmp_path):
    # Seed 4 does not complete within 500 iterations: the run is still going when we stop it.
    partial = tmp_path / 'partial.json'
    process = subprocess.Popen(CLI + ['run', '--robots', '3', '--seed', '4', '--json',
                                      str(partial)], cwd=tmp_path,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_until(lambda: len(swarm_processes(ros_domain_id)) == 5, 60.0,
                   'world, coordinator and 3 robots to start')
        stopped = time.monotonic()
        process.send_signal(signal.SIGINT)
        out, err = process.communicate(timeout=30.0)
        took = time.monotonic() - stopped
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == 130, out + err
    assert 'interrupted; every node is stopped' in err and took < 5.0
    assert swarm_processes(ros_domain_id) == []
    result = json.loads(partial.read_text())
    assert result['interrupted'] and not result['complete']
    assert 'interrupted' in result['reason']
    assert out.count('INTERRUPTED after') == 1


def test_sigterm_stops_every_process(ros_domain_id, tmp_path):
    process = subprocess.Popen(CLI + ['run', '--robots', '2', '--seed', '4'], cwd=tmp_path,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_until(lambda: len(swarm_processes(ros_domain_id)) == 4, 60.0,
                   'world, coordinator and 2 robots to start')
        process.terminate()
        process.communicate(timeout=30.0)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == 130
    wait_until(lambda: swarm_processes(ros_domain_id) == [], 5.0, 'no process left')


def kill_node_mid_run(domain_id, tmp_path, package, arguments, started):
    """Start ``run`` with ``arguments``; once ``started()``, SIGKILL the ``package`` node."""
    process = subprocess.Popen(CLI + ['run'] + arguments, cwd=tmp_path,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_until(started, 60.0, 'the swarm')
        victim = [pid for pid in swarm_processes(domain_id)
                  if package in Path(f'/proc/{pid}/cmdline').read_bytes()]
        os.kill(victim[0], signal.SIGKILL)
        out, err = process.communicate(timeout=60.0)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == 1, out + err
    wait_until(lambda: swarm_processes(domain_id) == [], 5.0, 'no process left')
    return err


def test_a_crashed_world_fails_the_run_and_cleans_up(ros_domain_id, tmp_path):
    err = kill_node_mid_run(ros_domain_id, tmp_path, b'swarm_route_world',
                            ['--robots', '2', '--seed', '4'],
                            lambda: len(swarm_processes(ros_domain_id)) == 4)
    assert 'world exited with status -9' in err


def test_a_killed_coordinator_fails_the_run_naming_it(ros_domain_id, tmp_path):
    # Mid-run (its log has the goal), where no one else announces the outcome: the run ends
    # FAILED by the crash itself, without waiting for an outcome that cannot come.
    partial = tmp_path / 'failed.json'
    err = kill_node_mid_run(
        ros_domain_id, tmp_path, b'swarm_route_coordinator',
        ['--robots', '2', '--seed', '4', '--max-iterations', '100000', '--json', str(partial)],
        lambda: any('goal 1 to' in log.read_text()
                    for log in tmp_path.glob('log/run/*/coordinator.log')))
    assert 'coordinator exited with status -9 (SIGKILL) before the run ended' in err
    result = json.loads(partial.read_text())
    assert not result['complete'] and 'coordinator exited with status -9' in result['reason']


def test_demo_writes_the_picture_and_the_result(ros_domain_id, tmp_path):
    done = subprocess.run(CLI + ['demo', '--out', str(tmp_path / 'demo')], cwd=tmp_path,
                          capture_output=True, text=True, timeout=RUN_TIMEOUT)
    assert done.returncode == 0, done.stdout + done.stderr
    assert 'COMPLETE after 39 iterations' in done.stdout
    assert (tmp_path / 'demo' / 'routes.png').read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
    result = json.loads((tmp_path / 'demo' / 'result.json').read_text())
    assert result['complete'] and len(result['robots']) == 9
    assert swarm_processes(ros_domain_id) == []


def test_ros2_run_layout_installs_one_executable_per_node():
    from ament_index_python.packages import get_package_prefix
    for package, executable in (('swarm_route_world', 'world'),
                                ('swarm_route_robot', 'robot'),
                                ('swarm_route_coordinator', 'coordinator')):
        path = Path(get_package_prefix(package)) / 'lib' / package / executable
        assert path.is_file() and os.access(path, os.X_OK), path


@pytest.mark.node_log_errors(r'parameter drift_angle_deg: Invalid parameter value \(200\.0\)')
def test_node_with_bad_parameters_exits_2_with_one_reason(ros_domain_id):
    from ament_index_python.packages import get_package_prefix
    robot = Path(get_package_prefix('swarm_route_robot')) / 'lib/swarm_route_robot/robot'
    done = subprocess.run([str(robot), '--ros-args', '-p', 'drift_angle_deg:=200.0'],
                          capture_output=True, text=True, timeout=30)
    assert done.returncode == 2
    assert 'parameter drift_angle_deg' in done.stderr and 'Traceback' not in done.stderr


def test_run_with_a_discovery_server_equals_headless(ros_domain_id, tmp_path):
    ros_json, headless_json = tmp_path / 'a.json', tmp_path / 'b.json'
    done = run('--robots', '4', '--seed', '2', '--discovery-server', '--json', str(ros_json),
               cwd=tmp_path)
    assert done.returncode in (0, 1), done.stdout + done.stderr
    subprocess.run(CLI + ['simulate', '--robots', '4', '--seed', '2', '--json',
                          str(headless_json)], capture_output=True, timeout=60)
    a, b = json.loads(ros_json.read_text()), json.loads(headless_json.read_text())
    assert a['iterations'] == b['iterations']
    assert [r['route'] for r in a['robots']] == [r['route'] for r in b['robots']]
    logs = list((tmp_path / 'log' / 'run').glob('*/discovery_server.log'))
    assert len(logs) == 1 and logs[0].stat().st_size > 0
    assert swarm_processes(ros_domain_id) == []   # the server is stopped too


def test_a_robot_killed_during_start_up_fails_the_run_at_once_with_the_json(
        ros_domain_id, tmp_path):
    out = tmp_path / 'result.json'
    process = subprocess.Popen(CLI + ['run', '--robots', '3', '--seed', '4', '--json', str(out)],
                               cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True)

    def last_robot():
        return [pid for pid in swarm_processes(ros_domain_id)
                if b'robot_id:=2' in Path(f'/proc/{pid}/cmdline').read_bytes()]
    try:
        # The last robot is killed as soon as it exists, long before it can have sent its
        # initial state (it has not imported rclpy yet), so the swarm cannot have started.
        wait_until(lambda: last_robot(), 60.0, 'robot 2 to start')
        os.kill(last_robot()[0], signal.SIGKILL)
        killed = time.monotonic()
        stdout, stderr = process.communicate(timeout=60.0)
        took = time.monotonic() - killed
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == 1, stdout + stderr
    assert 'robot_2 exited with status -9 (SIGKILL) during start-up' in stderr
    # At once, not after the 60 s startup timeout: the launcher polls every 50 ms, and
    # stopping the others takes the rest (bounded generously for a loaded machine).
    assert took < 10.0, took
    result = json.loads(out.read_text())
    assert not result['complete'] and 'robot_2 exited with status -9' in result['reason']
    wait_until(lambda: swarm_processes(ros_domain_id) == [], 5.0, 'no process left')
