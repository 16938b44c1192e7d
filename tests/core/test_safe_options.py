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

"""Each safe-profile option alone, on hand-built geometry where it changes the outcome."""

import math

import numpy as np
import pytest
from swarm_route_core.method.drift import bounded_drift, circular_drift
from swarm_route_core.method.particle import Avoidance, MethodParameters, ParticleState, step
from swarm_route_core.safe.cells import obstacle_constraints, separation_constraints
from swarm_route_core.safe.detour import detour_waypoint, STALL_STEPS
from swarm_route_core.safe.move_checks import arrival_slot
from swarm_route_core.safe.projection import project_into_cell
from swarm_route_core.scenario import load_scenario, resolve
from swarm_route_core.simulator import simulate
from swarm_route_core.world.geometry import Rectangle, World

WORLD = World(20.0, 20.0)
SQUARE = Rectangle(0, 2.0, 2.0, 4.0, 4.0)


def _params(**changes):
    # cf = 0 leaves v' = w v = v: every candidate below is worked out by hand.
    base = {'target': (18.0, 18.0), 'world': WORLD, 'v_max': 1.0, 'inertia': 1.0,
            'correction_factor': 0.0, 'drift_angle_deg': 90.0}
    base.update(changes)
    return MethodParameters(**base)


def _state(position, velocity):
    return ParticleState(0, 3, position, velocity, position, 20.0, 20.0)


# ---------------------------------------------------------------- swept check

WALL = Rectangle(0, 2.0, 0.0, 2.2, 4.0)   # 0.2 thick: a step of 0.8 jumps it


def test_paper_step_jumps_a_thin_wall():
    new, outcome = step(_state((1.7, 2.0), (0.8, 0.0)), (1.7, 2.0), [WALL], _params(),
                        np.random.default_rng(0))
    assert outcome.avoidance == Avoidance.NONE
    assert new.position == pytest.approx((2.5, 2.0))
    assert WALL.crossed_by((1.7, 2.0), new.position)


def test_swept_check_drifts_instead_of_jumping_the_wall():
    # The segment (1.7, 2) -> (2.5, 2) crosses the wall, so it drifts about the nearest
    # corner (2, 0) (tied with (2, 4); the lowest in corner order wins), r = sqrt(4.09).
    # At 90 degrees the clockwise point (4, 0.3) is beyond the wall and its chord crosses
    # it; the counter-clockwise point (0, -0.3) is outside the world: blocked, stay put.
    new, outcome = step(_state((1.7, 2.0), (0.8, 0.0)), (1.7, 2.0), [WALL],
                        _params(swept_check=True), np.random.default_rng(0))
    assert outcome.drift_corner == (2.0, 0.0)
    assert outcome.avoidance == Avoidance.BLOCKED
    assert new.position == (1.7, 2.0)
    # At 60 degrees the counter-clockwise point is inside the world and the step drifts.
    new, outcome = step(_state((1.7, 2.0), (0.8, 0.0)), (1.7, 2.0), [WALL],
                        _params(swept_check=True, drift_angle_deg=60.0),
                        np.random.default_rng(0))
    assert outcome.avoidance == Avoidance.DRIFT
    assert not WALL.crossed_by((1.7, 2.0), new.position)
    assert new.position[0] < 2.0


def test_swept_drift_refuses_a_chord_through_an_obstacle():
    # Paper: the preferred point (4, 0.3) is free, so it is taken although the chord
    # crosses the wall; swept: it is refused.
    paper = circular_drift((1.7, 2.0), WALL, [WALL], math.radians(90.0), WORLD)
    swept = circular_drift((1.7, 2.0), WALL, [WALL], math.radians(90.0), WORLD, swept=True)
    assert paper.point == pytest.approx((4.0, 0.3))
    assert WALL.crossed_by((1.7, 2.0), paper.point)
    assert swept.point is None


# ---------------------------------------------------------------- drift fallback

BELOW = Rectangle(1, 1.8, 1.0, 3.0, 1.8)
ABOVE = Rectangle(2, 1.5, 2.3, 2.5, 2.8)


