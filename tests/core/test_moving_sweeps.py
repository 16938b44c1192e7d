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

"""The safe profile keeps out of the space moving obstacles sweep, in continuous time."""

import glob

import pytest
from swarm_route_core.result import result_dict
from swarm_route_core.safe.flight_plan import flight_plan
from swarm_route_core.safe.sweeps import dodge, Sweeps, sweeps
from swarm_route_core.scenario import load_scenario, resolve
from swarm_route_core.simulator import simulate
from swarm_route_core.world.geometry import Rectangle, World
from swarm_route_core.world.moving import Sighting
from swarm_route_core.world.swept import meets

WORLD = World(20.0, 20.0)
RADIUS = 0.15
# A bar 0.3 wide, 4 long, seen at iteration 0 at x in [3.6, 3.9], sweeping east 1 unit an
# iteration: during step 1 it passes over x = 4.25, which neither of its positions at the
# iterations covers (grown by the radius: x in [3.45, 4.05], then [4.45, 5.05]).
BAR = Sighting(Rectangle(7, 3.6, 3.0, 3.9, 7.0), (1.0, 0.0), 0)


def test_a_thin_fast_bar_is_seen_between_the_iterations():
    sweep = Sweeps((BAR,), 1, WORLD, RADIUS, 4)
    here = (4.25, 5.0)
    assert not BAR.predicted(0, WORLD).inflated(RADIUS).contains(here)
    assert not BAR.predicted(1, WORLD).inflated(RADIUS).contains(here)
    assert not sweep.step_clear(here, here)        # standing still, it comes over
    assert not sweep.step_clear(here, (3.25, 5.0))     # west, towards it: met
    assert not sweep.step_clear(here, (4.25, 6.25))    # north: not out of its way in time
    assert sweep.step_clear(here, (5.25, 5.0))         # east, ahead of it at its speed
    # After the step a point ahead of it is clear until the bar arrives there: (6.5, 5)
    # is met once the bar's front (3.9 + t, grown) reaches 6.35, 1.45 after the step.
    assert sweep.clear_for((6.5, 5.0)) == pytest.approx(1.45, abs=1e-6)
    assert sweep.clear_for((1.0, 5.0)) == 4.0      # behind it: clear over the look-ahead
    assert sweeps((BAR,), 1, WORLD, RADIUS, 4) == sweep
    assert hash(sweeps((BAR,), 1, WORLD, RADIUS, 4)) == hash(sweep)
    assert sweeps((BAR,), 2, WORLD, RADIUS, 4) != sweep
    assert not Sweeps((), 1, WORLD, RADIUS, 4)


def test_a_move_meeting_the_bar_dodges_it_within_its_cell():
    sweep = Sweeps((BAR,), 1, WORLD, RADIUS, 4)
    start = (4.25, 5.0)
    # Wanting to go west through it; the cell allows nothing north of y = 5.5.
    end = dodge(start, (3.6, 5.0), sweep, [], lambda p: p[1] <= 5.5, WORLD, 1.0)
    assert sweep.step_clear(start, end) and end[1] <= 5.5
    assert meets(start, end, BAR.knots(0, 1, WORLD), 0.0) is False
    # A static wall east of it is not passed through.
    wall = Rectangle(0, 5.2, 0.0, 5.4, 20.0)
    end = dodge(start, (3.6, 5.0), sweep, [wall], lambda p: True, WORLD, 1.0)
    assert not wall.crossed_by(start, end) and sweep.step_clear(start, end)


def test_the_flight_plan_takes_a_robot_out_of_the_bars_way_on_the_way_too():
    layers = tuple((BAR.predicted(k, WORLD).inflated(RADIUS),) for k in range(1, 6))
    sweep = Sweeps((BAR,), 1, WORLD, RADIUS, 4)
    here, far = (4.25, 5.0), (15.0, 15.0)
    # By the layers alone the bar never holds (4.25, 5) at an iteration ...
    assert flight_plan([here, far], layers[:1], WORLD, 1.0, RADIUS) == {}
    # ... in continuous time it passes over it: the robot flees, on a move clear of it.
    plan = flight_plan([here, far], layers[:1], WORLD, 1.0, RADIUS, sweep)
    assert set(plan) == {here} and sweep.step_clear(here, plan[here])
    assert plan[here][0] > 5.0    # ahead of it, across where it is when the step ends


MOVING_WORLDS = sorted(glob.glob('scenarios/hard/moving*.yaml'))


def test_every_moving_world_is_there():
    assert {'scenarios/hard/moving.yaml', 'scenarios/hard/moving_fast.yaml',
            'scenarios/hard/moving_lanes.yaml', 'scenarios/hard/moving_bars.yaml'} <= set(
        MOVING_WORLDS)


@pytest.mark.parametrize('path', ['scenarios/hard/moving.yaml', 'scenarios/hard/moving_fast.yaml',
                                  'scenarios/hard/moving_lanes.yaml'])
def test_the_safe_profile_meets_no_moving_obstacle_on_the_way(path):
    base = load_scenario(path)
    paper_contacts = 0
    for seed in (1, 2):
        safe = result_dict(simulate(resolve(base.with_overrides(seed=seed).with_profile('safe'))))
        assert safe['complete']
        assert safe['violations']['moving_contacts'] == 0
        assert safe['violations']['inside_obstacle'] == 0
        paper = result_dict(simulate(resolve(base.with_overrides(
            seed=seed, max_iterations=150).with_profile('paper'))))
        paper_contacts += paper['violations']['moving_contacts']
    assert paper_contacts > 0   # the worlds are no easy ones: the paper's robots are hit


def test_the_issue_example_is_clear_now():
    # Issue 34: moving.yaml, safe profile, seed 9: robot 4's step 48 went through obstacle 6.
    resolved = resolve(load_scenario('scenarios/hard/moving.yaml').with_overrides(
        seed=9).with_profile('safe'))
    result = result_dict(simulate(resolved))
    assert result['complete'] and result['violations']['moving_contacts'] == 0
