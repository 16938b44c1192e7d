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

"""``experiments --ros`` on a tiny cell writes the very numbers the headless run writes."""

import io

import pytest
from swarm_route_core.scenario import Scenario
from swarm_route_tools.studies.experiment_folder import read_rows
from swarm_route_tools.studies.experiment_plan import ExperimentPlan
from swarm_route_tools.studies.experiments import run_experiments

# Seed 1 with 9 robots at 90 deg completes in 35 iterations with 12 drifts: every part of
# the method (PSO, sensing, broadcast obstacles, drift) shapes these numbers.
CELL = {'robots': (9,), 'angles': (90.0,), 'seeds': 1}
SAME = ('complete', 'iterations', 'drifts', 'blocked', 'reached', 'lost', 'inside_obstacle',
        'segment_crossings', 'lower_bound_iterations', 'scenario_digest')
CLOSE = ('mean_path_length', 'max_path_length', 'path_ratio', 'min_robot_distance')


def plan(tmp_path, name, **changes):
    return ExperimentPlan(base=Scenario(max_iterations=80), out=str(tmp_path / name),
                          figures=False, **CELL, **changes)


@pytest.mark.ros
@pytest.mark.parametrize('single_process, mode', [(True, 'ros-one-process'),
                                                  (False, 'ros-processes')])
def test_ros_cell_equals_headless(tmp_path, ros_domain_id, single_process, mode):
    headless = plan(tmp_path, 'headless')
    ros = plan(tmp_path, 'ros', ros=True, single_process=single_process,
               domain_id=ros_domain_id)
    assert not run_experiments(headless, io.StringIO()).interrupted
    outcome = run_experiments(ros, io.StringIO())
    assert not outcome.interrupted and outcome.failures == [] and outcome.runs_now == 1
    (a,), (b,) = read_rows(f'{headless.out}/runs.csv'), read_rows(f'{ros.out}/runs.csv')
    assert a['complete'] == 1 and a['iterations'] == 35 and a['drifts'] > 0
    for column in SAME:
        assert b[column] == a[column], column
    for column in CLOSE:
        assert b[column] == pytest.approx(a[column], rel=1e-12, abs=1e-12), column
    assert f'"{mode}"' in (tmp_path / 'ros' / 'experiment.json').read_text()


@pytest.mark.ros
def test_ros_safe_planner_equals_headless(tmp_path, ros_domain_id):
    # The safe profile's rows through the nodes (one process) equal its headless rows.
    cell = {**CELL, 'robots': (6,), 'planners': ('paper', 'safe')}
    headless = ExperimentPlan(base=Scenario(max_iterations=80), out=str(tmp_path / 'h'),
                              figures=False, **cell)
    ros = ExperimentPlan(base=Scenario(max_iterations=80), out=str(tmp_path / 'r'),
                         figures=False, ros=True, single_process=True,
                         domain_id=ros_domain_id, **cell)
    assert not run_experiments(headless, io.StringIO()).interrupted
    outcome = run_experiments(ros, io.StringIO())
    assert not outcome.interrupted and outcome.failures == [] and outcome.runs_now == 2
    rows = {r['planner']: r for r in read_rows(f'{headless.out}/runs.csv')}
    ros_rows = {r['planner']: r for r in read_rows(f'{ros.out}/runs.csv')}
    assert set(rows) == set(ros_rows) == {'paper', 'safe'}
    assert rows['safe']['complete'] == 1 and rows['safe']['min_robot_distance'] >= 0.3
    for planner in rows:
        for column in SAME:
            assert ros_rows[planner][column] == rows[planner][column], (planner, column)
        for column in CLOSE:
            assert ros_rows[planner][column] == pytest.approx(
                rows[planner][column], rel=1e-12, abs=1e-12), (planner, column)


@pytest.mark.ros
def test_ros_unicycle_episodes_equal_headless(tmp_path, ros_domain_id):
    # Two seeds as episodes of one swarm on the stand-in's bases: every column but the wall
    # time is the headless driven run's (the lengths and distances come from every tick).
    cell = {'robots': (3,), 'angles': (90.0,), 'seeds': 2}
    base = Scenario(max_iterations=80, base='unicycle')
    headless = ExperimentPlan(base=base, out=str(tmp_path / 'h'), figures=False, **cell)
    ros = ExperimentPlan(base=base, out=str(tmp_path / 'r'), figures=False, ros=True,
                         single_process=True, domain_id=ros_domain_id, **cell)
    assert not run_experiments(headless, io.StringIO()).interrupted
    outcome = run_experiments(ros, io.StringIO())
    assert not outcome.interrupted and outcome.failures == [] and outcome.runs_now == 2
    rows, ros_rows = read_rows(f'{headless.out}/runs.csv'), read_rows(f'{ros.out}/runs.csv')
    assert [r['seed'] for r in rows] == [r['seed'] for r in ros_rows] == [1, 2]
    assert [r['complete'] for r in rows] == [1, 0]   # seed 2 stops at the 80-iteration limit
    for row, ros_row in zip(rows, ros_rows):
        assert {k: v for k, v in ros_row.items() if k != 'wall_time_s'} == {
            k: v for k, v in row.items() if k != 'wall_time_s'}
