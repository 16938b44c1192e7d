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

"""The potential-field baseline: hand-computed forces and steps, and how it fails."""

import math

from hypothesis import given, settings
from hypothesis import strategies as st
import pytest
from swarm_route_core.method.potential_field import (attraction, field_force, field_step,
                                                     FieldParameters, nearest_point,
                                                     outward_normal, point_repulsion)
from swarm_route_core.world.geometry import Rectangle, World

WORLD = World(20.0, 20.0)
# The rectangle most fixtures push against: its left edge is x = 2, its top y = 2.
BLOCK = Rectangle(0, 2.0, 0.0, 3.0, 2.0)
EXACT = 1e-12


def params(target, **changes):
    """Return the documented defaults, spelled out, so a fixture states every gain."""
    values = {'target': target, 'world': WORLD, 'v_max': 1.0, 'attraction_gain': 0.5,
              'attraction_radius': 2.0, 'repulsion_gain': 2.0, 'influence_distance': 2.0}
    values.update(changes)
    return FieldParameters(**values)


def close(point, expected):
    return point == pytest.approx(expected, abs=EXACT)


def test_the_defaults_are_the_documented_gains():
    p = FieldParameters(target=(1.0, 1.0), world=WORLD, v_max=1.0)
    assert (p.attraction_gain, p.attraction_radius, p.repulsion_gain,
            p.influence_distance, p.robot_repulsion_gain) == (0.5, 2.0, 2.0, 2.0, 0.0)
    # The far pull zeta d* is v_max, and a wall straight ahead holds a robot 1 unit off:
    # eta (1/1 - 1/d0) / 1^2 = 1.
    assert p.attraction_gain * p.attraction_radius == p.v_max
    assert p.repulsion_gain * (1.0 - 1.0 / p.influence_distance) == 1.0


# ---------------------------------------------------------------- no obstacle

def test_far_from_the_target_the_pull_is_conic_and_the_step_is_v_max():
    # d = 5 > d* = 2: F = zeta d* (3, 4) / 5 = (0.6, 0.8), |F| = 1 = v_max.
    p = params((3.0, 4.0))
    assert close(attraction((0.0, 0.0), p), (0.6, 0.8))
    move = field_step((0.0, 0.0), [], [], p)
    assert close(move.position, (0.6, 0.8)) and not move.contact


def test_near_the_target_the_pull_is_linear_and_the_step_shorter():
    # d = 1 <= d*: F = zeta (1, 0) = (0.5, 0): half the way.
    p = params((18.0, 18.0))
    assert field_step((17.0, 18.0), [], [], p).position == (17.5, 18.0)
    # At the quadratic/conic switch both forms agree: |F| = zeta d* = 1.
    assert close(attraction((16.0, 18.0), p), (1.0, 0.0))


def test_a_force_above_v_max_is_cut_to_v_max_along_it():
    p = params((3.0, 4.0), v_max=0.5)
    assert close(field_step((0.0, 0.0), [], [], p).position, (0.3, 0.4))


def test_at_the_target_the_robot_stays():
    move = field_step((5.0, 5.0), [], [], params((5.0, 5.0)))
    assert move.position == (5.0, 5.0) and move.force == (0.0, 0.0)


# ---------------------------------------------------------------- one obstacle

def test_one_obstacle_pushes_along_the_normal_of_its_nearest_point():
    # Robot (1, 1), nearest point (2, 1), d = 1: eta (1/1 - 1/2) / 1 = 1 along (-1, 0).
    # Target (1, 5), d = 4: conic pull (0, 1). F = (-1, 1), |F| = sqrt 2 > v_max.
    p = params((1.0, 5.0))
    assert nearest_point(BLOCK, (1.0, 1.0)) == (2.0, 1.0)
    force, contact = field_force((1.0, 1.0), [BLOCK], [], p)
    assert close(force, (-1.0, 1.0)) and not contact
    h = 1.0 / math.sqrt(2.0)
    assert close(field_step((1.0, 1.0), [BLOCK], [], p).position, (1.0 - h, 1.0 + h))


