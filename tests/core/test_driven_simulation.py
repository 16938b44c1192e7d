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

"""simulate --base unicycle: the scenario's base and limits, the driven run and its JSON."""

from dataclasses import replace
import itertools
import json
import math
import subprocess
import sys

import numpy as np
import pytest
from swarm_route_core.drive.follower import planning_margin, Pose
from swarm_route_core.drive.lockstep import settle
from swarm_route_core.judge.metrics import min_robot_distance
from swarm_route_core.method.particle import Avoidance, ParticleState, step
from swarm_route_core.result import DriveTrace, result_dict, RunRecord
from swarm_route_core.scenario import (load_scenario, parse_scenario, resolve,
                                       ResolvedScenario, Scenario, ScenarioError)
from swarm_route_core.simulator import method_parameters, simulate, simulate_per_robot
from swarm_route_core.world.geometry import Rectangle

SAFE_UNICYCLE = Scenario().with_profile('safe').with_overrides(base='unicycle')


def _comparable(result):
    return {key: value for key, value in result.items() if key not in ('wall_time_s', 'timing')}


def test_the_ideal_base_is_the_default_and_changes_nothing():
    assert Scenario().base == 'ideal' and not Scenario().is_driven
    explicit = parse_scenario('base: ideal\ndrive: {max_linear_speed: 9.0}\n')
    assert resolve(explicit).digest() == resolve(Scenario()).digest()
    assert 'base' not in resolve(explicit).to_dict()
    safe = Scenario().with_profile('safe')
    assert safe.planning_radius == safe.robot_radius
    assert _comparable(result_dict(simulate(resolve(safe.with_overrides(base='ideal'))))) == \
        _comparable(result_dict(simulate(resolve(safe))))
    assert 'sim_time_s' not in result_dict(simulate(resolve(Scenario())))


def test_a_driven_base_is_part_of_the_resolved_scenario_and_its_digest():
    resolved = resolve(SAFE_UNICYCLE)
    data = resolved.to_dict()
    assert data['base'] == 'unicycle'
    assert data['drive'] == {'rate_hz': 10.0, 'max_linear_speed': 0.3, 'max_angular_speed': 1.0,
                             'heading_tolerance_deg': 5.0, 'goal_tolerance': 0.05,
                             'step_timeout_s': 30.0}
    assert resolved.digest() != resolve(Scenario().with_profile('safe')).digest()
    text = 'base: unicycle\ndrive: {rate_hz: 20, goal_tolerance: 0.1, step_timeout_s: 12}\n'
    parsed = parse_scenario(text)
    assert (parsed.base, parsed.drive_rate, parsed.goal_tolerance, parsed.step_timeout) == (
        'unicycle', 20.0, 0.1, 12.0)


def test_the_safe_profile_plans_a_driven_base_with_the_followers_margin():
    margin = planning_margin(SAFE_UNICYCLE.drive_limits)
    assert 0 < margin < 0.05
    # By hand (follower's docstring): a tick turns up to 1 rad/s x 0.1 s = 0.1 rad, more
    # than the 5 degree tolerance, so a driving tick's chord is within 2.5 degrees of the
    # bearing and a step of v_max = 1 within 2 sin(1.25 degrees) = 0.04363 of its chord.
    assert margin == pytest.approx(0.04363, abs=1e-5)
    assert SAFE_UNICYCLE.planning_radius == SAFE_UNICYCLE.robot_radius + margin
    # The paper's point robots plan as they are.
    assert Scenario(base='unicycle').planning_radius == 0.0


