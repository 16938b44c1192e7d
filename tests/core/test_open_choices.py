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

"""The paper's open choices: each reading does what it says, and the fast loop follows it."""

import math

import numpy as np
import pytest
from swarm_route_core.method.drift import circular_drift
from swarm_route_core.method.particle import (Avoidance, initial_state, MethodParameters,
                                              retarget, robot_generator, step)
from swarm_route_core.method.readings import DEFAULT_READING, OPEN_CHOICES, READING_KEYS
from swarm_route_core.scenario import parse_scenario, resolve, Scenario, ScenarioError
from swarm_route_core.simulator import DRAW_BLOCK, simulate, simulate_per_robot
from swarm_route_core.world.geometry import Rectangle, World

OTHER = {choice.field: choice.values[1] for choice in OPEN_CHOICES}
WORLD = World(20.0, 20.0)


def _outcome(record):
    return (record.complete, record.iterations, record.routes, record.avoidance)


def _params(**reading):
    return MethodParameters(target=(18.0, 18.0), world=WORLD, v_max=1.0, **reading)


def test_the_defaults_are_todays_method():
    scenario = Scenario()
    assert scenario.is_default_reading and scenario.reading == DEFAULT_READING
    assert 'reading' not in resolve(scenario).to_dict()   # so the digests stay as they were
    assert {choice.field: choice.default for choice in OPEN_CHOICES} == {
        **DEFAULT_READING, 'velocity_clamp': scenario.velocity_clamp}


@pytest.mark.parametrize('field', sorted(OTHER))
def test_each_other_reading_changes_the_runs_and_the_fast_loop_follows_it(field):
    changed = 0
    for seed in range(1, 5):
        for angle in (60.0, 90.0):
            base = Scenario(seed=seed, drift_angle_deg=angle, max_iterations=300)
            other = resolve(base.with_overrides(**{field: OTHER[field]}))
            # ==, not approx: every coordinate of every route is the same float.
            assert _outcome(simulate(other)) == _outcome(simulate_per_robot(other))
            changed += _outcome(simulate(other)) != _outcome(simulate(resolve(base)))
    assert changed > 0, f'{field}: {OTHER[field]} changes no run'


@pytest.mark.parametrize('seed', range(1, 9))
def test_every_reading_at_once_and_long_runs_keep_the_loops_equal(seed):
    # All the other readings together; 500 iterations cross the draw blocks (4 draws a step).
    resolved = resolve(Scenario(seed=seed, robots=6 + seed % 5, **OTHER))
    fast = simulate(resolved)
    assert _outcome(fast) == _outcome(simulate_per_robot(resolved))
    half = resolve(Scenario(seed=seed, random_coefficients='per_dimension',
                            drift_angle_deg=90.0))
    record = simulate(half)
    assert _outcome(record) == _outcome(simulate_per_robot(half))


def test_a_long_run_crosses_the_draw_blocks_with_four_draws_a_step():
    long_runs = 0
    for seed in range(1, 10):
        resolved = resolve(Scenario(seed=seed, random_coefficients='per_dimension'))
        record = simulate(resolved)
        assert _outcome(record) == _outcome(simulate_per_robot(resolved))
        long_runs += record.iterations > DRAW_BLOCK
    assert long_runs > 0


def test_zero_initial_velocity_draws_nothing():
    rng = robot_generator(3, 0)
    state = initial_state(0, (1.0, 1.0), _params(initial_velocity='zero'), rng)
    assert state.velocity == (0.0, 0.0)
    assert rng.random() == robot_generator(3, 0).random()


def test_without_a_first_personal_best_the_first_step_is_the_inertia_alone():
    params = _params(first_personal_best='first_step')
    state = initial_state(0, (1.0, 1.0), params, robot_generator(3, 0))
    assert state.personal_best_fitness == math.inf
    moved, _ = step(state, None, (), params, robot_generator(3, 1))
    assert moved.position == (1.0 + state.velocity[0], 1.0 + state.velocity[1])
    assert moved.personal_best == moved.position
    assert moved.personal_best_fitness == moved.fitness
    swarm = resolve(Scenario(first_personal_best='first_step', initial_velocity='zero'))
    record = simulate(swarm)
    # No velocity and no pull: every robot stands still at the first step.
    assert all(route[1] == route[0] for route in record.routes)


def test_per_dimension_coefficients_draw_four_numbers_a_step():
    params = _params(random_coefficients='per_dimension')
    rng = robot_generator(5, 0)
    state = initial_state(0, (1.0, 2.0), params, rng)
    moved, _ = step(state, (3.0, 1.0), (), params, rng)
    reference = robot_generator(5, 0)
    reference.random(2)   # the initial velocity's draws
    _, _, r2x, r2y = reference.random(4)
    assert rng.random() == reference.random()   # exactly four draws in the step
    # The personal best is the start, so only r2x, r2y pull (towards the global best).
    vx = state.velocity[0] + 2.0 * r2x * (3.0 - 1.0)
    vy = state.velocity[1] + 2.0 * r2y * (1.0 - 2.0)
    scale = min(1.0, 1.0 / math.hypot(vx, vy))
    assert moved.position == pytest.approx((1.0 + vx * scale, 2.0 + vy * scale), abs=1e-12)
    assert r2x != r2y


