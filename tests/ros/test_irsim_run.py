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
``run --sim irsim``: the swarm through its real processes, in IR-SIM, end to end.

In lock-step the run repeats exactly (the same JSON twice, but for the wall times), and its
routes are the headless stand-in's to rounding (IR-SIM integrates its diff drive by Euler;
the follower turns on the spot and then drives a straight chord, where Euler is exact); its
result carries IR-SIM's own contact counts.
"""

import json
import math
import subprocess
import sys

import pytest

pytestmark = pytest.mark.ros

CLI = [sys.executable, '-m', 'swarm_route_tools.cli']
TIMEOUT = 300.0   # [s]
OPTIONS = ['--profile', 'safe', '--robots', '3', '--seed', '2']


def cli(*args, cwd):
    return subprocess.run(CLI + list(args), capture_output=True, text=True, timeout=TIMEOUT,
                          cwd=cwd)


def without_wall_times(result):
    return {key: value for key, value in result.items() if key not in ('wall_time_s', 'timing')}


def test_a_lock_step_irsim_run_repeats_exactly_and_drives_the_headless_routes(
        ros_domain_id, tmp_path):
    runs = []
    for name in ('first', 'second'):
        path = tmp_path / f'{name}.json'
        done = cli('run', '--sim', 'irsim', *OPTIONS, '--json', str(path), cwd=tmp_path)
        assert done.returncode == 0, done.stdout + done.stderr
        assert 'the IR-SIM bridge and 3 robots (6 processes)' in done.stdout
        assert "irsim's own check: 0 robot-obstacle and 0 robot-robot contact samples" in \
            done.stdout
        runs.append(json.loads(path.read_text()))
    first, second = runs
    assert without_wall_times(first) == without_wall_times(second)
    contacts = first['violations']['simulator']
    assert contacts['simulator'] == 'irsim' and contacts['robots_in_contact'] == []
    # Every tick the bases moved was checked: the ticks of the driven trace.
    assert contacts['ticks'] == len(first['robots'][0]['trajectory']) - 1
    headless_path = tmp_path / 'headless.json'
    done = cli('simulate', '--base', 'unicycle', *OPTIONS, '--json', str(headless_path),
               cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    headless = json.loads(headless_path.read_text())
    assert first['complete'] and first['iterations'] == headless['iterations']
    assert first['sim_time_s'] == headless['sim_time_s']
    for ours, theirs in zip(first['robots'], headless['robots'], strict=True):
        assert len(ours['route']) == len(theirs['route'])
        assert max(math.dist(p, q) for p, q in zip(ours['route'], theirs['route'])) < 1e-9


def test_sim_and_render_are_refused_with_the_wrong_base_or_file(tmp_path):
    done = cli('run', '--sim', 'irsim', '--base', 'external', cwd=tmp_path)
    assert done.returncode == 2
    assert '--sim irsim plays unicycle bases (got --base external)' in done.stderr
    done = cli('run', '--render', 'out.png', '--sim', 'irsim', cwd=tmp_path)
    assert done.returncode == 2 and '--render must name a .gif file' in done.stderr
    done = cli('run', '--render', 'out.gif', cwd=tmp_path)
    assert done.returncode == 2 and 'it needs --sim irsim' in done.stderr