@pytest.mark.parametrize('text, message', [
    ('base: wheels', "base: must be one of ideal, unicycle, external (got 'wheels')"),
    ('base: unicycle\ndrive: {max_linear_speed: 0}',
     'drive.max_linear_speed: must be a positive number (got 0.0)'),
    ('base: unicycle\ndrive: {max_angular_speed: -1}',
     'drive.max_angular_speed: must be a positive number (got -1.0)'),
    ('base: unicycle\ndrive: {rate_hz: 0}', 'drive.rate_hz: must be a positive number'),
    ('base: unicycle\ndrive: {goal_tolerance: 1.0}',
     'drive.goal_tolerance: must be smaller than a step, v_max = 1 units (got 1.0)'),
    ('base: unicycle\nsensor_range: 0.05', 'drive.goal_tolerance: must be smaller than a step'),
    ('base: unicycle\ndrive: {heading_tolerance_deg: 90}',
     'drive.heading_tolerance_deg: must be less than 90 degrees (got 90.0)'),
    ('base: unicycle\ndrive: {step_timeout_s: 0.05}',
     'drive.step_timeout_s: must be at least one tick, 0.1 s (got 0.05)'),
    ('base: unicycle\ndrive: {speed: 1}', 'drive.speed: unknown key'),
    ('base: unicycle\ndrive: {goal_tolerance: fast}', 'drive.goal_tolerance: must be a number'),
])
def test_bad_drive_limits_are_refused_naming_the_key(text, message):
    with pytest.raises(ScenarioError, match=f'^<string>: {message}'.replace('(', r'\(')
                       .replace(')', r'\)')):
        parse_scenario(text)


def test_the_ideal_base_ignores_the_drive_limits_it_does_not_use():
    assert parse_scenario('sensor_range: 0.05').goal_tolerance == 0.05


def _check_driven(result, scenario):
    assert result['complete']
    violations = result['violations']
    assert violations['inside_obstacle'] == 0 and violations['segment_crossings'] == 0
    assert violations['min_robot_distance'] >= 2 * scenario.robot_radius
    for robot in result['robots']:
        assert robot['path_length'] == pytest.approx(robot['route_length'], rel=0.10)


@pytest.mark.parametrize('seed', [1, 2, 3])
def test_the_safe_profile_drives_the_paper_scenario_without_violations(seed):
    scenario = SAFE_UNICYCLE.with_overrides(seed=seed)
    record = simulate(resolve(scenario))
    result = result_dict(record)
    _check_driven(result, scenario)
    # Checked on every sample, which holds the positions of every iteration and far more.
    samples = record.drive.positions()
    assert min_robot_distance(samples) == result['violations']['min_robot_distance']
    # And against every pair of robots at every tick, without the k-d tree.
    closest = min(math.hypot(a[0] - b[0], a[1] - b[1])
                  for tick in zip(*samples) for a, b in itertools.combinations(tick, 2))
    assert closest == result['violations']['min_robot_distance']
    assert len(samples[0]) > 10 * record.iterations


@pytest.mark.parametrize('path', ['scenarios/hard/corridor.yaml',
                                  'scenarios/hard/moving.yaml'])
def test_the_safe_profile_drives_hard_worlds_without_violations(path):
    scenario = load_scenario(path).with_profile('safe').with_overrides(base='unicycle')
    _check_driven(result_dict(simulate(resolve(scenario))), scenario)


def short_of(position, waypoint, tolerance):
    """Return where a base that stops ``tolerance`` short of ``waypoint`` ends its step."""
    gap = math.dist(position, waypoint)
    if gap <= tolerance:
        return position   # near enough already: the follower does not drive
    t = 1.0 - tolerance / gap
    return (position[0] + t * (waypoint[0] - position[0]),
            position[1] + t * (waypoint[1] - position[1]))


