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

"""The ``simulate`` command as a user runs it: summary, JSON file, exit status."""

import json
import math
import subprocess
import sys

import pytest


def simulate(*args, cwd=None):
    return subprocess.run([sys.executable, '-m', 'swarm_route_tools.cli', 'simulate',
                           *args], capture_output=True, text=True, timeout=120, cwd=cwd)


def test_simulate_writes_the_json_result(tmp_path):
    path = tmp_path / 'out' / 'result.json'
    done = simulate('--seed', '1', '--json', str(path))
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith('COMPLETE after 39 iterations')
    result = json.loads(path.read_text())
    # 39: a regression pin, copied from the output (no independent reason for the number).
    assert result['complete'] and result['iterations'] == 39 and result['seed'] == 1
    # Independently, from the routes: 39 is the first iteration at which every robot is
    # within the completion distance (1, half the sensor range) of the target (18, 18).
    within = [[math.dist(p, (18.0, 18.0)) <= 1.0 for p in r['route']] for r in result['robots']]
    assert [all(column) for column in zip(*within)].index(True) == 39
    assert len(result['robots']) == 9 and len(result['obstacles']) == 4
    robot = result['robots'][0]
    assert set(robot) >= {'id', 'route', 'path_length', 'reached', 'drifts', 'blocked',
                          'max_step'}
    assert len(robot['route']) == 40
    assert set(result['violations']) == {'inside_obstacle', 'segment_crossings',
                                         'moving_contacts', 'crossings', 'inside_positions',
                                         'min_robot_distance'}
    assert result['violations']['moving_contacts'] == 0   # no moving obstacle to meet
    assert result['lower_bound_iterations'] <= result['iterations']
    assert all(length >= 20 for length in result['optimal_path_length'])
    assert result['scenario']['starts'] == [r['route'][0] for r in result['robots']]


def test_not_complete_exits_1():
    done = simulate('--max-iterations', '3')
    assert done.returncode == 1
    assert 'NOT COMPLETE after 3 iterations: max_iterations (3) reached' in done.stdout


@pytest.mark.parametrize('args, message', [
    (['--robots', '0'], 'argument --robots: must be an integer >= 1'),
    (['--drift-angle', '200'], 'argument --drift-angle: must be an angle in (0, 180)'),
    (['--no-drift', '--drift-angle', '60'], 'not allowed with argument --no-drift'),
    (['--seed', 'x'], "argument --seed: must be an integer (got 'x')"),
    (['--frobnicate'], 'unrecognized arguments: --frobnicate'),
    (['--scenario', '/nonexistent.yaml'], '/nonexistent.yaml: cannot read scenario file'),
])
def test_bad_input_is_one_line_and_exit_2(args, message):
    done = simulate(*args)
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], done.stderr
    assert 'Traceback' not in done.stderr


def test_bad_scenario_file_is_one_line_and_exit_2(tmp_path):
    path = tmp_path / 'typo.yaml'
    path.write_text('drift: {angel_deg: 60}\n')
    done = simulate('--scenario', str(path))
    assert done.returncode == 2
    assert done.stderr.strip() == (f'swarm-route simulate: error: {path}: drift.angel_deg: '
                                   "unknown key; allowed: enabled, angle_deg (got 'angel_deg')")


@pytest.mark.parametrize('text, message', [
    ('robots: 9\nseed: 1\n  bad: indentation\n', ':3: malformed YAML'),
    ('robots: nine\n', "robots: must be an integer (got 'nine')"),
    ('robtos: 9\n', 'robtos: unknown key'),
    ('target: [6, 6]\nobstacles: [{min: [5, 5], max: [7, 7]}]\n',
     'target: lies inside obstacle 0'),
    ('random_obstacles: {count: 60, size: [3, 3]}\n', 'could not place obstacle'),
])
@pytest.mark.parametrize('command', ['simulate', 'run', 'experiments'])
def test_every_class_of_bad_scenario_is_one_line_and_exit_2(tmp_path, command, text, message):
    path = tmp_path / 'bad.yaml'
    path.write_text(text)
    done = subprocess.run([sys.executable, '-m', 'swarm_route_tools.cli', command,
                           '--scenario', str(path)], capture_output=True, text=True,
                          timeout=120, cwd=tmp_path)
    assert done.returncode == 2, done.stdout + done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and str(path) in lines[0], done.stderr
    assert not (tmp_path / 'log').exists()   # nothing was started
