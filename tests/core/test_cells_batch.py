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
The safe step's swarm-wide (numpy) parts against one-robot references.

The commitments judged for the whole swarm at once (commitments.shifted_cell) against the
recursive one-robot judgement they replaced, written out here as the reference; the batched
projection against project_into_cell and against the nearest vertex of the cell; the batched
detour waypoints and obstacle half-planes against their one-robot loops.
"""

import functools
import itertools
import math

from hypothesis import example, given, settings
from hypothesis import strategies as st
import pytest
from swarm_route_core.safe import cells, commitments
from swarm_route_core.safe.cells import (_split, buffer_width, obstacle_constraints,
                                         obstacle_constraints_many)
from swarm_route_core.safe.commitments import shifted_cell
from swarm_route_core.safe.detour import _corner_routes, detour_waypoint, detour_waypoints, towards
from swarm_route_core.safe.projection import project_into_cell, project_many
from swarm_route_core.world.geometry import first_containing, Rectangle, World
from swarm_route_core.world.visibility import line_of_sight, rectangle_bounds, sight_lines

RADIUS, REACH = 0.15, 1.0
WORLD = World(20.0, 20.0)


def _reference_waypoint(position, target, obstacles, world, margin):
    # detour_waypoint as one robot's loop over its corners.
    if line_of_sight(position, target, obstacles):
        return target
    tries = [tuple(r.inflated(margin) for r in obstacles)] if margin > 0 else []
    bounds = rectangle_bounds(obstacles)
    for graph in tries + [tuple(obstacles)]:
        corners, remaining, corner_array = _corner_routes(graph, target, world)
        best, best_length = None, math.inf
        for corner, rest, visible in zip(corners, remaining,
                                         sight_lines(position, corner_array, bounds).tolist()):
            leg = math.dist(position, corner)
            if not visible or leg < 1e-6 or math.isinf(rest) or leg + rest >= best_length:
                continue
            best, best_length = corner, leg + rest
        if best is not None:
            return best
    return None


def _reference_move(position, target, obstacles):
    waypoint = _reference_waypoint(position, target, obstacles, WORLD, RADIUS) if (
        obstacles) else target
    return towards(position, target if waypoint is None else waypoint, REACH)


def _reference_shift(position, move, peer, peer_move, target):
    # How far the line between two robots moves towards ``peer`` (the scalar pair_shift).
    if peer < position:
        return -_reference_shift(peer, peer_move, position, move, target)
    split = _split(position, peer, buffer_width(RADIUS), REACH, target)
    if split is None or split[2] + split[3] == 0.0:
        return 0.0
    nx, ny, share, rest = split
    mine = nx * move[0] + ny * move[1]
    theirs = nx * peer_move[0] + ny * peer_move[1]
    low, high = mine - share, theirs + rest
    if low <= high:
        return min(max(0.0, low), high)
    if mine > 0.0 and theirs > 0.0:
        return high
    if mine < 0.0 and theirs < 0.0:
        return low
    return 0.0


def _reference_cell(everyone, target, obstacles):
    # The recursive judgement, robot by robot and level by level (memoised), and each robot's
    # cell and anchor from it, as shifted_cell and separation_constraints computed them.
    move = functools.lru_cache(None)(lambda i: _reference_move(everyone[i], target, obstacles))
    limit = buffer_width(RADIUS) + 2.0 * REACH

    def near(i):
        return [j for j in range(len(everyone)) if j != i
                and math.dist(everyone[i], everyone[j]) <= limit]

    def shift(i, j):
        if math.dist(everyone[i], everyone[j]) - buffer_width(RADIUS) >= 2.0 * REACH:
            return 0.0
        return _reference_shift(everyone[i], move(i), everyone[j], move(j), target)

    def shifts_of(i, depth):
        return {j: shift(i, j) for j in near(i)
                if shift(i, j) <= 0.0 or (depth >= 0 and commits(j, depth) is not None)}

    def planes(i, shifts):
        result = []
        for j in near(i):
            split = _split(everyone[i], everyone[j], buffer_width(RADIUS), REACH, target)
            if split is not None and split[2] + shifts.get(j, 0.0) < REACH:
                nx, ny, share, _ = split
                result.append((nx, ny, nx * everyone[i][0] + ny * everyone[i][1] + share
                               + shifts.get(j, 0.0)))
        return result

    @functools.lru_cache(None)
    def commits(i, depth):
        shifts = shifts_of(i, depth - 1)
        if not any(t < 0.0 for t in shifts.values()):
            return None
        position = everyone[i]
        if first_containing(obstacles, position) is not None:
            return None
        end = (position[0] + move(i)[0], position[1] + move(i)[1])
        cell = planes(i, shifts) + obstacle_constraints(position, obstacles, REACH)
        if WORLD.contains(end) and not cells.violated(end, cell):
            return end
        nearest = project_into_cell(position, end, cell, WORLD)
        if (math.dist(position, nearest) <= REACH and WORLD.contains(nearest)
                and not cells.violated(nearest, cell)):
            return nearest
        return None

    def cell(i):
        anchor = commits(i, commitments.COMMIT_DEPTH)
        shifts = shifts_of(i, commitments.COMMIT_DEPTH)
        if anchor is None:
            shifts = {j: max(0.0, t) for j, t in shifts.items()}
        return planes(i, shifts), everyone[i] if anchor is None else anchor

    return cell


def _same_planes(a, b):
    return len(a) == len(b) and all(x == pytest.approx(y, abs=1e-9)
                                    for p, q in zip(sorted(a), sorted(b)) for x, y in zip(p, q))


_crowd = st.lists(st.tuples(st.floats(1.0, 5.0), st.floats(1.0, 5.0)), min_size=2, max_size=30,
                  unique=True)
_boxes = st.lists(st.tuples(st.floats(0.0, 15.0), st.floats(0.0, 15.0), st.floats(0.2, 4.0),
                            st.floats(0.2, 4.0)), max_size=6)
_target = st.tuples(st.floats(8.0, 19.0), st.floats(0.0, 19.0))


def _obstacles(boxes):
    return tuple(Rectangle(i, x, y, x + w, y + h).inflated(RADIUS)
                 for i, (x, y, w, h) in enumerate(boxes))


@settings(max_examples=120, deadline=None)
@given(_crowd, _boxes, _target)
def test_swarm_judgement_gives_every_robot_the_recursive_judgements_cell(crowd, boxes, target):
    obstacles = _obstacles(boxes)
    everyone = tuple(sorted(crowd))
    reference = _reference_cell(everyone, target, obstacles)
    for i, position in enumerate(everyone):
        peers = [p for p in crowd if p != position]
        planes, anchor = shifted_cell(position, peers, RADIUS, REACH, target, obstacles, WORLD)
        want_planes, want_anchor = reference(i)
        assert _same_planes(planes, want_planes)
        assert math.dist(anchor, want_anchor) < 1e-9


def _nearest_vertex(point, planes, world):
    # The cell's nearest point by trying the point, every line's foot and every vertex.
    cell = [(-1.0, 0.0, 0.0), (1.0, 0.0, world.width), (0.0, -1.0, 0.0),
            (0.0, 1.0, world.height)] + list(planes)
    candidates = [point]
    for ax, ay, b in cell:
        excess = (ax * point[0] + ay * point[1] - b) / (ax * ax + ay * ay)
        candidates.append((point[0] - excess * ax, point[1] - excess * ay))
    for (a1, b1, c1), (a2, b2, c2) in itertools.combinations(cell, 2):
        det = a1 * b2 - a2 * b1
        if abs(det) > 1e-12:
            candidates.append(((c1 * b2 - c2 * b1) / det, (a1 * c2 - a2 * c1) / det))
    feasible = [c for c in candidates
                if all(ax * c[0] + ay * c[1] <= b + 1e-9 for ax, ay, b in cell)]
    return min(feasible, key=lambda c: math.dist(c, point))


_cell = st.lists(st.tuples(st.floats(0.0, 2.0 * math.pi), st.floats(0.0, 1.0)), max_size=12)


@settings(max_examples=150, deadline=None)
# Found by hypothesis: the program met the world's side at x = -1.1e-16, outside the world.
@example([(2.0, 2.0, 0.0, 0.0, []), (2.00001, 7.0, -2.0, -1.0, [(4.873554659758304, 0.40625)])])
@given(st.lists(st.tuples(st.floats(2.0, 18.0), st.floats(2.0, 18.0), st.floats(-3.0, 3.0),
                          st.floats(-3.0, 3.0), _cell), min_size=1, max_size=8))
def test_batched_projection_agrees_with_one_program_and_with_the_nearest_vertex(problems):
    # Each robot's cell: half-planes through points 0-1 units from it (so it holds the robot).
    positions, points, cell_list = [], [], []
    for x, y, dx, dy, planes in problems:
        positions.append((x, y))
        points.append((x + dx, y + dy))
        cell_list.append([(math.cos(a), math.sin(a),
                           math.cos(a) * x + math.sin(a) * y + gap) for a, gap in planes])
    batched = project_many(positions, points, cell_list, WORLD)
    for position, point, planes, got in zip(positions, points, cell_list, batched):
        one = project_into_cell(position, point, planes, WORLD)
        assert math.dist(got, one) < 1e-7
        assert not cells.violated(got, planes) and WORLD.contains(got)
        assert math.dist(got, point) <= math.dist(_nearest_vertex(point, planes, WORLD),
                                                  point) + 1e-7


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.floats(0.0, 20.0), st.floats(0.0, 20.0)), min_size=1,
                max_size=25), _boxes, _target, st.sampled_from([0.0, RADIUS]))
def test_batched_waypoints_are_each_robots_own(points, boxes, target, margin):
    obstacles = _obstacles(boxes)
    points = [p for p in points if first_containing(obstacles, p) is None] or [(0.0, 0.0)]
    got = detour_waypoints(points, target, obstacles, WORLD, margin)
    assert got == [_reference_waypoint(p, target, obstacles, WORLD, margin) for p in points]
    assert got[0] == detour_waypoint(points[0], target, obstacles, WORLD, margin)


@settings(max_examples=100, deadline=None)
@given(st.lists(st.tuples(st.sampled_from([2.0, 3.0, 4.5]) | st.floats(0.0, 20.0),
                          st.sampled_from([2.0, 3.0, 4.5]) | st.floats(0.0, 20.0)),
                min_size=1, max_size=10),
       st.lists(st.tuples(st.sampled_from([2.0, 3.0]) | st.floats(0.0, 15.0),
                          st.sampled_from([2.0, 3.0]) | st.floats(0.0, 15.0),
                          st.sampled_from([1.0, 2.5]) | st.floats(0.2, 4.0),
                          st.sampled_from([1.0, 2.5]) | st.floats(0.2, 4.0)), max_size=6))
def test_batched_obstacle_planes_are_each_robots_loop(points, boxes):
    # Robots on an obstacle's edge or corner too (the sampled coordinates): the edge's line.
    obstacles = [Rectangle(i, x, y, x + w, y + h) for i, (x, y, w, h) in enumerate(boxes)]
    for point, planes in zip(points, obstacle_constraints_many(points, obstacles, REACH)):
        want = obstacle_constraints(point, obstacles, REACH)
        assert len(planes) == len(want)
        for got, expected in zip(planes, want):
            assert got == pytest.approx(expected, abs=1e-12)
