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
One robot as a PSO particle: its state, its initial state, and one lock-step move.

Pure module: standard library and numpy. A step takes everything it depends on as
arguments (state, global best, known obstacles, parameters, generator, peers) and returns
new records; nothing is hidden, so a node and the headless simulator compute the same route.

With every safe-profile option off (the defaults) a step is the paper's method exactly.
Each option of the safe profile is one switch in :class:`MethodParameters`; see
:func:`step` for what each one changes.
"""

from dataclasses import dataclass, replace
import enum
import functools
import math
from typing import Optional, Sequence, Tuple

import numpy as np

from .drift import bounded_drift, circular_drift
from .peer_cell import among_peers
from .pso import (CLAMP_NORM, clamp_velocity, CONSTRICTION, CONSTRICTION_CHI, CONSTRICTION_PULL,
                  CONVERGENCE_NONE, fitness, initial_velocity, update_velocity)
from .readings import (CHOICES_BY_FIELD, FIRST_STEP, KEEP_VELOCITY, NEARER_TARGET, PER_DIMENSION,
                       RANDOM, SCALAR, SPREAD, START, STOP, ZERO)
from ..safe.arrival import arrival_radius
from ..safe.cells import HalfPlane, violated
from ..safe.commitments import kd_tree
from ..safe.detour import detour_waypoint, PROGRESS_FRACTION, STALL_STEPS, towards
from ..safe.flight_plan import flight_plan
from ..safe.move_checks import arrival_slot, blocking_obstacle, evasion, inflate, last_free_point
from ..safe.projection import cap_step, last_within, project_into_cell
from ..safe.shared_answers import latest
from ..safe.sweeps import dodge, Sweeps, sweeps, unseen_reach, within_seen
from ..world.geometry import first_containing, Point, Rectangle, World
from ..world.moving import Sighting
from ..world.visibility import line_of_sight, sparse_graphs


# The open choices (:mod:`choices`) one robot's step follows; ``arrival`` is the swarm's.
STEP_READINGS = ('random_coefficients', 'initial_velocity', 'first_personal_best',
                 'drift_choice', 'blocked')


class Avoidance(enum.IntEnum):
    """What a step did about obstacles (values match ``RobotState.AVOIDANCE_*``)."""

    NONE = 0
    DRIFT = 1
    BLOCKED = 2


@dataclass(frozen=True)
class MethodParameters:
    """
    The method's knobs for one robot; lengths in units, angle in degrees.

    The fields from ``swept_check`` on are the safe profile's options; their defaults are
    the paper's method (see :func:`step`). ``drive_tolerance`` [units] is how far from its
    waypoint a driven base may end a step (the follower's goal tolerance; 0 for the ideal
    base, which ends on it). Driven robots move at their own pace within a step, so their
    cells among peers never shift (:attr:`static_cells`), and a way out of an obstacle
    reaches far enough past its edge to be driven (:func:`move_checks.evasion`).
    """

    target: Point
    world: World
    v_max: float
    inertia: float = 1.0
    correction_factor: float = 2.0
    velocity_clamp: str = CLAMP_NORM
    drift_enabled: bool = True
    drift_angle_deg: float = 60.0
    swept_check: bool = False
    drift_fallback: bool = False
    robot_radius: float = 0.0
    convergence: str = CONVERGENCE_NONE
    stagnation_escape: bool = False
    target_attraction: bool = False
    swarm_size: int = 1
    drive_tolerance: float = 0.0
    # The paper's open choices of one robot's step (:mod:`choices`); defaults: today's.
    random_coefficients: str = SCALAR
    initial_velocity: str = RANDOM
    first_personal_best: str = START
    drift_choice: str = SPREAD
    blocked: str = STOP

    def __post_init__(self):
        """Refuse parameters the method cannot run with."""
        if not (self.v_max > 0 and math.isfinite(self.v_max)):
            raise ValueError(f'v_max must be a positive number (got {self.v_max!r})')
        if not 0.0 < self.drift_angle_deg < 180.0:
            raise ValueError('drift angle must lie strictly between 0 and 180 degrees '
                             f'(got {self.drift_angle_deg!r})')
        if not (self.robot_radius >= 0 and math.isfinite(self.robot_radius)):
            raise ValueError(f'robot radius must be a number >= 0 (got {self.robot_radius!r})')
        if not (self.drive_tolerance >= 0 and math.isfinite(self.drive_tolerance)):
            raise ValueError('drive tolerance must be a number >= 0 '
                             f'(got {self.drive_tolerance!r})')
        if not (isinstance(self.swarm_size, int) and self.swarm_size >= 1):
            raise ValueError(f'swarm size must be an integer >= 1 (got {self.swarm_size!r})')
        for name in STEP_READINGS:
            values = CHOICES_BY_FIELD[name].values
            if getattr(self, name) not in values:
                raise ValueError(f'{name} must be one of {", ".join(values)} '
                                 f'(got {getattr(self, name)!r})')
        if self.convergence not in (CONVERGENCE_NONE, CONSTRICTION):
            raise ValueError(f'convergence must be {CONVERGENCE_NONE!r} or {CONSTRICTION!r} '
                             f'(got {self.convergence!r})')

    @property
    def is_paper(self) -> bool:
        """Return True if every safe-profile option is off: the paper's method exactly."""
        return not (self.swept_check or self.drift_fallback or self.robot_radius > 0
                    or self.convergence != CONVERGENCE_NONE or self.stagnation_escape
                    or self.target_attraction)

    @property
    def static_cells(self) -> bool:
        """Return True for a driven base: each robot's whole chord keeps to its own cell."""
        return self.drive_tolerance > 0

    @property
    def completion_radius(self) -> float:
        """Return the paper's completion distance [units]: half the sensor range = v_max."""
        return self.v_max

    @property
    def arrival_radius(self) -> float:
        """Return the distance [units] of the target every robot must reach (:mod:`arrival`)."""
        return arrival_radius(self.completion_radius, self.swarm_size, self.robot_radius)


