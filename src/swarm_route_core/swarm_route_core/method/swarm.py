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
Swarm bookkeeping: the global best and the completion criterion.

Pure module: standard library only. Works on the particle's ``ParticleState`` records,
whether they come from the headless simulator or from decoded broadcasts.
"""

from typing import Iterable, Sequence, Tuple

from .particle import ParticleState
from ..world.geometry import Point


def global_best(states: Iterable[ParticleState]) -> Tuple[Point, float, int]:
    """Return ``(position, fitness, robot_id)`` of the best personal best (ties: lowest id)."""
    best = min(states, key=lambda s: (s.personal_best_fitness, s.robot_id))
    return best.personal_best, best.personal_best_fitness, best.robot_id


def has_reached(state: ParticleState, completion_radius: float) -> bool:
    """Return True if the robot is within the completion distance of the target."""
    return state.fitness <= completion_radius


def is_complete(states: Sequence[ParticleState], completion_radius: float) -> bool:
    """Return True if every active robot has reached the target (the paper's criterion)."""
    return bool(states) and all(has_reached(s, completion_radius) for s in states)
