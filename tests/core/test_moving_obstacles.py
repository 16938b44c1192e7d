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

"""Moving obstacles: constant velocity, bouncing off the world's edges, in closed form."""

import math

from hypothesis import given, settings
from hypothesis import strategies as st
import pytest
from swarm_route_core.judge.metrics import count_crossings, count_inside
from swarm_route_core.result import result_dict
from swarm_route_core.safe.flight_plan import flight_plan, safe_until
from swarm_route_core.safe.move_checks import evasion
from swarm_route_core.scenario import (load_scenario, parse_scenario, resolve, Scenario,
                                       ScenarioError)
from swarm_route_core.sense.obstacle_map import LOOKAHEAD, ObstacleMap
from swarm_route_core.simulator import simulate
from swarm_route_core.world.geometry import Rectangle, World
from swarm_route_core.world.moving import MovingObstacle, obstacles_at, Sighting

WORLD = World(10.0, 6.0)


def test_it_travels_then_bounces_off_the_right_edge():
    box = MovingObstacle(Rectangle(7, 1.0, 2.0, 3.0, 3.0), (1.5, 0.0))   # 2 wide: x in [0, 8]
    assert box.at(0, WORLD) == Rectangle(7, 1.0, 2.0, 3.0, 3.0)
    assert box.at(4, WORLD) == Rectangle(7, 7.0, 2.0, 9.0, 3.0)
    # 1 + 1.5 * 5 = 8.5 lies 0.5 beyond the end of the span 8: reflected to 7.5, moving left.
    assert box.state_at(5, WORLD) == (Rectangle(7, 7.5, 2.0, 9.5, 3.0), (-1.5, 0.0))
    # Back at the left edge (1 + 1.5 * 10 = 16 = 2 x 8) and moving right again.
    assert box.state_at(10, WORLD) == (Rectangle(7, 0.0, 2.0, 2.0, 3.0), (1.5, 0.0))


def test_both_axes_bounce_independently():
    box = MovingObstacle(Rectangle(1, 0.5, 4.0, 1.5, 5.0), (-1.0, 0.5))   # y span [0, 5]
    rect, velocity = box.state_at(2, WORLD)
    assert (rect.min_x, rect.min_y) == (1.5, 5.0) and velocity == (1.0, 0.5)
    rect, velocity = box.state_at(3, WORLD)
    assert (rect.min_x, rect.min_y) == (2.5, 4.5) and velocity == (1.0, -0.5)


def test_a_resting_obstacle_and_a_world_filling_one_stay_put():
    still = MovingObstacle(Rectangle(2, 1.0, 1.0, 2.0, 2.0), (0.0, 0.0))
    wide = MovingObstacle(Rectangle(3, 0.0, 1.0, 10.0, 2.0), (2.0, 0.0))   # no room in x
    assert still.at(99, WORLD) == still.rect
    assert wide.state_at(7, WORLD) == (wide.rect, (0.0, 0.0))


def test_obstacles_at_lists_the_static_then_the_moving():
    static = [Rectangle(0, 4.0, 4.0, 5.0, 5.0)]
    moving = [MovingObstacle(Rectangle(1, 0.0, 0.0, 1.0, 1.0), (1.0, 0.0))]
    assert obstacles_at(static, moving, 3, WORLD) == (static[0],
                                                      Rectangle(1, 3.0, 0.0, 4.0, 1.0))
    assert obstacles_at(static, [], 3, WORLD) == tuple(static)


def test_a_non_finite_velocity_is_refused():
    with pytest.raises(ValueError, match='moving obstacle 4: non-finite velocity'):
        MovingObstacle(Rectangle(4, 0.0, 0.0, 1.0, 1.0), (float('nan'), 0.0))


@settings(max_examples=200, deadline=None)
@given(x=st.floats(0.0, 7.0), y=st.floats(0.0, 4.0), vx=st.floats(-3.0, 3.0),
       vy=st.floats(-3.0, 3.0), iteration=st.integers(0, 500))
def test_it_always_stays_inside_the_world_and_keeps_its_size(x, y, vx, vy, iteration):
    box = MovingObstacle(Rectangle(0, x, y, x + 3.0, y + 2.0), (vx, vy))
    rect, velocity = box.state_at(iteration, WORLD)
    assert WORLD.contains_rectangle(rect)
    assert rect.max_x - rect.min_x == pytest.approx(3.0)
    assert rect.max_y - rect.min_y == pytest.approx(2.0)
    assert (abs(velocity[0]), abs(velocity[1])) == (abs(vx), abs(vy))
    # One iteration on, it has moved by its speed along each axis, or less at a bounce.
    after = box.at(iteration + 1, WORLD)
    assert abs(after.min_x - rect.min_x) <= abs(vx) + 1e-9
    assert abs(after.min_y - rect.min_y) <= abs(vy) + 1e-9


