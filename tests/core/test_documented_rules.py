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
The documented rules, each pinned by a fixture whose expected values are worked by hand.

The drift's tie goes counter-clockwise (docs/method.md, ``drift.circular_drift``); starts
are clear of the moving obstacles where they are at iteration 0 (``scenario.resolve``); the
safe profile's target attraction pulls each robot to its own arrival slot, not the target
(``particle.step``); robot ``i`` of seed ``s`` draws from ``default_rng([s, i])`` (DESIGN.md),
so streams differ across seeds and ids alike, and its sensor's noise from ``default_rng([s, i,
1_000_002])`` (docs/sensing.md).
"""

import itertools
import math

import numpy as np
import pytest
from swarm_route_core.method.drift import bounded_drift, circular_drift
from swarm_route_core.method.particle import MethodParameters, ParticleState, robot_generator, step
from swarm_route_core.safe.move_checks import arrival_slot
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.simulator import simulate
from swarm_route_core.world.geometry import Rectangle, World
from swarm_route_core.world.moving import MovingObstacle
from swarm_route_core.world.raycast import sensor_generator

WORLD = World(20.0, 20.0)
SQUARE = Rectangle(0, 0.0, 0.0, 2.0, 2.0)


# ---------------------------------------------------------------- the drift's tie

# A robot at (3, 3) drifting 90 degrees about the square's nearest corner (2, 2): the circle
# of radius sqrt(2) through it meets (1, 3) counter-clockwise and (3, 1) clockwise. Their
# summed distances to the other corners (0, 0), (2, 0), (0, 2) are sqrt(10) + sqrt(10) +
# sqrt(2) and sqrt(10) + sqrt(2) + sqrt(10): a tie, exact in floating point too (the mirror
# image about the diagonal), so only the tie rule decides.
TIE_AT, TIE_CCW, TIE_CW = (3.0, 3.0), (1.0, 3.0), (3.0, 1.0)


def test_a_drift_tie_goes_counter_clockwise():
    choice = circular_drift(TIE_AT, SQUARE, [SQUARE], math.radians(90.0), WORLD)
    assert choice.corner == (2.0, 2.0)
    assert choice.candidates == (TIE_CCW, TIE_CW)
    spreads = [sum(math.dist(p, c) for c in ((0.0, 0.0), (2.0, 0.0), (0.0, 2.0)))
               for p in choice.candidates]
    assert spreads[0] == spreads[1]   # the fixture is a tie
    assert (choice.preferred, choice.point) == (0, TIE_CCW)


def test_a_bounded_drift_tie_goes_counter_clockwise():
    # The safe profile's bounded drift, with room for the whole circle (diameter 2 sqrt(2)
    # within 3 units), so the angle stays 90 degrees.
    choice = bounded_drift(TIE_AT, SQUARE, [SQUARE], math.radians(90.0), WORLD, 3.0)
    assert (choice.preferred, choice.point) == (0, TIE_CCW)


def test_a_tie_in_distance_to_the_target_goes_counter_clockwise():
    # Target attraction prefers the point nearer the target; (4, 4) is sqrt(10) from both.
    choice = circular_drift(TIE_AT, SQUARE, [SQUARE], math.radians(90.0), WORLD,
                            toward=(4.0, 4.0))
    assert (choice.preferred, choice.point) == (0, TIE_CCW)
    # Not a tie: (4, 0) is nearer the clockwise point.
    choice = circular_drift(TIE_AT, SQUARE, [SQUARE], math.radians(90.0), WORLD,
                            toward=(4.0, 0.0))
    assert (choice.preferred, choice.point) == (1, TIE_CW)


# ---------------------------------------------------------------- starts and moving obstacles

def test_starts_are_clear_of_moving_obstacles_where_they_are_at_iteration_zero():
    # The box covers the start region [0, 2] x [0, 2] up to y = 1.75 at iteration 0 (and
    # x from 0.5 on at iteration 1): 30 starts drawn uniformly in the region would almost
    # all fall in it; every one must lie at y >= 1.75 (the box's edge is free).
    box = MovingObstacle(Rectangle(0, 0.0, 0.0, 2.0, 1.75), (0.5, 0.0))
    resolved = resolve(Scenario(robots=30, seed=5, random_obstacles=(0, 2.0, 2.0),
                                moving_obstacles=(box,)))
    assert len(resolved.starts) == 30
    assert all(1.75 <= y <= 2.0 and 0.0 <= x <= 2.0 for x, y in resolved.starts)
    assert not any(r.contains(s) for s in resolved.starts for r in resolved.obstacles_at(0))


def test_random_obstacles_keep_off_the_moving_ones_at_iteration_zero():
    box = MovingObstacle(Rectangle(0, 4.0, 4.0, 16.0, 16.0), (0.5, 0.0))
    for seed in range(1, 6):
        resolved = resolve(Scenario(seed=seed, random_obstacles=(4, 2.0, 2.0),
                                    moving_obstacles=(box,)))
        moving = resolved.obstacles_at(0)[-1]
        assert moving.id == 4 and not any(r.overlaps(moving) for r in resolved.obstacles)


# ---------------------------------------------------------------- arrival slots

def _attracted(robot_id, position):
    # The safe profile's target attraction alone (sized robots), from rest, personal best
    # here: eq. 2 leaves v = cf r2 (attractor - P), clamped to v_max = 1.
    params = MethodParameters(target=(18.0, 18.0), world=WORLD, v_max=1.0,
                              target_attraction=True, robot_radius=0.15)
    value = math.dist(position, params.target)
    state = ParticleState(robot_id, 0, position, (0.0, 0.0), position, value, value)
    rng = np.random.default_rng(1)
    assert 2.0 * rng.random(2)[1] * 2.0 >= 1.0   # cf r2 |attractor - P| > v_max: clamped
    return step(state, (1.0, 1.0), [], params, np.random.default_rng(1))[0].position


def test_target_attraction_pulls_each_robot_to_its_own_arrival_slot():
    slot = arrival_slot((18.0, 18.0), 1.0, 0.15, 0)
    # Robot 0's slot lies due right of the target (the sunflower's first point, angle 0).
    assert slot[1] == 18.0 and slot[0] > 18.0
    # From 2 units straight below its slot robot 0 moves straight up by v_max: towards the
    # target itself it would also have moved left.
    assert _attracted(0, (slot[0], 16.0)) == (slot[0], 17.0)
    # Robot 1, from the same place, heads for its own slot instead.
    other = arrival_slot((18.0, 18.0), 1.0, 0.15, 1)
    assert other != slot
    gap = math.dist(other, (slot[0], 16.0))
    moved = _attracted(1, (slot[0], 16.0))
    assert moved == pytest.approx((slot[0] + (other[0] - slot[0]) / gap,
                                   16.0 + (other[1] - 16.0) / gap), abs=1e-12)


def test_arrival_slots_lie_in_the_completion_disk_apart_from_each_other():
    # Slots keep 1.25 robot diameters apart within 0.75 of the completion radius.
    slots = [arrival_slot((18.0, 18.0), 1.0, 0.15, robot) for robot in range(9)]
    assert all(math.dist(s, (18.0, 18.0)) <= 0.75 for s in slots)
    assert min(math.dist(a, b) for a, b in itertools.combinations(slots, 2)) >= 0.375
    assert arrival_slot((18.0, 18.0), 1.0, 0.0, 3) == (18.0, 18.0)   # point robots


# ---------------------------------------------------------------- random streams

def test_robot_streams_are_default_rng_of_seed_and_id():
    for seed, robot in itertools.product((0, 1, 7, 123456), (0, 1, 2, 11)):
        assert np.array_equal(robot_generator(seed, robot).random(4),
                              np.random.default_rng([seed, robot]).random(4))


def test_sensor_streams_are_default_rng_of_seed_id_and_1000002():
    # docs/sensing.md: robot i's noise and dropouts come from default_rng([seed, i,
    # 1_000_002]), apart from its PSO stream [seed, i].
    for seed, robot in itertools.product((0, 4, 123456), (0, 1, 11)):
        assert np.array_equal(sensor_generator(seed, robot).random(4),
                              np.random.default_rng([seed, robot, 1_000_002]).random(4))
        assert sensor_generator(seed, robot).random() != robot_generator(seed, robot).random()


def test_robot_streams_differ_across_seeds_and_ids():
    # seed + id (or id + seed, or seed alone) would give (1, 2) and (2, 1) the same draws.
    firsts = {(seed, robot): robot_generator(seed, robot).random()
              for seed, robot in itertools.product(range(10), range(10))}
    assert len(set(firsts.values())) == len(firsts)


def test_the_first_step_follows_eqs_2_to_4_with_each_robots_own_stream():
    # No obstacles: robot i draws its initial velocity (two U(-1, 1)), then r1 and r2, from
    # default_rng([7, i]); from rest at its start (its own best) eq. 2 gives
    # v = w v0 + cf r1 (P - P) + cf r2 (g - P) with g the best start, clamped to 1 (eq. 4);
    # the new position is clipped to the world.
    resolved = resolve(Scenario(robots=5, seed=7, random_obstacles=(0, 2.0, 2.0)))
    record = simulate(resolved)
    starts, target = resolved.starts, (18.0, 18.0)
    best = min(starts, key=lambda s: math.dist(s, target))
    for robot, start in enumerate(starts):
        rng = np.random.default_rng([7, robot])
        v0 = rng.uniform(-1.0, 1.0, size=2)
        v0 = v0 / max(1.0, math.hypot(*v0))
        _, r2 = rng.random(), rng.random()
        v = v0 + 2.0 * r2 * (np.array(best) - np.array(start))
        v = v / max(1.0, math.hypot(*v))
        expected = np.clip(np.array(start) + v, 0.0, 20.0)
        assert record.routes[robot][1] == pytest.approx(tuple(expected), abs=1e-12)
