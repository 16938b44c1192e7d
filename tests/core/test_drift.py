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

"""Exact fixtures for the circular drift (section III), worked out by hand."""

import math

import numpy as np
import pytest
from swarm_route_core.method.drift import circular_drift, drift_points
from swarm_route_core.method.particle import (Avoidance, initial_state, MethodParameters,
                                              ParticleState, step)
from swarm_route_core.world.geometry import Rectangle, World

WORLD = World(20.0, 20.0)
# The obstacle [2, 4] x [2, 4]; the robot at P = (1, 2) sits 1 unit left of its lower-left
# corner C = (2, 2), so r = 1 and the robot's angle about C is 180 degrees.
OBSTACLE = Rectangle(0, 2.0, 2.0, 4.0, 4.0)
P = (1.0, 2.0)


def test_drift_90_degrees_by_hand():
    # At 180 +/- 90 degrees about C: 270 -> (2, 1) and 90 -> (2, 3). Summed distances to the
    # other corners (4, 2), (4, 4), (2, 4): from (2, 1) sqrt5 + sqrt13 + 3 = 8.84, from
    # (2, 3) sqrt5 + sqrt5 + 1 = 5.47, so the rule prefers (2, 1), the +90 degree point.
    choice = circular_drift(P, OBSTACLE, [OBSTACLE], math.radians(90.0), WORLD)
    assert choice.corner == (2.0, 2.0)
    assert choice.candidates[0] == pytest.approx((2.0, 1.0))
    assert choice.candidates[1] == pytest.approx((2.0, 3.0))
    assert choice.preferred == 0
    assert choice.point == pytest.approx((2.0, 1.0))


def test_drift_60_degrees_by_hand():
    # At 180 + 60 = 240 degrees: C + (cos 240, sin 240) = (1.5, 2 - sqrt3/2) = (1.5, 1.134);
    # at 120 degrees: (1.5, 2 + sqrt3/2). Sums to the other corners: 2.646 + 3.803 + 2.909 =
    # 9.358 against 2.646 + 2.745 + 1.240 = 6.631, so the lower point wins.
    choice = circular_drift(P, OBSTACLE, [OBSTACLE], math.radians(60.0), WORLD)
    assert choice.candidates[0] == pytest.approx((1.5, 2.0 - math.sqrt(3) / 2))
    assert choice.candidates[1] == pytest.approx((1.5, 2.0 + math.sqrt(3) / 2))
    assert choice.preferred == 0
    assert choice.point == pytest.approx((1.5, 2.0 - math.sqrt(3) / 2))


def test_preferred_point_blocked_takes_the_other():
    # A second known obstacle holds (2, 1), so the drift goes to (2, 3) on the edge of the
    # first one (the boundary is free space).
    other = Rectangle(1, 1.8, 0.5, 3.0, 1.5)
    choice = circular_drift(P, OBSTACLE, [OBSTACLE, other], math.radians(90.0), WORLD)
    assert choice.preferred == 0
    assert choice.point == pytest.approx((2.0, 3.0))


def test_both_points_blocked_gives_none():
    below = Rectangle(1, 1.8, 0.5, 3.0, 1.5)
    above = Rectangle(2, 1.5, 2.8, 2.5, 3.2)
    choice = circular_drift(P, OBSTACLE, [OBSTACLE, below, above], math.radians(90.0), WORLD)
    assert choice.point is None


def test_point_outside_world_counts_as_blocked():
    # Obstacle [1, 3] x [0.3, 2.3], robot at (0.5, 0.3): nearest corner (1, 0.3), r = 0.5,
    # angle 180. At 90 degrees the points are (1, -0.2) (sum 2.06 + 3.20 + 2.5 = 7.76, the
    # preferred one, but below the world's floor) and (1, 0.8) (sum 6.06, on the edge x = 1).
    obstacle = Rectangle(0, 1.0, 0.3, 3.0, 2.3)
    choice = circular_drift((0.5, 0.3), obstacle, [obstacle], math.radians(90.0), WORLD)
    assert choice.candidates[choice.preferred] == pytest.approx((1.0, -0.2))
    assert choice.point == pytest.approx((1.0, 0.8))


