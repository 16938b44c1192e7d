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

"""The APF runner, the planner registry, and ``experiments --planner`` side by side."""

import csv
from dataclasses import replace
import json
import math
import re

from experiments_support import _Exit, csv_rows, parse, run
import pytest
from swarm_route_core.planners import PLANNERS, run_planner, simulate_potential_field
from swarm_route_core.result import result_dict
from swarm_route_core.scenario import load_scenario, resolve, Scenario
from swarm_route_core.simulator import completion_reason, simulate
from swarm_route_tools.studies import experiments_cli, headless_runs
from swarm_route_tools.studies.report_sentences import failure_sentence, summary_sentence
from swarm_route_tools.studies.report_stats import planner_stats
from swarm_route_tools.studies.run_rows import RUN_COLUMNS

# A U open towards the start region, the target behind its closed corner: the field's
# local minimum sits inside it.
U_TRAP = """
world: {width: 20.0, height: 20.0}
target: [18.0, 18.0]
start_region: {min: [0.0, 0.0], max: [2.0, 2.0]}
robots: 6
sensor_range: 2.0
obstacles:
  - {min: [8.0, 12.0], max: [13.0, 13.0]}
  - {min: [12.0, 7.0], max: [13.0, 12.0]}
max_iterations: 150
"""
OPEN = Scenario(random_obstacles=(0, 2.0, 2.0), robots=4, seed=3)


@pytest.fixture
def u_trap(tmp_path):
    path = tmp_path / 'u_trap.yaml'
    path.write_text(U_TRAP, encoding='utf-8')
    return path


# ---------------------------------------------------------------- the APF runner

def test_apf_in_an_open_world_goes_straight_and_meets_the_straight_line_bound():
    record = simulate_potential_field(resolve(OPEN))
    result = result_dict(record)
    assert record.complete and record.iterations == result['lower_bound_iterations']
    assert record.reason == completion_reason(True, record.iterations, OPEN.max_iterations)
    for route in record.routes:
        (x0, y0), (tx, ty) = route[0], OPEN.target
        for x, y in route:   # every position on the segment start -> target
            assert abs((x - x0) * (ty - y0) - (y - y0) * (tx - x0)) < 1e-9
        assert len(route) == record.iterations + 1
    assert record.avoidance == [[0] * record.iterations for _ in record.routes]
    assert result['violations']['segment_crossings'] == 0


def test_apf_stops_at_max_iterations_in_a_u_trap_and_is_deterministic(u_trap):
    scenario = load_scenario(str(u_trap)).with_overrides(max_iterations=60)
    first = simulate_potential_field(resolve(scenario))
    again = simulate_potential_field(resolve(scenario))
    assert not first.complete and first.iterations == 60
    assert first.reason == completion_reason(False, 60, 60)
    assert first.routes == again.routes
    # The robots sit in the U's corner, left of x = 12 and below y = 12.
    stuck = [route[-1] for route in first.routes
             if math.dist(route[-1], scenario.target) > scenario.completion_radius]
    assert stuck and all(8.0 < x < 12.0 and 7.0 < y < 12.0 for x, y in stuck)


def test_the_registry_runs_each_planner_as_documented():
    assert set(PLANNERS) == {'paper', 'safe', 'apf'}
    scenario = replace(Scenario(), robots=6, seed=2, max_iterations=150)
    paper = run_planner('paper', scenario)
    assert paper.routes == simulate(resolve(scenario.with_profile('paper'))).routes
    assert paper.routes == simulate(resolve(scenario)).routes   # paper is the default
    safe = run_planner('safe', scenario)
    assert safe.routes == simulate(resolve(scenario.with_profile('safe'))).routes
    assert safe.routes != paper.routes
    assert run_planner('apf', scenario).routes == simulate_potential_field(
        resolve(scenario)).routes
    with pytest.raises(ValueError, match="'nope'"):
        run_planner('nope', scenario)


# ---------------------------------------------------------------- experiments --planner

def table_line(report, scenario, planner, drift):
    for line in report.splitlines():
        cells = [c.strip() for c in line.strip('|').split('|')]
        if cells[:3] == [f'`{scenario}`', f'`{planner}`', drift]:
            return cells
    raise AssertionError(f'no table line for {scenario} {planner} {drift}')


SMALL = ['--robots', '6', '--angles', '60', '--seeds', '2', '--max-iterations', '150',
         '--jobs', '1']