def test_a_weak_push_and_pull_add_without_the_cap():
    # Robot (0.5, 1), d = 1.5: eta (1/1.5 - 1/2) / 1.5^2 = 2 (1/6) / 2.25 = 4/27 along -x.
    # Target (0.5, 2), d = 1: linear pull (0, 0.5). |F| < v_max, so the step is F.
    p = params((0.5, 2.0))
    move = field_step((0.5, 1.0), [BLOCK], [], p)
    assert close(move.force, (-4.0 / 27.0, 0.5))
    assert close(move.position, (0.5 - 4.0 / 27.0, 1.5))


def test_near_a_corner_the_push_points_away_from_the_corner():
    # Robot (3.6, 2.8): nearest point is the corner (3, 2), offset (0.6, 0.8), d = 1.
    assert close(nearest_point(BLOCK, (3.6, 2.8)), (3.0, 2.0))
    assert close(point_repulsion((3.6, 2.8), (3.0, 2.0), 2.0, 2.0), (0.6, 0.8))


# ---------------------------------------------------------------- the influence boundary

def test_at_the_influence_distance_the_push_is_exactly_zero():
    # Robot (0, 1), d = 2 = d0: 1/d - 1/d0 = 0, the step is the pull alone.
    p = params((0.0, 10.0))
    assert point_repulsion((0.0, 1.0), (2.0, 1.0), 2.0, 2.0) == (0.0, 0.0)
    assert field_step((0.0, 1.0), [BLOCK], [], p) == field_step((0.0, 1.0), [], [], p)


def test_just_inside_the_influence_distance_the_push_is_small_and_continuous():
    d = 2.0 - 1e-3
    expected = 2.0 * (1.0 / d - 0.5) / (d * d)   # 2 (2.5e-4) / 3.996, about 1.25e-4
    force = point_repulsion((2.0 - d, 1.0), (2.0, 1.0), 2.0, 2.0)
    assert force == pytest.approx((-expected, 0.0), rel=1e-12)
    assert 1.2e-4 < expected < 1.3e-4
    assert point_repulsion((2.0 - 2.5, 1.0), (2.0, 1.0), 2.0, 2.0) == (0.0, 0.0)


# ---------------------------------------------------------------- the world's edge

def test_at_the_world_edge_the_step_is_clipped_and_the_robot_slides_along_it():
    # Robot (0.2, 1), a block from x = 1: nearest point (1, 1), d = 0.8,
    # eta (1.25 - 0.5) / 0.64 = 2.34375 along -x; pull (0, 1). |F| > v_max: cut to 1,
    # then the x below 0 is clipped to the edge.
    block = Rectangle(0, 1.0, 0.0, 3.0, 2.0)
    p = params((0.2, 10.0))
    move = field_step((0.2, 1.0), [block], [], p)
    assert close(move.force, (-2.34375, 1.0))
    size = math.hypot(2.34375, 1.0)
    assert 0.2 - 2.34375 / size < 0.0
    assert close(move.position, (0.0, 1.0 + 1.0 / size))


def test_the_world_edge_does_not_push():
    # Next to the edge x = 0, with nothing else about, the step is the pull alone.
    p = params((0.0, 10.0))
    assert close(field_step((0.0, 1.0), [], [], p).position, (0.0, 2.0))


# ---------------------------------------------------------------- contacts

@pytest.mark.parametrize('position, normal, landed', [
    ((2.0, 1.0), (-1.0, 0.0), (1.0, 1.0)),         # on the left edge
    ((2.2, 1.0), (-1.0, 0.0), (1.2, 1.0)),         # inside, nearest to the left edge
    ((2.9, 0.5), (1.0, 0.0), (3.9, 0.5)),          # inside, nearest to the right edge
])
def test_on_or_inside_an_obstacle_the_step_is_v_max_out_of_the_nearest_edge(
        position, normal, landed):
    p = params((18.0, 18.0))
    assert outward_normal(BLOCK, position) == normal
    move = field_step(position, [BLOCK], [], p)
    assert move.contact and close(move.position, landed)


def test_at_a_corner_the_contact_step_is_diagonal():
    p = params((18.0, 18.0))
    assert outward_normal(BLOCK, (2.0, 2.0)) == (-1.0, 1.0)
    h = 1.0 / math.sqrt(2.0)
    assert close(field_step((2.0, 2.0), [BLOCK], [], p).position, (2.0 - h, 2.0 + h))