def test_paper_drift_with_both_points_blocked_stays_put():
    new, outcome = step(_state((1.5, 2.0), (0.8, 0.3)), (1.5, 2.0), [SQUARE, BELOW, ABOVE],
                        _params(), np.random.default_rng(0))
    assert outcome.avoidance == Avoidance.BLOCKED
    assert new.position == (1.5, 2.0)


def test_drift_fallback_finds_a_move_when_both_points_are_blocked():
    # Corner (2, 2), r = 0.5: the 90-degree points (2, 1.5) and (2, 2.5) are blocked; the
    # fallback's first further angle, 135 degrees, gives (2.354, 1.646) inside BELOW and
    # (2.354, 2.354) inside SQUARE; the next, 180 degrees (a hair less), gives (2.5, 2.0) on
    # SQUARE's bottom edge: free space, a chord of 1.0 = v_max.
    new, outcome = step(_state((1.5, 2.0), (0.8, 0.3)), (1.5, 2.0), [SQUARE, BELOW, ABOVE],
                        _params(drift_fallback=True), np.random.default_rng(0))
    assert outcome.avoidance == Avoidance.DRIFT
    corner, radius = (2.0, 2.0), 0.5
    assert math.dist(new.position, corner) == pytest.approx(radius)
    assert new.position == pytest.approx((2.5, 2.0), abs=1e-6)
    assert math.dist(new.position, (1.5, 2.0)) <= 1.0
    assert not any(r.contains(new.position) for r in (SQUARE, BELOW, ABOVE))


def test_drift_fallback_keeps_a_drift_about_a_far_corner_within_v_max():
    # In front of the middle of a 10-unit wall the nearest corner is 5 units away: the
    # paper's 60-degree chord is 5 units long; the fallback narrows it to v_max.
    wall = Rectangle(0, 5.0, 10.0, 15.0, 10.2)
    position = (10.0, 9.9)
    paper = circular_drift(position, wall, [wall], math.radians(60.0), WORLD)
    bounded = bounded_drift(position, wall, [wall], math.radians(60.0), WORLD, 1.0)
    assert math.dist(position, paper.point) == pytest.approx(
        2 * math.dist(position, paper.corner) * math.sin(math.radians(30.0)))
    assert math.dist(position, paper.point) > 4.9
    assert math.dist(position, bounded.point) == pytest.approx(1.0)
    assert math.dist(position, bounded.point) <= 1.0
    assert math.dist(bounded.point, bounded.corner) == pytest.approx(
        math.dist(position, bounded.corner))


# ---------------------------------------------------------------- robot radius

def test_robot_radius_keeps_one_radius_off_a_known_obstacle():
    # The candidate (1.9, 3.0) is 0.1 from SQUARE's left edge: fine for a point robot,
    # inside the square grown by 0.15, so the robot drifts around the grown corner.
    state = _state((1.1, 3.0), (0.8, 0.0))
    point, _ = step(state, (1.1, 3.0), [SQUARE], _params(), np.random.default_rng(0))
    sized, outcome = step(state, (1.1, 3.0), [SQUARE], _params(robot_radius=0.15),
                          np.random.default_rng(0))
    assert point.position == pytest.approx((1.9, 3.0))
    assert SQUARE.distance_to(point.position) == pytest.approx(0.1)
    assert outcome.avoidance == Avoidance.DRIFT
    assert outcome.drift_corner == (1.85, 1.85)
    assert SQUARE.distance_to(sized.position) >= 0.15


def test_robot_radius_keeps_two_robots_moving_at_each_other_two_radii_apart():
    # Both step at once from the same iteration-(k-1) positions, 0.6 apart, each heading
    # 0.4 towards the other: point robots end 0.2 apart; sized ones at least 0.3 (each
    # keeps to its side of their separating line, however far that moved).
    a, b = (5.0, 5.0), (5.6, 5.0)
    gaps = {}
    for radius in (0.0, 0.15):
        params = _params(robot_radius=radius)
        new_a, _ = step(_state(a, (0.4, 0.0)), a, [], params, np.random.default_rng(1),
                        peers=[b])
        new_b, _ = step(_state(b, (-0.4, 0.0)), b, [], params, np.random.default_rng(2),
                        peers=[a])
        gaps[radius] = math.dist(new_a.position, new_b.position)
        assert math.dist(a, new_a.position) <= 0.4 + 1e-12
    assert gaps[0.0] == pytest.approx(0.2)
    assert gaps[0.15] >= 0.3


