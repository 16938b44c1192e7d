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

"""What ``goto`` shows while it waits and while its goal runs (issue 33); no nodes."""

import io
import subprocess
import sys
from types import SimpleNamespace

import pytest
from swarm_route_tools.running.goto import Progress


def feedback(arrived, active, iteration, fitness):
    return SimpleNamespace(robots_arrived=arrived, robots_active=active, iteration=iteration,
                           global_best_fitness=fitness)


def frames(stream):
    return [frame.rstrip() for frame in stream.getvalue().replace('\n', '\r').split('\r')
            if frame.strip()]


def test_the_wait_then_the_bar_of_the_goal_to_its_result():
    stream = io.StringIO()
    progress = Progress(stream)
    progress.waiting()
    progress.found()
    progress.feedback(feedback(0, 6, 0, 20.0))
    progress.feedback(feedback(5, 6, 26, 0.2))
    progress.close(SimpleNamespace(robots_arrived=6, iterations=27))
    shown = frames(stream)
    assert shown[0].startswith('waiting for a serving swarm on /swarm/navigate (00:0')
    bars = [frame for frame in shown if frame.startswith('robots arrived')]
    # Never 0/0; the first frame is the first feedback's; no space before the comma.
    assert bars[0].startswith('robots arrived: 0/6 |')
    assert bars[0].endswith(', iteration 0, best fitness 20.00')
    assert not any('0/0' in frame or ' ,' in frame for frame in bars)
    # The last frame is the result's: its robots and its iteration count.
    assert bars[-1].startswith('robots arrived: 6/6 |') and bars[-1].endswith(', iteration 27')


def test_a_goal_without_feedback_shows_no_bar():
    stream = io.StringIO()
    progress = Progress(stream)
    progress.found()
    progress.close(SimpleNamespace(robots_arrived=0, iterations=0))
    assert not any(frame.startswith('robots arrived') for frame in frames(stream))


@pytest.mark.parametrize('x, y, message', [
    ('nan', '5', "argument X: must be a finite number (got 'nan')"),
    ('5', 'inf', "argument Y: must be a finite number (got 'inf')"),
    ('east', '5', "argument X: must be a number (got 'east')"),
])
def test_goto_refuses_a_target_that_is_no_number_at_once(x, y, message):
    done = subprocess.run([sys.executable, '-m', 'swarm_route_tools.cli', 'goto', x, y],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    assert done.stderr == f'swarm-route goto: error: {message}\n'
