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

"""
The headless simulator: the lock-step iteration in one loop over the pure functions.

Pure module: standard library and numpy. What a robot knows at step ``k`` is what was
sensed or broadcast up to step ``k - 1``, exactly as in the distributed system: static
obstacles once found, moving ones by their latest sighting (where last seen, or where that
sighting predicts them at ``k`` with the safe profile's ``predict_motion``).

:func:`simulate` is the fast loop: the arithmetic of :func:`particle.step` written out
over plain floats (the same IEEE operations in the same order, ``math.hypot`` included),
each robot's ``r1, r2`` drawn from its own generator in blocks (``Generator.random(n)``
yields exactly the values of ``n`` calls of ``random()``), the circular drift by the very
:func:`circular_drift` the robot node calls, and sensing only of obstacles not yet known.
:func:`simulate_per_robot` is the plain loop over :func:`particle.step` and
:func:`geometry.sense`, the reference the tests hold :func:`simulate` equal to, bit for bit.
The fast loop is the paper's method in a static world only; a scenario with any
safe-profile option on, or with moving obstacles, runs through :func:`simulate_per_robot`
(the very steps the robot nodes take).
"""

from dataclasses import dataclass, replace
import math
import time
from typing import List, NamedTuple, Optional, Sequence, Tuple

from .drive.follower import Pose
from .drive.lockstep import drive_swarm, settle
from .drive.unicycle import observed
from .headless_sensing import knowledge
from .method.drift import circular_drift
from .method.particle import (Avoidance, hold, initial_state, MethodParameters, ParticleState,
                              retarget, robot_generator, step, STEP_READINGS)
from .method.pso import CLAMP_NORM
from .method.readings import AFTER_MOVE, KEEP_VELOCITY, NEARER_TARGET, PER_DIMENSION
from .method.swarm import global_best, is_complete
from .result import DriveTrace, RunRecord
from .scenario import ResolvedScenario, SCAN, Scenario
from .sense.obstacle_map import ObstacleMap
from .world.geometry import Point, Rectangle, World
from .world.sensors import START_HEADING

# Iterations of random draws taken from a robot's generator at a time.
DRAW_BLOCK = 256


def method_parameters(scenario: Scenario) -> MethodParameters:
    """Return the robots' method parameters for ``scenario``."""
    return MethodParameters(
        target=scenario.target, world=scenario.world, v_max=scenario.v_max,
        inertia=scenario.inertia, correction_factor=scenario.correction_factor,
        velocity_clamp=scenario.velocity_clamp, drift_enabled=scenario.drift_enabled,
        drift_angle_deg=scenario.drift_angle_deg, swept_check=scenario.swept_check,
        drift_fallback=scenario.drift_fallback, robot_radius=scenario.planning_radius,
        convergence=scenario.convergence, stagnation_escape=scenario.stagnation_escape,
        target_attraction=scenario.target_attraction, swarm_size=scenario.robots,
        drive_tolerance=scenario.goal_tolerance if scenario.is_driven else 0.0,
        **{name: getattr(scenario, name) for name in STEP_READINGS})


def completion_reason(complete: bool, iterations: int, max_iterations: int) -> str:
    """Return the one-line reason a run ended."""
    if complete:
        return 'every robot within the completion distance'   # the headline counts
    return f'max_iterations ({max_iterations}) reached before every robot arrived'


def simulate_per_robot(resolved: ResolvedScenario) -> RunRecord:
    """Run the scenario robot by robot through ``particle.step`` (the reference loop)."""
    scenario = resolved.scenario
    return simulate_goals(resolved, [(scenario.target, scenario.max_iterations)])[0]


@dataclass(frozen=True)
class GoalOutcome:
    """How one goal of :func:`simulate_goals` ended."""

    target: Point
    complete: bool
    iterations: int   # the goal's own steps [iterations]


