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
A sized robot among its peers: its buffered Voronoi cell, and its move kept to the cell.

Pure module: numpy. The safe profile's part of :func:`particle.step` that keeps a robot of
radius ``robot_radius`` off its peers (:mod:`cells`, :mod:`commitments`).
"""

import math
from typing import Dict, List, Sequence, Tuple

import numpy as np

from ..safe.cells import (HalfPlane, keep_off, obstacle_constraints, separation_constraints,
                          violated)
from ..safe.commitments import shifted_cell_core
from ..safe.detour import JIGGLE_FRACTION, JIGGLE_STEPS
from ..safe.projection import cap_towards, keep_to_cell, project_into_cell
from ..world.geometry import Point, Rectangle


def among_peers(state, new_position: Point, peers: Sequence[Point],
                flight: Dict[Point, Point],
                known: Tuple[Sequence[Rectangle], Sequence[Rectangle]], moving: bool,
                params,
                rng: np.random.Generator) -> Tuple[List[HalfPlane], Point, Point]:
    """
    Return the robot's cell among its peers, its anchor, and the move kept to the cell.

    ``state`` is the robot's :class:`particle.ParticleState`, ``params`` its
    :class:`particle.MethodParameters`; ``known`` are the (grown) obstacles the robot knows,
    and those the swarm knows alike, which the cell's shift is judged by.

    The cell is the buffered Voronoi cell among the peers that do not flee, whose lines move
    along with robots heading the same way while no moving obstacle is in view
    (``moving``), cut by half-planes off the fleeing peers' ends (``flight``). A robot of
    radius zero, or without peers, has no cell: the move is kept as it is.
    """
    position, world, v_max = state.position, params.world, params.v_max
    radius = params.robot_radius
    obstacles, judged = known
    if radius <= 0 or not peers:
        return [], position, new_position
    if moving:
        anchor = position
        staying = [peer for peer in peers if peer not in flight]
        planes = (separation_constraints(position, staying, radius, v_max, params.target)
                  + keep_off(position, [flight[p] for p in peers if p in flight], radius,
                             v_max))
        core = planes
    elif params.static_cells:
        anchor = position
        core = planes = separation_constraints(position, peers, radius, v_max, params.target)
    else:
        planes, anchor, core = shifted_cell_core(position, peers, radius, v_max, params.target,
                                                 judged, world)
    if not violated(new_position, core):
        return planes, anchor, new_position
    # The move leaves the robot's cell among its peers: go to the cell's point nearest the
    # intended one, with the cell cut down to a convex piece free of the known obstacles
    # too, so the robot slides along peers and walls alike. (The cell's core cuts out the
    # same cell from fewer half-planes.)
    cell = core + obstacle_constraints(position, obstacles, v_max)
    kept = keep_to_cell(position, new_position, cell, world, anchor)
    if (params.stagnation_escape and state.stalled_steps >= JIGGLE_STEPS
            and math.dist(position, kept) < JIGGLE_FRACTION * v_max):
        # Wedged among peers for a while (say at a corridor's mouth, each waiting for
        # another): a random sidestep inside the cell breaks the lock.
        heading = rng.uniform(0.0, 2.0 * math.pi)
        sidestep = (position[0] + 0.5 * v_max * math.cos(heading),
                    position[1] + 0.5 * v_max * math.sin(heading))
        kept = project_into_cell(anchor, sidestep, cell, world)
    return planes, anchor, cap_towards(position, kept, anchor, v_max)