@dataclass(frozen=True)
class ParticleState:
    """
    A robot's PSO state after ``iteration`` steps (0 = initial state).

    The last three fields are the stagnation escape's memory (they keep their defaults
    without it): ``progress_fitness`` [units] is the fitness when the robot last made
    progress, ``stalled_steps`` [iterations] how many steps since, ``escape_fitness`` [units]
    the progress fitness at which its current escape began (None: not escaping).
    """

    robot_id: int
    iteration: int
    position: Point
    velocity: Point
    personal_best: Point
    personal_best_fitness: float
    fitness: float
    avoidance: Avoidance = Avoidance.NONE
    progress_fitness: float = math.inf
    stalled_steps: int = 0
    escape_fitness: Optional[float] = None


@dataclass(frozen=True)
class StepOutcome:
    """What happened in one step: the PSO candidate and any drift around a corner."""

    avoidance: Avoidance
    candidate: Point
    drift_corner: Optional[Point] = None


def robot_generator(seed: int, robot_id: int) -> np.random.Generator:
    """Return robot ``robot_id``'s own random stream of the scenario ``seed``."""
    return np.random.default_rng([seed, robot_id])


def load_solvers(params: MethodParameters) -> None:
    """
    Import the solvers that steps of ``params`` may use, now rather than in a first step.

    :mod:`commitments` and :mod:`visibility` import scipy where they use it, through the
    functions called here (:func:`commitments.kd_tree`, :func:`visibility.sparse_graphs`), so that
    a robot of the paper's profile starts without it (about 0.9 s of CPU a process). A robot
    node calls this before its first step: on a loaded host the import would otherwise eat
    into that step's deadline.
    """
    if not params.is_paper:
        kd_tree()
        sparse_graphs()


def initial_state(robot_id: int, start: Point, params: MethodParameters,
                  rng: np.random.Generator) -> ParticleState:
    """
    Return iteration 0: at ``start``, random velocity, personal best = start.

    The readings ``initial_velocity: zero`` (nothing drawn) and ``first_personal_best:
    first_step`` (a personal best of fitness infinity at the start, so the first step has no
    cognitive pull) change that (:mod:`choices`).
    """
    start = (float(start[0]), float(start[1]))
    velocity = _first_velocity(params, rng)
    value = fitness(start, params.target)
    return ParticleState(robot_id, 0, start, velocity, start, _first_best(params, value), value)


def _first_velocity(params: MethodParameters, rng: np.random.Generator) -> Tuple[float, float]:
    if params.initial_velocity == ZERO:
        return (0.0, 0.0)
    return initial_velocity(params.v_max, params.velocity_clamp, rng)


def _first_best(params: MethodParameters, value: float) -> float:
    # Fitness infinity: the start is no personal best, and the first step replaces it.
    return math.inf if params.first_personal_best == FIRST_STEP else value


