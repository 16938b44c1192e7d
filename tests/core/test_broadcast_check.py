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

"""The broadcast check: every genuine broadcast passes, every kind of forgery is refused."""

import dataclasses
import math

import pytest
from swarm_route_coordinator.simulator import method_parameters
from swarm_route_robot import broadcast_check as bc
from swarm_route_robot.obstacle_map import ObstacleMap
from swarm_route_robot.particle import Avoidance, initial_state, robot_generator, step
from swarm_route_world.geometry import sense
from swarm_route_world.scenario import resolve, Scenario


def genuine_broadcasts(scenario):
    """Yield every broadcast of a run, in lock-step order, as the robots would send them."""
    resolved = resolve(scenario)
    params = method_parameters(scenario)
    rngs = [robot_generator(scenario.seed, i) for i in range(scenario.robots)]
    states = [initial_state(i, p, params, rngs[i]) for i, p in enumerate(resolved.starts)]
    known = ObstacleMap()
    for iteration in range(40):
        if iteration:
            best = min(states, key=lambda s: (s.personal_best_fitness, s.robot_id))
            obstacles = known.known
            states = [step(s, best.personal_best, obstacles, params, rngs[i])[0]
                      for i, s in enumerate(states)]
        for state in states:
            new = known.add(sense(state.position, resolved.obstacles, scenario.sensor_range))
            yield bc.Claim(state, tuple((r.id, r.corners) for r in new))


def checker(scenario, starts=None):
    return bc.BroadcastCheck(scenario.robots, scenario.world, scenario.target,
                             scenario.v_max, scenario.velocity_clamp,
                             scenario.drift_angle_deg, starts)


@pytest.mark.parametrize('seed, angle', [(s, a) for s in range(1, 9) for a in (60.0, 90.0)])
def test_every_genuine_broadcast_is_accepted(seed, angle):
    scenario = Scenario(seed=seed, drift_angle_deg=angle)
    check = checker(scenario, resolve(scenario).starts)
    drifts = 0
    for claim in genuine_broadcasts(scenario):
        reason, _ = check.check(claim)
        assert reason is None, (claim.state, reason)
        drifts += claim.state.avoidance == Avoidance.DRIFT
        assert check.check(claim)[0] == bc.REPEAT
    if seed == 1:
        assert drifts > 0   # the drift rule was exercised, not just plain moves


def forge(claim, **changes):
    return bc.Claim(dataclasses.replace(claim.state, **changes), claim.obstacles)


def test_each_forgery_is_refused_with_its_reason():
    scenario = Scenario(seed=1)
    check = checker(scenario, resolve(scenario).starts)
    claims = list(genuine_broadcasts(scenario))
    for claim in claims[:9 * 25]:       # 25 iterations of the nine robots
        assert check.check(claim)[0] is None
    last = claims[9 * 24 + 2].state      # robot 2 at iteration 24
    nxt = claims[9 * 25 + 2]              # its genuine iteration 25, not yet heard
    assert nxt.state.avoidance == Avoidance.NONE and check.obstacles
    target = scenario.target
    here = last.position
    known = min(check.obstacles)
    cases = {
        bc.NOT_FINITE: forge(nxt, position=(math.nan, 1.0)),
        bc.BAD_AVOIDANCE: forge(nxt, avoidance=7),
        bc.UNKNOWN_ROBOT: forge(nxt, robot_id=9),
        bc.OUTSIDE_WORLD: forge(nxt, position=(25.0, 1.0)),
        bc.NOT_RECTANGLE: bc.Claim(nxt.state, ((7, ((0, 0), (1, 0), (1, 1), (0.5, 1))),)),
        bc.OBSTACLE_CONFLICT: bc.Claim(nxt.state, ((known, ((0, 0), (1, 0), (1, 1), (0, 1))),)),
        bc.FITNESS_MISMATCH: forge(nxt, fitness=0.0),
        bc.DUPLICATE: forge(claims[9 * 24 + 2], velocity=(0.0, 0.0)),
        bc.OUT_OF_SEQUENCE: forge(nxt, iteration=27),
        # The spoofed global best: "I am at the target with fitness 0".
        bc.TOO_FAST: forge(nxt, position=target, fitness=0.0, personal_best=target,
                           personal_best_fitness=0.0),
        bc.BAD_DRIFT: forge(nxt, avoidance=Avoidance.DRIFT),
        bc.BAD_BLOCKED: forge(nxt, avoidance=Avoidance.BLOCKED),
        bc.PERSONAL_BEST_NOT_VISITED: forge(
            nxt, position=here, fitness=last.fitness, avoidance=Avoidance.NONE,
            personal_best=(here[0] + 0.5, here[1]),
            personal_best_fitness=math.dist((here[0] + 0.5, here[1]), target)),
    }
    assert set(cases) | {bc.BAD_START} == set(bc.REASONS)
    for reason, forgery in cases.items():
        assert check.check(forgery) == (reason, []), reason
    assert check.check(nxt)[0] is None   # the genuine state still gets through afterwards


def test_a_wrong_start_is_refused():
    scenario = Scenario(seed=1)
    check = checker(scenario, resolve(scenario).starts)
    first = next(genuine_broadcasts(scenario))
    moved = (first.state.position[0] + 0.01, first.state.position[1])
    assert check.check(forge(first, position=moved, personal_best=moved,
                             fitness=math.dist(moved, scenario.target),
                             personal_best_fitness=math.dist(moved, scenario.target))
                       )[0] == bc.BAD_START


def test_a_drift_is_credible_only_around_a_known_corner():
    scenario = Scenario(seed=1)
    resolved = resolve(scenario)
    check = checker(scenario)
    for claim in genuine_broadcasts(scenario):
        bare = bc.Claim(claim.state)   # its obstacles withheld from this checker
        if claim.state.avoidance == Avoidance.DRIFT:
            assert check.check(bare) == (bc.BAD_DRIFT, [])
            # A robot's own discoveries reach its checker through learn().
            check.learn(resolved.obstacles)
            assert check.check(bare)[0] is None
            return
        assert check.check(bare)[0] is None
    pytest.fail('seed 1 has no drift')


def test_refusals_are_counted_per_reason_and_new_pairs_flagged_once():
    tally = bc.RefusalTally()
    assert tally.count(3, bc.TOO_FAST) is True
    assert tally.count(3, bc.TOO_FAST) is False
    assert tally.count(4, bc.TOO_FAST) is True
    assert tally.count(3, bc.DUPLICATE) is True
    assert tally.counts == {bc.TOO_FAST: 3, bc.DUPLICATE: 1}
