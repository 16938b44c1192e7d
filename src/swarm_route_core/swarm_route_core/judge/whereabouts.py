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
Where a swarm that did not arrive is, and what to try: a line for a run's or a goal's end.

Pure module: standard library (and the pure core). It reads the robots' final positions alone,
so the headless summary and the coordinator's goal result say the same: how far the closest robot
is from the target, how many robots stand on the world's edge (the paper's method clips
positions to the world and, with inertia 1, keeps pushing them there), how many are
orbiting (within ``ORBIT_RADII`` completion distances, :mod:`failure_modes`) and the
advice that fits.
"""

from typing import Sequence

from .failure_modes import ORBIT_RADII
from ..method.particle import MethodParameters
from ..method.pso import CONSTRICTION
from ..world.geometry import distance, Point, World

# A position this close to the world's boundary stands on it [units].
EDGE_TOLERANCE = 1e-6


def on_edge(position: Point, world: World, tolerance: float = EDGE_TOLERANCE) -> bool:
    """Return True if ``position`` lies on the boundary of ``world`` (within ``tolerance``)."""
    x, y = position
    return (x <= tolerance or y <= tolerance or x >= world.width - tolerance
            or y >= world.height - tolerance)


def whereabouts(positions: Sequence[Point], target: Point, world: World,
                completion_radius: float, safe: bool) -> str:
    """
    Return where the robots at ``positions`` are against ``target``, and what to try.

    ``completion_radius`` [units] is the distance every robot must come within;
    ``safe`` tells that the run used the safe profile (every safe option on), else the
    advice is to use it. An empty swarm is said to be so.
    """
    if not positions:
        return 'no robot is left'
    distances = [distance(p, target) for p in positions]
    missing = [(p, d) for p, d in zip(positions, distances) if d > completion_radius]
    pinned = sum(on_edge(p, world) for p, _ in missing)
    orbiting = sum(d <= ORBIT_RADII * completion_radius for _, d in missing)
    parts = [f'{len(positions) - len(missing)}/{len(positions)} robots arrived',
             f'the closest robot is {min(distances):.2f} units from the target '
             f'(completion distance {completion_radius:g})']
    if pinned:
        parts.append(f"{pinned} pinned at the world's edge")
    if orbiting:
        parts.append(f'{orbiting} orbiting within {ORBIT_RADII:g} completion distances')
    if not missing:
        return '; '.join(parts)
    return '; '.join(parts) + '; try ' + _advice(safe, pinned, orbiting, len(missing))


def _advice(safe: bool, pinned: int, orbiting: int, missing: int) -> str:
    """Return what to try, by what the swarm does."""
    if not safe:
        why = ("the paper's method (inertia 1, positions clipped to the world) pins robots "
               'at the edge' if pinned else 'it adds constriction, a stagnation escape and '
               'the pull to the target')
        return f'--profile safe ({why})'
    if orbiting == missing:
        return 'a larger --max-iterations (every missing robot is near the target)'
    return 'a larger --max-iterations, another --seed or a target farther from obstacles'


def method_whereabouts(positions: Sequence[Point], target: Point, params: MethodParameters,
                       completion_radius: float) -> str:
    """Return :func:`whereabouts` for robots that run the method of ``params``."""
    safe = (params.swept_check and params.drift_fallback and params.stagnation_escape
            and params.target_attraction and params.convergence == CONSTRICTION)
    return whereabouts(positions, target, params.world, completion_radius, safe)