# ---------------------------------------------------------------- other robots

def test_other_robots_push_only_when_turned_on():
    p = params((18.0, 18.0))
    alone = field_step((5.0, 5.0), [], [], p)
    assert field_step((5.0, 5.0), [], [(5.25, 5.0)], p) == alone
    # gain 0.01, influence 0.5, d = 0.25: 0.01 (4 - 2) / 0.0625 = 0.32 away from the other.
    assert close(point_repulsion((5.0, 5.0), (5.25, 5.0), 0.01, 0.5), (-0.32, 0.0))
    on = params((5.0, 5.0), robot_repulsion_gain=0.01, robot_influence_distance=0.5)
    assert close(field_force((5.0, 5.0), [], [(5.25, 5.0)], on)[0], (-0.32, 0.0))
    assert point_repulsion((5.0, 5.0), (5.0, 5.0), 0.01, 0.5) == (0.0, 0.0)


# ---------------------------------------------------------------- how it fails

WALL = Rectangle(0, 10.0, 5.0, 11.0, 15.0)


def test_a_wall_straight_ahead_is_a_local_minimum_it_never_leaves():
    # From (5, 10) with the target (15, 10) behind the wall: four full steps reach x = 9,
    # where the push (d = 1) equals the pull exactly: F = 0, forever.
    p = params((15.0, 10.0))
    position = (5.0, 10.0)
    seen = []
    for _ in range(100):
        position = field_step(position, [WALL], [], p).position
        seen.append(position)
    assert seen[:5] == [(6.0, 10.0), (7.0, 10.0), (8.0, 10.0), (9.0, 10.0), (9.0, 10.0)]
    assert set(seen[4:]) == {(9.0, 10.0)}
    assert field_force((9.0, 10.0), [WALL], [], p) == ((0.0, 0.0), False)


def test_off_the_equilibrium_it_oscillates_in_front_of_the_wall():
    p = params((15.0, 10.0))
    position = (5.3, 10.0)
    xs = []
    for _ in range(300):
        position = field_step(position, [WALL], [], p).position
        assert position[1] == 10.0   # symmetric: no force along the wall, no way round
        xs.append(position[0])
    assert max(xs) < 9.3              # never closer than 0.7 to the wall, never past it
    moves = [b - a for a, b in zip(xs[-41:], xs[-40:])]
    assert all(m1 * m2 < 0 for m1, m2 in zip(moves, moves[1:]))   # back and forth
    assert min(abs(m) for m in moves) > 0.5                        # and not settling


def test_inside_a_u_the_robot_is_trapped():
    # A U open towards the robot, the target behind its bottom.
    u_trap = [Rectangle(0, 8.0, 8.0, 12.0, 9.0), Rectangle(1, 11.0, 9.0, 12.0, 14.0),
              Rectangle(2, 8.0, 13.0, 12.0, 14.0)]
    p = params((18.0, 11.0))
    position = (5.0, 11.0)
    for _ in range(400):
        position = field_step(position, u_trap, [], p).position
    assert 8.0 < position[0] < 11.0 and 9.0 < position[1] < 13.0


@pytest.mark.parametrize('name, value', [('v_max', 0.0), ('attraction_gain', -1.0),
                                         ('influence_distance', math.inf),
                                         ('repulsion_gain', -0.1),
                                         ('robot_repulsion_gain', math.nan)])
def test_bad_gains_are_refused_by_name(name, value):
    with pytest.raises(ValueError, match=name):
        params((1.0, 1.0), **{name: value})


coordinate = st.floats(0.0, 20.0, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(st.tuples(coordinate, coordinate), st.tuples(coordinate, coordinate),
       st.lists(st.tuples(coordinate, coordinate), max_size=3))
def test_a_step_never_exceeds_v_max_and_stays_in_the_world(position, target, others):
    p = params(target, robot_repulsion_gain=0.01, robot_influence_distance=0.5)
    new = field_step(position, [BLOCK, WALL], others, p).position
    assert math.dist(position, new) <= p.v_max + 1e-9
    assert WORLD.contains(new)
