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
The stress tool, in its short form: one run of each kind under one busy loop.

``tools/stress_runs.py`` is the measurement (20 runs of each kind under four busy loops, see
docs/faults-and-bad-input.md); here it runs once per kind, on the test's own domain, and
must find every result equal to the headless simulator's, with no gap, hang or noisy log.
"""

from pathlib import Path
import subprocess
import sys

import pytest

pytestmark = pytest.mark.ros

TOOL = Path(__file__).resolve().parents[2] / 'tools' / 'stress_runs.py'


def test_one_run_of_each_kind_under_load_equals_headless(ros_domain_id, tmp_path):
    done = subprocess.run(
        [sys.executable, str(TOOL), '--runs', '1', '--load', '1', '--out', str(tmp_path),
         '--domain', str(ros_domain_id)], capture_output=True, text=True, timeout=600)
    lines = done.stdout.splitlines()
    summary = {line.split(':')[0]: line for line in lines[-3:]}
    assert sorted(summary) == ['hosts', 'run', 'serve'], done.stdout + done.stderr
    for kind, line in summary.items():
        assert line.startswith(f'{kind}: 1 runs, 0 differ from headless, 0 with a gap, '
                               '0 hangs, 0 noisy'), done.stdout
    assert done.returncode == 0, done.stdout + done.stderr
