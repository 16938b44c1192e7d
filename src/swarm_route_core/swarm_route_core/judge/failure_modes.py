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
How a run failed, by rules on its routes alone (ground truth, after the fact).

Pure module: standard library only. Works on a JSON result (``result.result_dict``). With
``r`` the completion radius and ``v`` = ``v_max`` of the scenario, a robot that is not
within ``r`` of the target at the end (a *missing* robot) is

- **orbiting** if it ends within ``ORBIT_RADII * r`` of the target: it got there and
  circles or hovers without settling inside the completion disk;
- **trapped** if it ends farther away and made no progress over the last
  ``TRAP_WINDOW`` iterations: the closest it came to the target in that window is not
  ``PROGRESS_STEPS * v`` closer than the closest it had come before (a local minimum in
  front of a wall or inside a U, or a robot that oscillates in place);
- **unfinished** otherwise: far, but still getting closer when the run stopped.

A run is **crossing** if any route segment passes through a real obstacle's interior (a
position inside one implies such a segment). A run's classes are the union of its robots'
classes and ``crossing``; a complete run without crossings has none. Robots a ROS run lost
are left out.
"""

from dataclasses import dataclass
from typing import Any, Dict, Mapping, Sequence, Tuple

from ..world.geometry import distance, Point

ORBITING = 'orbiting'
TRAPPED = 'trapped'
UNFINISHED = 'unfinished'
CROSSING = 'crossing'
# Report order of the classes.
CLASSES = (TRAPPED, ORBITING, CROSSING, UNFINISHED)
# How many completion radii from the target a missing robot still counts as orbiting [1].
ORBIT_RADII = 3.0
# The trailing window without progress that makes a far robot trapped [iterations].
TRAP_WINDOW = 50
# The least progress in that window that is still progress, in v_max steps [1].
PROGRESS_STEPS = 0.5
# How classes are joined in the runs.csv ``failure`` column.
SEPARATOR = '+'


@dataclass(frozen=True)
class Failure:
    """A run's failure classes (report order) and each missing robot's class."""

    classes: Tuple[str, ...]
    robots: Dict[int, str]
    crossing_segments: int

    @property
    def text(self) -> str:
        """Return the classes as the runs.csv ``failure`` field ('' for none)."""
        return SEPARATOR.join(self.classes)


def robot_class(route: Sequence[Point], target: Point, completion_radius: float,
                v_max: float) -> str:
    """
    Return the class of one robot's route: '' if it ends in the completion disk.

    See the module docstring for the rules; a route of one point has no window and
    is ``trapped`` if it is far (it never moved).
    """
    if not route:
        return ''
    distances = [distance(p, target) for p in route]
    if distances[-1] <= completion_radius:
        return ''
    if distances[-1] <= ORBIT_RADII * completion_radius:
        return ORBITING
    window = min(TRAP_WINDOW, len(route) - 1)
    before = min(distances[:len(distances) - window])
    during = min(distances[len(distances) - window:]) if window else before
    if during > before - PROGRESS_STEPS * v_max:
        return TRAPPED
    return UNFINISHED


def classify(result: Mapping[str, Any]) -> Failure:
    """Return the failure classes of a JSON result."""
    scenario = result['scenario']
    # The arrival disk (older results without it: the paper's completion distance).
    radius = result.get('arrival', {}).get('radius', 0.5 * scenario['sensor_range'])
    v_max = 0.5 * scenario['sensor_range']
    target = tuple(result['target'])
    crossings = result['violations']['segment_crossings']
    robots: Dict[int, str] = {}
    for robot in result['robots']:
        if 'lost' in robot:
            continue
        kind = robot_class([tuple(p) for p in robot['route']], target, radius, v_max)
        if kind:
            robots[robot['id']] = kind
    found = set(robots.values()) | ({CROSSING} if crossings else set())
    return Failure(tuple(c for c in CLASSES if c in found), robots, crossings)


def parse_failure(text: str) -> Tuple[str, ...]:
    """Return the classes of a runs.csv ``failure`` field; ValueError names an unknown one."""
    if not text:
        return ()
    classes = tuple(text.split(SEPARATOR))
    for name in classes:
        if name not in CLASSES:
            raise ValueError(f'unknown failure class {name!r}; known: {", ".join(CLASSES)}')
    return classes
