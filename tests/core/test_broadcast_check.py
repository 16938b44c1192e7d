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
from swarm_route_core.episode import broadcast_check_for
from swarm_route_core.judge import broadcast_check as bc
from swarm_route_core.method.particle import Avoidance, initial_state, robot_generator, step
from swarm_route_core.scenario import load_scenario, resolve, Scenario
from swarm_route_core.sense.obstacle_map import ObstacleMap
from swarm_route_core.simulator import method_parameters
from swarm_route_core.world.geometry import sense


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
            positions = [s.position for s in states]
            states = [step(s, best.personal_best, obstacles, params, rngs[i],
                           peers=positions[:i] + positions[i + 1:])[0]
                      for i, s in enumerate(states)]
        for state in states:
            new = known.add(sense(state.position, resolved.obstacles, scenario.sensor_range))
            yield bc.Claim(state, tuple((r.id, r.corners) for r in new))


def checker(scenario, starts=None, profile_moves=bc.PAPER_MOVES):
    return bc.BroadcastCheck(scenario.robots, scenario.world, scenario.target,
                             scenario.v_max, scenario.velocity_clamp,
                             scenario.drift_angle_deg, starts, profile_moves)


def test_the_profile_says_what_a_drift_may_be():
    assert bc.profile_moves_of(method_parameters(Scenario())) == bc.PAPER_MOVES
    safe = Scenario().with_profile('safe')
    assert bc.profile_moves_of(method_parameters(safe)) == bc.BOUNDED_MOVES
    swept_only = Scenario(swept_check=True)
    assert bc.profile_moves_of(method_parameters(swept_only)) == bc.FREE_DRIFTS
    with pytest.raises(ValueError, match="profile_moves: 'loose' is none of"):
        checker(Scenario(), profile_moves='loose')


@pytest.mark.parametrize('name, seed', [('clutter', 1), ('u_trap', 2), ('long_wall', 3)])
def test_safe_profile_broadcasts_pass_its_own_rules_not_the_papers(name, seed):
    scenario = load_scenario(f'scenarios/hard/{name}.yaml').with_overrides(
        seed=seed).with_profile('safe')
    starts = resolve(scenario).starts
    safe, paper = checker(scenario, starts, bc.BOUNDED_MOVES), checker(scenario, starts)
    drifts, refused_by_paper = 0, 0
    for claim in genuine_broadcasts(scenario):
        assert safe.check(claim)[0] is None, claim.state
        drifts += claim.state.avoidance == Avoidance.DRIFT
        refused_by_paper += paper.check(claim)[0] is not None
    assert drifts > 0
    # The safe drifts (narrowed to v_max, slid along walls) are no chords of the paper's.
    assert refused_by_paper > 0


def test_bounded_moves_refuse_a_drift_longer_than_v_max():
    scenario = Scenario(seed=1).with_profile('safe')
    check = checker(scenario, resolve(scenario).starts, bc.BOUNDED_MOVES)
    first = next(iter(genuine_broadcasts(scenario)))
    assert check.check(first)[0] is None
    x, y = first.state.position
    away = (x + 1.2 * scenario.v_max, y)
    forged = forge(first, iteration=1, position=away, avoidance=Avoidance.DRIFT,
                   fitness=math.dist(away, scenario.target))
    assert check.check(forged) == (bc.TOO_FAST, [])
    free = checker(scenario, resolve(scenario).starts, bc.FREE_DRIFTS)
    assert free.check(first)[0] is None
    pb = forged.state
    if pb.fitness < first.state.personal_best_fitness:
        forged = forge(forged, personal_best=away, personal_best_fitness=pb.fitness)
    assert free.check(forged)[0] is None   # other mixes of the options do not bound drifts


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


def test_a_driven_base_may_drift_the_papers_long_chords_and_end_near_them():
    # On a driven base a paper drift is a chord about a corner, longer than v_max when the
    # corner is far: the base drives it and ends within the slack (its goal tolerance).
    scenario = Scenario(seed=1, drift_angle_deg=90.0)
    slack = 0.05
    starts = resolve(scenario).starts
    driven = bc.BroadcastCheck(scenario.robots, scenario.world, scenario.target,
                               scenario.v_max, scenario.velocity_clamp,
                               scenario.drift_angle_deg, starts, bc.PAPER_MOVES, slack)
    last, long_drifts, forged = {}, 0, None
    for claim in genuine_broadcasts(scenario):
        s = claim.state
        if s.robot_id in last and s.avoidance == Avoidance.DRIFT:
            move = math.dist(last[s.robot_id].position, s.position)
            if move > scenario.v_max + slack:
                long_drifts += 1
                # Where the base got to: a little short of the chord's end.
                x, y = last[s.robot_id].position
                near = (s.position[0] + 0.9 * slack * (x - s.position[0]) / move,
                        s.position[1] + 0.9 * slack * (y - s.position[1]) / move)
                beyond = (s.position[0] - 2.0 * slack * (x - s.position[0]) / move,
                          s.position[1] - 2.0 * slack * (y - s.position[1]) / move)
                forged = forged or (claim, near, beyond)
        assert driven.check(claim)[0] is None, claim.state
        last[s.robot_id] = s
    assert long_drifts > 0
    claim, near, beyond = forged
    for position, reason in ((near, None), (beyond, bc.TOO_FAST)):
        check = bc.BroadcastCheck(scenario.robots, scenario.world, scenario.target,
                                  scenario.v_max, scenario.velocity_clamp,
                                  scenario.drift_angle_deg, starts, bc.PAPER_MOVES, slack)
        for genuine in genuine_broadcasts(scenario):
            if genuine.state.robot_id == claim.state.robot_id and (
                    genuine.state.iteration == claim.state.iteration):
                break
            check.check(genuine)
        fitness = math.dist(position, scenario.target)
        moved = forge(claim, position=position, fitness=fitness)
        if fitness < claim.state.personal_best_fitness or (
                claim.state.personal_best == claim.state.position):
            moved = forge(moved, personal_best=position, personal_best_fitness=fitness)
        assert check.check(moved)[0] == reason, position


