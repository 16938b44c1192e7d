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

"""tools/measure_noise_mismatch.py: its rows are real runs, and it leaves perception as it was."""

import importlib.util
from pathlib import Path

from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.sense import scan_belief
from swarm_route_core.simulator import simulate

_SPEC = importlib.util.spec_from_file_location(
    'measure_noise_mismatch',
    Path(__file__).resolve().parents[2] / 'tools' / 'measure_noise_mismatch.py')
tool = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(tool)


def test_a_row_assuming_the_lidars_noise_is_the_headless_run():
    made = scan_belief.ScanBelief.__init__
    row = tool.run(0.02, 0.05, 0.02, robots=3, seed=5, max_iterations=4)
    assert scan_belief.ScanBelief.__init__ is made
    cells = [cell.strip() for cell in row.strip('|').split('|')]
    expected = simulate(resolve(Scenario(
        robots=3, seed=5, sensing='scan', sensor_noise_sigma=0.02, sensor_dropout=0.05,
        max_iterations=4).with_profile('safe')))
    assert cells[:5] == ['0.02', '0.02', str(expected.iterations), str(expected.complete),
                         str(len(expected.believed))]


def test_perceiving_with_another_noise_changes_the_belief():
    assumed = tool.run(0.02, 0.05, 0.0, robots=3, seed=5, max_iterations=4)
    told = tool.run(0.02, 0.05, 0.02, robots=3, seed=5, max_iterations=4)
    assert assumed.split('|')[5] != told.split('|')[5]
