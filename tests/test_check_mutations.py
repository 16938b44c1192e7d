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
tools/check_mutations.py in short, so its list cannot go stale unnoticed (issue 35).

Every listed mutation must still apply to today's source (its text once in its module) and
name test files that exist; a few of them are made and must be caught by one named test
each (a few seconds a mutant). The whole list runs with ``python3 tools/check_mutations.py``.
"""

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
_SPEC = importlib.util.spec_from_file_location('check_mutations',
                                               ROOT / 'tools' / 'check_mutations.py')
check_mutations = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(check_mutations)
MUTATIONS = {m.name: m for m in check_mutations.MUTATIONS}

# A few mutants, each with one test that must catch it: the metrics, the drive, the
# episode, the scenario checks and the ray-caster, one each.
SAMPLE = {
    'crossing_at_k_minus_1': 'tests/core/test_metrics_reference.py::'
    'test_a_step_crossing_a_moving_obstacle_counts_where_the_obstacle_is_when_it_ends',
    'settle_not_clipped': 'tests/core/test_follower.py::'
    'test_settle_takes_a_base_that_ended_a_hair_outside_the_world_at_its_edge',
    'episode_limits_unchecked': 'tests/core/test_episode.py::'
    'test_a_driven_episode_must_drive_with_the_limits_the_bases_were_started_with',
    'random_size_y_unchecked': 'tests/core/test_scenario.py::'
    'test_validation_errors_name_source_key_and_value',
    'peers_at_range_edge_unseen': 'tests/core/test_raycast.py::'
    'test_a_peer_whose_centre_lies_beyond_range_but_its_disc_within_is_seen',
}


def test_every_listed_mutation_still_applies_and_names_its_tests():
    assert len(MUTATIONS) == len(check_mutations.MUTATIONS), 'two mutations share a name'
    stale = [m.name for m in check_mutations.MUTATIONS if not check_mutations.applies(m)]
    assert not stale, f'no longer in the source (rewrite them for the code of today): {stale}'
    for mutation in check_mutations.MUTATIONS:
        assert mutation.replacement != mutation.text, mutation.name
        assert mutation.tests.split(), mutation.name
        for path in mutation.tests.split():
            assert (ROOT / path.split('::')[0]).is_file(), (mutation.name, path)


def test_a_mutation_that_no_longer_applies_is_told():
    gone = check_mutations.Mutation('gone', 'episode.py', 'no such line', 'x', 'nothing',
                                    'tests/core/test_episode.py')
    assert not check_mutations.applies(gone)
    assert check_mutations.run_mutation(gone, gone.tests) is None
    assert not check_mutations.applies(gone._replace(module='no_such_module.py'))


@pytest.mark.parametrize('name', sorted(SAMPLE))
def test_a_sample_of_the_mutants_is_caught(name):
    failed = check_mutations.run_mutation(MUTATIONS[name], SAMPLE[name])
    assert failed and all(test.startswith(SAMPLE[name]) for test in failed), failed