def test_a_base_that_ends_a_hair_inside_the_margin_is_led_out_and_goes_on():
    # Captured from an external base (slipping, goal tolerance 0.1) whose robot 2 had ended a
    # step 0.007 inside the obstacle's planning margin: every step since told it the same
    # 0.007 way out, which its follower, already within tolerance, never drove; the swarm
    # ran to max_iterations (a "hung" 240 s test). The way out now reaches past the edge
    # by twice the tolerance, so even a base that ends each step the tolerance short of its
    # waypoint drives out and on.
    scenario = parse_scenario(
        'world: {width: 8.0, height: 8.0}\ntarget: [6.5, 6.5]\nrobots: 3\n'
        'start_region: {min: [0.5, 0.5], max: [2.0, 2.0]}\n'
        'obstacles: [{min: [3.5, 2.5], max: [4.5, 4.0]}]\nbase: external\n'
        'drive: {rate_hz: 20.0, max_linear_speed: 1.5, max_angular_speed: 6.0, '
        'goal_tolerance: 0.1, step_timeout_s: 4.0}\n').with_profile('safe')
    params = method_parameters(scenario)
    assert params.drive_tolerance == 0.1 and params.static_cells
    obstacles = [Rectangle(0, 3.5, 2.5, 4.5, 4.0)]
    grown = obstacles[0].inflated(params.robot_radius)
    start = (3.313509544906401, 3.7034369682049917)
    assert grown.contains(start) and not obstacles[0].contains(start)
    fitness = math.dist(start, scenario.target)
    state = ParticleState(2, 270, start, (0.0, 0.0), start, fitness, fitness, Avoidance.DRIFT)
    rng = np.random.default_rng(1)
    peers = [(6.75, 6.53), (6.23, 6.79)]
    first, _ = step(state, (6.55, 6.37), obstacles, params, rng, peers=peers)
    assert math.dist(start, first.position) > 2.0 * params.drive_tolerance - 1e-9
    for _ in range(3):
        stepped, _ = step(state, (6.55, 6.37), obstacles, params, rng, peers=peers)
        reached = short_of(state.position, stepped.position, params.drive_tolerance)
        state = settle(state, stepped, reached, scenario.target, scenario.world)
    assert not grown.contains(state.position) and math.dist(start, state.position) > 0.5
    # The ideal base ends on its waypoint: its way out is the edge itself, as before.
    ideal = method_parameters(scenario.with_overrides(base='ideal'))
    assert ideal.drive_tolerance == 0.0 and not ideal.static_cells
    for bad in (-0.1, math.nan, math.inf):
        with pytest.raises(ValueError, match='drive tolerance must be a number >= 0'):
            replace(params, drive_tolerance=bad)


def test_a_driven_run_uses_the_positions_reached_and_records_every_tick():
    record = simulate(resolve(SAFE_UNICYCLE.with_overrides(robots=4, seed=5)))
    drive = record.drive
    result = result_dict(record)
    period = drive.period_ns / 1e9
    assert result['sample_period_s'] == period == 0.1
    assert result['sim_time_s'] == pytest.approx((len(drive.iterations) - 1) * period)
    for robot, route in zip(result['robots'], record.routes):
        trajectory = robot['trajectory']
        assert trajectory[0] == [0.0, *route[0], 0.0]
        assert [t for t, *_ in trajectory] == pytest.approx(
            [j * period for j in range(len(trajectory))])
        # The route's position at iteration k is where the base was at the last tick of k.
        ticks = drive.iterations
        ends = [j for j in range(len(ticks)) if j + 1 == len(ticks) or ticks[j + 1] != ticks[j]]
        by_iteration = {drive.iterations[j]: tuple(trajectory[j][1:3]) for j in ends}
        for k, position in enumerate(route):
            if k in by_iteration:
                assert position == by_iteration[k]
    # Same seed, same drive: nothing depends on the clock.
    same = SAFE_UNICYCLE.with_overrides(robots=4, seed=5)
    again = result_dict(simulate_per_robot(resolve(same)))
    assert _comparable(again) == _comparable(result)


def test_a_driven_path_length_is_the_length_of_the_samples_not_of_the_chords():
    # One step from (1, 1) to (2, 1), but the base swung out through (1.5, 1.5) on the way:
    # it drove 2 x sqrt(0.5) = 1.414 units, the route's chord is 1.
    scenario = Scenario(robots=1, base='unicycle', max_iterations=1)
    route = [(1.0, 1.0), (2.0, 1.0)]
    poses = [Pose(1.0, 1.0, 0.0), Pose(1.5, 1.5, 0.0), Pose(2.0, 1.0, 0.0)]
    drive = DriveTrace(100_000_000, [0, 1, 1], [poses])
    record = RunRecord(ResolvedScenario(scenario, (), (route[0],)), False, 1, 'fixture',
                       [route], [[0]], drive=drive)
    robot = result_dict(record)['robots'][0]
    assert robot['path_length'] == pytest.approx(2.0 * math.sqrt(0.5))
    assert robot['route_length'] == 1.0 and robot['max_step'] == 1.0


def test_the_paper_profile_drives_too():
    record = simulate(resolve(Scenario(base='unicycle', max_iterations=30)))
    assert record.drive is not None and record.iterations >= 1
    assert all(math.isfinite(p.x) for poses in record.drive.poses for p in poses)