def test_paper_and_apf_side_by_side_on_two_scenarios(tmp_path, u_trap, capsys):
    out = tmp_path / 'exp'
    scenarios = f'scenarios/paper.yaml,{u_trap}'
    assert run([*SMALL, '--planner', 'apf,paper', '--scenario', scenarios,
                '--out', str(out)]) == 0
    assert '8 runs now, 0 reused' in capsys.readouterr().out
    with open(out / 'runs.csv', newline='', encoding='utf-8') as stream:
        assert next(csv.reader(stream)) == list(RUN_COLUMNS)
    rows = csv_rows(out / 'runs.csv')
    assert {(r['scenario'], r['planner'], r['angle_deg'], r['seed']) for r in rows} == {
        (s, p, a, seed) for s in ('paper', 'u_trap') for p, a in (('paper', '60'),
                                                                  ('apf', 'none'))
        for seed in ('1', '2')}
    # A row is what the planner gives on its own.
    apf = next(r for r in rows if (r['scenario'], r['planner'], r['seed']) == (
        'u_trap', 'apf', '1'))
    alone = headless_runs.headless_row(
        load_scenario(str(u_trap)).with_overrides(robots=6, seed=1, drift_enabled=False),
        'apf', 'u_trap')
    assert apf['complete'] == '0' and apf['iterations'] == '150'
    assert apf['failure'] == alone['failure'] and 'trapped' in apf['failure'].split('+')
    assert int(apf['reached']) == alone['reached'] < 6
    paper_row = next(r for r in rows if (r['scenario'], r['planner'], r['seed']) == (
        'paper', 'paper', '1'))
    paper_scenario = load_scenario('scenarios/paper.yaml').with_overrides(
        robots=6, seed=1, max_iterations=150, drift_angle_deg=60.0)
    assert paper_row['iterations'] == str(run_planner('paper', paper_scenario).iterations)

    report = (out / 'report.md').read_text(encoding='utf-8')
    assert '## Planners side by side' in report
    line = table_line(report, 'u_trap', 'apf', '–')
    assert line[3] == '0/2 (0%)' and line[11] == '2'    # success, runs with a trapped robot
    complete = sum(r['complete'] == '1' for r in rows
                   if (r['scenario'], r['planner']) == ('paper', 'paper'))
    assert table_line(report, 'paper', 'paper', '60°')[3].startswith(f'{complete}/2')
    assert '`apf` on `u_trap` completes 0 of 2 runs (0%); of the 2 that do not, 2 with a ' \
           'robot trapped' in report
    # The classic tables are per scenario, for the paper planner only.
    assert '## `paper`, Table II: 60° angular drift' in report   # the paper's own setup
    assert '## `u_trap`, 60° angular drift' in report
    pictures = re.findall(r'!\[(failure_(\w+)_(\w+)\.png)\]', report)
    assert ('failure_apf_trapped.png', 'apf', 'trapped') in pictures
    for name, _, _ in pictures:
        assert (out / name).stat().st_size > 0
    # A picture is of the scenario where its class is most frequent: apf is trapped in the
    # U only, so its picture is of the U although `paper` comes first.
    traps = sum('trapped' in r['failure'] for r in rows if r['planner'] == 'apf')
    assert (f'`failure_apf_trapped.png`: apf trapped, `u_trap`, 6 robots, seed 1: of its '
            f'{traps} runs of this class, 2 are on `u_trap`') in report
    manifest = json.loads((out / 'experiment.json').read_text(encoding='utf-8'))
    assert sorted(manifest['scenarios']) == ['paper', 'u_trap']


def test_safe_joins_the_comparison(tmp_path, u_trap):
    out = tmp_path / 'exp'
    assert run([*SMALL, '--planner', 'paper,safe,apf', '--scenario', str(u_trap),
                '--no-figures', '--out', str(out)]) == 0
    rows = csv_rows(out / 'runs.csv')
    assert sorted({r['planner'] for r in rows}) == ['apf', 'paper', 'safe']
    assert len(rows) == 6
    report = (out / 'report.md').read_text(encoding='utf-8')
    safe = table_line(report, 'u_trap', 'safe', '60°')
    done = sum(r['complete'] == '1' for r in rows if r['planner'] == 'safe')
    assert safe[3].startswith(f'{done}/2')
    assert report.index('`paper`') < report.index('`safe`') < report.index('`apf` on')


def test_a_rerun_with_another_planner_reuses_the_first_planners_runs(tmp_path, capsys):
    out = tmp_path / 'exp'
    argv = [*SMALL, '--no-figures', '--out', str(out)]
    assert run(argv) == 0
    before = (out / 'runs.csv').read_text(encoding='utf-8')
    capsys.readouterr()
    assert run([*argv, '--planner', 'paper,apf']) == 0
    assert '2 runs now, 2 reused' in capsys.readouterr().out
    assert (out / 'runs.csv').read_text(encoding='utf-8').startswith(before)
    rows = csv_rows(out / 'runs.csv')
    assert sorted((r['planner'], r['seed']) for r in rows) == [
        ('apf', '1'), ('apf', '2'), ('paper', '1'), ('paper', '2')]


