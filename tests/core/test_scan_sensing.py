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

"""Sensing by scans in a scenario and a headless run: keys, refusals, the run, its JSON."""

from pathlib import Path

import pytest
from swarm_route_core.result import result_dict
from swarm_route_core.scenario import (load_scenario, parse_scenario, resolve, Scenario,
                                       scenario_from_dict, scenario_to_dict, ScenarioError)
from swarm_route_core.sense.perception import ESTIMATE_ID_BLOCK
from swarm_route_core.simulator import simulate
from swarm_route_core.world.raycast import Sensor
from swarm_route_tools.cli import build_parser, scenario_from_arguments

SCAN_YAML = """
sensing: scan
sensor: {beams: 180, fov_deg: 270.0, noise_sigma: 0.01, dropout: 0.02}
sensor_range: 2.5
"""


def test_corners_are_the_default_and_the_sensor_follows_the_sensor_range():
    scenario = Scenario()
    assert scenario.sensing == 'corners'
    assert scenario.sensor == Sensor(beams=360, fov_deg=360.0, range_max=2.0)
    assert Scenario(sensor_range=3.0).sensor.range_max == 3.0
    # A scenario of corners says nothing of scans: its digest is the one it always had.
    data = resolve(scenario).to_dict()
    assert 'sensing' not in data and 'sensor' not in data


def test_the_sensor_section_is_read_and_round_trips():
    scenario = parse_scenario(SCAN_YAML)
    assert scenario.sensing == 'scan'
    assert scenario.sensor == Sensor(180, 270.0, 2.5, 0.01, 0.02)
    assert scenario_from_dict(scenario_to_dict(scenario)) == scenario
    data = resolve(scenario).to_dict()
    assert data['sensing'] == 'scan' and data['sensor']['range_max'] == 2.5


@pytest.mark.parametrize('text, key', [
    ('sensing: lidar', 'sensing'),
    ('sensor: {beams: 0}', r'sensor\.beams'),
    ('sensor: {beams: 3.5}', r'sensor\.beams'),
    ('sensor: {fov_deg: 400}', r'sensor\.fov_deg'),
    ('sensor: {range_max: -1.0}', r'sensor\.range_max'),
    ('sensor: {noise_sigma: -0.1}', r'sensor\.noise_sigma'),
    ('sensor: {dropout: 1.0}', r'sensor\.dropout'),
    ('sensor: {lasers: 3}', r'sensor\.lasers'),
    ('sensor: 3', 'sensor'),
])
def test_a_bad_sensing_value_is_refused_naming_its_key(text, key):
    with pytest.raises(ScenarioError, match=rf'^bad\.yaml: {key}: '):
        parse_scenario(text, source='bad.yaml')


def test_scans_among_moving_obstacles_track_them_and_static_worlds_do_not():
    # Refused before the robots tracked what moves (issue 28); now each robot tracks.
    from swarm_route_core.headless_sensing import knowledge
    from swarm_route_core.scenario import resolve
    moving = load_scenario('scenarios/hard/moving.yaml').with_overrides(sensing='scan')
    beliefs = knowledge(resolve(moving)).beliefs
    assert all(b.tracking is not None and b.tracking.speed_bound == moving.v_max
               for b in beliefs)
    static = load_scenario('scenarios/paper.yaml').with_overrides(sensing='scan')
    assert all(b.tracking is None for b in knowledge(resolve(static)).beliefs)


def test_every_command_that_runs_a_scenario_takes_the_option(tmp_path):
    parser = build_parser()
    args = parser.parse_args(['simulate', '--sensing', 'scan'])
    assert scenario_from_arguments(args).sensing == 'scan'
    assert scenario_from_arguments(parser.parse_args(['run'])).sensing == 'corners'
    path = tmp_path / 'scan.yaml'
    path.write_text('sensing: scan\n')
    assert scenario_from_arguments(parser.parse_args(['run', '--scenario', str(path)])
                                   ).sensing == 'scan'


def test_a_run_with_scans_repeats_and_reports_its_belief_beside_the_truth():
    scenario = Scenario(seed=4).with_profile('safe').with_overrides(sensing='scan')
    first, again = simulate(resolve(scenario)), simulate(resolve(scenario))
    assert first.routes == again.routes and first.believed == again.believed
    result = result_dict(first)
    # Seed 4 meets obstacles on the way: the robots believe estimates of their own making.
    assert result['complete'] and result['believed']
    assert result['violations']['inside_obstacle'] == 0
    assert result['violations']['segment_crossings'] == 0
    assert len(result['obstacles']) == 4   # the truth, as in every run
    for robot in result['robots']:
        assert all(e['id'] // ESTIMATE_ID_BLOCK == robot['id'] == e['robot']
                   for e in robot['believed'])
    assert sum(len(r['believed']) for r in result['robots']) == len(result['believed'])
    corners = result_dict(simulate(resolve(scenario.with_overrides(sensing='corners'))))
    assert 'believed' not in corners and corners['robots'][0].get('believed') is None


def test_noise_comes_from_the_sensor_streams_and_leaves_the_routes_repeatable():
    scenario = Scenario(seed=4).with_profile('safe').with_overrides(
        sensing='scan', sensor_noise_sigma=0.02, sensor_dropout=0.05)
    first, again = simulate(resolve(scenario)), simulate(resolve(scenario))
    assert first.routes == again.routes
    clean = simulate(resolve(scenario.with_overrides(sensor_noise_sigma=0.0,
                                                     sensor_dropout=0.0)))
    assert first.believed != clean.believed


def test_a_reset_must_sense_the_way_the_swarm_does():
    from swarm_route_core.episode import episode_refusal
    scans, corners = Scenario(sensing='scan'), Scenario()
    for episode, swarm in ((scans, 'corners'), (corners, 'scan')):
        assert 'one swarm senses one way' in episode_refusal(9, 'ideal', episode,
                                                             sensing=swarm)
    assert episode_refusal(9, 'ideal', scans, sensing='scan') is None
    assert episode_refusal(9, 'ideal', corners, sensing='corners') is None
    assert episode_refusal(9, 'ideal', scans) is None      # a node that does not sense
    # The world's sensors stay as they were started: the robots perceive with that noise,
    # and track moving obstacles only if started in a world that has them.
    noisy = scans.with_overrides(sensor_noise_sigma=0.02)
    assert episode_refusal(9, 'ideal', noisy, sensing='scan', sensors=scans) == (
        'the episode scans with sensor.noise_sigma 0.02 (ours 0): the sensors stay as the '
        'swarm was started; start another swarm for these')
    assert episode_refusal(9, 'ideal', noisy.with_overrides(seed=7), sensing='scan',
                           sensors=noisy) is None
    assert episode_refusal(9, 'ideal', corners, sensing='corners', sensors=scans) is None
    hard = Path(__file__).resolve().parents[2] / 'scenarios' / 'hard'
    moving = load_scenario(str(hard / 'moving.yaml')).with_overrides(robots=9, sensing='scan')
    assert 'the episode has moving obstacles' in episode_refusal(9, 'ideal', moving,
                                                                 sensors=scans)
    assert 'the episode has no moving obstacles' in episode_refusal(9, 'ideal', scans,
                                                                    sensors=moving)
    assert episode_refusal(9, 'ideal', moving.with_overrides(seed=3), sensors=moving) is None
