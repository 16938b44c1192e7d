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

"""Arrival at scale: the disk that packs robots of a radius, and where the rule applies."""

import itertools
import math

import pytest
from swarm_route_core.method.particle import MethodParameters
from swarm_route_core.result import result_dict, RunRecord
from swarm_route_core.safe.arrival import (arrival_radius, ARRIVAL_RULE, crowded, lattice_slot,
                                           packing_radius)
from swarm_route_core.safe.move_checks import arrival_slot
from swarm_route_core.scenario import load_scenario, resolve, ResolvedScenario, Scenario
from swarm_route_core.simulator import simulate
from swarm_route_core.world.geometry import World


@pytest.mark.parametrize('robots, rings', [(1, 0.0), (7, 1.0), (19, 2.0), (37, 3.0)])
def test_packing_radius_of_full_hexagons(robots, rings):
    # 1, 7, 19, 37 robots fill the hexagonal lattice's rings 0..k exactly: the disk reaches
    # the k-th ring's corners, k spacings of two radii from the target.
    assert packing_radius(robots, 0.15) == pytest.approx(rings * 0.3)


def test_packing_radius_grows_like_the_area():
    # Hexagonal density: N robots take N * (sqrt(3) / 2) (2 r)^2 of area.
    for robots in (100, 200, 400):
        area = robots * math.sqrt(3.0) / 2.0 * 0.3 ** 2
        assert packing_radius(robots, 0.15) == pytest.approx(math.sqrt(area / math.pi),
                                                             rel=0.15)
    assert packing_radius(8, 0.15) > packing_radius(7, 0.15)


def test_arrival_radius_rule():
    # Point robots and swarms the completion disk holds keep the completion distance.
    assert arrival_radius(1.0, 100, 0.0) == 1.0
    assert arrival_radius(1.0, 12, 0.15) == 1.0
    assert arrival_radius(1.0, 37, 0.15) == 1.0      # rings 0..3 of spacing 0.3 reach 0.9
    assert not crowded(1.0, 37, 0.15) and crowded(1.0, 100, 0.15)
    # 100 robots of radius 0.15 are crowded: their slots are the 100 points nearest the
    # target of the lattice of spacing 1.25 x 0.3 = 0.375. The lattice's points i a + j b
    # lie at spacing x sqrt(i^2 + i j + j^2); the squared norms 0, 1, 3, 4, 7, 9, 12, 13,
    # 16, 19, 21, 25, 27 hold 1, 6, 6, 6, 12, 6, 6, 12, 6, 12, 12, 6, 6 points (97 in all),
    # and norm^2 28 the next 12: the 100th slot is at 0.375 sqrt(28). The disk is that plus
    # a radius.
    assert arrival_radius(1.0, 100, 0.15) == pytest.approx(0.375 * math.sqrt(28.0) + 0.15)


@pytest.mark.parametrize('robots, norm', [(98, 28), (200, 57)])
def test_the_crowded_arrival_radius_reaches_the_farthest_slot_of_any_count(robots, norm):
    # Counting the lattice's points by squared norm as above: norms up to 27 hold 97 points,
    # 28 the next 12 (109), then 31 (121), 36 (127), 37 (139), 39 (151), 43 (163), 48 (169),
    # 49 (18 points: 7 a and 5 a + 3 b, 187), 52 (199), 57 (211). So the 98th slot is the
    # first of norm 28 (the 97th of norm 27), the 200th the first of norm 57 (the 199th of
    # 52): the farthest slot, not the one before it, sets the disk.
    assert crowded(1.0, robots, 0.15)
    assert arrival_radius(1.0, robots, 0.15) == pytest.approx(0.375 * math.sqrt(norm) + 0.15)


@pytest.mark.parametrize('robots, radius', [(0, 0.15), (5, 0.0), (5, -1.0), (5, math.nan)])
def test_packing_radius_refuses_bad_values(robots, radius):
    with pytest.raises(ValueError, match='robots|radius'):
        packing_radius(robots, radius)