# ---------------------------------------------------------------- scenarios

MOVING_YAML = """
robots: 2
obstacles:
  - {min: [8.0, 8.0], max: [10.0, 10.0]}
random_obstacles: {count: 1, size: [1.0, 1.0]}
moving_obstacles:
  - {min: [2.0, 5.0], max: [4.0, 6.0], velocity: [0.5, 0.0]}
"""


def test_moving_obstacles_load_and_are_numbered_after_the_static_ones():
    scenario = parse_scenario(MOVING_YAML)
    assert scenario.moving_obstacles == (
        MovingObstacle(Rectangle(0, 2.0, 5.0, 4.0, 6.0), (0.5, 0.0)),)
    resolved = resolve(scenario)
    assert [r.id for r in resolved.obstacles] == [0, 1]
    assert resolved.moving == (MovingObstacle(Rectangle(2, 2.0, 5.0, 4.0, 6.0), (0.5, 0.0)),)
    assert resolved.obstacles_at(4) == resolved.obstacles + (Rectangle(2, 4.0, 5.0, 6.0, 6.0),)
    assert resolved.to_dict()['moving_obstacles'] == [
        {'min': [2.0, 5.0], 'max': [4.0, 6.0], 'velocity': [0.5, 0.0]}]
    # The motion is part of the digest: robots with another velocity refuse the run.
    faster = parse_scenario(MOVING_YAML.replace('[0.5, 0.0]', '[0.6, 0.0]'))
    assert resolve(faster).digest() != resolved.digest()
    # A scenario without moving obstacles keeps its digest (no empty key is added).
    assert 'moving_obstacles' not in resolve(Scenario()).to_dict()


def test_sensing_reports_moving_obstacles_where_they_are_then():
    resolved = resolve(parse_scenario(MOVING_YAML))
    static, seen = resolved.sense((7.0, 5.5), 0)       # the box is 3 units away at 0
    assert seen == []
    static, seen = resolved.sense((7.0, 5.5), 4)       # and touching distance 1 at 4
    assert seen == [Sighting(Rectangle(2, 4.0, 5.0, 6.0, 6.0), (0.5, 0.0), 4)]
    assert [r.id for r in static] == [r.id for r in resolved.obstacles
                                      if r.distance_to((7.0, 5.5)) <= 2.0]


@pytest.mark.parametrize('text, message', [
    ('moving_obstacles: [{min: [1, 1], max: [2, 2]}]',
     r'moving_obstacles\[0\]: needs a velocity \[vx, vy\]'),
    ('moving_obstacles: [{min: [1, 1], max: [2, 2], velocity: [3.0, 0]}]',
     r'moving_obstacles\[0\].velocity: must not exceed the sensor range per iteration'),
    ('moving_obstacles: [{min: [1, 1], max: [2, 2], velocity: [0, 3.0]}]',
     r'moving_obstacles\[0\].velocity: must not exceed the sensor range per iteration'),
    ('moving_obstacles: [{min: [19, 1], max: [21, 2], velocity: [1, 0]}]',
     r'moving_obstacles\[0\]: lies \(partly\) outside the world'),
    ('moving_obstacles: [{min: [17, 17], max: [19, 19], velocity: [1, 0]}]',
     'target: lies inside moving obstacle 0 at iteration 0'),
    ('moving_obstacles: [{min: [1, 1], max: [2, 2], velocity: [1, 0], spin: 3}]',
     r'moving_obstacles\[0\].spin: unknown key; allowed: min, max, velocity'),
    ('moving_obstacles: [{min: [1, 1], max: [2, 2], velocity: one}]',
     r'moving_obstacles\[0\].velocity: must be a list of two numbers'),
    ('moving_obstacles: {min: [1, 1]}', 'moving_obstacles: must be a list of'),
])
def test_bad_moving_obstacles_are_refused_in_one_line(text, message):
    with pytest.raises(ScenarioError, match=message):
        parse_scenario(text, source='bad.yaml')


# ---------------------------------------------------------------- knowledge

