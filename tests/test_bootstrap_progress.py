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

"""A bootstrap that talks (issue 33): each step, its time and its log's last line; no orphans."""

import os
from pathlib import Path
import signal
import subprocess
import time

ROOT = Path(__file__).resolve().parents[1]


def step_script(tmp_path, command):
    """Return a bash script that runs ``command`` as bootstrap step 2 of 3."""
    return (f'set -euo pipefail\nSR_ROOT={tmp_path}\nsource {ROOT}/tools/bootstrap.sh\n'
            f'SR_PROGRESS_EVERY=1\nsr_run_step 2 "testing a step" {tmp_path}/step.log "" '
            f'{command}\n')


def test_a_step_says_what_it_does_how_long_and_its_last_line(tmp_path):
    done = subprocess.run(['bash', '-c', step_script(
        tmp_path, "bash -c 'echo collecting numpy; sleep 2.5; echo installing'")],
        capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    lines = done.stderr.splitlines()
    assert lines[0] == f'swarm-route: [2/4] testing a step (log: {tmp_path}/step.log)'
    # Not a terminal: a line every SR_PROGRESS_EVERY seconds with the log's last line.
    assert any(line.endswith('s  collecting numpy') for line in lines[1:-1]), lines
    assert lines[-1].startswith('swarm-route: [2/4] done in ')
    assert (tmp_path / 'step.log').read_text() == 'collecting numpy\ninstalling\n'


def test_a_failing_step_returns_its_status(tmp_path):
    done = subprocess.run(['bash', '-c', step_script(tmp_path, "bash -c 'exit 3'") +
                           'echo unreachable\n'], capture_output=True, text=True, timeout=60)
    assert done.returncode == 3 and 'unreachable' not in done.stdout
    assert 'done in' not in done.stderr


def test_an_interrupted_step_leaves_no_process_behind(tmp_path):
    marker = tmp_path / 'child.pid'
    script = step_script(tmp_path, f"bash -c 'echo $$ > {marker}; sleep 300'")
    bootstrap = subprocess.Popen(['bash', '-c', script], stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 30
    while not marker.exists() or not marker.read_text().strip():
        assert time.monotonic() < deadline, 'the step never started'
        time.sleep(0.1)
    child = int(marker.read_text())
    bootstrap.send_signal(signal.SIGTERM)
    assert bootstrap.wait(timeout=30) == 130
    deadline = time.monotonic() + 10
    while os.path.exists(f'/proc/{child}') and time.monotonic() < deadline:
        time.sleep(0.1)
    state = Path(f'/proc/{child}/stat').read_text().split()[2] \
        if os.path.exists(f'/proc/{child}') else 'gone'
    assert state in ('gone', 'Z'), f'the step outlived the bootstrap ({state})'
