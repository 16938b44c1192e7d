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

"""The ``experiments`` command headless: files, columns, best-of values, resume, refusal."""

import csv
import math
import re

from experiments_support import _Exit, csv_rows, parse, run
import pytest
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.simulator import simulate
from swarm_route_tools.studies import headless_runs
from swarm_route_tools.studies.report_sentences import trend
from swarm_route_tools.studies.report_stats import cell_stats
from swarm_route_tools.studies.run_rows import NO_DRIFT, RUN_COLUMNS, run_key

SMALL = ['--robots', '6,9', '--angles', '60,90', '--seeds', '2', '--max-iterations', '150']
FIGURES = ('iterations_vs_robots.png', 'fig3_no_drift.png', 'fig4_drift60.png',
           'fig5_drift90_closeup.png', 'fig6_drift60_closeup.png')


def report_best(report_text, title, robots):
    """Return the best-of cell of ``robots`` in the table under ``## title``."""
    section = report_text.split(f'## {title}', 1)[1].split('\n## ', 1)[0]
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip('|').split('|')]
        if cells and cells[0] == str(robots):
            match = re.match(r'(\d+) \(seed \d+\)$', cells[3])
            return int(match.group(1)) if match else None
    raise AssertionError(f'no row for {robots} robots under {title}')


def test_small_grid_writes_every_file_with_the_right_rows(tmp_path, capsys):
    out = tmp_path / 'exp'
    assert run([*SMALL, '--jobs', '1', '--out', str(out)]) == 0
    for name in ('runs.csv', 'report.md', 'experiment.json') + FIGURES:
        assert (out / name).stat().st_size > 0, name
    with open(out / 'runs.csv', newline='', encoding='utf-8') as stream:
        assert next(csv.reader(stream)) == list(RUN_COLUMNS)
    rows = csv_rows(out / 'runs.csv')
    assert len(rows) == 8
    assert {(int(r['robots']), r['angle_deg'], int(r['seed'])) for r in rows} == {
        (n, a, s) for n in (6, 9) for a in ('60', '90') for s in (1, 2)}
    # The same seed gives the same layout at every angle: the runs are comparable.
    digests = {(r['robots'], r['seed']): set() for r in rows}
    for r in rows:
        digests[(r['robots'], r['seed'])].add(r['scenario_digest'])
    assert all(len(d) == 2 for d in digests.values())   # drift angle is in the digest
    known = next(r for r in rows if (r['robots'], r['angle_deg'], r['seed']) == ('9', '60', '1'))
    # 39: a regression pin (as `simulate --seed 1`, copied from its output). Independently:
    # the grid's run is the headless simulation of the same scenario, and no run beats the
    # straight-line lower bound.
    assert known['complete'] == '1' and known['iterations'] == '39'
    record = simulate(resolve(Scenario(robots=9, seed=1, drift_angle_deg=60.0,
                                       max_iterations=150)))
    assert (record.complete, record.iterations) == (True, 39)
    for r in rows:
        # The farthest start's distance to the completion disk (radius 1 about (18, 18)),
        # covered at v_max = 1 a step at best.
        starts = resolve(Scenario(robots=int(r['robots']), seed=int(r['seed']))).starts
        bound = math.ceil(max(math.dist(s, (18.0, 18.0)) for s in starts) - 1.0)
        assert r['complete'] == '0' or int(r['iterations']) >= bound
    report = (out / 'report.md').read_text(encoding='utf-8')
    checked = 0
    for title, angle in (('Table I: 90° angular drift', '90'),
                         ('Table II: 60° angular drift', '60')):
        for robots in (6, 9):
            complete = [int(r['iterations']) for r in rows if r['angle_deg'] == angle
                        and r['robots'] == str(robots) and r['complete'] == '1']
            expected = min(complete) if complete else None
            assert report_best(report, title, robots) == expected, (title, robots)
            checked += expected is not None
    assert checked >= 3   # the comparison is against real numbers, not only dashes
    assert '| 9 | 37 | 0.551 |' in report   # the paper's numbers sit beside ours
    assert 'seed' in report.split('## Figures', 1)[1]
    # runs.csv's failure column names the classes: the report defines each (issue 33).
    classes = report.split('## Failure classes', 1)[1].split('##', 1)[0]
    names = ('orbiting', 'trapped', 'unfinished', 'crossing')
    assert all(f'**{name}**' in classes for name in names)
    assert '8 runs now, 0 reused' in capsys.readouterr().out


def test_an_interrupted_run_resumes_without_repeating_finished_runs(tmp_path, monkeypatch):
    out = tmp_path / 'exp'
    argv = [*SMALL, '--jobs', '1', '--no-figures', '--out', str(out)]
    real = headless_runs.headless_row
    calls = []

    def interrupted_after_three(scenario, *how):
        if len(calls) == 3:
            raise KeyboardInterrupt
        calls.append((scenario.robots, scenario.drift_angle_deg, scenario.seed))
        return real(scenario, *how)

    monkeypatch.setattr(headless_runs, 'headless_row', interrupted_after_three)
    assert run(argv) == 130
    first = (out / 'runs.csv').read_text(encoding='utf-8')
    assert len(first.splitlines()) == 1 + 3
    assert not (out / 'report.md').exists()
    # A row the killed writer left half-written is dropped, not parsed.
    with open(out / 'runs.csv', 'a', encoding='utf-8') as stream:
        stream.write('9,60,2,1,4')
    calls.clear()
    monkeypatch.setattr(headless_runs, 'headless_row', lambda s, *how: (
        calls.append((s.robots, s.drift_angle_deg, s.seed)) or real(s, *how)))
    assert run(argv) == 0
    assert len(calls) == 5
    text = (out / 'runs.csv').read_text(encoding='utf-8')
    assert text.startswith(first)   # the finished rows are untouched
    rows = csv_rows(out / 'runs.csv')
    assert len(rows) == 8 and len({run_key(r) for r in rows}) == 8
    assert (out / 'report.md').exists()