def _file_step(obstacles=()):
    # A robot 0.5 behind another on their way to the target, both heading there at v_max:
    # one lock-step of both from the same positions.
    behind, ahead = (10.0, 10.0), (10.5, 10.0)
    params = _params(robot_radius=0.15, target=(18.0, 10.0))
    new_behind, _ = step(_state(behind, (1.0, 0.0)), behind, obstacles, params,
                         np.random.default_rng(1), peers=[ahead])
    new_ahead, _ = step(_state(ahead, (1.0, 0.0)), ahead, obstacles, params,
                        np.random.default_rng(2), peers=[behind])
    return behind, ahead, new_behind.position, new_ahead.position


def test_robots_in_file_move_their_separating_line_along_with_them():
    # Free gap 0.5 - 0.3 = 0.2: the plain split lets the robot behind close only its share
    # of it (0.196); with the line moved by the leader's commitment to carry on, the robot
    # behind makes the full step to 11.0 and the leader, which must end beyond 11.3, makes
    # its own full step to 11.5.
    behind, ahead, new_behind, new_ahead = _file_step()
    (nx, ny, bound), = separation_constraints(behind, [ahead], 0.15, 1.0, (18.0, 10.0))
    assert bound - nx * behind[0] - ny * behind[1] == pytest.approx(0.196, abs=1e-3)
    assert new_behind == pytest.approx((11.0, 10.0))
    assert new_ahead == pytest.approx((11.5, 10.0))
    assert math.dist(new_behind, new_ahead) >= 0.3


def test_a_leader_that_cannot_carry_on_holds_its_follower_to_the_plain_split():
    # A wall right in front of the leader: its nominal move cannot keep to its cell, so it
    # commits to nothing and the robot behind gets only its plain share of the gap.
    wall = Rectangle(0, 11.0, 8.0, 11.5, 12.0)
    behind, ahead, new_behind, new_ahead = _file_step([wall])
    (nx, ny, bound), = separation_constraints(behind, [ahead], 0.15, 1.0, (18.0, 10.0))
    assert nx * new_behind[0] + ny * new_behind[1] <= bound + 1e-9
    assert new_behind[0] < 10.2
    assert math.dist(new_behind, new_ahead) >= 0.3


def test_a_leader_cut_short_by_an_obstacle_still_commits_to_what_it_can_do():
    # The leader's nominal end (11.5, 10) lies beyond the half-plane that keeps it off the
    # corner of a block diagonally ahead, but a point of its cell within reach (near the
    # block's corner) leaves room for the robot 0.7 behind: that one makes its full step
    # (free gap 0.4: plainly it would close only 0.3985), the leader stays beyond 11.1.
    block = Rectangle(0, 11.3, 10.2, 13.0, 12.0)
    behind, ahead = (9.8, 10.0), (10.5, 10.0)
    corner_plane, = obstacle_constraints(ahead, [block.inflated(0.15)], 1.0)
    assert corner_plane[0] * 11.5 + corner_plane[1] * 10.0 > corner_plane[2]
    params = _params(robot_radius=0.15, target=(18.0, 10.0))
    new_behind, _ = step(_state(behind, (1.0, 0.0)), behind, [block], params,
                         np.random.default_rng(1), peers=[ahead])
    new_ahead, _ = step(_state(ahead, (1.0, 0.0)), ahead, [block], params,
                        np.random.default_rng(2), peers=[behind])
    assert new_behind.position == pytest.approx((10.8, 10.0))
    assert new_ahead.position[0] >= 11.1
    assert math.dist(new_behind.position, new_ahead.position) >= 0.3


