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

"""Geometry, sensing and run metrics, with hand-checked values."""

import math

import pytest
from swarm_route_core.judge.metrics import (count_crossings, count_inside, lower_bound_iterations,
                                            min_robot_distance, path_length, shortest_route_length)
from swarm_route_core.world.geometry import first_containing, Rectangle, sense, World

SQUARE = Rectangle(0, 2.0, 2.0, 4.0, 4.0)


def test_inside_is_strict():
    assert SQUARE.contains((3.0, 3.0))
    assert not SQUARE.contains((2.0, 3.0))
    assert not SQUARE.contains((4.0, 4.0))


def test_distance_to_rectangle():
    assert SQUARE.distance_to((3.0, 3.0)) == 0.0
    assert SQUARE.distance_to((0.0, 3.0)) == 2.0
    assert SQUARE.distance_to((1.0, 1.0)) == pytest.approx(math.sqrt(2))


@pytest.mark.parametrize('start, end, crosses', [
    ((0.0, 3.0), (6.0, 3.0), True),      # straight through
    ((0.0, 0.0), (6.0, 6.0), True),      # along the diagonal
    ((0.0, 2.0), (6.0, 2.0), False),     # along the bottom edge
    ((0.0, 4.0), (4.0, 0.0), False),     # touching the corner (2, 2) only
    ((0.0, 0.0), (1.0, 1.0), False),     # short of it
    ((3.0, 3.0), (3.5, 3.5), True),      # wholly inside
    ((3.0, 5.0), (3.0, 4.0), False),     # ends on the top edge
])
def test_segment_crossing(start, end, crosses):
    assert SQUARE.crossed_by(start, end) is crosses


def test_sensing_reports_obstacles_within_range_by_id():
    far = Rectangle(1, 10.0, 10.0, 12.0, 12.0)
    near = Rectangle(2, 0.0, 5.0, 1.0, 6.0)
    assert sense((1.0, 3.0), [far, near, SQUARE], 2.0) == [SQUARE, near]
    assert sense((1.0, 3.0), [far], 2.0) == []


def test_first_containing_takes_the_lowest_id():
    overlapping = Rectangle(7, 2.5, 2.5, 5.0, 5.0)
    assert first_containing([overlapping, SQUARE], (3.0, 3.0)) == SQUARE
    assert first_containing([overlapping, SQUARE], (1.0, 1.0)) is None


def test_rectangle_refuses_degenerate_bounds():
    with pytest.raises(ValueError, match='must exceed'):
        Rectangle(0, 1.0, 1.0, 1.0, 2.0)


def test_world_clip_and_contains():
    world = World(20.0, 10.0)
    assert world.clip((-1.0, 12.0)) == (0.0, 10.0)
    assert world.contains((20.0, 0.0)) and not world.contains((20.1, 0.0))


def test_path_length_and_violations():
    routes = [[(0.0, 3.0), (3.0, 3.0), (6.0, 3.0)], [(0.0, 0.0), (0.0, 1.0)]]
    assert path_length(routes[0]) == 6.0
    assert count_inside(routes, [SQUARE]) == 1
    assert count_crossings(routes, [SQUARE]) == 2
    # At iteration 0 the robots are 3 apart, at iteration 1 sqrt(9 + 4); iteration 2 has one.
    assert min_robot_distance(routes) == 3.0


def test_lower_bound_iterations():
    # Farthest start (0, 0): 18 sqrt2 = 25.46 from (18, 18), minus the 1-unit disk, v_max 1.
    assert lower_bound_iterations([(0.0, 0.0), (2.0, 2.0)], (18.0, 18.0), 1.0, 1.0) == 25


def test_shortest_route_goes_round_the_corner():
    # From (0, 3) to (6, 3) past the square: via (2, 4) and (4, 4) (or the bottom corners),
    # sqrt(4 + 1) + 2 + sqrt(4 + 1).
    assert shortest_route_length((0.0, 3.0), (6.0, 3.0), [SQUARE]) == pytest.approx(
        2 + 2 * math.sqrt(5))
    assert shortest_route_length((0.0, 0.0), (1.0, 5.0), [SQUARE]) == pytest.approx(
        math.hypot(1, 5))


def test_shortest_route_unreachable_is_infinite():
    walls = [Rectangle(0, 1.0, -1.0, 2.0, 10.0)]
    assert shortest_route_length((0.0, 5.0), (5.0, 5.0), walls) == pytest.approx(
        math.hypot(1, 5) + 1 + math.hypot(3, 5))
    # A closed box of overlapping walls. (Walls that only touch leave a zero-width gap along
    # the shared edge, which is free space by the strict-interior rule.)
    box = [Rectangle(0, 3.5, 3.5, 6.5, 4.5), Rectangle(1, 3.5, 5.5, 6.5, 6.5),
           Rectangle(2, 3.5, 3.5, 4.5, 6.5), Rectangle(3, 5.5, 3.5, 6.5, 6.5)]
    assert shortest_route_length((0.0, 0.0), (5.0, 5.0), box) == math.inf
