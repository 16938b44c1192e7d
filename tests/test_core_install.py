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
The core alone: ``pip install src/swarm_route_core`` into a Python without ROS, then run it.

The new environment has no ROS at all (rclpy does not import there), and its headless
simulator writes the same JSON result as this workspace's.
"""

import json
import os
from pathlib import Path
import shutil
import subprocess
import sys

import pytest
from swarm_route_core.result import result_dict
from swarm_route_core.scenario import load_scenario, resolve, Scenario
from swarm_route_core.simulator import simulate

ROOT = Path(__file__).resolve().parents[1]
# The interpreter this workspace's venv was made from: no ROS, no numpy of ours.
BASE_PYTHON = getattr(sys, '_base_executable', sys.executable)
# Nothing of the ROS environment reaches the new one.
ROS_VARIABLES = ('PYTHONPATH', 'AMENT_PREFIX_PATH', 'CMAKE_PREFIX_PATH', 'LD_LIBRARY_PATH',
                 'COLCON_PREFIX_PATH', 'VIRTUAL_ENV', 'PYTHONHOME')


@pytest.fixture(scope='module')
def core_python(tmp_path_factory):
    """Return the python of a new venv holding only swarm_route_core and its requirements."""
    folder = tmp_path_factory.mktemp('core-venv')
    env = {k: v for k, v in os.environ.items() if k not in ROS_VARIABLES}
    env['PIP_DISABLE_PIP_VERSION_CHECK'] = '1'
    subprocess.run([BASE_PYTHON, '-m', 'venv', str(folder / 'venv')], check=True, env=env,
                   timeout=300)
    python = folder / 'venv' / 'bin' / 'python'
    # From a copy: pip builds in the source folder, and a build/ left there (with modules since
    # removed from src) would go into every later wheel.
    source = shutil.copytree(ROOT / 'src' / 'swarm_route_core', folder / 'swarm_route_core',
                             ignore=shutil.ignore_patterns('build', '*.egg-info', '__pycache__'))
    installed = subprocess.run(
        [str(python), '-m', 'pip', 'install', '--progress-bar', 'off', str(source)],
        capture_output=True, text=True, env=env, cwd=folder, timeout=600)
    assert installed.returncode == 0, installed.stdout[-2000:] + installed.stderr[-2000:]
    return python, env, folder


def run_in(core_python, *args):
    python, env, folder = core_python
    return subprocess.run([str(python), *args], capture_output=True, text=True, env=env,
                          cwd=folder, timeout=300)


def test_the_new_environment_has_no_ros(core_python):
    for module in ('rclpy', 'swarm_route_msgs', 'geometry_msgs', 'matplotlib'):
        done = run_in(core_python, '-c', f'import {module}')
        assert done.returncode != 0 and 'ModuleNotFoundError' in done.stderr, module
    where = run_in(core_python, '-c', 'import swarm_route_core; print(swarm_route_core.__file__)')
    assert where.stdout.startswith(str(core_python[2] / 'venv')), where.stdout


@pytest.mark.parametrize('options, scenario', [
    (['--seed', '3', '--robots', '6'], Scenario().with_overrides(seed=3, robots=6)),
    (['--scenario', str(ROOT / 'scenarios' / 'hard' / 'moving.yaml'), '--profile', 'safe'],
     load_scenario(str(ROOT / 'scenarios' / 'hard' / 'moving.yaml')).with_profile('safe')),
])
def test_python_m_swarm_route_core_simulate_writes_the_same_json(core_python, options,
                                                                 scenario):
    out = core_python[2] / 'result.json'
    done = run_in(core_python, '-m', 'swarm_route_core', 'simulate', *options,
                  '--json', str(out))
    record = simulate(resolve(scenario))
    assert done.returncode == (0 if record.complete else 1), done.stderr
    assert 'iterations' in done.stdout
    theirs = json.loads(out.read_text(encoding='utf-8'))
    ours = json.loads(json.dumps(result_dict(record)))
    for result in (theirs, ours):
        del result['wall_time_s']
    assert theirs == ours


def test_bad_input_is_one_line_and_status_2(core_python):
    done = run_in(core_python, '-m', 'swarm_route_core', 'simulate', '--robots', '0')
    assert done.returncode == 2
    assert done.stderr.strip().count('\n') == 0 and 'must be an integer >= 1' in done.stderr