def test_simulate_base_unicycle_on_the_command_line(tmp_path):
    out = tmp_path / 'run.json'
    done = subprocess.run([sys.executable, '-m', 'swarm_route_core', 'simulate', '--base',
                           'unicycle', '--profile', 'safe', '--robots', '4', '--json',
                           str(out)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert 'unicycle bases:' in done.stdout and 's simulated' in done.stdout
    result = json.loads(out.read_text())
    assert result['base'] == 'unicycle' and result['scenario']['base'] == 'unicycle'
    bad = subprocess.run([sys.executable, '-m', 'swarm_route_core', 'simulate', '--base',
                          'wheels'], capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "invalid choice: 'wheels'" in bad.stderr


def test_simulate_refuses_external_bases_which_only_ros_drives(tmp_path):
    path = tmp_path / 'external.yaml'
    path.write_text('base: external\n')
    done = subprocess.run([sys.executable, '-m', 'swarm_route_core', 'simulate', '--scenario',
                           str(path)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    assert done.stderr.strip().endswith(
        f'error: {path}: base: simulate moves only ideal and unicycle bases so far '
        "(got 'external')")


def test_experiments_through_the_nodes_refuse_external_bases(tmp_path, capsys):
    from swarm_route_tools.cli import main
    path = tmp_path / 'driven.yaml'
    path.write_text('base: external\nrobots: 2\n')
    assert main(['experiments', '--ros', '--scenario', str(path), '--seeds', '1']) == 2
    error = capsys.readouterr().err
    assert error.rstrip().endswith(
        f'{path}: base: experiments moves only ideal and unicycle bases (episodes put only '
        "the stand-in world's robots back at their starts) (got 'external')")


def test_experiments_sweep_unicycle_bases_headless(tmp_path, capsys):
    from swarm_route_tools.cli import main
    out = tmp_path / 'sweep'
    status = main(['experiments', '--base', 'unicycle', '--robots', '3', '--angles', '60',
                   '--seeds', '2', '--no-figures', '--out', str(out)])
    assert status == 0
    rows = (out / 'runs.csv').read_text().splitlines()
    assert len(rows) == 3   # a header, two runs
    # The rows are the headless driven runs' (simulate --base unicycle, seeds 1 and 2), of
    # the safe profile: the default planner on a driven base (issue 33). The runs finish
    # in any order.
    by_seed = {row.split(',')[4]: row.split(',') for row in rows[1:]}
    for seed in (1, 2):
        record = simulate(resolve(Scenario(robots=3, seed=seed,
                                           base='unicycle').with_profile('safe')))
        row = by_seed[str(seed)]
        assert row[1] == 'safe'
        assert row[5:7] == [str(int(record.complete)), str(record.iterations)]
    assert '--base unicycle' in (out / 'report.md').read_text()
    assert '--planner safe' in (out / 'report.md').read_text()


def test_experiments_refuse_external_bases_headless(tmp_path, capsys):
    from swarm_route_tools.cli import main
    # --base offers only the bases experiments moves (issue 33); a file's is refused.
    with pytest.raises(SystemExit) as stop:
        main(['experiments', '--base', 'external', '--seeds', '1'])
    assert stop.value.code == 2
    assert "argument --base: invalid choice: 'external' (choose from 'ideal', 'unicycle')" in \
        capsys.readouterr().err
    path = tmp_path / 'external.yaml'
    path.write_text('base: external\n')
    assert main(['experiments', '--scenario', str(path), '--seeds', '1']) == 2
    assert 'experiments moves only ideal and unicycle bases headless' in capsys.readouterr().err


@pytest.mark.parametrize('command, bases', [
    ('simulate', "'ideal', 'unicycle'"), ('inspect', "'ideal'"),
    ('experiments', "'ideal', 'unicycle'")])
def test_commands_offer_only_the_bases_they_move(command, bases, capsys):
    from swarm_route_tools.cli import build_parser
    argv = [command, *(['bag'] if command == 'inspect' else []), '--base', 'external']
    with pytest.raises(SystemExit):
        build_parser().parse_args(argv)
    assert f'(choose from {bases})' in capsys.readouterr().err
