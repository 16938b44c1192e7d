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

"""The nodes sense by corners only: a scenario with scans is refused before any launch."""

import pytest
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_tools.running.node_specs import swarm_nodes
from swarm_route_util.parameters import ParameterError


def test_a_scenario_with_scans_is_refused_by_the_launcher():
    with pytest.raises(ParameterError, match=r"sensing: scans run headless only .*'scan'"):
        swarm_nodes(resolve(Scenario(sensing='scan')), '')
    assert len(swarm_nodes(resolve(Scenario()), '')) == 2 + 9
