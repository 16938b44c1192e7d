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
import math

from hypothesis import given, settings
from hypothesis import strategies as st
import pytest
from swarm_route_core.result import result_dict
from swarm_route_core.safe.flight_plan import flight_plan
from swarm_route_core.safe.sweeps import dodge, Sweeps, sweeps, unseen_reach, within_seen
from swarm_route_core.scenario import load_scenario, resolve
from swarm_route_core.simulator import simulate
from swarm_route_core.world.geometry import Rectangle, World
from swarm_route_core.world.moving import MovingObstacle, Sighting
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


@settings(max_examples=300, deadline=None)
@given(heading=st.floats(0.0, 2.0 * math.pi), reach=st.floats(0.0, 1.0),
       bearing=st.floats(0.0, 2.0 * math.pi), gap=st.floats(0.0, 3.0),
       course=st.floats(0.0, 2.0 * math.pi), speed=st.floats(0.0, 1.0),
       w=st.floats(0.1, 3.0), h=st.floats(0.1, 3.0))
def test_a_step_within_the_unseen_reach_meets_no_obstacle_beyond_the_sensor(
        heading, reach, bearing, gap, course, speed, w, h):
    # v_max 1, so the sensor reaches 2: an obstacle no robot sees is farther than that.
    v_max, radius = 1.0, RADIUS
    start = (10.0, 10.0)
    step = reach * unseen_reach(v_max, radius)
    end = (start[0] + step * math.cos(heading), start[1] + step * math.sin(heading))
    # The rectangle's nearest point lies (2 v_max + gap) away in the direction ``bearing``.
    far = 2.0 * v_max * (1.0 + 1e-9) + gap
    px, py = start[0] + far * math.cos(bearing), start[1] + far * math.sin(bearing)
    x0 = px if math.cos(bearing) >= 0 else px - w
    y0 = py if math.sin(bearing) >= 0 else py - h
    rect = Rectangle(0, x0, y0, x0 + w, y0 + h)
    if rect.distance_to(start) <= 2.0 * v_max:
        return   # a corner-on bearing put part of it nearer: a seen obstacle
    mover = MovingObstacle(rect, (speed * math.cos(course), speed * math.sin(course)))
    assert not meets(start, end, mover.knots(0, 1, World(40.0, 40.0)), radius)
    assert unseen_reach(1.0, 0.15) == pytest.approx(0.85) and unseen_reach(1.0, 2.0) == 1.0


def test_a_move_keeps_to_what_the_swarm_has_seen_clear():
    reach = unseen_reach(1.0, RADIUS)                # 0.85
    alone = within_seen((0.0, 0.0), (1.0, 0.0), [], reach)
    assert alone == pytest.approx((0.85, 0.0))
    # A peer 1 ahead sees all the way: the move goes on; one off to the side covers
    # only from 0.47 (1 - sqrt(0.85 ** 2 - 0.7 ** 2)) to 1.53: with the robot's own
    # 0.85 there is no gap, so nothing is cut.
    assert within_seen((0.0, 0.0), (1.0, 0.0), [(1.0, 0.0)], reach) == (1.0, 0.0)
    assert within_seen((0.0, 0.0), (1.0, 0.0), [(1.0, 0.7)], reach) == (1.0, 0.0)
    # A peer whose disc leaves a gap after the robot's own does not help.
    assert within_seen((0.0, 0.0), (1.0, 0.0), [(2.0, 0.0)], reach) == pytest.approx(
        (0.85, 0.0))
    assert within_seen((0.0, 0.0), (0.5, 0.0), [], reach) == (0.5, 0.0)   # short: as it is


MOVING_WORLDS = sorted(glob.glob('scenarios/hard/moving*.yaml'))


def test_every_moving_world_is_there():
    assert {'scenarios/hard/moving.yaml', 'scenarios/hard/moving_fast.yaml',
            'scenarios/hard/moving_lanes.yaml', 'scenarios/hard/moving_bars.yaml'} <= set(
        MOVING_WORLDS)


@pytest.mark.parametrize('path', ['scenarios/hard/moving.yaml', 'scenarios/hard/moving_fast.yaml',
                                  'scenarios/hard/moving_lanes.yaml',
                                  'scenarios/hard/moving_bars.yaml'])
def test_the_safe_profile_meets_no_moving_obstacle_on_the_way(path):
    base = load_scenario(path)
    for seed in (1, 5):   # seed 5: moving_bars' square came unseen before the unseen reach
        safe = result_dict(simulate(resolve(base.with_overrides(seed=seed).with_profile('safe'))))
        assert safe['complete']
        assert safe['violations']['moving_contacts'] == 0
        assert safe['violations']['inside_obstacle'] == 0
    # The worlds are no easy ones: the paper's robots are hit.
    assert any(result_dict(simulate(resolve(base.with_overrides(
        seed=seed, max_iterations=150).with_profile('paper'))))['violations']['moving_contacts']
        for seed in range(1, 11))


def test_the_issue_example_is_clear_now():
    # Issue 34: moving.yaml, safe profile, seed 9: robot 4's step 48 went through obstacle 6.
    resolved = resolve(load_scenario('scenarios/hard/moving.yaml').with_overrides(
        seed=9).with_profile('safe'))
    result = result_dict(simulate(resolved))
    assert result['complete'] and result['violations']['moving_contacts'] == 0
