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
The safe step's answers shared by the swarm within a step, against answers found afresh.

A robot's cell is the step's judgement whatever order it lists its peers in (the judgement
found by comparing lists, by the set of positions, or made anew); a robot's escape waypoint
is its own whether a batch of the swarm found it first or not; memo.latest answers as the
function does; and the projection of a crowded cell (many redundant half-planes, most of
them violated) is the nearest point of the cell.
"""

import math
import random

from hypothesis import given, settings
from hypothesis import strategies as st
import pytest
from swarm_route_core.safe import cells, commitments
from swarm_route_core.safe.commitments import shifted_cell, shifted_cell_core
from swarm_route_core.safe.detour import detour_waypoint, detour_waypoints
from swarm_route_core.safe.projection import project_into_cell, project_many
from swarm_route_core.safe.shared_answers import latest
from swarm_route_core.world.geometry import Rectangle
from test_cells_batch import (_boxes, _crowd, _nearest_vertex, _obstacles, _target, RADIUS,
                              REACH, WORLD)


@settings(max_examples=60, deadline=None)
@given(_crowd, _boxes, _target, st.randoms(use_true_random=False))
def test_a_robots_cell_is_the_same_whatever_order_the_swarm_lists_its_peers(
        crowd, boxes, target, shuffle):
    obstacles = _obstacles(boxes)
    # As the simulator lists them: every robot its peers in the swarm's order.
    in_order = [shifted_cell(p, crowd[:i] + crowd[i + 1:], RADIUS, REACH, target, obstacles,
                             WORLD) for i, p in enumerate(crowd)]
    # Each robot its peers in an order of its own, and once more with the judgement made anew.
    for i, position in enumerate(crowd):
        peers = crowd[:i] + crowd[i + 1:]
        shuffle.shuffle(peers)
        assert shifted_cell(position, peers, RADIUS, REACH, target, obstacles,
                            WORLD) == in_order[i]
        fresh = commitments._Judgement(tuple(sorted(crowd)), RADIUS, REACH, target, obstacles,
                                       WORLD)
        assert fresh.cell_of(fresh.index[position]) == in_order[i]


def test_robots_on_the_very_same_point_share_one_judgement_of_the_whole_swarm():
    crowd = [(2.0, 2.0), (2.0, 2.0), (2.5, 2.0), (3.0, 2.6)]
    cell = shifted_cell(crowd[0], crowd[1:], RADIUS, REACH, (15.0, 15.0), (), WORLD)
    fresh = commitments._Judgement(tuple(sorted(crowd)), RADIUS, REACH, (15.0, 15.0), (), WORLD)
    assert cell == fresh.cell_of(fresh.index[crowd[0]])
    # The same swarm listed by another robot, and a swarm that lost the duplicate.
    assert shifted_cell(crowd[2], crowd[:2] + crowd[3:], RADIUS, REACH, (15.0, 15.0), (),
                        WORLD) == fresh.cell_of(fresh.index[crowd[2]])
    fewer = commitments._Judgement(tuple(sorted(crowd[1:])), RADIUS, REACH, (15.0, 15.0), (),
                                   WORLD)
    assert shifted_cell(crowd[2], [crowd[1], crowd[3]], RADIUS, REACH, (15.0, 15.0), (),
                        WORLD) == fewer.cell_of(fewer.index[crowd[2]])


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.floats(0.0, 20.0), st.floats(0.0, 20.0)), min_size=1,
                max_size=20, unique=True), _boxes, _target)
def test_an_escape_waypoint_is_the_robots_own_whether_a_batch_found_it_or_not(
        points, boxes, target):
    obstacles = _obstacles(boxes)
    alone = [detour_waypoint(p, target, obstacles, WORLD, RADIUS) for p in points]
    assert detour_waypoints(points, target, obstacles, WORLD, RADIUS) == alone
    # After the batch, on another known map, and back: the same answers.
    moved = tuple(Rectangle(r.id, r.min_x + 0.5, r.min_y, r.max_x + 0.5, r.max_y)
                  for r in obstacles)
    again = [detour_waypoint(p, target, moved, WORLD, RADIUS) for p in points]
    assert detour_waypoints(points, target, moved, WORLD, RADIUS) == again
    assert [detour_waypoint(p, target, obstacles, WORLD, RADIUS) for p in points] == alone


def test_latest_answers_as_the_function_and_forgets_the_oldest_call():
    calls = []

    @latest(2)
    def double(value):
        calls.append(value)
        return 2 * value

    assert [double(1), double(1), double(2), double(1)] == [2, 2, 4, 2]
    assert calls == [1, 2]
    assert double(3) == 6 and double(2) == 4   # 2 was the oldest of (1, 2) when 3 came
    assert calls == [1, 2, 3, 2]
    assert double((1.0, 2.0)) == (1.0, 2.0, 1.0, 2.0)
    with pytest.raises(ValueError, match='at least one call'):
        latest(0)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(1, 4), st.integers(5, 30))
def test_the_projection_of_a_crowded_cell_is_its_nearest_point(seed, robots, planes):
    # Cells of many half-planes 0.05-1.2 units from the robot, most of them redundant, and
    # ends up to 2.5 units away: most half-planes violated, the most violated often redundant.
    generator = random.Random(seed)
    positions, ends, cell_list = [], [], []
    for _ in range(robots):
        x, y = generator.uniform(3.0, 17.0), generator.uniform(3.0, 17.0)
        cell = []
        for _ in range(planes):
            angle, gap = generator.uniform(0.0, 2.0 * math.pi), generator.uniform(0.05, 1.2)
            cell.append((math.cos(angle), math.sin(angle),
                         math.cos(angle) * x + math.sin(angle) * y + gap))
        positions.append((x, y))
        heading, length = generator.uniform(0.0, 2.0 * math.pi), generator.uniform(0.0, 2.5)
        ends.append((x + length * math.cos(heading), y + length * math.sin(heading)))
        cell_list.append(cell)
    batched = project_many(positions, ends, cell_list, WORLD)
    for position, end, cell, got in zip(positions, ends, cell_list, batched):
        assert not cells.violated(got, cell) and WORLD.contains(got)
        assert math.dist(got, project_into_cell(position, end, cell, WORLD)) < 1e-7
        assert math.dist(got, _nearest_vertex(end, cell, WORLD)) < 1e-7


_dense = st.lists(st.tuples(st.floats(4.0, 6.5), st.floats(4.0, 6.5)), min_size=3, max_size=40,
                  unique=True)


@settings(max_examples=60, deadline=None)
@given(_dense, _target, st.randoms(use_true_random=False))
def test_a_cells_core_cuts_out_the_same_cell_as_all_its_half_planes(crowd, target, draw):
    # Dense crowds (most lines far from a robot's cell) and points all round each robot.
    for i, position in enumerate(crowd):
        planes, anchor, core = shifted_cell_core(position, crowd[:i] + crowd[i + 1:], RADIUS,
                                                 REACH, target, (), WORLD)
        assert (planes, anchor) == shifted_cell(position, crowd[:i] + crowd[i + 1:], RADIUS,
                                                REACH, target, (), WORLD)
        assert set(core) <= set(planes)
        for _ in range(10):
            point = (position[0] + draw.uniform(-1.5, 1.5), position[1] + draw.uniform(-1.5, 1.5))
            assert cells.violated(point, core) == cells.violated(point, planes)
            assert math.dist(project_into_cell(anchor, point, core, WORLD),
                             project_into_cell(anchor, point, planes, WORLD)) < 1e-9


def test_the_cores_of_a_packed_crowd_leave_out_lines_that_cannot_bound_the_cells():
    # A hexagonal crowd round the target, as at arrival: every robot's cell is bounded by
    # its nearest neighbours, and the lines of many of the others lie beyond it.
    spacing = 0.32
    crowd = [(10.0 + spacing * (i + 0.5 * j), 10.0 + spacing * math.sqrt(3.0) / 2.0 * j)
             for i in range(-4, 5) for j in range(-4, 5)]
    every = kept = 0
    for i, position in enumerate(crowd):
        planes, _, core = shifted_cell_core(position, crowd[:i] + crowd[i + 1:], RADIUS, REACH,
                                            (10.0, 10.0), (), WORLD)
        every, kept = every + len(planes), kept + len(core)
    assert kept < 0.95 * every


def test_nearly_parallel_lines_through_the_nearest_point_give_the_one_programs_answer():
    # Found by hypothesis: two lines through (2, 2) whose normals are 1.2e-7 apart; every
    # point of a sliver along them is within rounding of the nearest distance, and the batch
    # gives project_into_cell's point of it.
    position, end = (2.0, 2.0), (3.0, 2.0)
    cell = [(math.cos(a), math.sin(a), math.cos(a) * 2.0 + math.sin(a) * 2.0)
            for a in (0.0, 1.192092896e-07)]
    got, = project_many([position], [end], [cell], WORLD)
    assert math.dist(got, project_into_cell(position, end, cell, WORLD)) < 1e-12
    assert math.dist(got, end) <= 1.0 + 1e-12 and not cells.violated(got, cell)
