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

"""Where a swarm that did not arrive is, and what to try (issue 33)."""

from swarm_route_core.judge.whereabouts import method_whereabouts, on_edge, whereabouts
from swarm_route_core.method.particle import MethodParameters
from swarm_route_core.result import result_dict, summary_text
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.simulator import method_parameters, simulate, simulate_goals
from swarm_route_core.world.geometry import World

WORLD = World(20.0, 20.0)


def test_edges_are_the_world_boundary():
    assert on_edge((0.0, 5.0), WORLD) and on_edge((5.0, 20.0), WORLD)
    assert on_edge((20.0, 3.0), WORLD) and on_edge((3.0, 0.0), WORLD)
    assert not on_edge((0.01, 5.0), WORLD) and not on_edge((10.0, 10.0), WORLD)


def test_the_line_counts_arrived_closest_pinned_and_orbiting():
    # Target (18, 18), completion distance 1: one arrived, one orbiting at 2.5, two on the
    # world's top edge (the paper's clipped robots), one far inside.
    positions = [(18.0, 18.5), (18.0, 15.5), (18.0, 20.0), (10.0, 20.0), (5.0, 5.0)]
    text = whereabouts(positions, (18.0, 18.0), WORLD, 1.0, safe=False)
    assert text == ('1/5 robots arrived; the closest robot is 0.50 units from the target '
                    "(completion distance 1); 2 pinned at the world's edge; 2 orbiting "
                    "within 3 completion distances; try --profile safe (the paper's method "
                    '(inertia 1, positions clipped to the world) pins robots at the edge)')


def test_the_advice_fits_the_profile_and_the_swarm():
    near = [(18.0, 16.0), (16.0, 18.0)]
    assert whereabouts(near, (18.0, 18.0), WORLD, 1.0, safe=True).endswith(
        'try a larger --max-iterations (every missing robot is near the target)')
    far = [(5.0, 5.0)]
    assert whereabouts(far, (18.0, 18.0), WORLD, 1.0, safe=True).endswith(
        'try a larger --max-iterations, another --seed or a target farther from obstacles')
    assert whereabouts(far, (18.0, 18.0), WORLD, 1.0, safe=False).endswith(
        'try --profile safe (it adds constriction, a stagnation escape and the pull to the '
        'target)')
    assert whereabouts([], (18.0, 18.0), WORLD, 1.0, safe=True) == 'no robot is left'
    assert whereabouts([(18.0, 18.0)], (18.0, 18.0), WORLD, 1.0, safe=True) == (
        '1/1 robots arrived; the closest robot is 0.00 units from the target (completion '
        'distance 1)')


def test_the_coordinators_line_knows_the_safe_method():
    safe = method_parameters(Scenario().with_profile('safe'))
    paper = MethodParameters(target=(18.0, 18.0), world=WORLD, v_max=1.0)
    far = [(5.0, 5.0)]
    assert 'try a larger --max-iterations' in method_whereabouts(far, (18.0, 18.0), safe, 1.0)
    assert 'try --profile safe' in method_whereabouts(far, (18.0, 18.0), paper, 1.0)


def test_a_run_that_did_not_complete_says_where_its_robots_are():
    record = simulate(resolve(Scenario(max_iterations=3)))
    lines = summary_text(result_dict(record)).splitlines()
    assert lines[0].startswith('NOT COMPLETE after 3 iterations')
    assert lines[1].startswith('  where: 0/9 robots arrived; the closest robot is ')
    assert lines[1].endswith('try --profile safe (it adds constriction, a stagnation escape '
                             'and the pull to the target)')
    complete = summary_text(result_dict(simulate(resolve(Scenario()))))
    assert 'where:' not in complete


def test_the_paper_pins_a_served_swarm_at_the_edge_where_safe_arrives():
    # Issue 33: serve, goto 18 2, goto 18 18. The paper's method ends the second goal at
    # its limit with the whole swarm clipped to the world's edge; the safe profile (serve's
    # default now) completes both.
    goals = [((18.0, 2.0), 500), ((18.0, 18.0), 500)]
    paper = Scenario().with_profile('paper')
    record, outcomes = simulate_goals(resolve(paper), goals)
    assert [o.complete for o in outcomes] == [True, False]
    where = method_whereabouts([route[-1] for route in record.routes], (18.0, 18.0),
                               method_parameters(paper), paper.arrival_radius)
    assert where.startswith('0/9 robots arrived; the closest robot is 2.00 units from the '
                            "target (completion distance 1); 9 pinned at the world's edge")
    _, outcomes = simulate_goals(resolve(Scenario().with_profile('safe')), goals)
    assert [(o.complete, o.iterations) for o in outcomes] == [(True, 23), (True, 23)]
