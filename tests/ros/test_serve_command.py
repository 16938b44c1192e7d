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

"""``./swarm-route serve`` and ``goto`` as a user runs them: separate processes, real DDS."""

import contextlib
import queue
import signal
import subprocess
import sys
import threading
import time

import pytest
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.simulator import simulate_goals
from test_run_command import swarm_processes

pytestmark = pytest.mark.ros

CLI = [sys.executable, '-m', 'swarm_route_tools.cli']
GOTO_TIMEOUT = 120.0   # [s] one goal, from discovery to result, on a loaded machine


class Lines:
    """The stdout lines of a process, read in a thread, waited for with a deadline."""

    def __init__(self, process):
        self.seen = []
        self._queue = queue.Queue()
        threading.Thread(target=self._read, args=(process.stdout,), daemon=True).start()

    def _read(self, stream):
        for line in stream:
            self._queue.put(line.rstrip('\n'))

    def wait_for(self, text, timeout):
        deadline = time.monotonic() + timeout
        while not any(text in line for line in self.seen):
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                raise AssertionError(f'no line with {text!r} within {timeout} s: {self.seen}')
            try:
                self.seen.append(self._queue.get(timeout=remaining))
            except queue.Empty:
                pass


@contextlib.contextmanager
def serving(*arguments, cwd):
    """Run ``serve`` with ``arguments``; yield it and its lines; end it with Ctrl-C, status 0."""
    serve = subprocess.Popen(CLI + ['serve', *arguments], cwd=cwd, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    try:
        yield serve, Lines(serve)
        serve.send_signal(signal.SIGINT)
        serve.communicate(timeout=30.0)
    finally:
        if serve.poll() is None:
            serve.kill()
    assert serve.returncode == 0


def goto(*arguments):
    return subprocess.run(CLI + ['goto', *arguments], capture_output=True, text=True,
                          timeout=GOTO_TIMEOUT)


@pytest.mark.parametrize('mode', [[], ['--single-process']], ids=['processes', 'one-process'])
def test_serve_takes_goals_from_goto_until_ctrl_c(ros_domain_id, tmp_path, mode):
    targets = [(18.0, 18.0), (10.0, 10.0)]
    # serve runs the safe profile unless told otherwise (issue 33).
    _, outcomes = simulate_goals(resolve(Scenario(robots=6, seed=2).with_profile('safe')),
                                 [(t, 500) for t in targets])
    with serving('--robots', '6', '--seed', '2', *mode, cwd=tmp_path) as (serve, lines):
        lines.wait_for('IDLE at iteration 0', 90.0)
        for (x, y), expected in zip(targets, outcomes):
            done = goto(str(x), str(y))
            assert done.returncode == 0, done.stdout + done.stderr
            assert done.stdout.startswith(f'COMPLETE after {expected.iterations} iterations, '
                                          '6 robots arrived'), done.stdout
            # The progress bar's last frame is the result's (issue 33).
            last = done.stderr.replace('\r', '\n').strip().splitlines()[-1]
            assert last.startswith('robots arrived: 6/6 |'), done.stderr
            assert last.endswith(f', iteration {expected.iterations}'), done.stderr
            assert '0/0' not in done.stderr
        refused = goto('25', '3')
        assert refused.returncode == 2 and 'lies outside the world' in refused.stdout
        limited = goto('3', '17', '--max-iterations', '3')
        assert limited.returncode == 1 and limited.stdout.startswith('MAX_ITERATIONS after 3')
        # Where the swarm is, and what to try (issue 33).
        assert '0/6 robots arrived; the closest robot is ' in limited.stdout
        assert 'try a larger --max-iterations' in limited.stdout
        lines.wait_for('IDLE at iteration', 10.0)
        assert serve.poll() is None   # still serving
    assert swarm_processes(ros_domain_id) == []


def test_goto_without_a_swarm_says_so(ros_domain_id):
    done = goto('18', '18', '--timeout', '1')
    assert done.returncode == 1 and 'no swarm serves /swarm/navigate' in done.stdout
    # It says what it waits for, and shows no bar of a goal it never sent (issue 33).
    assert 'waiting for a serving swarm on /swarm/navigate' in done.stderr
    assert 'robots arrived' not in done.stderr


def test_soak_runs_goals_in_a_row_as_headless_and_prints_the_growth(ros_domain_id, tmp_path):
    done = subprocess.run(CLI + ['soak', '--goals', '3', '--every', '1', '--single-process'],
                          cwd=tmp_path, capture_output=True, text=True, timeout=GOTO_TIMEOUT)
    assert done.returncode == 0, done.stdout + done.stderr
    lines = done.stdout.splitlines()
    assert [line.split(':')[1].strip() for line in lines[:3]] == [
        'COMPLETE after 39 iterations', 'COMPLETE after 92 iterations',
        'COMPLETE after 15 iterations']
    assert '3 goals in' in done.stdout and 'every goal as headless' in done.stdout
    assert 'growth from the first sample to the last: processes +0' in done.stdout


@pytest.mark.parametrize('flag, value', [(['--serve'], 'true'), ([], 'false')])
def test_the_coordinator_host_command_passes_serve(flag, value):
    done = subprocess.run(CLI + ['coordinator', *flag, '--dry-run'], capture_output=True,
                          text=True, timeout=60.0)
    assert done.returncode == 0, done.stderr
    assert f'serve:={value}' in done.stderr and 'goals:=0' in done.stderr