def test_an_arrived_robot_stays_in_the_completion_disk():
    # Inside the completion disk (radius v_max = 1) and moving out at v_max: with the
    # target attraction the move stops at the disk's edge; without it, it goes on.
    position = (18.5, 18.0)
    moved = {}
    for attraction in (False, True):
        params = _params(target_attraction=attraction)
        state = ParticleState(0, 3, position, (1.0, 0.0), position, 0.5, 0.5)
        moved[attraction], _ = step(state, position, [], params, np.random.default_rng(0))
    assert moved[False].position == pytest.approx((19.5, 18.0))
    assert moved[True].position == pytest.approx((19.0, 18.0))
    assert moved[True].fitness <= 1.0


def test_peer_nearer_the_target_gets_the_smaller_share_of_the_gap():
    # Free gap 1.0 - 0.3 = 0.7 on the line to the target; the robot behind (farther from the
    # target) may close most of it, the one ahead hardly any: the shares sum to the gap.
    behind, ahead, target = (10.0, 10.0), (11.0, 10.0), (18.0, 10.0)
    (bx, by, b_bound), = separation_constraints(behind, [ahead], 0.15, 1.0, target)
    (ax, ay, a_bound), = separation_constraints(ahead, [behind], 0.15, 1.0, target)
    share_behind = b_bound - (bx * behind[0] + by * behind[1])
    share_ahead = a_bound - (ax * ahead[0] + ay * ahead[1])
    assert share_behind + share_ahead == pytest.approx(0.7, abs=1e-8)
    assert share_behind == pytest.approx(0.7 * 0.5 * (1 + math.tanh(4.0)), abs=1e-8)
    assert share_behind > 0.69


def test_cell_projection_slides_along_a_wall_and_a_peer():
    # A robot on SQUARE's bottom edge with a peer 0.4 to its left: it may not go up into the
    # square, and towards the peer only its share of the 0.1 free gap (the peer is farther
    # from the target, so that share is small). Heading up-left it gets just that share;
    # heading up-right it slides along the edge.
    position, peer, target = (3.0, 2.0), (2.6, 2.0), (18.0, 18.0)
    planes = separation_constraints(position, [peer], 0.15, 1.0, target)
    planes += obstacle_constraints(position, [SQUARE], 1.0)
    stuck = project_into_cell(position, (2.5, 2.5), planes, WORLD)
    slide = project_into_cell(position, (3.5, 2.5), planes, WORLD)
    weight = 0.5 * (1 + math.tanh((math.dist(position, target) - math.dist(peer, target))
                                  / 0.25))
    assert stuck == pytest.approx((3.0 - 0.1 * weight, 2.0), abs=1e-6)
    assert slide == pytest.approx((3.5, 2.0), abs=1e-6)
    assert not SQUARE.contains(slide)


def test_resolve_spaces_starts_two_radii_apart_and_one_off_obstacles():
    scenario = load_scenario('scenarios/blocking.yaml').with_overrides(
        robots=12, start_min=(7.0, 7.0), start_max=(9.0, 9.0))
    for seed in range(1, 6):
        point = resolve(scenario, seed).starts
        sized = resolve(scenario.with_profile('safe'), seed).starts
        assert min(math.dist(a, b) for i, a in enumerate(point) for b in point[i + 1:]) < 0.3
        assert min(math.dist(a, b) for i, a in enumerate(sized) for b in sized[i + 1:]) >= 0.3
        assert min(r.distance_to(p) for r in scenario.obstacles for p in sized) >= 0.15


# ---------------------------------------------------------------- convergence

def _spread_after(convergence, steps=80):
    # One robot at its own best, which is the global best: with cf = 2 and inertia 1.0 the
    # velocity never decays; Clerc-Kennedy constriction (chi 0.7298) damps it to rest.
    params = _params(correction_factor=2.0, convergence=convergence, target=(10.0, 10.0))
    state = ParticleState(0, 0, (10.0, 10.0), (1.0, 0.0), (10.0, 10.0), 0.0, 0.0)
    rng = np.random.default_rng(7)
    distances = []
    for _ in range(steps):
        state, _ = step(state, state.personal_best, [], params, rng)
        distances.append(math.dist(state.position, (10.0, 10.0)))
    return max(distances[-20:])


