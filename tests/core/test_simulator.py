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

"""Invariants of the method (hypothesis) and of the headless simulator over many seeds."""

import json
import math

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
from swarm_route_core.judge.metrics import count_inside
from swarm_route_core.method.particle import Avoidance, MethodParameters, ParticleState, step
from swarm_route_core.result import result_dict
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.simulator import simulate
from swarm_route_core.world.geometry import Rectangle, World

WORLD = World(20.0, 20.0)
coordinate = st.floats(0.0, 20.0, allow_nan=False)
point = st.tuples(coordinate, coordinate)


@st.composite
def rectangles(draw, max_count=6):
    count = draw(st.integers(0, max_count))
    rects = []
    for i in range(count):
        x, y = draw(st.floats(0.0, 18.0)), draw(st.floats(0.0, 18.0))
        w, h = draw(st.floats(0.2, 2.0)), draw(st.floats(0.2, 2.0))
        rects.append(Rectangle(i, x, y, x + w, y + h))
    return rects


@st.composite
def situations(draw):
    """Draw known obstacles, a robot state outside them, a global best and parameters."""
    obstacles = draw(rectangles())
    position = draw(point.filter(lambda p: not any(r.contains(p) for r in obstacles)))
    velocity = draw(st.tuples(st.floats(-3, 3), st.floats(-3, 3)))
    personal_best, global_best = draw(point), draw(point)
    params = MethodParameters(
        target=draw(point), world=WORLD, v_max=draw(st.floats(0.1, 2.0)),
        inertia=draw(st.floats(0.0, 1.5)), correction_factor=draw(st.floats(0.0, 3.0)),
        velocity_clamp=draw(st.sampled_from(['norm', 'component'])),
        drift_enabled=draw(st.booleans()), drift_angle_deg=draw(st.floats(1.0, 179.0)))
    state = ParticleState(0, 0, position, velocity, personal_best, 100.0, 100.0)
    return state, global_best, obstacles, params, draw(st.integers(0, 2**32 - 1))


@settings(max_examples=300, deadline=None)
@given(situations())
def test_a_pso_move_never_exceeds_v_max(situation):
    state, global_best, obstacles, params, seed = situation
    new, outcome = step(state, global_best, obstacles, params, np.random.default_rng(seed))
    if outcome.avoidance == Avoidance.NONE:
        limit = params.v_max * (math.sqrt(2) if params.velocity_clamp == 'component' else 1)
        assert math.dist(state.position, new.position) <= limit + 1e-9


@settings(max_examples=300, deadline=None)
@given(situations())
def test_with_drift_no_step_ends_inside_a_known_obstacle(situation):
    state, global_best, obstacles, params, seed = situation
    params = MethodParameters(**{**params.__dict__, 'drift_enabled': True})
    new, _ = step(state, global_best, obstacles, params, np.random.default_rng(seed))
    assert not any(rect.contains(new.position) for rect in obstacles)


@settings(max_examples=300, deadline=None)
@given(situations())
def test_robots_never_leave_the_world(situation):
    state, global_best, obstacles, params, seed = situation
    new, _ = step(state, global_best, obstacles, params, np.random.default_rng(seed))
    assert WORLD.contains(new.position)


def _json(scenario):
    result = result_dict(simulate(resolve(scenario)))
    result.pop('wall_time_s')
    return json.dumps(result, sort_keys=True)


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000), st.integers(1, 8), st.sampled_from([30.0, 60.0, 90.0]))
def test_same_seed_same_json_different_seed_different_routes(seed, robots, angle):
    scenario = Scenario(seed=seed, robots=robots, drift_angle_deg=angle, max_iterations=60)
    assert _json(scenario) == _json(scenario)
    other = scenario.with_overrides(seed=seed + 1)
    routes = simulate(resolve(scenario)).routes
    assert routes != simulate(resolve(other)).routes


@pytest.mark.parametrize('angle_deg', [60.0, 90.0])
def test_drift_chord_is_the_longest_step(angle_deg):
    # Over 40 paper runs every step longer than v_max is a drift, and none is longer than
    # the drift chord 2 r sin(theta / 2) for the farthest corner a sensed obstacle can have
    # (r <= sensor_range + the obstacle's diagonal).
    limit = 2 * (2.0 + 2.0 * math.sqrt(2)) * math.sin(math.radians(angle_deg) / 2)
    longest_drift = 0.0
    for seed in range(1, 41):
        result = result_dict(simulate(resolve(Scenario(seed=seed, drift_angle_deg=angle_deg,
                                                       max_iterations=150))))
        for robot in result['robots']:
            route = robot['route']
            for k in range(1, len(route)):
                length = math.dist(route[k - 1], route[k])
                if length > 1.0 + 1e-9:
                    assert k in robot['drift_steps']
                    longest_drift = max(longest_drift, length)
            assert robot['max_step'] <= limit
    assert longest_drift > 1.0, 'no drift ever exceeded v_max: the fixture is too easy'


def test_without_drift_robots_end_inside_obstacles_with_drift_never():
    seeds = range(1, 41)
    inside_without, inside_with = [], []
    for seed in seeds:
        for enabled, tally in ((False, inside_without), (True, inside_with)):
            resolved = resolve(Scenario(seed=seed, drift_enabled=enabled, max_iterations=150))
            tally.append(count_inside(simulate(resolved).routes, resolved.obstacles))
    # The paper's Fig. 3: without the drift some robots pass through obstacles ...
    assert sum(1 for n in inside_without if n) >= 5
    # ... and its claim: with it, none ever stands inside one.
    assert sum(inside_with) == 0


def test_completion_is_the_papers_criterion():
    record = simulate(resolve(Scenario(seed=1)))
    assert record.complete
    final = [route[-1] for route in record.routes]
    assert all(math.dist(p, (18.0, 18.0)) <= 1.0 for p in final)
    # One iteration earlier, at least one robot was still outside the disk.
    before = [route[-2] for route in record.routes]
    assert any(math.dist(p, (18.0, 18.0)) > 1.0 for p in before)
    assert all(len(route) == record.iterations + 1 for route in record.routes)


def test_max_iterations_ends_a_run_as_not_complete():
    record = simulate(resolve(Scenario(seed=1, max_iterations=5)))
    assert not record.complete and record.iterations == 5
    assert 'max_iterations (5)' in record.reason