def retarget(state: ParticleState, target: Point, params: MethodParameters,
             rng: Optional[np.random.Generator] = None) -> ParticleState:
    """
    Return ``state`` aimed at a new goal's ``target``, as the paper's run begins there.

    The robot keeps its position, its iteration count and (outside this record) its map and
    its random stream. Its personal best becomes where it stands, with the fitness towards
    ``target``; the stagnation escape's memory starts afresh. With ``rng`` (a goal after the
    first), it draws a new initial velocity from it exactly as :func:`initial_state` does;
    without (the first goal, which starts from the initial state, or the coordinator, which
    only needs the personal bests for the global best) the velocity is kept.
    """
    value = fitness(state.position, target)
    velocity = state.velocity if rng is None else _first_velocity(params, rng)
    return ParticleState(state.robot_id, state.iteration, state.position, velocity,
                         state.position, _first_best(params, value), value)


def hold(state: ParticleState) -> ParticleState:
    """
    Return an arrived robot one step later, standing where it is (reading ``after_move``).

    It draws nothing, and its velocity is zero.
    """
    return replace(state, iteration=state.iteration + 1, velocity=(0.0, 0.0),
                   avoidance=Avoidance.NONE)


def step(state: ParticleState, global_best: Optional[Point],
         known_obstacles: Sequence[Rectangle], params: MethodParameters,
         rng: np.random.Generator, peers: Sequence[Point] = (),
         ahead: Sequence[Sequence[Rectangle]] = (), shared: Optional[Sequence[Rectangle]] = None,
         sightings: Sequence[Sighting] = ()) -> Tuple[ParticleState, StepOutcome]:
    """
    Move one robot by one PSO step, drifting if the candidate is in a known obstacle.

    The velocity after the step is the move actually made: the clamped PSO velocity for a
    free move, the chord for a drift (it may exceed ``v_max``, as in the paper), the clipped
    move at the world's edge, zero when blocked. ``peers`` are the other robots' positions
    at the previous iteration (only the robot radius uses them); ``shared`` (None: the known
    ones) the obstacles all robots know alike, which a pair's judgements take; ``ahead[j]``
    where the moving obstacles will be ``j + 1`` iterations after the step
    (``ObstacleMap.ahead``), kept clear of like the known obstacles (a sized robot in their
    way flees by the swarm's :func:`flight.flight_plan`, the others keep off its end).

    The safe profile's options, each on its own:

    - ``swept_check``: a move whose segment passes through a known obstacle is treated like
      one that ends in it (the drift's chord too);
    - ``drift_fallback``: no move is longer than ``v_max``; a drift narrows its angle so its
      chord is at most ``v_max`` and, when both points are blocked, tries further angles,
      then the free part of the PSO move, before staying put; and it never stays put (or
      ends) inside a known obstacle: one that moves onto the robot is stepped out of
      (:func:`safety.evasion`), within the robot's cell among its peers as far as that goes;
      and by the moving obstacles' ``sightings`` (``ObstacleMap.motions``) the step and the
      flight plan keep clear of them in continuous time (:mod:`sweeps`);
    - ``robot_radius`` > 0: known obstacles count as grown by the radius, and the new
      position keeps to the robot's buffered Voronoi cell among ``peers``, whose lines move
      along with robots heading the same way (:func:`commitments.shifted_cell`; not while moving
      obstacles are in view: then robots in their way flee by the flight plan);
    - ``convergence='constriction'``: Clerc and Kennedy's constriction (settling, not orbiting);
    - ``stagnation_escape``: after :data:`detour.STALL_STEPS` steps without progress the robot
      follows the known obstacles' outline towards the target (see :mod:`detour`); a sized
      robot wedged among peers for :data:`detour.JIGGLE_STEPS` steps sidesteps at random;
    - ``target_attraction``: the social term pulls towards the known target (the fitness's
      optimum) instead of the swarm's global best, a drift prefers the point on its circle
      nearer the target, and a robot in the completion disk does not step out of it.

    With all of them off, ``rng`` is drawn from exactly as in the paper's step, which
    follows the open choices of ``params`` (:mod:`choices`): ``random_coefficients``,
    ``drift_choice``, ``blocked``. ``global_best`` None (no robot has a personal best yet,
    reading ``first_personal_best: first_step``) means no social pull.
    """
    if global_best is None:
        global_best = state.position
    if not params.is_paper:
        return _safe_step(state, global_best, known_obstacles, params, rng, peers, ahead, shared,
                          sightings)
    position = state.position
    velocity = update_velocity(state.velocity, position, state.personal_best, global_best,
                               params.inertia, params.correction_factor, rng,
                               params.random_coefficients == PER_DIMENSION)
    velocity = clamp_velocity(velocity, params.v_max, params.velocity_clamp)
    candidate = params.world.clip((position[0] + velocity[0], position[1] + velocity[1]))
    avoidance, corner, new_position = Avoidance.NONE, None, candidate
    if params.drift_enabled:
        obstacle = first_containing(known_obstacles, candidate)
        if obstacle is not None:
            toward = params.target if params.drift_choice == NEARER_TARGET else None
            choice = circular_drift(position, obstacle, known_obstacles,
                                    math.radians(params.drift_angle_deg), params.world,
                                    toward=toward)
            corner = choice.corner
            if choice.point is None:
                avoidance, new_position = Avoidance.BLOCKED, position
            else:
                avoidance, new_position = Avoidance.DRIFT, choice.point
    value = fitness(new_position, params.target)
    if value < state.personal_best_fitness:
        personal_best, personal_best_fitness = new_position, value
    else:
        personal_best, personal_best_fitness = state.personal_best, state.personal_best_fitness
    moved = (new_position[0] - position[0], new_position[1] - position[1])
    if avoidance == Avoidance.BLOCKED and params.blocked == KEEP_VELOCITY:
        moved = velocity
    new_state = ParticleState(state.robot_id, state.iteration + 1, new_position, moved,
                              personal_best, personal_best_fitness, value, avoidance)
    return new_state, StepOutcome(avoidance, candidate, corner)


