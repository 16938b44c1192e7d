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
A simulator's collision flags, counted per sample.

Pure module: standard library only. A simulator bridge (the IR-SIM bridge in
swarm_route_world) tells the tally, after every tick it simulates, which robots touch an
obstacle and which pairs of robots touch each other, as the simulator itself judged it; the
tally counts the samples in contact: one per robot and tick for an obstacle, one per pair and
tick for two robots. The run's JSON puts these beside our own ground truth.
"""

from dataclasses import dataclass, field
from typing import Any, Dict, Iterable, Set, Tuple


@dataclass
class ContactTally:
    """Samples in contact over an episode (see the module docstring)."""

    ticks: int = 0
    robot_obstacle: int = 0
    robot_robot: int = 0
    robots_in_contact: Set[int] = field(default_factory=set)

    def add(self, obstacle_contacts: Iterable[int],
            robot_contacts: Iterable[Tuple[int, int]]) -> bool:
        """
        Count one tick: the robots touching an obstacle, the pairs of robots touching.

        A pair is counted once whichever way round it is given. Return True if a count grew.
        """
        robots = set(obstacle_contacts)
        pairs = {(min(a, b), max(a, b)) for a, b in robot_contacts}
        if any(a == b for a, b in pairs):
            raise ValueError(f'a robot cannot touch itself (got pairs {sorted(pairs)})')
        self.ticks += 1
        self.robot_obstacle += len(robots)
        self.robot_robot += len(pairs)
        self.robots_in_contact.update(robots)
        for pair in pairs:
            self.robots_in_contact.update(pair)
        return bool(robots or pairs)

    def as_dict(self) -> Dict[str, Any]:
        """Return the counts as the JSON result spells them."""
        return {'ticks': self.ticks, 'robot_obstacle': self.robot_obstacle,
                'robot_robot': self.robot_robot,
                'robots_in_contact': sorted(self.robots_in_contact)}
