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
arguments (state, global best, known obstacles, parameters, generator) and returns new
records; nothing is hidden, so a node and the headless simulator compute the same route.
"""

from dataclasses import dataclass
import enum
import math
from typing import Optional, Sequence, Tuple

import numpy as np
from swarm_route_world.geometry import first_containing, Point, Rectangle, World

from .drift import circular_drift
from .pso import CLAMP_NORM, clamp_velocity, fitness, initial_velocity, update_velocity


class Avoidance(enum.IntEnum):
    """What a step did about obstacles (values match ``RobotState.AVOIDANCE_*``)."""

    NONE = 0
    DRIFT = 1
    BLOCKED = 2


@dataclass(frozen=True)
class MethodParameters:
    """The method's knobs for one robot; lengths in units, angle in degrees."""

    target: Point
    world: World
    v_max: float
    inertia: float = 1.0
    correction_factor: float = 2.0
    velocity_clamp: str = CLAMP_NORM
    drift_enabled: bool = True
    drift_angle_deg: float = 60.0

    def __post_init__(self):
        """Refuse parameters the method cannot run with."""
        if not (self.v_max > 0 and math.isfinite(self.v_max)):
            raise ValueError(f'v_max must be a positive number (got {self.v_max!r})')
        if not 0.0 < self.drift_angle_deg < 180.0:
            raise ValueError('drift angle must lie strictly between 0 and 180 degrees '
                             f'(got {self.drift_angle_deg!r})')

    @property
    def completion_radius(self) -> float:
        """Return the paper's completion distance [units]: half the sensor range = v_max."""
        return self.v_max


@dataclass(frozen=True)
class ParticleState:
    """A robot's PSO state after ``iteration`` steps (0 = initial state)."""

    robot_id: int
    iteration: int
    position: Point
    velocity: Point
    personal_best: Point
    personal_best_fitness: float
    fitness: float
    avoidance: Avoidance = Avoidance.NONE


@dataclass(frozen=True)
class StepOutcome:
    """What happened in one step: the PSO candidate and any drift around a corner."""

    avoidance: Avoidance
    candidate: Point
    drift_corner: Optional[Point] = None


def robot_generator(seed: int, robot_id: int) -> np.random.Generator:
    """Return robot ``robot_id``'s own random stream of the scenario ``seed``."""
    return np.random.default_rng([seed, robot_id])


def initial_state(robot_id: int, start: Point, params: MethodParameters,
                  rng: np.random.Generator) -> ParticleState:
    """Return iteration 0: at ``start``, random velocity, personal best = start."""
    start = (float(start[0]), float(start[1]))
    velocity = initial_velocity(params.v_max, params.velocity_clamp, rng)
    value = fitness(start, params.target)
    return ParticleState(robot_id, 0, start, velocity, start, value, value)


def step(state: ParticleState, global_best: Point, known_obstacles: Sequence[Rectangle],
         params: MethodParameters,
         rng: np.random.Generator) -> Tuple[ParticleState, StepOutcome]:
    """
    Move one robot by one PSO step, drifting if the candidate is in a known obstacle.

    The velocity after the step is the move actually made: the clamped PSO velocity for a
    free move, the chord for a drift (it may exceed ``v_max``, as in the paper), the clipped
    move at the world's edge, zero when blocked.
    """
    position = state.position
    velocity = update_velocity(state.velocity, position, state.personal_best, global_best,
                               params.inertia, params.correction_factor, rng)
    velocity = clamp_velocity(velocity, params.v_max, params.velocity_clamp)
    candidate = params.world.clip((position[0] + velocity[0], position[1] + velocity[1]))
    avoidance, corner, new_position = Avoidance.NONE, None, candidate
    if params.drift_enabled:
        obstacle = first_containing(known_obstacles, candidate)
        if obstacle is not None:
            choice = circular_drift(position, obstacle, known_obstacles,
                                    math.radians(params.drift_angle_deg), params.world)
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
    new_state = ParticleState(
        state.robot_id, state.iteration + 1, new_position,
        (new_position[0] - position[0], new_position[1] - position[1]),
        personal_best, personal_best_fitness, value, avoidance)
    return new_state, StepOutcome(avoidance, candidate, corner)