def _safe_step(state: ParticleState, global_best: Point, known_obstacles: Sequence[Rectangle],
               params: MethodParameters, rng: np.random.Generator, peers: Sequence[Point],
               ahead: Sequence[Sequence[Rectangle]], shared: Optional[Sequence[Rectangle]],
               sightings: Sequence[Sighting]) -> Tuple[ParticleState, StepOutcome]:
    position, world, v_max = state.position, params.world, params.v_max
    layers = _layers(known_obstacles, ahead, params.robot_radius)
    obstacles = [rect for layer in layers for rect in layer]
    judged = obstacles if shared is None else [
        rect for layer in _layers(shared, ahead, params.robot_radius) for rect in layer]
    attractor = global_best
    if params.target_attraction:
        attractor = arrival_slot(params.target, params.completion_radius, params.robot_radius,
                                 state.robot_id, params.swarm_size)
    if params.convergence == CONSTRICTION:
        inertia, pull = CONSTRICTION_CHI, CONSTRICTION_CHI * CONSTRICTION_PULL
    else:
        inertia, pull = params.inertia, params.correction_factor
    velocity = update_velocity(state.velocity, position, state.personal_best, attractor,
                               inertia, pull, rng)
    velocity = clamp_velocity(velocity, v_max, params.velocity_clamp)
    if params.stagnation_escape and state.escape_fitness is not None:
        waypoint = detour_waypoint(position, params.target, obstacles, world,
                                   passage_margin=params.robot_radius)
        if waypoint is not None:
            velocity = towards(position, waypoint, v_max)
    candidate = world.clip((position[0] + velocity[0], position[1] + velocity[1]))
    avoidance, corner, new_position = _safe_drift(position, candidate, obstacles, params)
    flight = {}
    sweep = None
    if params.drift_fallback and sightings:
        sweep = sweeps(tuple(sightings), state.iteration + 1, world, params.robot_radius,
                       len(ahead))
    if params.drift_fallback and params.robot_radius > 0 and ahead:
        flight = flight_plan([position] + list(peers), layers, world, v_max,
                             params.robot_radius, sweep)
    if position in flight:
        # In a moving obstacle's way: the swarm's flight plan says where to go.
        avoidance, new_position = Avoidance.DRIFT, flight[position]
    else:
        planes, anchor, new_position = among_peers(state, new_position, peers, flight,
                                                   (obstacles, judged), bool(ahead), params,
                                                   rng)
        arrived = params.arrival_radius
        if (params.target_attraction and anchor == position and state.fitness <= arrived
                and fitness(new_position, params.target) > arrived):
            # Arrived robots stay arrived: the move stops at the completion disk's edge.
            new_position = last_within(position, new_position, params.target, arrived)
        if params.drift_fallback:
            new_position = cap_step(position, new_position, v_max)
            if sweep:
                new_position = within_seen(position, new_position, peers,
                                           unseen_reach(v_max, params.robot_radius))
            if first_containing(obstacles, new_position) is not None:
                # A moving obstacle comes onto the robot: never stay put inside one.
                escape = evasion(position, obstacles, world, v_max, planes,
                                 params.robot_radius, params.drive_tolerance)
                if escape is None:
                    avoidance, new_position = Avoidance.BLOCKED, position
                else:
                    avoidance = Avoidance.DRIFT
                    new_position = project_into_cell(anchor, escape, planes, world)
        if sweep and not sweep.step_clear(position, new_position):
            # It would meet a moving obstacle on the way: dodge, within its cell.
            avoidance = Avoidance.DRIFT
            new_position = _dodge(position, new_position, sweep, layers[0], planes, params)
    value = fitness(new_position, params.target)
    if value < state.personal_best_fitness:
        personal_best, personal_best_fitness = new_position, value
    else:
        personal_best, personal_best_fitness = state.personal_best, state.personal_best_fitness
    memory = {}
    if params.stagnation_escape:
        memory = _stagnation_memory(state, new_position, value, obstacles, params)
    new_state = ParticleState(
        state.robot_id, state.iteration + 1, new_position,
        (new_position[0] - position[0], new_position[1] - position[1]),
        personal_best, personal_best_fitness, value, avoidance, **memory)
    return new_state, StepOutcome(avoidance, candidate, corner)


