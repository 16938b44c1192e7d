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

"""Episodes without ROS: the scenario a reset asks for, its text, and refusals."""

import glob
import os

import pytest
from swarm_route_core.episode import (episode_refusal, episode_scenario, parse_options,
                                      scenario_text)
from swarm_route_core.scenario import (load_scenario, parse_scenario, resolve, Scenario,
                                       ScenarioError)
from swarm_route_core.world.geometry import Rectangle
from swarm_route_core.world.moving import MovingObstacle

SCENARIOS = sorted(glob.glob(os.path.join(os.path.dirname(__file__), '..', '..', 'scenarios',
                                          '**', '*.yaml'), recursive=True))


@pytest.mark.parametrize('scenario', [
    Scenario(),
    Scenario(robots=12, seed=7, drift_angle_deg=90.0, max_iterations=80),
    Scenario(drift_enabled=False, velocity_clamp='component').with_profile('safe'),
    # Floats: the digest tells 5 from 5.0, as the YAML reader makes every length a float.
    Scenario(obstacles=(Rectangle(0, 5.0, 5.0, 7.0, 8.0), Rectangle(1, 10.0, 2.0, 11.0, 3.0)),
             random_obstacles=(2, 1.5, 1.0),
             moving_obstacles=(
                 MovingObstacle(Rectangle(0, 12.0, 12.0, 13.0, 13.0), (0.1, -0.2)),)),
])
def test_scenario_text_reads_back_equal(scenario):
    assert parse_scenario(scenario_text(scenario)) == scenario
    assert episode_scenario(scenario_text(scenario), -1).digest() == resolve(scenario).digest()


@pytest.mark.parametrize('path', SCENARIOS)
def test_every_shipped_scenario_survives_its_text(path):
    scenario = load_scenario(path)
    assert parse_scenario(scenario_text(scenario)) == scenario


def test_seed_and_options_override_the_text():
    text = scenario_text(Scenario(robots=6, seed=1))
    resolved = episode_scenario(text, 4, '{drift_angle_deg: 90, max_iterations: 60}')
    assert resolved.digest() == resolve(Scenario(robots=6, seed=4, drift_angle_deg=90.0,
                                                 max_iterations=60)).digest()
    assert episode_scenario('', -1).digest() == resolve(Scenario()).digest()
    assert episode_scenario('', 3, '{profile: safe, robots: 8}').scenario == \
        Scenario(seed=3, robots=8).with_profile('safe')
    assert episode_scenario('', 2, '{drift_enabled: false}').scenario.drift_enabled is False


@pytest.mark.parametrize('text, seed, options, message', [
    ('robots: [1', 1, '', 'malformed YAML'),
    ('- 1', 1, '', 'must be a mapping of keys'),
    ('robots: 0', 1, '', 'robots: must be at least 1'),
    ('colour: red', 1, '', 'colour: unknown key'),
    ('', -2, '', 'seed: must be 0 or more, or -1'),
    ('', 1, '{robots: nine}', 'options.robots: must be int'),
    ('', 1, '{robots: true}', 'options.robots: must be int'),
    ('', 1, '{drift_angle_deg: "90"}', 'options.drift_angle_deg: must be a number'),
    ('', 1, '{drift_enabled: 1}', 'options.drift_enabled: must be bool'),
    ('', 1, '{speed: 3}', 'options.speed: unknown key'),
    ('', 1, '[robots]', 'options: must be a mapping'),
    ('', 1, '{robots: [', 'options: malformed YAML'),
    ('', 1, '{profile: fast}', 'profile: must be one of paper, safe'),
    ('', 1, '{drift_angle_deg: 180}', 'drift.angle_deg'),
    ('random_obstacles: {count: 300}', 1, '', 'could not place obstacle'),
])
def test_a_broken_request_names_what_is_wrong(text, seed, options, message):
    with pytest.raises(ScenarioError, match='reset request') as caught:
        episode_scenario(text, seed, options)
    assert message in str(caught.value)


def test_options_are_checked_alone():
    assert parse_options('') == {} and parse_options('  ') == {}
    assert parse_options('{drift_angle_deg: 90}') == {'drift_angle_deg': 90.0}


def test_refusals_one_swarm_per_count_and_base():
    assert episode_refusal(9, 'ideal', Scenario(robots=9)) is None
    assert 'one swarm serves one robot count' in episode_refusal(9, 'ideal', Scenario(robots=8))
    external = Scenario(robots=9, base='external')
    assert 'only the stand-in world' in episode_refusal(9, 'ideal', external)
    assert 'only the stand-in world' in episode_refusal(9, 'external', Scenario(robots=9))
    assert 'one swarm serves one base' in episode_refusal(9, 'ideal',
                                                          Scenario(robots=9, base='unicycle'))


def test_a_driven_episode_must_drive_with_the_limits_the_bases_were_started_with():
    started = parse_scenario('robots: 9\nbase: unicycle').drive_limits
    same = parse_scenario('robots: 9\nbase: unicycle')
    assert episode_refusal(9, 'unicycle', same, started) is None
    faster = parse_scenario('robots: 9\nbase: unicycle\ndrive: {max_linear_speed: 0.5}')
    assert episode_refusal(9, 'unicycle', faster, started) == (
        'the episode drives with drive.max_linear_speed 0.5 (ours 0.3): the bases keep the '
        'limits they were started with; start another swarm for these')
    # Without the bases' limits (a swarm not on the stand-in) nothing is compared.
    assert episode_refusal(9, 'unicycle', faster) is None