def simulate_goals(resolved: ResolvedScenario, goals: Sequence[Tuple[Point, int]]
                   ) -> Tuple[RunRecord, List[GoalOutcome]]:
    """
    Run ``goals`` ``(target, max_iterations)`` one after the other, as a serving swarm does.

    The swarm stays where each goal leaves it and keeps its map; at each goal every robot
    is aimed at the goal's target by :func:`particle.retarget` (from the second goal on
    with a fresh velocity from its own generator), so a run of goals is repeatable from the
    seed, node for node. Return the record of the whole run (routes and iterations over
    every goal; the completion and reason of the last goal) and each goal's outcome.
    """
    began = time.perf_counter()
    scenario = resolved.scenario
    params = method_parameters(scenario)
    radius = scenario.arrival_radius
    # Reading arrival: after_move: a robot whose move ended in the disk stays there.
    holding = scenario.arrival == AFTER_MOVE
    generators = [robot_generator(scenario.seed, i) for i in range(scenario.robots)]
    states: List[ParticleState] = [initial_state(i, start, params, generators[i])
                                   for i, start in enumerate(resolved.starts)]
    known = knowledge(resolved)
    known.look(states, None, 0)
    routes = [[state.position] for state in states]
    avoidance: List[List[int]] = [[] for _ in states]
    driven = Driven(resolved) if scenario.is_driven else None
    iteration = 0
    outcomes: List[GoalOutcome] = []
    complete, limit = False, scenario.max_iterations
    for number, (target, limit) in enumerate(goals):
        params = replace(params, target=(float(target[0]), float(target[1])))
        states = [retarget(state, params.target, params, generators[i] if number else None)
                  for i, state in enumerate(states)]
        first = iteration
        complete = is_complete(states, radius)
        while not complete and iteration - first < limit:
            iteration += 1
            best, value, _ = global_best(states)
            if math.isinf(value):
                best = None   # no personal best yet (reading first_personal_best: first_step)
            planning = known.robots_planning(iteration)
            # Every robot steps from the iteration k-1 positions of its peers (lock-step).
            positions = [state.position for state in states]
            stepped = [hold(state) if holding and state.fitness <= radius
                       else step(state, best, planning[i][0], params, generators[i],
                                 peers=positions[:i] + positions[i + 1:], ahead=planning[i][1],
                                 shared=planning[i][2], sightings=planning[i][3])[0]
                       for i, state in enumerate(states)]
            if driven is not None:
                reached = driven.step(iteration, [s.position for s in stepped])
                stepped = [settle(before, after, point, params.target, params.world)
                           for before, after, point in zip(states, stepped, reached)]
            states = stepped
            known.look(states, positions, iteration, driven and driven.poses)
            for state in states:
                routes[state.robot_id].append(state.position)
                avoidance[state.robot_id].append(int(state.avoidance))
            complete = is_complete(states, radius)
        outcomes.append(GoalOutcome(params.target, complete, iteration - first))
    taken = outcomes[-1].iterations if outcomes else 0
    record = RunRecord(resolved, complete, iteration, completion_reason(complete, taken, limit),
                       routes, avoidance, wall_time_s=time.perf_counter() - began)
    if driven is not None:
        record.drive = driven.trace()
    record.believed = known.believed
    return record, outcomes


class Driven:
    """The driven bases of a headless run: their poses and every tick's sample."""

    def __init__(self, resolved: ResolvedScenario):
        """Place every base at its start, heading :data:`sensors.START_HEADING`."""
        self.limits = resolved.scenario.drive_limits
        self.poses = [Pose(x, y, START_HEADING) for x, y in resolved.starts]
        self.samples: List[List[Pose]] = [[pose] for pose in self.poses]
        self.iterations = [0]

    def step(self, iteration: int, waypoints: Sequence[Point]) -> List[Point]:
        """Drive step ``iteration`` to ``waypoints``; return the positions reached."""
        self.poses, ticks = drive_swarm(self.poses, waypoints, self.limits)
        for tick in ticks:
            for samples, pose in zip(self.samples, tick):
                # As odometry reports it (the heading through its quaternion): the nodes'
                # trace is read from odometry and equals this one.
                samples.append(observed(pose))
        self.iterations.extend([iteration] * len(ticks))
        return [(pose.x, pose.y) for pose in self.poses]

    def trace(self) -> DriveTrace:
        """Return the samples as a :class:`result.DriveTrace`."""
        return DriveTrace(self.limits.period_ns, self.iterations, self.samples)


