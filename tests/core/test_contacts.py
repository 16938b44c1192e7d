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

"""A simulator's collision flags counted per sample (swarm_route_core.judge.contacts)."""

import pytest
from swarm_route_core.judge.contacts import ContactTally


def test_each_robot_on_an_obstacle_and_each_pair_counts_once_a_tick():
    tally = ContactTally()
    assert tally.add([], []) is False
    assert tally.add([2], [(0, 1), (1, 0)]) is True     # the same pair both ways round
    assert tally.add([2, 3], [(4, 1)]) is True
    assert tally.as_dict() == {'ticks': 3, 'robot_obstacle': 3, 'robot_robot': 2,
                               'robots_in_contact': [0, 1, 2, 3, 4]}


def test_a_robot_touching_itself_is_refused():
    with pytest.raises(ValueError, match=r'cannot touch itself .*\(1, 1\)'):
        ContactTally().add([], [(1, 1)])
