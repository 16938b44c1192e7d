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

"""The profiles: scenario fields and YAML, the CLI option, and the lock-step of a safe run."""

import numpy as np
import pytest
from swarm_route_core.method.particle import (initial_state, MethodParameters, ParticleState,
                                              robot_generator, step)
from swarm_route_core.method.swarm import global_best
from swarm_route_core.scenario import (parse_scenario, PROFILES, resolve, Scenario,
                                       scenario_from_dict, ScenarioError)
from swarm_route_core.sense.obstacle_map import ObstacleMap
from swarm_route_core.simulator import method_parameters, simulate
from swarm_route_core.world.geometry import Rectangle, World
from swarm_route_core.world.moving import MovingObstacle
from swarm_route_tools.cli import build_parser, scenario_from_arguments

SAFE = {'swept_check': True, 'drift_fallback': True, 'robot_radius': 0.15,
        'convergence': 'constriction', 'stagnation_escape': True, 'target_attraction': True,
        'predict_motion': True}
# The options that shape a step; predict_motion shapes what a robot believes of moving
# obstacles (obstacle_map.ObstacleMap.believed), not the step itself.
STEP_OPTIONS = tuple(SAFE)[:-1]


def test_profiles_switch_every_option():
    assert PROFILES == ('paper', 'safe')
    paper = Scenario()
    assert paper.is_paper
    safe = paper.with_profile('safe')
    assert safe.safety_options == SAFE and not safe.is_paper
    assert safe.with_profile('paper') == paper
    # Nothing else changes.
    fields = {'swept_check': False, 'drift_fallback': False, 'robot_radius': 0.0,
              'convergence': 'none', 'stagnation_escape': False, 'target_attraction': False,
              'predict_motion': False}
    assert safe.with_overrides(**fields) == paper


def test_unknown_profile_is_refused_in_one_line():
    with pytest.raises(ScenarioError, match=r"profile: must be one of paper, safe \(got 'fast'\)"):
        Scenario().with_profile('fast')


def test_safety_section_reads_validates_and_round_trips():
    scenario = parse_scenario('safety: {robot_radius: 0.2, swept_check: true}', 'x.yaml')
    assert scenario.robot_radius == 0.2 and scenario.swept_check
    assert not scenario.drift_fallback
    data = resolve(scenario).to_dict()
    assert data['safety']['robot_radius'] == 0.2
    data.pop('starts')
    assert scenario_from_dict(data, 'again').safety_options == scenario.safety_options


@pytest.mark.parametrize('text, message', [
    ('safety: {robot_radius: -0.1}', 'x.yaml: safety.robot_radius: must be a number >= 0 '
                                     '(got -0.1)'),
    ('safety: {convergence: inertia}', 'x.yaml: safety.convergence: must be one of none, '
                                       "constriction (got 'inertia')"),
    ('safety: {swept_check: 1}', 'x.yaml: safety.swept_check: must be true or false (got 1)'),
    ('safety: {sweep: true}', 'x.yaml: safety.sweep: unknown key; allowed: swept_check, '),
    ('safety: 3', 'x.yaml: safety: must be a mapping (got 3)'),
])
def test_bad_safety_values_are_refused_naming_file_key_and_value(text, message):
    with pytest.raises(ScenarioError) as error:
        parse_scenario(text, 'x.yaml')
    assert str(error.value).startswith(message)


def test_paper_scenarios_keep_their_dict_and_digest():
    # No safety section for the paper profile, so digests of earlier runs and bags still hold.
    resolved = resolve(Scenario())
    assert 'safety' not in resolved.to_dict()
    assert resolve(Scenario().with_profile('safe')).digest() != resolved.digest()


def test_cli_profile_option_applies_the_profile():
    parser = build_parser()
    args = parser.parse_args(['simulate', '--scenario', 'scenarios/paper.yaml',
                              '--profile', 'safe'])
    assert scenario_from_arguments(args).safety_options == SAFE
    args = parser.parse_args(['simulate', '--profile', 'paper'])
    assert scenario_from_arguments(args).is_paper
    assert scenario_from_arguments(parser.parse_args(['simulate'])).is_paper
    with pytest.raises(SystemExit):
        parser.parse_args(['simulate', '--profile', 'fast'])


def test_method_parameters_carry_the_options():
    params = method_parameters(Scenario().with_profile('safe'))
    assert (params.swept_check, params.drift_fallback, params.robot_radius, params.convergence,
            params.stagnation_escape, params.target_attraction) == tuple(
                SAFE[key] for key in STEP_OPTIONS)
    assert method_parameters(Scenario()).is_paper