def _safe_drift(position: Point, candidate: Point, obstacles: Sequence[Rectangle],
                params: MethodParameters) -> Tuple[Avoidance, Optional[Point], Point]:
    # The safe step's drift round a known obstacle that blocks the move to ``candidate``:
    # the avoidance, the drift's corner and the new position (``candidate`` if none blocks).
    avoidance, corner, new_position = Avoidance.NONE, None, candidate
    if params.drift_enabled:
        obstacle = blocking_obstacle(position, candidate, obstacles, params.swept_check)
        if obstacle is not None:
            world, v_max = params.world, params.v_max
            angle = math.radians(params.drift_angle_deg)
            toward = params.target if params.target_attraction else None
            if params.drift_fallback:
                choice = bounded_drift(position, obstacle, obstacles, angle, world, v_max,
                                       swept=params.swept_check, toward=toward)
            else:
                choice = circular_drift(position, obstacle, obstacles, angle, world,
                                        swept=params.swept_check, toward=toward)
            corner = choice.corner
            if choice.point is not None:
                avoidance, new_position = Avoidance.DRIFT, choice.point
            elif params.drift_fallback and last_free_point(position, candidate,
                                                           obstacles) != position:
                avoidance = Avoidance.DRIFT
                new_position = last_free_point(position, candidate, obstacles)
            else:
                avoidance, new_position = Avoidance.BLOCKED, position
    return avoidance, corner, new_position


def _dodge(position: Point, intended: Point, sweep: Sweeps, known: Sequence[Rectangle],
           planes: Sequence[HalfPlane], params: MethodParameters) -> Point:
    # sweeps.dodge among the static obstacles known (grown), within the cell's planes.
    static = [rect for rect in known if rect.id not in sweep.ids]
    return dodge(position, intended, sweep, static, lambda p: not violated(p, planes),
                 params.world, params.v_max)


def _layers(known_obstacles: Sequence[Rectangle], ahead: Sequence[Sequence[Rectangle]],
            radius: float) -> Tuple[Tuple[Rectangle, ...], ...]:
    # The obstacles grown by the radius, at the step's end and then each iteration after.
    return _grown(tuple(tuple(layer) for layer in [known_obstacles, *ahead]), radius)


@latest(2)
@functools.lru_cache(maxsize=8)
def _grown(layers: Tuple[Tuple[Rectangle, ...], ...],
           radius: float) -> Tuple[Tuple[Rectangle, ...], ...]:
    # Cached: every robot of a step grows the same known obstacles (found by equality,
    # :mod:`memo`, before the hash).
    return tuple(tuple(inflate(layer, radius)) for layer in layers)


def _stagnation_memory(state: ParticleState, position: Point, value: float,
                       obstacles: Sequence[Rectangle], params: MethodParameters) -> dict:
    """Return the escape's memory fields after a move to ``position`` (fitness ``value``)."""
    progress = PROGRESS_FRACTION * params.v_max
    if value < state.progress_fitness - progress:
        progress_fitness, stalled = value, 0
    else:
        progress_fitness, stalled = state.progress_fitness, state.stalled_steps + 1
    escape = state.escape_fitness
    if escape is None:
        if stalled >= STALL_STEPS and value > params.arrival_radius:
            escape = progress_fitness
    elif value < escape - progress and line_of_sight(position, params.target, obstacles):
        escape, progress_fitness, stalled = None, value, 0
    return {'progress_fitness': progress_fitness, 'stalled_steps': stalled,
            'escape_fitness': escape}
