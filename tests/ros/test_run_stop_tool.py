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
The run-stop measurement, in its short form: one try of each way, no busy loop.

``tools/measure_run_stop.py`` is the measurement (docs/faults-and-bad-input.md); here it
makes one try per way on the test's own domain, and must see the run end as it should.
"""

from pathlib import Path
import re
import subprocess
import sys

import pytest

pytestmark = pytest.mark.ros

TOOL = Path(__file__).resolve().parents[2] / 'tools' / 'measure_run_stop.py'


@pytest.mark.parametrize('way, status, reason', [
    ('sigint', 130, 'the run was interrupted before it ended'),
    ('coordinator', 1, 'coordinator exited with status -9 (SIGKILL) before the run ended')])
def test_one_try_ends_the_run_as_it_should(ros_domain_id, way, status, reason):
    done = subprocess.run(
        [sys.executable, str(TOOL), '--tries', '1', '--load', '0', '--way', way,
         '--domain', str(ros_domain_id)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    line, slowest = done.stdout.splitlines()
    assert re.match(rf'try 1: exit [0-9.]+ s after the signal, status {status}, nodes gone at '
                    r'[0-9.]+ s, load [0-9.]+; reason: ', line), line
    assert reason[:90] in line
    assert re.fullmatch(r'slowest exit of 1: [0-9.]+ s', slowest)