def test_constriction_settles_where_inertia_one_keeps_orbiting():
    assert _spread_after('none') > 0.5
    assert _spread_after('constriction') < 0.01


def test_constriction_alone_completes_the_open_world_where_inertia_one_orbits():
    scenario = load_scenario('scenarios/open.yaml').with_overrides(robots=9, seed=3)
    paper = simulate(resolve(scenario))
    settled = simulate(resolve(scenario.with_overrides(convergence='constriction')))
    assert not paper.complete
    assert settled.complete and settled.iterations < 100


# ---------------------------------------------------------------- stagnation escape

# A U opening to the left, the target behind its closed back.
U_BARS = [Rectangle(0, 8.0, 13.0, 14.0, 13.6), Rectangle(1, 8.0, 6.4, 14.0, 7.0),
          Rectangle(2, 13.4, 7.0, 14.0, 13.0)]


def _run_in_u(**options):
    params = _params(correction_factor=2.0, target=(18.0, 10.0), drift_angle_deg=60.0,
                     **options)
    start = (12.5, 10.0)
    state = ParticleState(0, 0, start, (0.5, 0.0), start, 5.5, 5.5)
    rng = np.random.default_rng(4)
    for _ in range(200):
        state, _ = step(state, state.personal_best, U_BARS, params, rng)
        if state.fitness <= params.completion_radius:
            return state
    return state


def test_without_escape_a_robot_stays_in_the_u():
    state = _run_in_u(swept_check=True)
    assert state.fitness > 1.0
    assert state.position[0] < 13.4


def test_stagnation_escape_follows_the_bars_out_and_reaches_the_target():
    state = _run_in_u(swept_check=True, stagnation_escape=True)
    assert state.fitness <= 1.0
    assert state.iteration < 60


def test_escape_starts_after_the_stall_steps_and_heads_for_a_corner():
    params = _params(correction_factor=2.0, target=(18.0, 10.0), stagnation_escape=True,
                     swept_check=True)
    state = ParticleState(0, 0, (13.0, 10.0), (0.0, 0.0), (13.0, 10.0), 5.0, 5.0)
    rng = np.random.default_rng(0)
    # With no velocity and no pull (it is its own best) the robot never moves: the first
    # step sets the progress mark, then STALL_STEPS steps without progress start the escape.
    for _ in range(1 + STALL_STEPS):
        assert state.escape_fitness is None
        state, _ = step(state, state.personal_best, U_BARS, params, rng)
    assert state.escape_fitness == 5.0
    state, _ = step(state, state.personal_best, U_BARS, params, rng)
    assert state.position != (13.0, 10.0)
    corner = detour_waypoint((13.0, 10.0), (18.0, 10.0), U_BARS, WORLD)
    assert corner in [c for bar in U_BARS for c in bar.inflated(1e-6).corners]


# ---------------------------------------------------------------- target attraction

def test_target_attraction_pulls_towards_the_target_not_the_global_best():
    params = _params(correction_factor=2.0, inertia=0.0)
    state = _state((5.0, 5.0), (0.0, 0.0))
    paper, _ = step(state, (5.0, 5.0), [], params, np.random.default_rng(0))
    attracting = _params(correction_factor=2.0, inertia=0.0, target_attraction=True)
    attracted, _ = step(state, (5.0, 5.0), [], attracting, np.random.default_rng(0))
    assert paper.position == (5.0, 5.0)
    assert attracted.position == pytest.approx((5.0 + math.sqrt(0.5), 5.0 + math.sqrt(0.5)))


def test_sized_robots_aim_at_their_own_slots_in_the_completion_disk():
    slots = [arrival_slot((18.0, 18.0), 1.0, 0.15, i) for i in range(9)]
    assert arrival_slot((18.0, 18.0), 1.0, 0.0, 4) == (18.0, 18.0)
    assert all(math.dist(s, (18.0, 18.0)) <= 0.75 for s in slots)
    assert min(math.dist(a, b) for i, a in enumerate(slots) for b in slots[i + 1:]) >= 0.375
    assert arrival_slot((18.0, 18.0), 1.0, 0.15, 9) == slots[0]