def test_a_scenario_of_the_same_name_with_other_content_is_refused(
        tmp_path, u_trap, capsys):
    out = tmp_path / 'exp'
    argv = [*SMALL, '--planner', 'apf', '--no-figures', '--out', str(out)]
    assert run([*argv, '--scenario', str(u_trap)]) == 0
    u_trap.write_text(U_TRAP.replace('[8.0, 12.0]', '[7.0, 12.0]'), encoding='utf-8')
    capsys.readouterr()
    assert run([*argv, '--scenario', str(u_trap)]) == 2
    error = capsys.readouterr().err
    assert 'scenarios.u_trap.obstacles' in error and 'another --out' in error


def test_a_folder_names_each_of_its_files(tmp_path, u_trap):
    folder = tmp_path / 'worlds'
    folder.mkdir()
    (folder / 'b_open.yaml').write_text('random_obstacles: {count: 0}\n', encoding='utf-8')
    (folder / 'a_trap.yaml').write_text(U_TRAP, encoding='utf-8')
    (folder / 'notes.txt').write_text('not a scenario', encoding='utf-8')
    plan = experiments_cli.plan_from_arguments(parse([*SMALL, '--scenario', str(folder),
                                                      '--out', str(tmp_path / 'exp')]))
    assert [n.name for n in plan.named] == ['a_trap', 'b_open']
    assert plan.named[1].scenario.random_obstacles[0] == 0


def test_files_of_the_same_name_are_told_apart_by_their_folders():
    assert experiments_cli.scenario_names(['scenarios/open.yaml', 'scenarios/hard/open.yaml',
                                           'x/u.yaml']) == ['scenarios/open', 'hard/open', 'u']


def test_apf_through_ros_is_refused_in_one_line(tmp_path, capsys):
    assert run([*SMALL, '--planner', 'paper,apf', '--ros', '--out',
                str(tmp_path / 'exp')]) == 2
    error = capsys.readouterr().err.strip()
    assert error.count('\n') == 0 and '--planner apf cannot run with --ros' in error
    assert not (tmp_path / 'exp').exists()


def test_an_unknown_planner_is_refused_by_the_parser():
    with pytest.raises(_Exit, match='planners must be among paper, safe, apf'):
        parse(['--planner', 'paper,astar'])


def _row(planner, seed, complete, failure='', crossings=0, distance=0.5, ratio=1.2):
    return {'scenario': 'w', 'planner': planner, 'robots': 6, 'seed': seed,
            'angle_deg': 'none' if planner == 'apf' else '60', 'complete': complete,
            'iterations': 30 + seed if complete else 150, 'lower_bound_iterations': 25,
            'path_ratio': ratio, 'segment_crossings': crossings, 'inside_obstacle': 0,
            'min_robot_distance': distance, 'failure': failure}


def test_planner_statistics_and_the_plain_sentences_from_hand_made_rows():
    rows = [_row('apf', 1, 1), _row('apf', 2, 0, 'trapped', distance=0.0),
            _row('apf', 3, 0, 'trapped+crossing', crossings=3, distance=0.1, ratio=None),
            _row('paper', 1, 1, distance=None), _row('other', 1, 0, 'orbiting')]
    stats = planner_stats(rows, 'w', 'apf', 'none')
    assert (stats.runs, stats.complete, stats.median_iterations) == (3, 1, 31)
    assert (stats.runs_crossing, stats.segments_crossing) == (1, 3)
    assert (stats.least_robot_distance, stats.median_robot_distance) == (0.0, 0.1)
    assert stats.failures == {'trapped': 2, 'orbiting': 0, 'crossing': 1, 'unfinished': 0}
    assert stats.median_path_ratio == 1.2   # complete runs only
    assert failure_sentence('w', 'apf', [stats]) == (
        '`apf` on `w` completes 1 of 3 runs (33%); of the 2 that do not, 2 with a robot '
        'trapped; 1 of 3 runs cross an obstacle.')
    assert summary_sentence('apf', {'w': [stats]}) == (
        '`apf` fails on `w` (2 of 3 runs incomplete; runs by class: trapped 2, crossing 1).')
    clean = planner_stats(rows, 'w', 'paper', 60.0)
    assert clean.least_robot_distance is None
    assert summary_sentence('paper', {'w': [clean], 'v': [clean]}) == (
        '`paper` completes every run without crossing an obstacle on `w` and `v`.')
