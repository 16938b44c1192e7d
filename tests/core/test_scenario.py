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

"""Scenario loading, validation messages and seeded resolution."""

import glob
import os

import pytest
from swarm_route_core.scenario import (load_scenario, parse_scenario, PLACEMENT_TRIES, resolve,
                                       Scenario, ScenarioError)
from swarm_route_core.simulator import simulate
from swarm_route_core.world.geometry import Rectangle

SCENARIOS = os.path.join(os.path.dirname(__file__), '..', '..', 'scenarios')


def test_defaults_are_the_papers_setup():
    s = Scenario()
    assert (s.width, s.height, s.target, s.robots, s.sensor_range) == (
        20.0, 20.0, (18.0, 18.0), 9, 2.0)
    assert s.v_max == 1.0 and s.random_obstacles == (4, 2.0, 2.0)
    assert (s.inertia, s.correction_factor, s.drift_angle_deg) == (1.0, 2.0, 60.0)


def test_paper_yaml_equals_defaults():
    assert load_scenario(os.path.join(SCENARIOS, 'paper.yaml')) == Scenario()


# Every scenario shipped, the hard worlds of scenarios/hard/ included.
SHIPPED = sorted(os.path.relpath(path, SCENARIOS) for path in glob.glob(
    os.path.join(SCENARIOS, '**', '*.yaml'), recursive=True))


def test_every_shipped_scenario_is_tested():
    assert set(SHIPPED) >= {'paper.yaml', 'blocking.yaml', 'staggered.yaml', 'open.yaml',
                            'hard/clutter.yaml', 'hard/corridor.yaml', 'hard/long_wall.yaml',
                            'hard/moving.yaml', 'hard/thin_walls.yaml', 'hard/u_trap.yaml'}


@pytest.mark.parametrize('name', SHIPPED)
def test_shipped_scenarios_load_and_resolve_by_the_placement_rules(name):
    scenario = load_scenario(os.path.join(SCENARIOS, name))
    resolved = resolve(scenario)
    assert len(resolved.starts) == scenario.robots
    world = scenario.world
    at_start = resolved.obstacles_at(0)
    for x, y in resolved.starts:
        assert scenario.start_min[0] <= x <= scenario.start_max[0]
        assert scenario.start_min[1] <= y <= scenario.start_max[1]
        assert not any(rect.contains((x, y)) for rect in at_start)
    assert all(world.contains_rectangle(rect) for rect in at_start)
    assert not any(rect.contains(scenario.target) for rect in at_start)
    # Headless, the run goes and its routes stay in the world.
    record = simulate(resolved)
    assert record.iterations > 0
    assert all(world.contains(p) for route in record.routes for p in route)


def test_blocking_scenario_has_an_obstacle_on_the_straight_line():
    s = load_scenario(os.path.join(SCENARIOS, 'blocking.yaml'))
    centre = ((s.start_min[0] + s.start_max[0]) / 2, (s.start_min[1] + s.start_max[1]) / 2)
    assert any(rect.crossed_by(centre, s.target) for rect in s.obstacles)


def test_explicit_obstacles_alone_mean_no_random_ones():
    s = parse_scenario('obstacles: [{min: [5, 5], max: [7, 7]}]')
    assert s.random_obstacles[0] == 0
    assert resolve(s).obstacles == (Rectangle(0, 5.0, 5.0, 7.0, 7.0),)


def test_resolution_follows_the_papers_placement_rules():
    for seed in range(1, 30):
        resolved = resolve(Scenario(), seed)
        obstacles = resolved.obstacles
        assert len(obstacles) == 4
        for i, rect in enumerate(obstacles):
            assert (rect.max_x - rect.min_x, rect.max_y - rect.min_y) == pytest.approx((2, 2))
            assert Scenario().world.contains_rectangle(rect)
            assert rect.distance_to((18.0, 18.0)) > 1.0
            assert rect.min_x >= 2.0 or rect.min_y >= 2.0
            assert not any(rect.overlaps(other) for other in obstacles[i + 1:])
        for x, y in resolved.starts:
            assert 0.0 <= x <= 2.0 and 0.0 <= y <= 2.0


def test_same_seed_same_layout_different_seed_different_layout():
    assert resolve(Scenario(), 4) == resolve(Scenario(), 4)
    assert resolve(Scenario(), 4).obstacles != resolve(Scenario(), 5).obstacles
    # Obstacles come from their own stream: the robot count does not move them.
    assert resolve(Scenario(robots=3), 4).obstacles == resolve(Scenario(robots=12), 4).obstacles