def _moved_from_first(scenario, check, offset):
    # The first robot's start, then a plain move by ``offset``: the check's verdict on it.
    first = next(iter(genuine_broadcasts(scenario)))
    assert check.check(first)[0] is None
    x, y = first.state.position
    away = (x + offset[0], y + offset[1])
    fitness = math.dist(away, scenario.target)
    assert fitness < first.state.personal_best_fitness   # towards the target: a new best
    return check.check(forge(first, iteration=1, position=away, fitness=fitness,
                             personal_best=away, personal_best_fitness=fitness))[0]


def test_the_component_clamp_allows_genuine_moves_up_to_root_two_v_max():
    # Clamping each component to v_max lets a move be sqrt(2) v_max long: a genuine run
    # makes such moves, and the check must take them (and still refuse longer ones).
    scenario = Scenario(seed=1, velocity_clamp='component')
    check = checker(scenario, resolve(scenario).starts)
    last, longer = {}, 0
    for claim in genuine_broadcasts(scenario):
        s = claim.state
        assert check.check(claim)[0] is None, s
        if s.robot_id in last and s.avoidance == Avoidance.NONE:
            longer += math.dist(last[s.robot_id], s.position) > 1.3 * scenario.v_max
        last[s.robot_id] = s.position
    assert longer > 0
    fresh = checker(scenario, resolve(scenario).starts)
    assert _moved_from_first(scenario, fresh, (1.0, 1.0)) is None
    fresh = checker(scenario, resolve(scenario).starts)
    assert _moved_from_first(scenario, fresh, (1.0, 1.01)) == bc.TOO_FAST


def test_a_runs_check_gives_a_driven_base_its_goal_tolerance_as_slack():
    # A driven base ends its step within the goal tolerance (0.05) of its waypoint: a move
    # of v_max + 0.04 is credible from it, not from an ideal base.
    driven = Scenario(seed=1, base='unicycle')
    assert driven.drive_limits.goal_tolerance == 0.05
    check = broadcast_check_for(resolve(driven))
    assert _moved_from_first(driven, check, (1.04, 0.0)) is None
    check = broadcast_check_for(resolve(driven))
    assert _moved_from_first(driven, check, (1.06, 0.0)) == bc.TOO_FAST
    ideal = Scenario(seed=1)
    check = broadcast_check_for(resolve(ideal))
    assert _moved_from_first(ideal, check, (1.04, 0.0)) == bc.TOO_FAST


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


def test_a_wrong_start_heard_after_the_genuine_one_is_still_a_wrong_start():
    scenario = Scenario(seed=1)
    check = checker(scenario, resolve(scenario).starts)
    first = next(genuine_broadcasts(scenario))
    assert check.check(first)[0] is None
    moved = (first.state.position[0] + 0.01, first.state.position[1])
    forged = forge(first, position=moved, personal_best=moved,
                   fitness=math.dist(moved, scenario.target),
                   personal_best_fitness=math.dist(moved, scenario.target))
    assert check.check(forged) == (bc.BAD_START, [])
    assert check.check(first) == (bc.REPEAT, [])   # the genuine start stays recorded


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


def test_moving_obstacles_may_move_but_not_change_size_or_nature():
    scenario = Scenario(seed=1)
    check = checker(scenario, resolve(scenario).starts)
    claims = [c for c in genuine_broadcasts(scenario) if c.state.iteration == 0]
    box = ((1.0, 1.0), (3.0, 1.0), (3.0, 2.0), (1.0, 2.0))
    moved = ((2.0, 1.0), (4.0, 1.0), (4.0, 2.0), (2.0, 2.0))
    bigger = ((2.0, 1.0), (5.0, 1.0), (5.0, 2.0), (2.0, 2.0))

    def claim(i, corners, velocity):
        return bc.Claim(claims[i].state, ((50, corners),), (velocity,))
    reason, rects = check.check(claim(0, box, (0.5, 0.0)))
    assert reason is None and rects[0].min_x == 1.0
    # Seen elsewhere later by another robot: a moving obstacle is believed where it is now.
    assert check.check(claim(1, moved, (0.5, 0.0)))[0] is None
    assert check.obstacles[50].min_x == 2.0
    # Of another size, or claimed static, it is a contradiction.
    assert check.check(claim(2, bigger, (0.5, 0.0))) == (bc.OBSTACLE_CONFLICT, [])
    assert check.check(bc.Claim(claims[3].state, ((50, moved),))) == (bc.OBSTACLE_CONFLICT, [])
    # And a static obstacle does not start moving.
    assert check.check(bc.Claim(claims[4].state, ((60, box),)))[0] is None
    assert check.check(claim(5, moved, (0.5, 0.0)))[0] is None      # id 50: fine
    assert check.check(bc.Claim(claims[6].state, ((60, moved),), ((0.5, 0.0),))) == (
        bc.OBSTACLE_CONFLICT, [])