def test_a_rerun_reuses_rows_and_may_widen_the_grid(tmp_path, capsys):
    out = tmp_path / 'exp'
    base = ['--angles', '60', '--max-iterations', '150', '--jobs', '1', '--no-figures',
            '--out', str(out)]
    assert run(['--robots', '6', '--seeds', '2', *base]) == 0
    before = (out / 'runs.csv').read_text(encoding='utf-8')
    assert run(['--robots', '6,9', '--seeds', '3', *base]) == 0
    assert '4 runs now, 2 reused' in capsys.readouterr().out
    assert (out / 'runs.csv').read_text(encoding='utf-8').startswith(before)
    assert len(csv_rows(out / 'runs.csv')) == 6


def test_parallel_jobs_give_the_same_rows(tmp_path):
    argv = ['--robots', '6,9', '--angles', '90', '--seeds', '2', '--max-iterations', '150',
            '--no-figures']
    assert run([*argv, '--jobs', '1', '--out', str(tmp_path / 'one')]) == 0
    assert run([*argv, '--jobs', '2', '--out', str(tmp_path / 'two')]) == 0

    def without_time(path):
        return sorted(tuple(v for k, v in r.items() if k != 'wall_time_s')
                      for r in csv_rows(path))

    assert without_time(tmp_path / 'one' / 'runs.csv') == without_time(
        tmp_path / 'two' / 'runs.csv')


def test_other_settings_in_the_same_folder_are_refused(tmp_path, capsys):
    out = tmp_path / 'exp'
    argv = ['--robots', '6', '--angles', '60', '--seeds', '1', '--jobs', '1', '--no-figures',
            '--out', str(out)]
    assert run([*argv, '--max-iterations', '150']) == 0
    before = (out / 'runs.csv').read_text(encoding='utf-8')
    capsys.readouterr()
    assert run([*argv, '--max-iterations', '100']) == 2
    error = capsys.readouterr().err.strip()
    assert error.startswith('swarm-route experiments: error: ')
    assert 'scenarios.default.max_iterations' in error and 'another --out' in error
    assert (out / 'runs.csv').read_text(encoding='utf-8') == before


@pytest.mark.parametrize('argv, message', [
    (['--robots', '6,x'], 'comma-separated list of integers'),
    (['--robots', '0'], 'robot counts must be >= 1'),
    (['--angles', '180'], 'angles must lie in (0, 180)'),
    (['--seeds', '0'], 'must be an integer >= 1'),
])
def test_bad_arguments_name_the_problem(argv, message):
    with pytest.raises(_Exit, match=re.escape(message)):
        parse(argv)


def test_single_process_needs_ros(capsys):
    assert run(['--single-process']) == 2
    assert '--single-process needs --ros' in capsys.readouterr().err


def _row(robots, angle, seed, complete, iterations, crossings=0):
    return {'robots': robots, 'angle_deg': angle, 'seed': seed, 'complete': complete,
            'iterations': iterations, 'wall_time_s': 0.01 * iterations, 'path_ratio': 1.5,
            'lower_bound_iterations': 24, 'segment_crossings': crossings,
            'inside_obstacle': 0}


def test_cell_statistics_count_only_complete_runs():
    rows = [_row(6, '60', 1, 1, 40), _row(6, '60', 2, 0, 500, crossings=2),
            _row(6, '60', 3, 1, 30), _row(6, '60', 4, 1, 50), _row(8, '60', 1, 1, 20),
            _row(6, '90', 1, 1, 10)]
    stats = cell_stats(rows, 6, 60.0)
    assert (stats.runs, stats.complete, stats.best, stats.best_seed) == (4, 3, 30, 3)
    assert (stats.median, stats.mean, stats.std) == (40, 40.0, 10.0)
    assert stats.success_rate == 0.75 and stats.runs_crossing == 1
    assert stats.best_time_s == pytest.approx(0.30)
    empty = cell_stats([_row(6, NO_DRIFT, 1, 0, 500)], 6, NO_DRIFT)
    assert empty.best is None and empty.median is None and empty.std is None


@pytest.mark.parametrize('series, kind, exceptions', [
    ([(6, 44), (8, 38), (9, 37)], 'strictly decreasing', []),
    ([(6, 44), (8, 44), (9, 37)], 'non-increasing', ['6 -> 8 robots: 44 -> 44']),
    ([(6, 25), (8, 35), (9, 28)], 'not monotone', ['6 -> 8 robots: 25 -> 35']),
    ([(6, 25), (8, None), (9, 28)], 'not monotone', ['6 -> 9 robots: 25 -> 28']),
    ([(6, 25)], 'undefined', []),
])
def test_trend_names_every_step_that_does_not_fall(series, kind, exceptions):
    assert trend(series) == (kind, exceptions)
