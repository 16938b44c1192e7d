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

"""The entry script's environment cache (issue 30): used while fresh, never once stale."""

import os
from pathlib import Path
import subprocess

import pytest

ROOT = Path(__file__).resolve().parents[1]
# Variables bash itself changes between two shells, and the ones the test passes in.
VOLATILE = {'_', 'PWD', 'OLDPWD', 'SHLVL'}

# A workspace's install/setup.bash of our own: it counts how often it is sourced, prepends
# to PATH, unsets a variable and builds SR_TEST_VALUE from its incoming value (a variable
# outside bootstrap's fixed list of inputs).
SETUP = """echo sourced >> "{root}/sourced"
export PATH="/opt/fake/bin:$PATH"
export SR_TEST_VALUE="{value}${{SR_TEST_VALUE:-}}"
unset SR_TEST_GONE
"""


def activate(root, how='sr_activate_cached', **env):
    """Return the environment a command gets from ``how`` with SR_ROOT=root, and the run."""
    script = (f'set -euo pipefail\nSR_ROOT={root}\nsource {ROOT}/tools/bootstrap.sh\n'
              f'{how}\nenv -0\n')
    base = {k: v for k, v in os.environ.items() if not k.startswith('SR_TEST')}
    base.update({'SWARM_ROUTE_ROS': 'venv', **env})
    done = subprocess.run(['bash', '-c', script], capture_output=True, env=base, timeout=60)
    assert done.returncode == 0, done.stderr.decode()
    pairs = (entry.split('=', 1) for entry in done.stdout.decode().split('\0') if entry)
    return {k: v for k, v in pairs if k not in VOLATILE}


@pytest.fixture
def workspace(tmp_path):
    """Return a workspace with a stamp and an install/setup.bash, never activated."""
    (tmp_path / '.venv').mkdir()
    (tmp_path / '.venv' / 'swarm-route.stamp').write_text('mode venv\n')
    (tmp_path / 'install').mkdir()
    write_setup(tmp_path, 'one')
    return tmp_path


def write_setup(root, value):
    (root / 'install' / 'setup.bash').write_text(SETUP.format(root=root, value=value))


def times_sourced(root):
    path = root / 'sourced'
    return len(path.read_text().splitlines()) if path.exists() else 0


def test_a_second_command_uses_the_cache_and_gets_the_same_environment(workspace):
    fresh = activate(workspace, how='sr_activate', SR_TEST_GONE='x')
    assert times_sourced(workspace) == 1
    first = activate(workspace, SR_TEST_GONE='x')
    second = activate(workspace, SR_TEST_GONE='x')
    assert times_sourced(workspace) == 2, 'the second command sourced setup.bash again'
    assert first == second == fresh
    assert second['SR_TEST_VALUE'] == 'one' and 'SR_TEST_GONE' not in second
    assert second['PATH'].startswith(f'/opt/fake/bin:{workspace}/.venv/bin:')


def test_a_changed_setup_script_is_sourced_again(workspace):
    activate(workspace)
    write_setup(workspace, 'two, longer')
    assert activate(workspace)['SR_TEST_VALUE'] == 'two, longer'
    assert times_sourced(workspace) == 2


def test_a_new_bootstrap_stamp_computes_it_again(workspace):
    activate(workspace)
    stamp = workspace / '.venv' / 'swarm-route.stamp'
    stamp.write_text('mode venv\nsources 2\n')
    activate(workspace)
    assert times_sourced(workspace) == 2


@pytest.mark.parametrize('name, value', [
    ('PATH', '/usr/local/other:/usr/bin:/bin'),     # in bootstrap's list of inputs
    ('SR_TEST_VALUE', '-incoming'),                 # only changed by the last activation
    ('SR_TEST_GONE', 'set'),                        # only unset by it
    ('ROS_DISTRO', 'jazzy'),                        # read by the mode, changed by nothing
])
def test_a_different_incoming_variable_computes_it_again(workspace, name, value):
    activate(workspace)
    got = activate(workspace, **{name: value})
    assert times_sourced(workspace) == 2, f'{name} changed and the cache was used'
    if name == 'PATH':
        assert got['PATH'].endswith(f'{workspace}/.venv/bin:{value}')
    if name == 'SR_TEST_VALUE':
        assert got['SR_TEST_VALUE'] == 'one-incoming'
    if name == 'SR_TEST_GONE':
        assert 'SR_TEST_GONE' not in got


def test_a_damaged_cache_is_not_used(workspace):
    activate(workspace)
    cache = workspace / '.venv' / 'swarm-route.env'
    cache.write_text(cache.read_text().replace('\n--\n', '\n'))
    assert activate(workspace)['SR_TEST_VALUE'] == 'one'
    assert times_sourced(workspace) == 2


def test_the_workspace_environment_from_the_cache_is_the_computed_one():
    # The real workspace: colcon's setup.bash, its packages' hooks and the venv's variables.
    fresh = activate(ROOT, how='sr_activate')
    activate(ROOT)
    assert activate(ROOT) == fresh
    assert 'swarm_route_msgs' in fresh['AMENT_PREFIX_PATH']