def _replay_lock_step(resolved, record):
    # Every recorded step k against particle.step from the record's iteration k - 1 alone:
    # each robot's own state carried on, the global best of the k - 1 states, what anyone
    # sensed at the k - 1 positions, and the peers' k - 1 positions (the lock-step's inputs
    # as docs/nodes-and-topics.md states them); returns the steps checked.
    scenario = resolved.scenario
    params = method_parameters(scenario)
    streams = [robot_generator(scenario.seed, i) for i in range(scenario.robots)]
    states = [initial_state(i, start, params, streams[i])
              for i, start in enumerate(resolved.starts)]
    known = ObstacleMap()
    for k in range(1, record.iterations + 1):
        before = [route[k - 1] for route in record.routes]
        for position in before:
            known.learn(*resolved.sense(position, k - 1))
        best = global_best(states)[0]
        obstacles = known.believed(k, scenario.world, scenario.predict_motion)
        ahead = known.ahead(k, scenario.world, scenario.predict_motion)
        sightings = known.motions(scenario.predict_motion)
        states = [step(state, best, obstacles, params, streams[i],
                       peers=before[:i] + before[i + 1:], ahead=ahead,
                       sightings=sightings)[0]
                  for i, state in enumerate(states)]
        assert [s.position for s in states] == [route[k] for route in record.routes], k
        assert [int(s.avoidance) for s in states] == [a[k - 1] for a in record.avoidance], k
    return record.iterations * scenario.robots


@pytest.mark.parametrize('option', STEP_OPTIONS + ('all', 'moving'))
def test_every_step_of_a_safe_run_follows_from_the_iteration_before(option):
    # Each safe option alone, all of them, and all of them among moving obstacles.
    scenario = Scenario(robots=6, seed=4, max_iterations=80)
    if option in ('all', 'moving'):
        scenario = scenario.with_profile('safe')
    else:
        scenario = scenario.with_overrides(**{option: SAFE[option]})
    if option == 'moving':
        scenario = scenario.with_overrides(moving_obstacles=(
            MovingObstacle(Rectangle(0, 2.0, 6.0, 4.0, 7.5), (0.5, 0.25)),))
    resolved = resolve(scenario)
    record = simulate(resolved)
    assert _replay_lock_step(resolved, record) > 0
    if option in ('all', 'moving'):
        # The profile shapes the routes: this is not the paper's run under another name.
        assert simulate(resolve(scenario.with_profile('paper'))).routes != record.routes


def test_paper_step_ignores_peers_and_draws_as_before():
    params = MethodParameters(target=(18.0, 18.0), world=World(20.0, 20.0), v_max=1.0)
    obstacles = [Rectangle(0, 2.0, 2.0, 4.0, 4.0)]
    state = initial_state(0, (1.0, 1.5), params, np.random.default_rng(5))
    alone = step(state, (1.5, 1.5), obstacles, params, np.random.default_rng(9))
    crowded = step(state, (1.5, 1.5), obstacles, params, np.random.default_rng(9),
                   peers=[(1.05, 1.5), (1.0, 1.6)])
    assert alone == crowded
    rng = np.random.default_rng(9)
    step(state, (1.5, 1.5), obstacles, params, rng, peers=[(1.05, 1.5)])
    # Two draws, r1 and r2, exactly as the paper's step.
    assert rng.random() == np.random.default_rng(9).random(3)[2]


def test_particle_state_memory_fields_default_for_existing_callers():
    state = ParticleState(0, 0, (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), 1.0, 1.0)
    assert state.stalled_steps == 0 and state.escape_fitness is None


@pytest.mark.parametrize('argv, profile', [
    (['simulate'], 'paper'),
    (['run'], 'paper'),
    (['demo'], 'paper'),
    (['simulate', '--base', 'unicycle'], 'safe'),
    (['run', '--base', 'external'], 'safe'),
    (['demo', '--base', 'unicycle'], 'safe'),
    (['serve'], 'safe'),
    (['serve', '--base', 'unicycle'], 'safe'),
    (['robot', '--id', '0', '--base', 'unicycle'], 'safe'),
    (['robot', '--id', '0'], 'paper'),
    (['coordinator', '--serve'], 'safe'),
    (['coordinator'], 'paper'),
    (['serve', '--profile', 'paper'], 'paper'),
    (['run', '--base', 'unicycle', '--profile', 'paper'], 'paper'),
])
def test_the_default_profile_is_safe_where_a_swarm_is_commanded_or_driven(argv, profile):
    # Issue 33: the paper's method where the paper is reproduced (ideal bases), the safe one
    # on serve and on every driven base; --profile always wins.
    args = build_parser().parse_args(argv)
    scenario = scenario_from_arguments(args)
    assert scenario.is_paper == (profile == 'paper')
    if profile == 'safe':
        assert scenario.safety_options == SAFE


def test_a_safety_section_in_the_file_beats_the_commands_default(tmp_path):
    path = tmp_path / 'own.yaml'
    path.write_text('safety: {swept_check: true}\n')
    args = build_parser().parse_args(['serve', '--scenario', str(path)])
    scenario = scenario_from_arguments(args)
    assert scenario.swept_check and not scenario.drift_fallback
    path.write_text('robots: 3\n')
    assert scenario_from_arguments(build_parser().parse_args(
        ['serve', '--scenario', str(path)])).safety_options == SAFE


@pytest.mark.parametrize('command, says', [
    ('serve', 'else safe (a swarm commanded to arrive)'),
    ('run', 'else safe on a driven base (--base unicycle or external, --sim irsim) and '
            'paper on the ideal one'),
])
def test_help_says_which_default_profile_applies(command, says, capsys):
    with pytest.raises(SystemExit):
        build_parser().parse_args([command, '--help'])
    assert says in ' '.join(capsys.readouterr().out.split())
