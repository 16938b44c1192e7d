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
The choices the paper leaves open: each one a scenario option, today's reading its default.

Pure module: standard library only. Every choice has two readings; the first is the one
``../shared/DESIGN.md`` decided by argument (so a scenario that names none of them runs
exactly as before). The speed clamp is the scenario's ``pso.velocity_clamp``; the others are
the YAML section ``reading:`` (see :data:`READING_KEYS`). They apply to the paper's profile:
the safe profile fixes each of them its own way.
"""

from dataclasses import dataclass
from typing import Dict, Tuple


@dataclass(frozen=True)
class OpenChoice:
    """One choice the paper leaves open: its scenario field, readings (default first), text."""

    field: str
    values: Tuple[str, str]
    question: str
    readings: Tuple[str, str]

    @property
    def default(self) -> str:
        """Return today's reading (the one the design decided)."""
        return self.values[0]


# r1, r2: one scalar each per robot and step (the paper's ``rand()``), or one per dimension.
SCALAR, PER_DIMENSION = 'scalar', 'per_dimension'
# The initial velocity: each component from U(-v_max, v_max), or zero (nothing drawn).
RANDOM, ZERO = 'random', 'zero'
# The first personal best: the start, or none until the first step (then the first step
# has neither a cognitive nor a social pull: only the inertia moves the robot).
START, FIRST_STEP = 'start', 'first_step'
# The drift's choice of the two points: the larger summed distance to the obstacle's other
# three corners, or the one nearer the target.
SPREAD, NEARER_TARGET = 'spread', 'nearer_target'
# When a robot has arrived: only when every robot is in the completion disk at the swarm's
# check after a step, or as soon as its own move ends in the disk (it then stays there).
SWARM_CHECK, AFTER_MOVE = 'swarm_check', 'after_move'
# A blocked robot (both drift points blocked) stays put with velocity zero, or stays put
# keeping its clamped PSO velocity for the next step.
STOP, KEEP_VELOCITY = 'stop', 'keep_velocity'

OPEN_CHOICES: Tuple[OpenChoice, ...] = (
    OpenChoice('velocity_clamp', ('norm', 'component'), 'speed clamp (eq. 4)',
               ('the speed (vector length) is clamped to v_max',
                'each component is clipped to [-v_max, v_max]')),
    OpenChoice('random_coefficients', (SCALAR, PER_DIMENSION), 'r1, r2 of eq. 2',
               ('one scalar each per robot and step', 'one per dimension (x, y)')),
    OpenChoice('initial_velocity', (RANDOM, ZERO), 'initial velocity',
               ('each component from U(-v_max, v_max), clamped', 'zero')),
    OpenChoice('first_personal_best', (START, FIRST_STEP), 'first personal best',
               ('the start position', 'none until the first step')),
    OpenChoice('drift_choice', (SPREAD, NEARER_TARGET), "drift's choice of point",
               ("larger summed distance to the obstacle's other corners",
                'nearer the target')),
    OpenChoice('arrival', (SWARM_CHECK, AFTER_MOVE), "when a robot's arrival is judged",
               ('only at the swarm check: every robot in the disk at once',
                'after its own move; an arrived robot stays')),
    OpenChoice('blocked', (STOP, KEEP_VELOCITY), 'a blocked robot',
               ('stays put, velocity zero', 'stays put, keeps its PSO velocity')),
)
CHOICES_BY_FIELD: Dict[str, OpenChoice] = {choice.field: choice for choice in OPEN_CHOICES}
# The ``reading:`` YAML section: every open choice but the speed clamp (``pso:``).
READING_KEYS: Tuple[str, ...] = tuple(choice.field for choice in OPEN_CHOICES
                                      if choice.field != 'velocity_clamp')
DEFAULT_READING: Dict[str, str] = {field: CHOICES_BY_FIELD[field].default
                                   for field in READING_KEYS}