def simulate(resolved: ResolvedScenario) -> RunRecord:
    """
    Run the scenario to completion or ``max_iterations`` and record every route.

    Gives exactly the routes of :func:`simulate_per_robot` (and of the nodes), faster; a
    scenario with safe-profile options, moving obstacles or a driven base is left to
    :func:`simulate_per_robot`. The phases: the rules of the run (:func:`_fast_rules`),
    the robots' starts, the first look round (:class:`_Sensing`), then the iterations
    (:func:`_fast_iterations`), each one :func:`_fast_step` of all robots.
    """
    scenario = resolved.scenario
    if not scenario.is_paper or resolved.moving or scenario.is_driven or scenario.sensing == SCAN:
        return simulate_per_robot(resolved)
    began = time.perf_counter()
    params = method_parameters(scenario)
    rules = _fast_rules(scenario, params)
    generators = [robot_generator(scenario.seed, i) for i in range(scenario.robots)]
    initial = [initial_state(i, start, params, generators[i])
               for i, start in enumerate(resolved.starts)]
    # One tuple per robot: position, velocity, personal best and its fitness, fitness.
    robots = [(s.position[0], s.position[1], s.velocity[0], s.velocity[1],
               s.personal_best[0], s.personal_best[1], s.personal_best_fitness, s.fitness)
              for s in initial]
    routes = [[s.position] for s in initial]
    avoidance: List[List[int]] = [[] for _ in initial]
    sensing = _Sensing(resolved.obstacles, scenario.sensor_range)
    sensing.first_look(robots)
    complete, iteration = _fast_iterations(rules, generators, robots,
                                           list(zip(routes, avoidance)), sensing,
                                           scenario.max_iterations)
    return RunRecord(resolved, complete, iteration,
                     completion_reason(complete, iteration, scenario.max_iterations),
                     routes, avoidance, wall_time_s=time.perf_counter() - began)


class _FastRules(NamedTuple):
    """The constants of the fast loop, as plain values (unpacked once a step)."""

    radius: float
    sensor_range: float
    world: World
    width: float
    height: float
    target_x: float
    target_y: float
    inertia: float
    pull: float
    v_max: float
    clamp_norm: bool
    drift_enabled: bool
    angle_rad: float
    draws_per_step: int
    per_dimension: bool
    toward: Optional[Point]
    keep_blocked: bool
    holding: bool


def _fast_rules(scenario: Scenario, params: MethodParameters) -> _FastRules:
    # The rules of the run, from the scenario and the method parameters.
    world = params.world
    # The open choices (:mod:`readings`): per step a robot draws 2 numbers, or 4 per axis.
    per_dimension = params.random_coefficients == PER_DIMENSION
    return _FastRules(
        scenario.arrival_radius, scenario.sensor_range, world, world.width, world.height,
        params.target[0], params.target[1], params.inertia, params.correction_factor,
        params.v_max, params.velocity_clamp == CLAMP_NORM, params.drift_enabled,
        math.radians(params.drift_angle_deg), 4 if per_dimension else 2, per_dimension,
        params.target if params.drift_choice == NEARER_TARGET else None,
        params.blocked == KEEP_VELOCITY, scenario.arrival == AFTER_MOVE)


class _Sensing:
    """
    What the fast loop's robots know of the static obstacles, and what they do not yet.

    The known obstacles with their bounds, and the unknown ones with their box grown by a
    margin beyond the sensor range: a robot outside it certainly senses nothing there;
    inside it, geometry.sense's own test decides.
    """

    def __init__(self, obstacles: Sequence[Rectangle], sensor_range: float):
        """Start knowing none of ``obstacles``."""
        self.sensor_range = sensor_range
        self.known = ObstacleMap()
        margin = sensor_range * (1.0 + 1e-9) + 1e-9
        self.unknown = [(rect, rect.min_x - margin, rect.min_y - margin, rect.max_x + margin,
                         rect.max_y + margin) for rect in obstacles]
        self.bounds: list = []

    def first_look(self, robots: Sequence[tuple]) -> None:
        """Learn the obstacles the robots sense at their starts."""
        found = [entry[0] for entry in self.unknown for robot in robots
                 if entry[0].distance_to((robot[0], robot[1])) <= self.sensor_range]
        if found:
            self.learn(found)

    def learn(self, found: List[Rectangle]) -> None:
        """Add the obstacles ``found`` to the known ones."""
        if self.known.add(found):
            self.unknown = [entry for entry in self.unknown if entry[0] not in found]
            self.bounds = [(r.min_x, r.max_x, r.min_y, r.max_y, r) for r in self.known.known]


def _fast_iterations(rules: _FastRules, generators: list, robots: List[tuple],
                     records: list, sensing: _Sensing, max_iterations: int) -> Tuple[bool, int]:
    # The iterations until the swarm completes or max_iterations; returns whether it did
    # and the last iteration. Draws are taken from the generators in blocks.
    iteration = 0
    complete = all(robot[7] <= rules.radius for robot in robots)
    draws_per_step = rules.draws_per_step
    draws: list = []
    draw_at = draws_per_step * DRAW_BLOCK
    best = min(range(len(robots)), key=lambda i: robots[i][6])
    while not complete and iteration < max_iterations:
        iteration += 1
        if draw_at == draws_per_step * DRAW_BLOCK:
            block = min(DRAW_BLOCK, max_iterations - iteration + 1)
            draws = [g.random(draws_per_step * block).tolist() for g in generators]
            draw_at = 0
        robots, best, complete, found = _fast_step(rules, robots, draws, draw_at, records,
                                                   best, sensing)
        draw_at += draws_per_step
        if found:
            sensing.learn(found)
    return complete, iteration


