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

"""Pictures that show what the summary counts, and the JSON's list of where (issue 33)."""

import matplotlib
import pytest
from swarm_route_core.judge.metrics import (count_crossings, count_inside, crossing_places,
                                            inside_places)
from swarm_route_core.result import result_dict
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.simulator import simulate
from swarm_route_core.world.geometry import Rectangle
from swarm_route_tools.studies.figures import iterations_vs_robots
from swarm_route_tools.studies.plots import draw_routes, outcome_title, scenario_label

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402, I100, after the backend

BOX = Rectangle(7, 2.0, 2.0, 4.0, 4.0)


def test_the_places_are_where_the_counts_count():
    # Robot 0 jumps through the box (segment 1 -> 2), robot 1 stops inside it at step 1.
    routes = [[(0.0, 3.0), (1.0, 3.0), (5.0, 3.0)], [(3.0, 0.0), (3.0, 3.0)]]
    assert crossing_places(routes, [BOX]) == [(0, 2, (7,)), (1, 1, (7,))]
    assert inside_places(routes, [BOX]) == [(1, 1, (7,))]
    assert count_crossings(routes, [BOX]) == 2 and count_inside(routes, [BOX]) == 1
    # A moving box: at iteration 2 it has gone, so robot 0's jump crosses nothing.
    moving = [BOX, BOX, Rectangle(7, 10.0, 10.0, 11.0, 11.0)]
    assert crossing_places(routes, lambda k: [moving[k]]) == [(1, 1, (7,))]
    assert crossing_places(routes, []) == [] and inside_places([[]], [BOX]) == []


@pytest.mark.parametrize('scenario, crossings, inside', [
    (Scenario(), 2, 0), (Scenario(base='unicycle'), 9, 8)])
def test_the_json_lists_every_crossing_and_position_inside(scenario, crossings, inside):
    # The demo (2 crossings) and demo --base unicycle with the paper profile (9 and 8).
    record = simulate(resolve(scenario))
    v = result_dict(record)['violations']
    assert (v['segment_crossings'], v['inside_obstacle']) == (crossings, inside)
    assert len(v['crossings']) == crossings and len(v['inside_positions']) == inside
    for place in v['crossings'] + v['inside_positions']:
        assert 0 <= place['robot'] < scenario.robots and 1 <= place['iteration'] <= \
            record.iterations and place['obstacles']
    assert {p['iteration'] for p in v['crossings']} <= set(range(1, record.iterations + 1))


def labels_and_title(result, **options):
    figure, axes = plt.subplots()
    draw_routes(axes, result, **options)
    legend = [text.get_text() for text in axes.get_legend().get_texts()]
    title = axes.get_title()
    plt.close(figure)
    return legend, title


def test_a_routes_picture_marks_crossings_insides_starts_and_ends():
    result = result_dict(simulate(resolve(Scenario(base='unicycle'))))
    legend, title = labels_and_title(result, name='paper')
    for label in ('start', 'end', 'segment through an obstacle (9)',
                  'position inside an obstacle (8)'):
        assert label in legend
    assert title == ('paper, paper profile, unicycle base: COMPLETE after 50 iterations\n'
                     '9 robots, circular drift 60°, seed 1; 9 segments through obstacles, '
                     '8 positions inside')


def test_the_title_names_a_safe_not_complete_run():
    result = result_dict(simulate(resolve(Scenario(max_iterations=3).with_profile('safe'))))
    assert outcome_title(result, scenario_label('scenarios/hard/u_trap.yaml')).startswith(
        'u_trap, safe profile, ideal base: NOT COMPLETE after 3 iterations\n')
    assert scenario_label('<paper defaults>') == "the paper's setup"


def test_a_close_up_names_only_what_is_in_view():
    result = result_dict(simulate(resolve(Scenario())))
    legend, title = labels_and_title(result, title='close', limits=((7.0, 8.5), (16.0, 17.5)))
    assert title.startswith('close\nthe paper')
    # The drifts are there; the start region, the target, the ends and the two crossings
    # (near (9.2, 15.6)) are not.
    assert legend == ['drift']


def test_iterations_against_robots_shows_rates_and_bound(tmp_path):
    rows = [{'robots': n, 'angle_deg': a, 'seed': s, 'complete': int(s != 3),
             'iterations': 30 + s + n, 'lower_bound_iterations': 24, 'wall_time_s': 0.1,
             'path_ratio': 1.1, 'segment_crossings': 0, 'inside_obstacle': 0}
            for n in (6, 9) for a in ('60', '90') for s in (1, 2, 3)]
    path = tmp_path / 'ivr.png'
    figure_count = len(plt.get_fignums())
    iterations_vs_robots(rows, (6, 9), (90.0, 60.0), 3, str(path), paper=True)
    assert path.stat().st_size > 0 and len(plt.get_fignums()) == figure_count