def test_a_newer_sighting_replaces_an_older_one_and_prediction_is_exact():
    known = ObstacleMap()
    static = Rectangle(0, 8.0, 8.0, 9.0, 9.0)
    first = Sighting(Rectangle(1, 1.0, 1.0, 2.0, 2.0), (0.5, 0.0), 3)
    later = Sighting(Rectangle(1, 2.0, 1.0, 3.0, 2.0), (0.5, 0.0), 5)
    assert known.learn([static], [later]) == ([static], [later])
    assert known.see([first]) == []                 # older: ignored
    assert known.see([later]) == []                 # the same again: no news
    assert known.known == [static, later.rect]      # by id, the moving one as last seen
    world = World(20.0, 20.0)
    assert known.believed(6, world, predict=False) == [static, later.rect]
    # Predicted: where it will be at the step's end (6), and the LOOKAHEAD iterations after.
    assert known.believed(6, world, predict=True) == [static, Rectangle(1, 2.5, 1.0, 3.5, 2.0)]
    assert known.ahead(6, world, predict=False) == []
    assert known.ahead(6, world, predict=True) == [
        [Rectangle(1, 2.5 + 0.5 * k, 1.0, 3.5 + 0.5 * k, 2.0)] for k in range(1, LOOKAHEAD + 1)]
    assert known.sightings == [later] and len(known) == 2


def test_violations_count_against_where_moving_obstacles_really_are():
    resolved = resolve(parse_scenario(MOVING_YAML))
    # A robot standing at (5, 5.5) from iteration 0: the box (x from 2 + 0.5 k) covers it
    # strictly at iterations 3 to 5 (x in (1, 3) and beyond until min_x reaches 5).
    routes = [[(5.0, 5.5)] * 8]
    inside = [k for k in range(8) if any(r.contains((5.0, 5.5))
                                         for r in resolved.obstacles_at(k))]
    assert inside == [3, 4, 5]
    assert count_inside(routes, resolved.obstacles_at) == 3
    assert count_inside(routes, resolved.obstacles) == 0       # the static truth alone
    # Stepping from (5, 4) to (5, 7) at step 4 passes through the box where it is then.
    assert count_crossings([[(5.0, 4.0)] * 4 + [(5.0, 7.0)]], resolved.obstacles_at) == 1


def test_safe_robots_never_end_inside_a_moving_obstacle():
    # The paper's robots, who take a moving obstacle where it was seen, are run over; the
    # safe profile's, who predict it and step out of its way, never end inside one.
    base = load_scenario('scenarios/hard/moving.yaml')
    paper_inside = safe_inside = 0
    for seed in range(1, 11):
        for profile in ('paper', 'safe'):
            result = result_dict(simulate(resolve(base.with_overrides(
                robots=9, seed=seed, max_iterations=200).with_profile(profile))))
            inside = result['violations']['inside_obstacle']
            if profile == 'paper':
                paper_inside += inside
            else:
                safe_inside += inside
                assert result['complete']
                assert result['violations']['min_robot_distance'] >= 0.3 - 1e-9
                assert max(robot['max_step'] for robot in result['robots']) <= 1.0 + 1e-9
    assert paper_inside > 0
    assert safe_inside == 0


def test_evasion_steps_out_of_an_obstacle_that_came_onto_the_robot():
    world = World(20.0, 20.0)
    box = Rectangle(0, 4.0, 4.0, 6.0, 6.0)
    # Nearest edge first: from (4.3, 5.0) the way out is 0.3 to the left.
    out = evasion((4.3, 5.0), [box], world, 1.0)
    assert out[0] < 4.0 and abs(out[0] - 4.0) < 1e-6 and out[1] == 5.0
    # A way blocked by another obstacle is not taken: then the bottom edge (0.4 away).
    wall = Rectangle(1, 3.0, 4.0, 4.0, 5.5)
    out = evasion((4.3, 4.4), [box, wall], world, 1.0)
    assert out[0] == 4.3 and out[1] < 4.0
    # Deep inside, it gets as far out as one step goes; outside every obstacle, None.
    deep = Rectangle(2, 0.0, 10.0, 20.0, 13.0)
    assert evasion((10.0, 11.6), [deep], world, 1.0) == pytest.approx((10.0, 12.6))   # up: 1.4
    assert evasion((1.0, 1.0), [box], world, 1.0) is None


def test_evasion_keeps_to_the_cell_when_a_way_out_ends_there():
    world = World(20.0, 20.0)
    box = Rectangle(0, 4.0, 4.0, 6.0, 6.0)
    # From (4.3, 4.6) the left way out is 0.3 and the bottom one 0.6. A peer's cell boundary
    # x >= 4.25 (the half-plane -x + 4.25 <= 0) forbids the left one: the bottom one is taken.
    out = evasion((4.3, 4.6), [box], world, 1.0, [(-1.0, 0.0, -4.25)])
    assert out[0] == pytest.approx(4.3) and out[1] < 4.0
    out = evasion((4.3, 4.6), [box], world, 1.0)                  # no peers: left
    assert out[0] < 4.0 and out[1] == 4.6