@pytest.mark.parametrize('angle_deg', [30.0, 60.0, 90.0, 120.0, 179.0])
def test_drift_chord_is_2_r_sin_half_angle(angle_deg):
    corner = (2.0, 2.0)
    position = (0.5, 1.2)
    radius = math.dist(position, corner)
    for point in drift_points(position, corner, math.radians(angle_deg)):
        assert math.dist(point, corner) == pytest.approx(radius)
        assert math.dist(point, position) == pytest.approx(
            2 * radius * math.sin(math.radians(angle_deg) / 2))


def _params(**changes):
    base = {'target': (18.0, 18.0), 'world': WORLD, 'v_max': 1.0, 'inertia': 1.0,
            'correction_factor': 0.0, 'drift_angle_deg': 90.0}
    base.update(changes)
    return MethodParameters(**base)


def test_step_drifts_when_candidate_lands_in_known_obstacle():
    # cf = 0 leaves v' = v = (0.8, 0.3): the candidate (2.3, 2.3) is inside the obstacle.
    # Nearest corner (2, 2), r = 0.5, 90 degrees: (2, 1.5) is preferred over (2, 2.5).
    state = ParticleState(0, 4, (1.5, 2.0), (0.8, 0.3), (1.5, 2.0), 1.0, 1.0)
    new, outcome = step(state, (1.5, 2.0), [OBSTACLE], _params(), np.random.default_rng(0))
    assert outcome.avoidance == Avoidance.DRIFT
    assert outcome.candidate == pytest.approx((2.3, 2.3))
    assert outcome.drift_corner == (2.0, 2.0)
    assert new.position == pytest.approx((2.0, 1.5))
    assert new.velocity == pytest.approx((0.5, -0.5))
    assert new.iteration == 5
    assert new.avoidance == Avoidance.DRIFT


def test_step_blocked_stays_put_with_zero_velocity():
    below = Rectangle(1, 1.8, 1.0, 3.0, 1.8)
    above = Rectangle(2, 1.5, 2.3, 2.5, 2.8)
    state = ParticleState(0, 0, (1.5, 2.0), (0.8, 0.3), (1.5, 2.0), 1.0, 1.0)
    new, outcome = step(state, (1.5, 2.0), [OBSTACLE, below, above], _params(),
                        np.random.default_rng(0))
    assert outcome.avoidance == Avoidance.BLOCKED
    assert new.position == (1.5, 2.0)
    assert new.velocity == (0.0, 0.0)


def test_unknown_obstacle_is_not_avoided():
    state = ParticleState(0, 0, (1.5, 2.0), (0.8, 0.3), (1.5, 2.0), 1.0, 1.0)
    new, outcome = step(state, (1.5, 2.0), [], _params(), np.random.default_rng(0))
    assert outcome.avoidance == Avoidance.NONE
    assert new.position == pytest.approx((2.3, 2.3))


def test_drift_off_ends_inside():
    state = ParticleState(0, 0, (1.5, 2.0), (0.8, 0.3), (1.5, 2.0), 1.0, 1.0)
    new, _ = step(state, (1.5, 2.0), [OBSTACLE], _params(drift_enabled=False),
                  np.random.default_rng(0))
    assert OBSTACLE.contains(new.position)


def test_initial_state_senses_nothing_and_is_its_own_best():
    state = initial_state(3, (1.0, 1.0), _params(), np.random.default_rng([1, 3]))
    assert state.personal_best == (1.0, 1.0)
    assert state.fitness == pytest.approx(math.hypot(17.0, 17.0))
    assert math.hypot(*state.velocity) <= 1.0
