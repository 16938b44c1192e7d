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


"""The fast headless simulator gives exactly the routes of the per-robot reference loop."""

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
from swarm_route_core.method.particle import Avoidance
from swarm_route_core.scenario import load_scenario, resolve, Scenario
from swarm_route_core.simulator import DRAW_BLOCK, simulate, simulate_per_robot


def _outcome(record):
    return (record.complete, record.iterations, record.reason, record.routes,
            record.avoidance)


def _assert_identical(resolved):
    fast, reference = simulate(resolved), simulate_per_robot(resolved)
    # ==, not approx: every coordinate of every route is the same float.
    assert _outcome(fast) == _outcome(reference)
    return reference


@pytest.mark.parametrize('name', ['paper', 'blocking', 'staggered', 'open'])
@pytest.mark.parametrize('clamp', ['norm', 'component'])
def test_fast_loop_equals_per_robot_steps_over_seeds_angles_and_drift(name, clamp):
    scenario = load_scenario(f'scenarios/{name}.yaml').with_overrides(velocity_clamp=clamp)
    tally = {Avoidance.DRIFT: 0, Avoidance.BLOCKED: 0}
    for seed in range(1, 6):
        for angle, drift in ((30.0, True), (60.0, True), (90.0, True), (150.0, True),
                             (60.0, False)):
            resolved = resolve(scenario.with_overrides(
                seed=seed, drift_angle_deg=angle, drift_enabled=drift, max_iterations=200))
            for steps in _assert_identical(resolved).avoidance:
                for kind in tally:
                    tally[kind] += steps.count(kind)
    if name != 'open':
        assert tally[Avoidance.DRIFT] > 0, 'no drift: the fixture is too easy'
    if name in ('paper', 'staggered'):
        assert tally[Avoidance.BLOCKED] > 0, 'no blocked step: the fixture is too easy'


def test_fast_loop_equals_per_robot_steps_on_full_length_runs():
    # Runs of 500 iterations cross the generator's draw blocks (DRAW_BLOCK iterations).
    long_runs = 0
    for seed in range(1, 7):
        reference = _assert_identical(resolve(Scenario(seed=seed)))
        long_runs += reference.iterations > DRAW_BLOCK
    assert long_runs > 0


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(1, 16), st.floats(0.0, 1.2),
       st.floats(0.0, 3.0), st.floats(1.0, 179.0), st.floats(0.5, 4.0))
def test_fast_loop_equals_per_robot_steps_for_any_parameters(seed, robots, inertia,
                                                             correction, angle, sensor):
    # Inertia below 1 lets robots meet exactly on the global best: ties of fitness, which
    # must go to the lowest id in both loops.
    _assert_identical(resolve(Scenario(
        seed=seed, robots=robots, inertia=inertia, correction_factor=correction,
        drift_angle_deg=angle, sensor_range=sensor, max_iterations=120)))


def test_block_draws_are_the_scalar_draws():
    # The fast loop's premise: Generator.random(n) yields the values of n random() calls.
    for seed in range(50):
        one, block = np.random.default_rng([seed, 3]), np.random.default_rng([seed, 3])
        one.uniform(-1.0, 1.0, size=2)
        block.uniform(-1.0, 1.0, size=2)
        blocks = block.random(16).tolist() + block.random(24).tolist()
        assert [one.random() for _ in range(40)] == blocks
