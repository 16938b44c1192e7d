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
Every metric a result reports, checked against a brute-force reference written here.

The references share nothing with ``metrics`` but the documented rules: every pair of robots
at every iteration; every segment sampled densely against every obstacle where it is when
the step ends (moving obstacles advanced one iteration at a time, bouncing off the world's
edges, not by the closed form of ``moving``); shortest routes by networkx over a graph whose
legs are checked by sampling. On the quarter-unit lattice the sampling is exact (see
:func:`samples`), so there the references must equal the metrics; on the real, floating-point
routes of simulated runs a sampled crossing must be one the metric counts.
"""

import math

from hypothesis import event, given, settings
from hypothesis import strategies as st
import networkx as nx
import numpy as np
import pytest
from swarm_route_core.judge.metrics import (count_crossings, count_inside, count_moving_contacts,
                                            longest_step, lower_bound_iterations,
                                            min_robot_distance, path_length,
                                            shortest_route_length, step_times)
from swarm_route_core.method.particle import Avoidance
from swarm_route_core.result import result_dict
from swarm_route_core.scenario import resolve, Scenario, ScenarioError
from swarm_route_core.simulator import simulate
from swarm_route_core.world.geometry import Rectangle, World
from swarm_route_core.world.moving import MovingObstacle
from swarm_route_core.world.swept import meets

# Lattice points per unit: every coordinate, size and velocity of the lattice worlds is a
# multiple of 1 / QUARTER, so all the sampling arithmetic below is exact in floating point.
QUARTER = 4
SIDE = 10 * QUARTER                       # a 10 x 10 world: crowded enough to cross often
WORLD = World(SIDE / QUARTER, SIDE / QUARTER)


# ---------------------------------------------------------------- the references

def frames_by_stepping(static, moving, world, iterations):
    """
    Return every obstacle at iterations ``0..iterations``, the moving ones stepped.

    Each moving obstacle's lower-left corner advances by its velocity once per iteration and
    is mirrored back whenever it leaves ``[0, world size - obstacle size]``, its velocity
    reversed (the documented bounce), one step at a time.
    """
    state = [[m.rect.min_x, m.rect.min_y, m.velocity[0], m.velocity[1]] for m in moving]
    spans = [(world.width - (m.rect.max_x - m.rect.min_x),
              world.height - (m.rect.max_y - m.rect.min_y)) for m in moving]
    frames = []
    for _ in range(iterations + 1):
        frames.append(list(static) + [
            Rectangle(m.rect.id, x, y, x + m.rect.max_x - m.rect.min_x,
                      y + m.rect.max_y - m.rect.min_y)
            for m, (x, y, _, _) in zip(moving, state)])
        for entry, span in zip(state, spans):
            for axis in (0, 1):
                if span[axis] <= 0.0:
                    continue
                entry[axis] += entry[axis + 2]
                while not 0.0 <= entry[axis] <= span[axis]:
                    entry[axis] = (2.0 * span[axis] - entry[axis] if entry[axis] > span[axis]
                                   else -entry[axis])
                    entry[axis + 2] = -entry[axis + 2]
    return frames


def strictly_inside(xs, ys, rect):
    """Return which of the points ``(xs, ys)`` lie in the open rectangle (numpy arrays)."""
    return (rect.min_x < xs) & (xs < rect.max_x) & (rect.min_y < ys) & (ys < rect.max_y)


def samples(a, b):
    """
    Return the number of equal parts a lattice segment is sampled in.

    On the lattice the stretch of a segment inside an open rectangle is an interval of the
    segment's parameter with ends ``p / dx`` or ``q / dy`` (``dx``, ``dy`` the segment's
    extent in lattice steps), so a nonempty one is at least ``1 / D**2`` long,
    ``D = max(|dx|, |dy|)``. Sampling at ``n >= 2 D**2`` parts puts a sample strictly inside
    it; ``n`` a power of two keeps every sample exact.
    """
    extent = max(abs(b[0] - a[0]), abs(b[1] - a[1])) * QUARTER
    return 1 << max(1, math.ceil(math.log2(2 * max(extent, 1.0) ** 2)))


def segment_enters(a, b, rects, parts=None):
    """Return True if a sample of the segment ``a``-``b`` lies strictly inside a rectangle."""
    # Only rectangles whose interior meets the segment's bounding box can hold a sample.
    rects = [r for r in rects if r.min_x < max(a[0], b[0]) and min(a[0], b[0]) < r.max_x
             and r.min_y < max(a[1], b[1]) and min(a[1], b[1]) < r.max_y]
    if not rects:
        return False
    parts = parts or samples(a, b)
    t = np.arange(parts + 1) / parts
    xs, ys = a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])
    return any(strictly_inside(xs, ys, rect).any() for rect in rects)


def crossings_by_sampling(routes, frames, parts=None):
    """Count the steps (segment ``k - 1`` to ``k``) that enter an obstacle as it is at ``k``."""
    return sum(1 for route in routes for k in range(1, len(route))
               if segment_enters(route[k - 1], route[k], frames[k], parts))


def contacts_by_sampling(routes, moving, world, radius, parts=64, depth=1e-6):
    """
    Return the steps ``(robot, k)`` in which a sample of the robot lies in a moving obstacle.

    Robot and obstacles are taken together at ``parts`` times per step: the robot on its
    segment, the obstacles stepped ``1 / parts`` of their velocity at a time (exact for a
    power of two), each grown by ``radius``; a sample counts if it is ``depth`` inside.
    """
    slow = [MovingObstacle(m.rect, (m.velocity[0] / parts, m.velocity[1] / parts))
            for m in moving]
    frames = frames_by_stepping([], slow, world, (max(map(len, routes)) - 1) * parts)
    t = np.arange(parts + 1) / parts
    found = set()
    for robot, route in enumerate(routes):
        for k in range(1, len(route)):
            (ax, ay), (bx, by) = route[k - 1], route[k]
            xs, ys = ax + t * (bx - ax), ay + t * (by - ay)
            for j in range(parts + 1):
                if any(r.min_x - radius + depth < xs[j] < r.max_x + radius - depth
                       and r.min_y - radius + depth < ys[j] < r.max_y + radius - depth
                       for r in frames[(k - 1) * parts + j]):
                    found.add((robot, k))
                    break
    return found


def inside_by_brute_force(routes, frames):
    """Count the positions ``route[k]`` strictly inside an obstacle as it is at ``k``."""
    return sum(1 for route in routes for k, (x, y) in enumerate(route)
               if any(r.min_x < x < r.max_x and r.min_y < y < r.max_y for r in frames[k]))


def min_distance_by_brute_force(routes):
    """Return the smallest distance of any two robots at any iteration both have (numpy)."""
    best = math.inf
    for k in range(max(len(route) for route in routes)):
        here = np.array([route[k] for route in routes if k < len(route)])
        if len(here) < 2:
            continue
        gaps = np.hypot(*(here[:, None, :] - here[None, :, :]).transpose(2, 0, 1))
        best = min(best, float(gaps[~np.eye(len(here), dtype=bool)].min()))
    return best


def lower_bound_by_counting(starts, target, radius, v_max):
    """
    Return the fewest steps of ``v_max`` that bring every start to the disk, counted up.

    A start already in the disk needs none; a distance within 1e-12 steps of a whole number
    of steps needs that number (the bound forgives rounding of that size).
    """
    steps = 0
    while any((math.dist(s, target) - radius) / v_max - 1e-12 > steps for s in starts):
        steps += 1
    return steps


def shortest_by_networkx(start, target, obstacles):
    """
    Return the shortest obstacle-free route's length, networkx over a sampled visibility graph.

    The free space's shortest routes bend only at obstacle corners not inside another
    obstacle; a leg is free if no sample of it lies strictly inside an obstacle.
    """
    nodes = [start, target] + [
        c for rect in obstacles for c in rect.corners
        if not any(o.min_x < c[0] < o.max_x and o.min_y < c[1] < o.max_y for o in obstacles)]
    graph = nx.Graph()
    graph.add_nodes_from(range(len(nodes)))
    for i, a in enumerate(nodes):
        for j in range(i + 1, len(nodes)):
            if not segment_enters(a, nodes[j], obstacles):
                graph.add_edge(i, j, weight=math.dist(a, nodes[j]))
    try:
        return nx.dijkstra_path_length(graph, 0, 1)
    except nx.NetworkXNoPath:
        return math.inf


# ---------------------------------------------------------------- lattice strategies

def _lattice(low, high):
    return st.integers(low, high).map(lambda n: n / QUARTER)


@st.composite
def lattice_routes(draw, robots=(3, 30), steps=10):
    """Draw 3-30 routes of 1-11 positions (robots dropped midway end early) on the lattice."""
    routes = []
    for _ in range(draw(st.integers(*robots))):
        x, y = draw(st.integers(0, SIDE)), draw(st.integers(0, SIDE))
        route = [(x / QUARTER, y / QUARTER)]
        for _ in range(draw(st.integers(0, steps))):
            # Mostly steps of up to 2 units; now and then a jump across the world.
            reach = draw(st.sampled_from((QUARTER, 2 * QUARTER, SIDE)))
            x = min(max(x + draw(st.integers(-reach, reach)), 0), SIDE)
            y = min(max(y + draw(st.integers(-reach, reach)), 0), SIDE)
            route.append((x / QUARTER, y / QUARTER))
        routes.append(route)
    return routes


@st.composite
def lattice_rectangle(draw, rect_id):
    """Draw a rectangle of the lattice inside the world, 0.25 to 4 units a side."""
    width, height = draw(st.integers(1, 16)), draw(st.integers(1, 16))
    x, y = draw(st.integers(0, SIDE - width)), draw(st.integers(0, SIDE - height))
    return Rectangle(rect_id, x / QUARTER, y / QUARTER, (x + width) / QUARTER,
                     (y + height) / QUARTER)


@st.composite
def lattice_obstacles(draw, static=(0, 6), moving=(0, 3)):
    """Draw static rectangles and moving ones (velocities up to 2 units an axis)."""
    count = draw(st.integers(*static))
    rects = [draw(lattice_rectangle(i)) for i in range(count)]
    movers = [MovingObstacle(draw(lattice_rectangle(count + i)),
                             (draw(_lattice(-8, 8)), draw(_lattice(-8, 8))))
              for i in range(draw(st.integers(*moving)))]
    return rects, movers


# ---------------------------------------------------------------- properties on the lattice

@settings(max_examples=150, deadline=None)
@given(lattice_routes(), lattice_obstacles())
def test_violations_equal_the_brute_force_on_the_lattice(routes, obstacles):
    static, moving = obstacles
    iterations = max(len(route) for route in routes) - 1
    frames = frames_by_stepping(static, moving, WORLD, iterations)

    def at(k):
        return list(static) + [m.at(k, WORLD) for m in moving]

    # The closed form of the moving obstacles is where stepping them puts them.
    assert [at(k) for k in range(iterations + 1)] == frames
    assert count_inside(routes, at) == inside_by_brute_force(routes, frames)
    crossings = count_crossings(routes, at)
    event(f'crossings: {min(crossings, 3)}')
    assert crossings == crossings_by_sampling(routes, frames)
    assert math.isclose(min_robot_distance(routes), min_distance_by_brute_force(routes),
                        rel_tol=1e-15)


@settings(max_examples=150, deadline=None)
@given(lattice_routes(robots=(1, 6)), st.lists(lattice_rectangle(0), max_size=6))
def test_static_violations_and_path_metrics_equal_the_brute_force(routes, static):
    frames = frames_by_stepping(static, [], WORLD, max(len(route) for route in routes))
    assert count_inside(routes, static) == inside_by_brute_force(routes, frames)
    assert count_crossings(routes, static) == crossings_by_sampling(routes, frames)
    for route in routes:
        moves = np.hypot(*np.diff(np.array(route), axis=0).T) if len(route) > 1 else [0.0]
        assert math.isclose(path_length(route), float(np.sum(moves)), abs_tol=1e-12)
        assert math.isclose(longest_step(route), float(np.max(moves)), abs_tol=1e-12)


@settings(max_examples=60, deadline=None)
@given(lattice_routes(robots=(2, 2), steps=0), st.lists(lattice_rectangle(0), max_size=5))
def test_shortest_route_equals_networkx_over_a_sampled_visibility_graph(ends, obstacles):
    (start,), (target,) = ends
    obstacles = [Rectangle(i, r.min_x, r.min_y, r.max_x, r.max_y)
                 for i, r in enumerate(obstacles)]
    expected = shortest_by_networkx(start, target, obstacles)
    found = shortest_route_length(start, target, obstacles)
    assert found == expected or math.isclose(found, expected, rel_tol=1e-12)


@settings(max_examples=100, deadline=None)
@given(st.lists(st.tuples(st.floats(0.0, 20.0), st.floats(0.0, 20.0)), min_size=1,
                max_size=30),
       st.tuples(st.floats(0.0, 20.0), st.floats(0.0, 20.0)), st.floats(0.0, 3.0),
       st.floats(0.1, 3.0))
def test_lower_bound_is_the_fewest_straight_steps(starts, target, radius, v_max):
    assert lower_bound_iterations(starts, target, radius, v_max) == lower_bound_by_counting(
        starts, target, radius, v_max)


# ---------------------------------------------------------------- properties on real runs

_moving = st.lists(st.tuples(st.floats(3.0, 16.0), st.floats(3.0, 16.0), st.floats(0.5, 3.0),
                             st.floats(0.5, 3.0), st.floats(-1.5, 1.5), st.floats(-1.5, 1.5)),
                   max_size=3)


# The paper's method with 3-30 robots; the safe profile (whose step costs more) with 3-8.
_swarms = st.one_of(st.tuples(st.just('paper'), st.integers(3, 30)),
                    st.tuples(st.just('safe'), st.integers(3, 8)))


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**31 - 1), _swarms, st.integers(0, 8), _moving)
def test_a_simulated_runs_violations_equal_the_brute_force(seed, swarm, count, moving):
    profile, robots = swarm
    movers = tuple(MovingObstacle(Rectangle(i, x, y, x + w, y + h), (vx, vy))
                   for i, (x, y, w, h, vx, vy) in enumerate(moving))
    try:
        resolved = resolve(Scenario(
            seed=seed, robots=robots, random_obstacles=(count, 2.0, 2.0),
            moving_obstacles=movers, max_iterations=40).with_profile(profile))
    except ScenarioError:
        return   # no room for that many obstacles, or a mover on the target: nothing to run
    record = simulate(resolved)
    routes = record.routes
    frames = [resolved.obstacles_at(k) for k in range(record.iterations + 1)]
    violations = result_dict(record)['violations']
    assert violations['inside_obstacle'] == inside_by_brute_force(routes, frames)
    assert math.isclose(violations['min_robot_distance'], min_distance_by_brute_force(routes),
                        rel_tol=1e-12, abs_tol=1e-15)
    # Step by step, against the obstacles where they are when the step ends: off the lattice
    # a sample inside is a crossing for sure; a crossing no sample saw must be a barely
    # clipped corner that sampling 1024 times finer finds.
    counted = 0
    for route in routes:
        for k in range(1, len(route)):
            step = [route[k - 1], route[k]]
            crossed = count_crossings([step], frames[k]) == 1
            counted += crossed
            if segment_enters(*step, frames[k], parts=4096):
                assert crossed, (step, k)
            elif crossed:
                assert segment_enters(*step, frames[k], parts=4096 * 1024), (step, k)
    assert violations['segment_crossings'] == counted
    # In continuous time: each step by the exact test, one robot, step and obstacle at a
    # time; every step a sample finds inside is one of them.
    radius, world = resolved.scenario.robot_radius, resolved.scenario.world
    met = {(robot, k) for robot, route in enumerate(routes) for k in range(1, len(route))
           if any(meets(route[k - 1], route[k], m.knots(k - 1, k, world), radius)
                  for m in resolved.moving)}
    assert violations['moving_contacts'] == len(met)
    assert contacts_by_sampling(routes, resolved.moving, world, radius) <= met
    inside = min(violations['inside_obstacle'], 3)
    event(f'{profile}, crossings: {min(counted, 3)}, inside: {inside}, '
          f'moving contacts: {min(len(met), 3)}')


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(3, 30))
def test_a_results_robot_fields_follow_from_its_route(seed, robots):
    resolved = resolve(Scenario(seed=seed, robots=robots, max_iterations=60))
    record = simulate(resolved)
    result = result_dict(record)
    scenario = resolved.scenario
    # The paper's completion distance for point robots: half the sensor range of 2 units.
    radius = 1.0
    for robot, route, steps in zip(result['robots'], record.routes, record.avoidance):
        assert robot['reached'] == (math.dist(route[-1], (18.0, 18.0)) <= radius)
        assert robot['drift_steps'] == [k for k in range(1, len(route))
                                        if steps[k - 1] == Avoidance.DRIFT]
        assert robot['drifts'] == len(robot['drift_steps'])
        assert robot['blocked'] == sum(1 for k in range(1, len(route))
                                       if steps[k - 1] == Avoidance.BLOCKED)
        # A blocked step stays put; a drift moves.
        assert all(route[k] == route[k - 1] for k in range(1, len(route))
                   if steps[k - 1] == Avoidance.BLOCKED)
    assert result['optimal_path_length'] == [
        shortest_route_length(start, scenario.target, resolved.obstacles)
        for start in resolved.starts]


# ---------------------------------------------------------------- worked by hand

def test_the_closest_pair_need_not_be_neighbouring_ids():
    # Robot 0 and robot 2 stand 0.5 apart at iteration 1; every other pair is 5 or more
    # apart at every iteration, and robot 1 is dropped after iteration 1.
    routes = [[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0)],
              [(5.0, 0.0), (6.0, 0.0)],
              [(0.0, 5.0), (1.0, 1.5), (2.0, 8.0)]]
    assert min_robot_distance(routes) == 0.5


def test_a_step_crossing_a_moving_obstacle_counts_where_the_obstacle_is_when_it_ends():
    # A 2 x 2 box at x in [0, 2] at iteration 0 moves 2 units right per iteration: at
    # iteration 1 it covers x in [2, 4], y in [4, 6].
    box = MovingObstacle(Rectangle(0, 0.0, 4.0, 2.0, 6.0), (2.0, 0.0))
    world = World(20.0, 20.0)

    def at(k):
        return [box.at(k, world)]

    # Step 1 up the line x = 3 passes through the box where it is at iteration 1 ...
    assert count_crossings([[(3.0, 3.0), (3.0, 7.0)]], at) == 1
    # ... and the same step up x = 1 passed where the box was at iteration 0, not at 1.
    assert count_crossings([[(1.0, 3.0), (1.0, 7.0)]], at) == 0
    # Positions count against the box of their own iteration too: (1, 5) is inside it at
    # iteration 0 only, (3, 5) at iteration 1 only.
    assert count_inside([[(1.0, 5.0), (3.0, 5.0)]], at) == 2
    assert count_inside([[(3.0, 5.0), (1.0, 5.0)]], at) == 0


def test_a_step_meets_a_moving_obstacle_on_the_way_in_continuous_time():
    # The box of the test above: during step 1 it covers x in [2 s, 2 + 2 s] at fraction s.
    box = MovingObstacle(Rectangle(0, 0.0, 4.0, 2.0, 6.0), (2.0, 0.0))
    world = World(20.0, 20.0)
    # Up x = 1 the robot is in y in (4, 6) for s in (0.25, 0.75), the box holds x = 1 for
    # s < 0.5: they meet, though the box has left when the step ends.
    assert count_moving_contacts([[(1.0, 3.0), (1.0, 7.0)]], [box], world) == 1
    assert count_crossings([[(1.0, 3.0), (1.0, 7.0)]], lambda k: [box.at(k, world)]) == 0
    # Up x = 3 they meet for s in (0.5, 0.75); up x = 5 the box comes too late.
    assert count_moving_contacts([[(3.0, 3.0), (3.0, 7.0)]], [box], world) == 1
    assert count_moving_contacts([[(5.0, 3.0), (5.0, 7.0)]], [box], world) == 0
    # Up x = 4.7 the box's right edge (2 + 2 s, grown by the radius) must pass 4.7: never
    # for a point (s > 1.35) or a disc of 0.5 (s > 1.1); for a disc of 1 from s = 0.85.
    assert count_moving_contacts([[(4.7, 3.0), (4.7, 7.0)]], [box], world, 0.5) == 0
    assert count_moving_contacts([[(4.7, 3.0), (4.7, 7.0)]], [box], world, 1.0) == 1
    # A step counts once, however many obstacles or pieces it meets; steps count apart.
    twin = MovingObstacle(Rectangle(1, 0.0, 4.0, 2.0, 6.0), (2.0, 0.0))
    assert count_moving_contacts([[(1.0, 3.0), (1.0, 7.0), (1.0, 7.0)]], [box, twin],
                                 world) == 1
    assert count_moving_contacts([[(1.0, 3.0), (1.0, 7.0)], [(3.0, 3.0), (3.0, 7.0)]],
                                 [box, twin], world) == 2


def test_driven_samples_are_spread_evenly_over_their_step():
    assert step_times([0, 1, 1, 1, 1, 2, 2, 3]) == [0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0]
    box = MovingObstacle(Rectangle(0, 0.0, 4.0, 2.0, 6.0), (2.0, 0.0))
    # The step up x = 1 driven in two samples meets the box in its first half.
    route = [[(1.0, 3.0), (1.0, 5.0), (1.0, 7.0)]]
    assert count_moving_contacts(route, [box], World(20.0, 20.0), 0.0, [0.0, 0.5, 1.0]) == 1
    with pytest.raises(ValueError, match='times must increase'):
        count_moving_contacts(route, [box], World(20.0, 20.0), 0.0, [0.0, 1.0, 1.0])


def test_grazing_a_corner_or_running_along_an_edge_is_no_crossing():
    square = [Rectangle(0, 2.0, 2.0, 4.0, 4.0)]
    assert count_crossings([[(0.0, 4.0), (4.0, 0.0)]], square) == 0      # touches (2, 2)
    assert count_crossings([[(0.0, 4.0), (6.0, 4.0)]], square) == 0      # along the top
    assert count_crossings([[(1.0, 3.0), (3.0, 5.0)]], square) == 0      # touches (2, 4)
    # The other diagonal runs from corner (2, 4) to corner (4, 2) through the inside.
    assert count_crossings([[(0.0, 6.0), (6.0, 0.0)], [(1.0, 3.0), (3.0, 5.0)]],
                           square) == 1


def test_the_shortest_route_round_one_square_by_hand():
    # From (1, 3) to (5, 3) past [2, 4] x [2, 4]: up to (2, 4), along the top to (4, 4), down:
    # sqrt(2) + 2 + sqrt(2).
    square = [Rectangle(0, 2.0, 2.0, 4.0, 4.0)]
    assert math.isclose(shortest_route_length((1.0, 3.0), (5.0, 3.0), square),
                        2.0 + 2.0 * math.sqrt(2.0))


def test_the_references_see_what_they_should():
    # The brute-force helpers on the fixtures above, so a reference that saw nothing would
    # not pass the properties unnoticed.
    square = [Rectangle(0, 2.0, 2.0, 4.0, 4.0)]
    assert crossings_by_sampling([[(0.0, 6.0), (6.0, 0.0)]], [square, square]) == 1
    assert crossings_by_sampling([[(1.0, 3.0), (3.0, 5.0)]], [square, square]) == 0
    assert inside_by_brute_force([[(3.0, 3.0), (2.0, 3.0)]], [square, square]) == 1
    assert min_distance_by_brute_force([[(0.0, 0.0)], [(5.0, 0.0)], [(0.0, 0.5)]]) == 0.5
    assert math.isclose(shortest_by_networkx((1.0, 3.0), (5.0, 3.0), square),
                        2.0 + 2.0 * math.sqrt(2.0))
    box = MovingObstacle(Rectangle(0, 7.0, 0.0, 9.0, 1.0), (1.5, 0.0))
    # In the 10-wide world the box's left edge travels in [0, 8]: 7, 8.5 -> 7.5, 6, 4.5.
    assert [f[0].min_x for f in frames_by_stepping([], [box], WORLD, 4)] == [
        7.0, 7.5, 6.0, 4.5, 3.0]
    assert lower_bound_by_counting([(0.0, 0.0)], (3.0, 4.0), 1.0, 1.0) == 4
