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

"""The hard worlds are hard for the paper's method, and the safe profile meets its goals."""

import glob
import statistics

import pytest
from swarm_route_core.judge.metrics import (count_crossings, longest_step, lower_bound_iterations,
                                            min_robot_distance, path_length, shortest_route_length)
from swarm_route_core.scenario import load_scenario, resolve
from swarm_route_core.simulator import simulate

# The static hard worlds (moving obstacles have their own scenario and tests).
KINDS = ('clutter', 'corridor', 'long_wall', 'thin_walls', 'u_trap')
HARD = [f'scenarios/hard/{kind}.yaml' for kind in KINDS]
RUNS = [(1, 6), (2, 9), (3, 12)]   # (seed, robots)


def test_every_hard_kind_is_there_and_says_what_it_tests():
    assert set(HARD) <= set(glob.glob('scenarios/hard/*.yaml'))
    for path in HARD:
        with open(path, encoding='utf-8') as stream:
            text = stream.read()
        assert text.startswith('# ') and 'Tests ' in text
        assert load_scenario(path).random_obstacles[0] == 0   # explicit obstacles only
    assert 12 <= len(load_scenario('scenarios/hard/clutter.yaml').obstacles) <= 20


def test_the_paper_method_fails_somewhere_in_every_hard_world():
    # Crossing walls, moves longer than v_max, or not arriving: each world defeats it once.
    for path in HARD:
        failures = 0
        for seed, robots in RUNS:
            resolved = resolve(load_scenario(path).with_overrides(seed=seed, robots=robots))
            record = simulate(resolved)
            failures += (not record.complete
                         or count_crossings(record.routes, resolved.obstacles) > 0
                         or max(longest_step(r) for r in record.routes) > 1.0)
        assert failures > 0, path


def _check_goals(resolved):
    record = simulate(resolved)
    scenario = resolved.scenario
    assert record.complete
    assert count_crossings(record.routes, resolved.obstacles) == 0
    assert max(longest_step(route) for route in record.routes) <= scenario.v_max
    assert min_robot_distance(record.routes) >= 2 * scenario.robot_radius
    return record


@pytest.mark.parametrize('path', HARD)
def test_safe_profile_meets_the_goals_in_every_hard_world(path):
    # corridor seed 4 with 11 robots once wedged three robots at the corridor's mouth for good
    # (each waiting for another) until wedged robots learnt to sidestep.
    for seed, robots in RUNS + ([(4, 11)] if 'corridor' in path else []):
        _check_goals(resolve(load_scenario(path).with_profile('safe').with_overrides(
            seed=seed, robots=robots)))


def test_safe_profile_meets_the_goals_on_the_paper_scenario():
    iteration_ratios, length_ratios = [], []
    for seed in range(1, 7):
        for robots in (6, 9, 12):
            resolved = resolve(load_scenario('scenarios/paper.yaml').with_profile(
                'safe').with_overrides(seed=seed, robots=robots))
            record = _check_goals(resolved)
            scenario = resolved.scenario
            iteration_ratios.append(record.iterations / lower_bound_iterations(
                resolved.starts, scenario.target, scenario.completion_radius, scenario.v_max))
            length_ratios += [path_length(route) / shortest_route_length(
                start, scenario.target, resolved.obstacles)
                for route, start in zip(record.routes, resolved.starts)]
    assert statistics.median(length_ratios) <= 1.15
    assert statistics.median(iteration_ratios) <= 1.25
