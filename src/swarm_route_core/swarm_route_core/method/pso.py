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
The paper's PSO: fitness (eq. 1), velocity update (eqs. 2-3) and the speed clamp (eq. 4).

Pure module: standard library and numpy. Points and velocities are ``(x, y)`` tuples in world
units and units/iteration.
"""

import math
from typing import Tuple

import numpy as np

Vector = Tuple[float, float]

CLAMP_NORM = 'norm'
CLAMP_COMPONENT = 'component'

# Convergence rules: none keeps eq. 2 as it is; constriction is Clerc and Kennedy's
# ``v' = chi (v + c r1 (pbest - P) + c r2 (gbest - P))`` with ``c = 2.05``, ``phi = 2 c = 4.1``
# and ``chi = 2 / |2 - phi - sqrt(phi^2 - 4 phi)| = 0.7298``: a damped swarm that settles.
CONVERGENCE_NONE = 'none'
CONSTRICTION = 'constriction'
CONSTRICTION_PULL = 2.05
CONSTRICTION_CHI = 2.0 / abs(2.0 - 2 * CONSTRICTION_PULL
                             - math.sqrt((2 * CONSTRICTION_PULL) ** 2 - 8 * CONSTRICTION_PULL))


def fitness(position: Vector, target: Vector) -> float:
    """
    Return the Euclidean distance [units] from ``position`` to ``target`` (eq. 1).

    Lower is better: the paper's text and eq. 1 agree on that; its step (iii) says
    "greater", which contradicts both.
    """
    return math.hypot(target[0] - position[0], target[1] - position[1])


def clamp_velocity(velocity: Vector, v_max: float, mode: str = CLAMP_NORM) -> Vector:
    """
    Limit ``velocity`` [units/iteration] to ``v_max``.

    ``norm`` (the paper's reason for eq. 4: no step longer than half the sensor range) scales
    the vector down to length ``v_max``; ``component`` clips each component to
    ``[-v_max, v_max]`` like textbook PSO, which lets diagonal speed reach ``1.41 v_max``.
    """
    vx, vy = velocity
    if mode == CLAMP_NORM:
        speed = math.hypot(vx, vy)
        if speed > v_max:
            scale = v_max / speed
            return (vx * scale, vy * scale)
        return (vx, vy)
    if mode == CLAMP_COMPONENT:
        return (min(max(vx, -v_max), v_max), min(max(vy, -v_max), v_max))
    raise ValueError(f'velocity clamp must be {CLAMP_NORM!r} or {CLAMP_COMPONENT!r} '
                     f'(got {mode!r})')


def initial_velocity(v_max: float, mode: str, rng: np.random.Generator) -> Vector:
    """Draw each component from ``U(-v_max, v_max)`` and clamp like any velocity."""
    vx, vy = rng.uniform(-v_max, v_max, size=2)
    return clamp_velocity((float(vx), float(vy)), v_max, mode)


def update_velocity(velocity: Vector, position: Vector, personal_best: Vector,
                    global_best: Vector, inertia: float, correction_factor: float,
                    rng: np.random.Generator, per_dimension: bool = False) -> Vector:
    """
    Return eq. 2's next velocity, unclamped.

    ``v' = w v + cf r1 (pbest - P) + cf r2 (gbest - P)`` with ``r1, r2 ~ U(0, 1)`` drawn
    in that order from ``rng``, one scalar each (the paper's ``rand()``), or with
    ``per_dimension`` one each per axis, drawn ``r1x, r1y, r2x, r2y``.
    """
    if per_dimension:
        personal_x = correction_factor * rng.random()
        personal_y = correction_factor * rng.random()
        global_x = correction_factor * rng.random()
        global_y = correction_factor * rng.random()
    else:
        personal_x = personal_y = correction_factor * rng.random()
        global_x = global_y = correction_factor * rng.random()
    px, py = position
    return (inertia * velocity[0] + personal_x * (personal_best[0] - px)
            + global_x * (global_best[0] - px),
            inertia * velocity[1] + personal_y * (personal_best[1] - py)
            + global_y * (global_best[1] - py))
