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

"""``experiments --readings``: the readings, their scores against the tables, the files."""

from experiments_support import csv_rows, parse, run
import pytest
from swarm_route_core.scenario import Scenario
from swarm_route_tools.studies import readings
from swarm_route_tools.studies.report_stats import PAPER_TABLES
from swarm_route_tools.studies.run_rows import run_key

SMALL = ['--robots', '6,8', '--seeds', '2', '--max-iterations', '120', '--jobs', '1']


def test_every_combination_is_a_reading_with_its_own_name():
    every = readings.all_readings(readings.choice_fields('all'))
    assert len(every) == 2 ** 7
    labels = {readings.reading_label(r) for r in every}
    assert len(labels) == len(every) and readings.DEFAULT_LABEL in labels
    assert 'component+after_move' in labels
    two = readings.all_readings(readings.choice_fields('arrival,velocity_clamp'))
    assert [readings.reading_label(r) for r in two] == [
        'default', 'after_move', 'component', 'component+after_move']
    with pytest.raises(ValueError, match="unknown choice 'speed'; known: all, velocity_clamp"):
        readings.choice_fields('arrival,speed')


def _rows(label, best):
    # One complete run per cell of the tables at ``best(angle, robots)`` iterations and
    # one that ran out of iterations.
    rows = []
    for angle, table in PAPER_TABLES.items():
        for robots in table:
            for seed, (complete, iterations) in enumerate(
                    [(1, best(angle, robots)), (0, 120)], start=1):
                rows.append({'scenario': label, 'planner': 'paper', 'robots': robots,
                             'angle_deg': f'{angle:g}', 'seed': seed, 'complete': complete,
                             'iterations': iterations, 'wall_time_s': 0.001,
                             'path_ratio': None, 'lower_bound_iterations': 24,
                             'segment_crossings': 0, 'inside_obstacle': 0})
    return rows


def test_scores_measure_the_distance_to_the_tables_and_the_trend():
    exact = _rows('exact', lambda angle, robots: PAPER_TABLES[angle][robots][0])
    flat = _rows('flat', lambda angle, robots: 30)
    scenarios = {'exact': Scenario(max_iterations=120), 'flat': Scenario(max_iterations=120)}
    scores = readings.score_readings(exact + flat, scenarios, (6, 8, 9, 10, 12), 2)
    assert [s.label for s in scores] == ['exact', 'flat']
    first, second = scores
    assert first.distance_best == 0.0 and first.values_match and first.falls
    assert first.falls_strictly and first.success_rate == 0.5 and not first.completes
    paper = [v[0] for table in PAPER_TABLES.values() for v in table.values()]
    assert second.distance_best == pytest.approx(sum(abs(v - 30) for v in paper) / 10)
    assert second.slopes == {90.0: 0.0, 60.0: 0.0} and not second.falls
    # A cell where nothing completes counts as max_iterations.
    missing = [r for r in exact if not (r['robots'] == 6 and r['angle_deg'] == '90')]
    score, = readings.score_readings(missing, {'exact': Scenario(max_iterations=120)},
                                     (6, 8, 9, 10, 12), 2)
    assert score.distance_best == pytest.approx((120 - 44) / 10)
    text = readings.readings_markdown(scores, (6, 8, 9, 10, 12), 2, {'runs_now': 40})
    assert "Tables I and II's best-of-20 iterations" in text
    assert '1 of 2 readings reproduce it: `exact`' in text
    assert 'iterations decrease at every added robot' in text
    assert 'no reading reproduces it' in text   # the success claim: half the runs fail


def test_the_readings_study_writes_its_files_and_resumes(tmp_path, capsys):
    out = tmp_path / 'study'
    argv = [*SMALL, '--readings', 'arrival,initial_velocity', '--out', str(out)]
    assert run(argv) == 0
    assert '32 runs now, 0 reused' in capsys.readouterr().out
    rows = csv_rows(out / 'runs.csv')
    assert len(rows) == 4 * 2 * 2 * 2 and len({run_key(r) for r in rows}) == len(rows)
    assert {r['scenario'] for r in rows} == {'default', 'after_move', 'zero',
                                             'zero+after_move'}
    cells = csv_rows(out / 'readings.csv')
    assert len(cells) == 4 * 2 * 2
    assert {c['reading'] for c in cells if c['rank'] == '1'} == {cells[0]['reading']}
    assert (out / 'readings_best_of_20.png').stat().st_size > 10_000
    text = (out / 'readings.md').read_text(encoding='utf-8')
    assert '4 readings' in text and '## The ranking' in text
    assert "| when a robot's arrival is judged |" in text
    # The rows are those of the single runs.
    default = [r for r in rows if r['scenario'] == 'zero' and r['seed'] == '2'
               and r['robots'] == '8' and r['angle_deg'] == '60'][0]
    alone = readings.reading_row(('zero', 'paper', Scenario(
        robots=8, seed=2, drift_angle_deg=60.0, max_iterations=120, initial_velocity='zero')))
    assert int(default['iterations']) == alone['iterations']
    assert default['scenario_digest'] == alone['scenario_digest']
    assert run(argv) == 0
    assert '0 runs now, 32 reused' in capsys.readouterr().out


@pytest.mark.parametrize('extra, message', [
    (['--readings', 'speed'], "unknown choice 'speed'"),
    (['--readings', '--ros'], 'neither --ros nor --planner'),
    (['--readings', '--planner', 'safe'], 'neither --ros nor --planner'),
    (['--scheduler', 'tcp://127.0.0.1:9', '--ros'], 'cannot run with --ros'),
])
def test_bad_readings_arguments_name_the_problem(extra, message, capsys):
    assert run([*SMALL, *extra]) == 2
    assert message in capsys.readouterr().err


def test_the_default_output_folder_of_a_study_is_readings():
    from swarm_route_tools.studies import experiments_cli
    assert experiments_cli.plan_from_arguments(parse(['--readings', 'arrival'])).out == 'readings'
    assert experiments_cli.plan_from_arguments(parse([])).out == 'experiments'


def test_a_folder_of_the_default_reading_keeps_its_manifest():
    # Folders made before the readings existed resume: their manifest names no reading.
    from swarm_route_tools.studies.experiment_folder import manifest
    from swarm_route_tools.studies.experiments_cli import plan_from_arguments
    plan = plan_from_arguments(parse([]))
    assert 'arrival' not in manifest(plan)['scenarios']['default']
    study = plan_from_arguments(parse(['--readings', 'arrival']))
    assert manifest(study)['scenarios']['after_move']['arrival'] == 'after_move'
