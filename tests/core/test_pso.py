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

"""Exact fixtures for the PSO update (eqs. 2-3), the speed clamp (eq. 4) and fitness (eq. 1)."""

import math

import numpy as np
import pytest
from swarm_route_core.method.particle import MethodParameters, ParticleState, step
from swarm_route_core.method.pso import clamp_velocity, fitness, initial_velocity, update_velocity
from swarm_route_core.world.geometry import World

# numpy's default_rng(42) draws 0.7739560485559633, then 0.4388784397520523.
R1, R2 = 0.7739560485559633, 0.4388784397520523


def test_fitness_is_distance_to_target():
    assert fitness((15.0, 14.0), (18.0, 18.0)) == 5.0


def test_update_velocity_matches_equation_2():
    # v' = w v + cf r1 (pbest - P) + cf r2 (gbest - P)
    #    = 0.5 (0.2, -0.1) + 2 r1 (1, 2) + 2 r2 (3, -1)
    v = update_velocity((0.2, -0.1), (1.0, 1.0), (2.0, 3.0), (4.0, 0.0), 0.5, 2.0,
                        np.random.default_rng(42))
    assert v == pytest.approx((0.1 + 2 * R1 * 1 + 2 * R2 * 3, -0.05 + 2 * R1 * 2 - 2 * R2))
    assert v == pytest.approx((4.28118273562424, 2.1680673147197487))


def test_norm_clamp_keeps_direction():
    assert clamp_velocity((3.0, 4.0), 1.0) == pytest.approx((0.6, 0.8))
    assert clamp_velocity((0.3, -0.4), 1.0) == (0.3, -0.4)


def test_component_clamp_lets_the_diagonal_reach_sqrt2():
    v = clamp_velocity((3.0, -4.0), 1.0, 'component')
    assert v == (1.0, -1.0)
    assert math.hypot(*v) == pytest.approx(math.sqrt(2))


def test_unknown_clamp_is_refused():
    with pytest.raises(ValueError, match="'diagonal'"):
        clamp_velocity((1.0, 1.0), 1.0, 'diagonal')


def test_initial_velocity_components_are_uniform_then_clamped():
    # default_rng(42).uniform(-1, 1, 2) = 2 * (R1, R2) - 1 = (0.548, -0.122): norm < 1.
    v = initial_velocity(1.0, 'norm', np.random.default_rng(42))
    assert v == pytest.approx((2 * R1 - 1, 2 * R2 - 1))


def test_step_moves_by_clamped_velocity_and_updates_personal_best():
    params = MethodParameters(target=(18.0, 18.0), world=World(20.0, 20.0), v_max=1.0,
                              inertia=0.5, correction_factor=2.0)
    state = ParticleState(0, 0, (1.0, 1.0), (0.2, -0.1), (2.0, 3.0), 99.0, 99.0)
    new, _ = step(state, (4.0, 0.0), [], params, np.random.default_rng(42))
    raw = (4.28118273562424, 2.1680673147197487)
    speed = math.hypot(*raw)
    expected = (1.0 + raw[0] / speed, 1.0 + raw[1] / speed)
    assert new.position == pytest.approx(expected)
    assert math.hypot(*new.velocity) == pytest.approx(1.0)
    assert new.personal_best == new.position
    assert new.personal_best_fitness == pytest.approx(fitness(expected, (18.0, 18.0)))


def test_step_keeps_personal_best_when_worse():
    params = MethodParameters(target=(18.0, 18.0), world=World(20.0, 20.0), v_max=1.0,
                              correction_factor=0.0)
    state = ParticleState(0, 0, (5.0, 5.0), (-0.5, 0.0), (6.0, 6.0), 16.97, 18.38)
    new, _ = step(state, (6.0, 6.0), [], params, np.random.default_rng(0))
    assert new.position == pytest.approx((4.5, 5.0))
    assert new.personal_best == (6.0, 6.0)


def test_candidate_is_clipped_to_the_world():
    params = MethodParameters(target=(18.0, 18.0), world=World(20.0, 20.0), v_max=1.0,
                              correction_factor=0.0)
    state = ParticleState(0, 0, (0.3, 5.0), (-0.8, 0.0), (0.3, 5.0), 20.0, 20.0)
    new, _ = step(state, (0.3, 5.0), [], params, np.random.default_rng(0))
    assert new.position == pytest.approx((0.0, 5.0))
    assert new.velocity == pytest.approx((-0.3, 0.0))


@pytest.mark.parametrize('kwargs, message', [
    ({'v_max': 0.0}, 'v_max'),
    ({'v_max': 1.0, 'drift_angle_deg': 180.0}, 'drift angle'),
])
def test_bad_parameters_are_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        MethodParameters(target=(1.0, 1.0), world=World(2.0, 2.0), **kwargs)
