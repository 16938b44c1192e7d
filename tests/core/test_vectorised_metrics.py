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

"""The vectorised tests and the incremental projection against their plain definitions."""

import math

from hypothesis import example, given, settings, strategies as st
import numpy as np
from swarm_route_core.judge import metrics
from swarm_route_core.judge.metrics import min_robot_distance
from swarm_route_core.safe.cells import violated
from swarm_route_core.safe.projection import project_into_cell
from swarm_route_core.world.geometry import Rectangle, World
from swarm_route_core.world.visibility import crossings, rectangle_bounds

# Coordinates on a coarse grid, so segments often run along edges and through corners.
COORD = st.integers(0, 16).map(lambda v: v * 0.5)
POINT = st.tuples(COORD, COORD)


@st.composite
def rectangles(draw):
    x, y = draw(COORD), draw(COORD)
    return Rectangle(0, x, y, x + draw(st.integers(1, 6)) * 0.5, y + draw(st.integers(1, 6)) * 0.5)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(POINT, POINT), min_size=1, max_size=20),
       st.lists(rectangles(), min_size=1, max_size=5))
def test_crossings_equal_crossed_by(segments, obstacles):
    starts = np.array([a for a, _ in segments])
    ends = np.array([b for _, b in segments])
    table = crossings(starts, ends, rectangle_bounds(obstacles))
    assert table.tolist() == [[r.crossed_by(a, b) for r in obstacles] for a, b in segments]


def test_crossings_beyond_one_chunk_equal_crossed_by():
    # 6000 segments: more than one chunk of 4096 (visibility._CHUNK), so the second chunk's
    # answers must land on its own rows (716 of its 1904 segments cross an obstacle).
    rng = np.random.default_rng(35)
    obstacles = [Rectangle(i, 2.0 * i, 0.0, 2.0 * i + 1.0, 1.0) for i in range(5)]
    starts = np.column_stack([rng.uniform(-0.5, 10.0, 6000), rng.uniform(-1.0, 2.0, 6000)])
    ends = starts + rng.uniform(-1.5, 1.5, (6000, 2))
    table = crossings(starts, ends, rectangle_bounds(obstacles))
    expected = [[r.crossed_by(tuple(a), tuple(b)) for r in obstacles]
                for a, b in zip(starts.tolist(), ends.tolist())]
    assert table.tolist() == expected
    assert sum(map(any, expected[4096:])) == 716


def _pairwise(routes):
    best = math.inf
    for k in range(max((len(r) for r in routes), default=0)):
        here = [route[k] for route in routes if k < len(route)]
        for i, a in enumerate(here):
            for b in here[i + 1:]:
                best = min(best, math.hypot(a[0] - b[0], a[1] - b[1]))
    return best


@settings(max_examples=200, deadline=None)
@given(st.lists(st.lists(st.tuples(st.floats(0, 20), st.floats(0, 20)), max_size=6),
                min_size=1, max_size=7))
# Found by hypothesis: a gap whose square underflows ties at 0 with the point itself.
@example([[(0.0, 0.0)], [(0.0, 2.936979386394897e-213)]])
# And three at once: robots 1 and 2 coincide, robot 0 is an underflowing gap from them.
@example([[(0.0, 0.5), (0.0, 2.225073858507203e-309)], [(0.0, 0.0), (0.0, 0.0)],
          [(0.0, 1.0), (0.0, 0.0)]])
def test_min_robot_distance_equals_the_pairwise_loop(routes):
    expected = _pairwise(routes)
    assert min_robot_distance(routes) == expected
    # Both ways it measures: directly (small runs) and by a k-d tree (large ones).
    table = metrics._positions(routes)
    present = ~np.isnan(table[..., 0])
    if present.sum(axis=0).max(initial=0) >= 2:
        assert metrics._closest_directly(table) == expected
        assert metrics._closest_by_tree(table, present) == expected


def test_a_large_run_is_measured_by_the_tree_and_equals_the_pairwise_loop():
    # 60 robots over 800 iterations: 1.4 million pairs, past the direct comparison's limit.
    rng = np.random.default_rng(3)
    routes = rng.uniform(0.0, 100.0, (60, 800, 2)).tolist()
    assert 60 * 59 // 2 * 800 > metrics._DIRECT_PAIRS
    assert min_robot_distance(routes) == _pairwise(routes)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(st.floats(0, 2 * math.pi), st.floats(0.05, 1.0)), max_size=8),
       st.tuples(st.floats(-3, 3), st.floats(-3, 3)))
def test_projection_is_the_cells_nearest_point(planes, offset):
    # A cell around (5, 5) (each half-plane holds it) and a point to project.
    world = World(10.0, 10.0)
    position = (5.0, 5.0)
    cell = [(math.cos(a), math.sin(a), math.cos(a) * 5.0 + math.sin(a) * 5.0 + gap)
            for a, gap in planes]
    point = (5.0 + offset[0], 5.0 + offset[1])
    kept = project_into_cell(position, point, cell, world)
    assert not violated(kept, cell) and world.contains(kept)
    # No point of the cell on a fine ring around the result is nearer to the target point.
    distance = math.dist(kept, point)
    for k in range(72):
        for step in (1e-3, 1e-2):
            probe = (kept[0] + step * math.cos(k * math.pi / 36),
                     kept[1] + step * math.sin(k * math.pi / 36))
            if not violated(probe, cell) and world.contains(probe):
                assert math.dist(probe, point) >= distance - 1e-9