def test_method_parameters_and_scenario_agree():
    params = MethodParameters(target=(55.0, 55.0), world=World(60.0, 60.0), v_max=1.0,
                              robot_radius=0.15, swarm_size=100)
    assert params.completion_radius == 1.0
    assert params.arrival_radius == arrival_radius(1.0, 100, 0.15) > packing_radius(100, 0.15)
    with pytest.raises(ValueError, match='swarm size'):
        MethodParameters(target=(1.0, 1.0), world=World(2.0, 2.0), v_max=1.0, swarm_size=0)
    scenario = load_scenario('scenarios/scale/large.yaml')
    assert scenario.robots == 100
    assert scenario.with_profile('safe').arrival_radius == params.arrival_radius
    assert scenario.with_profile('paper').arrival_radius == 1.0


def test_result_states_the_rule():
    result = result_dict(simulate(resolve(load_scenario('scenarios/paper.yaml'))))
    assert result['arrival'] == {'radius': 1.0, 'rule': ARRIVAL_RULE}
    assert all(r['reached'] for r in result['robots']) == result['complete']


def test_a_crowded_swarm_has_a_slot_a_robot_apart_from_each_other():
    slots = [lattice_slot(100, 0.15, robot) for robot in range(100)]
    assert slots[0] == (0.0, 0.0)                        # robot 0 on the target
    assert slots[1] == pytest.approx((0.375, 0.0))       # then ring 1 from the +x axis on
    assert slots[2] == pytest.approx((0.375 / 2, 0.375 * math.sqrt(3.0) / 2))
    assert len(set(slots)) == 100
    gaps = [math.dist(a, b) for a, b in itertools.combinations(slots, 2)]
    assert min(gaps) == pytest.approx(0.375)
    # Every slot lies within the arrival disk, at least a robot radius inside its edge.
    radius = arrival_radius(1.0, 100, 0.15)
    assert max(math.hypot(*slot) for slot in slots) == pytest.approx(radius - 0.15)
    assert lattice_slot(100, 0.15, 100) == slots[0]


def test_a_crowded_swarm_aims_each_robot_at_a_slot_of_its_own():
    # The completion disk (radius 1) cannot hold 100 robots of radius 0.15: each robot's
    # point is its own, 1.25 diameters from any other's, all within the arrival disk.
    target = (10.0, 12.0)
    points = [arrival_slot(target, 1.0, 0.15, robot, 100) for robot in range(100)]
    assert points[0] == target
    assert min(math.dist(a, b) for a, b in itertools.combinations(points, 2)) == (
        pytest.approx(0.375))
    assert max(math.dist(p, target) for p in points) == pytest.approx(
        0.375 * math.sqrt(28.0))
    # 12 such robots fit the disk: they share the sunflower's slots inside it.
    few = {arrival_slot(target, 1.0, 0.15, robot, 12) for robot in range(12)}
    assert all(math.dist(p, target) < 1.0 for p in few)


def test_reached_is_judged_against_the_arrival_radius_not_the_completion_distance():
    # 100 robots of radius 0.15: the arrival radius is 0.375 sqrt(28) + 0.15 = 2.134 (see
    # test_arrival_radius_rule), the completion distance 1. Robots end 0.5, 1.5, 2.1 and 2.2
    # units from the target; the rest stay at their starts, far away.
    scenario = Scenario(robots=100, robot_radius=0.15, max_iterations=1)
    target = scenario.target
    ends = {0: 0.5, 1: 1.5, 2: 2.1, 3: 2.2}
    starts = tuple((1.0 + 0.4 * (i % 10), 1.0 + 0.4 * (i // 10)) for i in range(100))
    routes = [[start, (target[0] - ends[i], target[1]) if i in ends else start]
              for i, start in enumerate(starts)]
    record = RunRecord(ResolvedScenario(scenario, (), starts), False, 1, 'fixture', routes,
                       [[0] for _ in routes])
    result = result_dict(record)
    assert result['arrival']['radius'] == pytest.approx(0.375 * math.sqrt(28.0) + 0.15)
    assert [r['reached'] for r in result['robots'][:5]] == [True, True, True, False, False]
    assert sum(r['reached'] for r in result['robots']) == 3