def test_starts_avoid_an_explicit_obstacle_in_the_start_region():
    s = parse_scenario('obstacles: [{min: [0.5, 0.0], max: [2.0, 1.5]}]\nrobots: 40')
    for point in resolve(s).starts:
        assert not s.obstacles[0].contains(point)


@pytest.mark.parametrize('text, message', [
    ('world: {width: 0}', 'world.width: must be a positive number (got 0.0)'),
    ('world: {height: -3}', 'world.height: must be a positive number'),
    ('target: [25, 5]', 'target: must lie inside the world'),
    ('target: [6, 6]\nobstacles: [{min: [5, 5], max: [7, 7]}]',
     'target: lies inside obstacle 0'),
    ('obstacles: [{min: [19, 19], max: [21, 20]}]', 'obstacles[0]: lies (partly) outside'),
    ('obstacles: [{min: [5, 5], max: [5, 7]}]', 'obstacles[0]: max must exceed min'),
    ('obstacles: [{min: [5, 5]}]', 'obstacles[0]: needs both min and max'),
    ('obstacles: [{min: [5, 5], max: [7, 7], colour: red}]', 'obstacles[0].colour: unknown'),
    ('start_region: {min: [3, 3], max: [1, 1]}', 'start_region: min must not exceed max'),
    ('start_region: {min: [1, 1], max: [2, 2]}\nobstacles: [{min: [0, 0], max: [4, 4]}]',
     'start_region: lies entirely inside obstacle 0'),
    ('robots: 0', 'robots: must be at least 1 (got 0)'),
    ('robots: 2.5', 'robots: must be an integer (got 2.5)'),
    ('sensor_range: 0', 'sensor_range: must be a positive number'),
    ('sensor_range: .nan', 'sensor_range: must be a finite number'),
    ('drift: {angle_deg: 180}', 'drift.angle_deg: must lie strictly between 0 and 180'),
    ('drift: {angle_deg: 0}', 'drift.angle_deg: must lie strictly between 0 and 180'),
    ('drift: {enabled: yes please}', 'drift.enabled: must be true or false'),
    ('drift: {angel_deg: 60}', 'drift.angel_deg: unknown key; allowed: enabled, angle_deg'),
    ('robtos: 9', 'robtos: unknown key'),
    ('pso: {velocity_clamp: diagonal}', 'pso.velocity_clamp: must be one of norm, component'),
    ('pso: {correction_factor: -1}', 'pso.correction_factor: must be a number >= 0'),
    ('pso: 3', 'pso: must be a mapping'),
    ('max_iterations: 0', 'max_iterations: must be at least 1'),
    ('seed: -1', 'seed: must be 0 or more'),
    ('random_obstacles: {count: -1}', 'random_obstacles.count: must be 0 or more'),
    ('random_obstacles: {size: [0, 2]}', 'random_obstacles.size: must be two positive'),
    ('random_obstacles: {size: [2, 0]}', 'random_obstacles.size: must be two positive'),
    ('random_obstacles: {size: [30, 2]}', 'random_obstacles.size: does not fit'),
    ('target: [1, 2, 3]', 'target: must be a list of two numbers'),
    ('- 1\n- 2', 'a scenario must be a mapping'),
])
def test_validation_errors_name_source_key_and_value(text, message):
    with pytest.raises(ScenarioError) as error:
        parse_scenario(text, source='bad.yaml')
    assert str(error.value).startswith('bad.yaml: ')
    assert message in str(error.value)


def test_malformed_yaml_names_the_line():
    with pytest.raises(ScenarioError, match=r'^bad.yaml:3: malformed YAML'):
        parse_scenario('robots: 9\nseed: 1\n  bad: indentation\n', source='bad.yaml')


def test_missing_file_is_a_clear_error(tmp_path):
    path = str(tmp_path / 'nope.yaml')
    with pytest.raises(ScenarioError, match='nope.yaml: cannot read scenario file'):
        load_scenario(path)


def test_unplaceable_random_obstacles_fail_after_bounded_tries():
    with pytest.raises(ScenarioError, match=f'in {PLACEMENT_TRIES} tries'):
        resolve(parse_scenario('random_obstacles: {count: 40, size: [4, 4]}'))


def test_overrides_are_validated():
    with pytest.raises(ScenarioError, match='robots: must be at least 1'):
        Scenario().with_overrides(robots=0)
    assert Scenario().with_overrides(robots=None) == Scenario()
