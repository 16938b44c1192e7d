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

"""Hypothesis invariants of the safe profile: no crossing, no long step, no close pair."""

import math

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
from swarm_route_core.judge.metrics import count_crossings, longest_step, min_robot_distance
from swarm_route_core.method.particle import ParticleState, step
from swarm_route_core.safe.move_checks import inflate
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.simulator import method_parameters, simulate
from swarm_route_core.world.geometry import Rectangle, World
from swarm_route_core.world.moving import MovingObstacle, Sighting

RADIUS = 0.15


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(2, 12), st.integers(0, 12),
       st.floats(0.3, 4.0), st.floats(0.3, 4.0), st.floats(1.0, 179.0))
def test_safe_runs_never_cross_never_jump_never_touch(seed, robots, count, size_x, size_y,
                                                      angle):
    scenario = Scenario(seed=seed, robots=robots, random_obstacles=(count, size_x, size_y),
                        drift_angle_deg=angle, max_iterations=60).with_profile('safe')
    try:
        resolved = resolve(scenario)
    except ValueError:
        return   # no room for that many obstacles: nothing to run
    record = simulate(resolved)
    assert count_crossings(record.routes, resolved.obstacles) == 0
    assert max(longest_step(route) for route in record.routes) <= scenario.v_max
    assert min_robot_distance(record.routes) >= 2 * RADIUS


_coordinate = st.floats(0.5, 19.5)
# A corner of the world 3 units wide, the target in the far corner: crowded robots whose
# separating lines move along with them (commitments.shifted_cell).
_crowded = st.floats(0.2, 3.2)


def _boxes(coordinate, largest: float, count: int):
    # Up to ``count`` obstacles (x, y, width, height) with corners drawn from ``coordinate``.
    return st.lists(st.tuples(coordinate, coordinate, st.floats(0.05, largest),
                              st.floats(0.05, largest)), max_size=count)


def _robots(coordinate, count: int):
    # Two to ``count`` robots (x, y, vx, vy) placed by ``coordinate``, any velocity.
    return st.lists(st.tuples(coordinate, coordinate, st.floats(-1, 1), st.floats(-1, 1)),
                    min_size=2, max_size=count)


@settings(max_examples=200, deadline=None)
@given(_boxes(_coordinate, 3.0, 6), _robots(_coordinate, 6), st.integers(0, 2**31 - 1))
def test_one_lock_step_keeps_every_pair_apart_and_out_of_obstacles(boxes, robots, seed):
    # Robots placed anywhere legal (two radii apart, a radius off every obstacle), with any
    # velocity and their own best as the global best: one simultaneous step of all of them.
    _check_one_lock_step(boxes, robots, seed)


@settings(max_examples=200, deadline=None)
@given(_boxes(_crowded, 1.5, 3), _robots(_crowded, 14), st.integers(0, 2**31 - 1))
def test_one_lock_step_of_a_crowd_keeps_every_pair_apart(boxes, robots, seed):
    _check_one_lock_step(boxes, robots, seed)


@settings(max_examples=200, deadline=None)
@given(_boxes(_crowded, 1.5, 2),
       st.tuples(st.floats(0.0, 3.0), st.floats(0.0, 3.0), st.floats(0.5, 2.5),
                 st.floats(0.5, 2.5), st.floats(-0.6, 0.6), st.floats(-0.6, 0.6)),
       _robots(_crowded, 14), st.integers(0, 2**31 - 1))
def test_one_lock_step_of_a_crowd_under_a_moving_obstacle_keeps_every_pair_apart(
        boxes, box, robots, seed):
    # A moving obstacle anywhere over the crowd, where it will be at the step's end and the
    # iterations after: the robots in its way flee by the flight plan, the others keep off.
    x, y, w, h, vx, vy = box
    moving = MovingObstacle(Rectangle(len(boxes), x, y, x + w, y + h), (vx, vy))
    world = World(20.0, 20.0)
    ahead = [[moving.at(k, world)] for k in range(2, 6)]
    _check_one_lock_step(boxes, robots, seed, [moving.at(1, world)], ahead)
    # Knowing its motion (the sighting at iteration 0, for step 1), the robots keep clear of
    # it in continuous time as well, and every pair still ends apart.
    sighting = Sighting(moving.rect, moving.velocity, 0)
    _check_one_lock_step(boxes, robots, seed, [moving.at(1, world)], ahead, (sighting,))


def _check_one_lock_step(boxes, robots, seed, moving=(), ahead=(), sightings=()):
    obstacles = [Rectangle(i, x, y, x + w, y + h) for i, (x, y, w, h) in enumerate(boxes)]
    grown = inflate(obstacles, RADIUS)
    placed = []
    for x, y, vx, vy in robots:
        if any(r.contains((x, y)) for r in grown):
            continue
        if all(math.dist((x, y), p) >= 2 * RADIUS for p, _ in placed):
            placed.append(((x, y), (vx, vy)))
    if len(placed) < 2:
        return
    params = method_parameters(Scenario().with_profile('safe'))
    positions = [p for p, _ in placed]
    moved = []
    for i, (position, velocity) in enumerate(placed):
        # Step 1 (from iteration 0) if the motion is known, as the layers have it.
        state = ParticleState(i, 0 if sightings else 5, position, velocity, position, 30.0, 30.0)
        new, _ = step(state, position, obstacles + list(moving), params,
                      np.random.default_rng([seed, i]), peers=positions[:i] + positions[i + 1:],
                      ahead=ahead, sightings=sightings)
        assert math.dist(position, new.position) <= params.v_max
        assert not any(r.crossed_by(position, new.position) for r in grown)
        moved.append(new.position)
    for i, a in enumerate(moved):
        for b in moved[i + 1:]:
            assert math.dist(a, b) >= 2 * RADIUS