def test_evasion_never_crosses_the_body_of_an_obstacle_it_is_only_near():
    # A thin estimate (y 5.0-5.2) grown by the robot radius 0.15; the robot at y 4.86 is in
    # that margin, not in the estimate. Below, another grown obstacle closes its own side.
    # The nearest way out, up across the estimate to y 5.35, leads through the obstacle
    # (unseen-world corridor 5 with noisy scans did so, 44 positions inside): never taken.
    world = World(20.0, 20.0)
    thin = Rectangle(0, 0.0, 5.0, 10.0, 5.2).inflated(0.15)
    below = Rectangle(1, 0.0, 4.3, 10.0, 4.7).inflated(0.15)
    out = evasion((5.0, 4.86), [thin, below], world, 1.0, radius=0.15)
    assert out is not None and out[1] == pytest.approx(4.86) and out[0] > 5.0
    assert not Rectangle(0, 0.0, 5.0, 10.0, 5.2).crossed_by((5.0, 4.86), out)
    # Without the radius the grown boxes are taken as the obstacles: up is the nearest.
    assert evasion((5.0, 4.86), [thin, below], world, 1.0)[1] > 5.2
    # Walled in on its side too, it still never crosses a body: at worst it stays in the
    # margins, outside every obstacle.
    bodies = [Rectangle(0, 0.0, 5.0, 10.0, 5.2), Rectangle(1, 0.0, 4.3, 10.0, 4.7),
              Rectangle(2, 5.65, 4.15, 5.85, 4.85), Rectangle(3, 4.15, 4.15, 4.35, 4.85)]
    out = evasion((5.0, 4.86), [body.inflated(0.15) for body in bodies], world, 1.0,
                  radius=0.15)
    assert out is None or not any(body.crossed_by((5.0, 4.86), out) or body.contains(out)
                                  for body in bodies)


def test_a_file_of_robots_in_an_obstacles_way_flees_from_its_front():
    # Three robots 0.3 apart in a file, an obstacle (grown) below y = 5.1 holding them all:
    # the front one steps out first, the others follow into the room it leaves. The plan
    # is the same whatever order the positions come in, and every end keeps two radii.
    world = World(20.0, 20.0)
    file = [(5.0, 5.0), (5.0, 4.7), (5.0, 4.4)]
    aside = (8.0, 8.0)                                    # in no obstacle's way: not planned
    layers = ((Rectangle(0, 3.0, 3.0, 7.0, 5.1),),)
    plan = flight_plan(file + [aside], layers, world, 1.0, 0.15)
    assert flight_plan([aside] + file[::-1], layers, world, 1.0, 0.15) == plan
    assert sorted(plan) == sorted(file)
    assert plan[(5.0, 5.0)] == pytest.approx((5.0, 5.1))   # straight across the edge
    for start, end in plan.items():
        assert math.dist(start, end) <= 1.0
        assert safe_until(end, layers) == len(layers)     # out of the obstacle's way
    ends = list(plan.values()) + [aside]
    assert min(math.dist(a, b) for i, a in enumerate(ends) for b in ends[i + 1:]) >= 0.3


# Random worlds (3 static 2 x 2 obstacles and these moving ones, as
# tools/measure_moving.py draws them, rounded) where an obstacle sweeps over packed robots:
# before the flight plan a robot getting out of its way left its cell, and two robots came
# 0.10 and 0.02 units close.
SWEPT_CROWDS = [
    (6, 1, [((7.6, 5.0, 8.6, 6.3), (0.54, -0.28)), ((6.8, 10.0, 8.4, 11.2), (-0.1, -0.49)),
            ((11.0, 15.0, 12.6, 16.5), (0.23, -0.58)), ((5.8, 5.6, 7.9, 8.0), (0.31, -0.05))]),
    (9, 2, [((9.1, 4.1, 10.6, 6.1), (-0.58, 0.13)), ((9.9, 13.8, 11.7, 15.7), (0.5, -0.37)),
            ((10.4, 10.8, 12.8, 13.0), (0.06, 0.5)), ((13.3, 4.6, 14.7, 6.5), (0.14, -0.12))]),
]


@pytest.mark.parametrize('robots, seed, moving', SWEPT_CROWDS)
def test_robots_under_a_sweeping_obstacle_keep_two_radii_apart(robots, seed, moving):
    boxes = tuple(MovingObstacle(Rectangle(i, *bounds), velocity)
                  for i, (bounds, velocity) in enumerate(moving))
    scenario = Scenario(robots=robots, seed=seed, random_obstacles=(3, 2.0, 2.0),
                        moving_obstacles=boxes, max_iterations=300).with_profile('safe')
    result = result_dict(simulate(resolve(scenario)))
    assert result['complete']
    assert result['violations']['min_robot_distance'] >= 0.3 - 1e-9
    assert result['violations']['inside_obstacle'] == 0
    assert result['violations']['segment_crossings'] == 0
    assert max(robot['max_step'] for robot in result['robots']) <= 1.0 + 1e-9