def test_the_drift_nearer_the_target_takes_the_other_point_where_the_rule_differs():
    obstacle = Rectangle(0, 4.0, 4.0, 6.0, 6.0)
    differing = 0
    for x in np.linspace(2.5, 3.9, 8):
        for y in np.linspace(2.5, 3.9, 8):
            spread = circular_drift((x, y), obstacle, [obstacle], math.radians(60), WORLD)
            nearer = circular_drift((x, y), obstacle, [obstacle], math.radians(60), WORLD,
                                    toward=(18.0, 18.0))
            gaps = [math.dist(p, (18.0, 18.0)) for p in nearer.candidates]
            assert nearer.preferred == (0 if gaps[0] <= gaps[1] else 1)
            differing += spread.preferred != nearer.preferred
    assert differing > 0


def test_a_new_goal_under_zero_initial_velocity_starts_still_and_draws_nothing():
    params = _params(initial_velocity='zero')
    state = initial_state(0, (1.0, 1.0), params, robot_generator(3, 0))
    rng = robot_generator(3, 0)
    aimed = retarget(state, (4.0, 5.0), params, rng)
    assert aimed.velocity == (0.0, 0.0) and aimed.personal_best == (1.0, 1.0)
    assert aimed.fitness == aimed.personal_best_fitness == 5.0
    assert rng.random() == robot_generator(3, 0).random()
    # The paper's reading draws a new velocity for the new goal, as a start does.
    drawn = retarget(state, (4.0, 5.0), _params(), robot_generator(3, 0))
    assert drawn.velocity == initial_state(0, (1.0, 1.0), _params(),
                                           robot_generator(3, 0)).velocity != (0.0, 0.0)


def test_an_arrived_robot_stays_where_its_move_ended():
    record = simulate(resolve(Scenario(seed=2, arrival='after_move', max_iterations=300)))
    radius = 1.0   # the completion distance: half the default sensor range of 2
    held = 0
    for route in record.routes:
        arrived = next((k for k, p in enumerate(route) if math.dist(p, (18.0, 18.0)) <= radius),
                       None)
        if arrived is not None:
            held += arrived < len(route) - 1   # it arrived before the run ended: it waited
            assert all(p == route[arrived] for p in route[arrived:])
    assert record.complete and held >= len(record.routes) - 1 >= 8   # not passed vacuously


def test_a_blocked_robot_keeps_its_velocity_or_stops():
    # Both drift points about obstacle 0's corner (5, 7) lie in obstacles 1 and 2.
    obstacles = [Rectangle(0, 5.0, 5.0, 7.0, 7.0), Rectangle(1, 3.0, 5.0, 4.8, 6.9),
                 Rectangle(2, 5.2, 7.2, 9.0, 9.0)]
    found = {}
    for blocked in ('stop', 'keep_velocity'):
        params = _params(blocked=blocked, drift_angle_deg=90.0)
        for seed in range(200):
            state = initial_state(0, (4.5, 7.5), params, robot_generator(seed, 0))
            moved, outcome = step(state, (6.0, 6.0), obstacles, params,
                                  robot_generator(seed, 1))
            if outcome.avoidance == Avoidance.BLOCKED:
                found[blocked] = (state, moved)
                break
    assert set(found) == {'stop', 'keep_velocity'}, 'no blocked step: the fixture is too easy'
    assert found['stop'][1].velocity == (0.0, 0.0)
    state, moved = found['keep_velocity']
    assert moved.position == state.position
    assert moved.velocity != (0.0, 0.0) and math.hypot(*moved.velocity) <= 1.0 + 1e-12


def test_the_reading_section_parses_and_bad_values_are_named():
    scenario = parse_scenario('reading: {arrival: after_move, drift_choice: nearer_target}\n')
    assert scenario.arrival == 'after_move' and scenario.drift_choice == 'nearer_target'
    assert resolve(scenario).to_dict()['reading']['arrival'] == 'after_move'
    assert resolve(scenario).digest() != resolve(Scenario()).digest()
    with pytest.raises(ScenarioError, match=r'reading\.arrival: must be one of swarm_check, '
                       r"after_move \(got 'later'\)"):
        parse_scenario('reading: {arrival: later}\n')
    with pytest.raises(ScenarioError, match=r'reading\.speed: unknown key'):
        parse_scenario('reading: {speed: 1}\n')
    with pytest.raises(ScenarioError, match='safe profile fixes them'):
        Scenario(blocked='keep_velocity').with_profile('safe')
    with pytest.raises(ValueError, match='blocked must be one of'):
        _params(blocked='bounce')
    assert set(READING_KEYS) == set(OTHER) - {'velocity_clamp'}