def _fast_step(rules: _FastRules, robots: List[tuple], draws: list, draw_at: int,
               records: list, best: int,
               sensing: _Sensing) -> Tuple[List[tuple], int, bool, List[Rectangle]]:
    # One iteration of every robot: their new tuples, the best robot, whether all are in,
    # the obstacles sensed. particle.step's arithmetic over plain floats, spelled out.
    (radius, sensor_range, world, width, height, target_x, target_y, inertia, pull, v_max,
     clamp_norm, drift_enabled, angle_rad, _, per_dimension, toward, keep_blocked,
     holding) = rules
    low_v, hypot = -v_max, math.hypot
    drift_code, blocked_code = int(Avoidance.DRIFT), int(Avoidance.BLOCKED)
    obstacles, bounds, unknown = sensing.known.known, sensing.bounds, sensing.unknown
    global_x, global_y = robots[best][4:6]
    # No personal best yet (first_personal_best: first_step): no social pull.
    no_best = robots[best][6] == math.inf
    top = math.inf   # the lowest personal best so far this step (ties: lowest id)
    found, complete, moved = [], True, []
    for index, ((x, y, vx, vy, best_x, best_y, best_value, value), robot_draws,
                (route, steps)) in enumerate(zip(robots, draws, records)):
        if holding and value <= radius:
            # particle.hold: an arrived robot stays, draws nothing, velocity zero.
            if best_value < top:
                top, best = best_value, index
            moved.append((x, y, 0.0, 0.0, best_x, best_y, best_value, value))
            route.append((x, y))
            steps.append(0)
            continue
        if no_best:
            global_x, global_y = x, y
        pull_personal = pull_personal_y = pull * robot_draws[draw_at]
        pull_global = pull_global_y = pull * robot_draws[draw_at + 1]
        if per_dimension:
            pull_personal_y = pull_global
            pull_global = pull * robot_draws[draw_at + 2]
            pull_global_y = pull * robot_draws[draw_at + 3]
        vx = inertia * vx + pull_personal * (best_x - x) + pull_global * (global_x - x)
        vy = (inertia * vy + pull_personal_y * (best_y - y)
              + pull_global_y * (global_y - y))
        if clamp_norm:
            speed = hypot(vx, vy)
            if speed > v_max:
                scale = v_max / speed
                vx, vy = vx * scale, vy * scale
        else:
            # min(max(v, -v_max), v_max), spelled out.
            vx = low_v if low_v > vx else (v_max if v_max < vx else vx)
            vy = low_v if low_v > vy else (v_max if v_max < vy else vy)
        # World.clip, min(max(c, 0.0), size), spelled out.
        new_x = x + vx
        new_x = 0.0 if 0.0 > new_x else (width if width < new_x else new_x)
        new_y = y + vy
        new_y = 0.0 if 0.0 > new_y else (height if height < new_y else new_y)
        code = 0
        if drift_enabled:
            for low_x, high_x, low_y, high_y, rect in bounds:
                if low_x < new_x < high_x and low_y < new_y < high_y:
                    point = circular_drift((x, y), rect, obstacles, angle_rad, world,
                                           toward=toward).point
                    if point is None:
                        code, new_x, new_y = blocked_code, x, y
                    else:
                        code, (new_x, new_y) = drift_code, point
                    break
        value = hypot(target_x - new_x, target_y - new_y)
        if value < best_value:
            best_x, best_y, best_value = new_x, new_y, value
        if best_value < top:
            top, best = best_value, index
        if code != blocked_code or not keep_blocked:
            vx, vy = new_x - x, new_y - y
        moved.append((new_x, new_y, vx, vy, best_x, best_y, best_value, value))
        route.append((new_x, new_y))
        steps.append(code)
        if value > radius:
            complete = False
        for rect, low_x, low_y, high_x, high_y in unknown:
            if (low_x <= new_x <= high_x and low_y <= new_y <= high_y
                    and rect.distance_to((new_x, new_y)) <= sensor_range):
                found.append(rect)
    return moved, best, complete, found
