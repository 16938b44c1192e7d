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
The artificial-potential-field baseline (Khatib 1986): one robot's move down the field.

Pure module: standard library only. This is the method the paper cites first ([2]), as a
per-robot planner on the same footing as the PSO robots: the same target, world, ``v_max``
and knowledge (the obstacles the swarm sensed up to the previous iteration, the other
robots' previous positions). It is deliberately the classic method with nothing added: no
escape from local minima, no damping of oscillation, no check of the step's segment.

The *force* is a desired velocity [units/iteration], the negative gradient of

- an attractive potential, quadratic within ``attraction_radius`` ``d*`` of the target and
  conic beyond it (Latombe's combined form): ``F = zeta (target - q)`` for ``d <= d*``,
  ``F = zeta d* (target - q) / d`` beyond, so ``zeta`` is in [1/iteration] and the far pull
  has the constant magnitude ``zeta d*`` [units/iteration];
- one repulsive potential per known obstacle, Khatib's
  ``U = eta / 2 (1/d - 1/d0)^2`` for ``d < d0`` (0 beyond), whose force is
  ``eta (1/d - 1/d0) / d^2`` along the unit vector from the rectangle's nearest point to the
  robot; ``d`` is the distance to that nearest point [units], ``d0`` the influence distance
  [units], ``eta`` in [units^4/iteration];
- optionally the same repulsive form from each other robot (a point), with its own gain and
  influence distance.

The step is the force's direction times ``min(|F|, v_max)``, clipped to the world as the
PSO step is (the world's edges do not repel: the paper's robots know the area's size and
stop at its edge). On an obstacle's boundary or inside it ``d = 0`` and the repulsion is
unbounded: then that alone decides the step, ``v_max`` along the outward normal of the
nearest edge (the sum of the normals of the contacts).
"""

from dataclasses import dataclass
import math
from typing import Optional, Sequence, Tuple

from ..world.geometry import Point, Rectangle, World

# Closer than this [units] a push is as strong as at this distance (a finite 1e27 gain).
NEAREST_DISTANCE = 1e-9


@dataclass(frozen=True)
class FieldParameters:
    """
    The field's gains for one robot; lengths in units, forces in units/iteration.

    The defaults suit the paper's units (sensor range 2, ``v_max`` 1): the far pull
    ``zeta d*`` equals ``v_max``; the influence distance is the sensor range, so every
    obstacle that can push a robot is one the swarm knows (it sensed everything within the
    sensor range of where the robot stands); a robot pulled at full strength straight at a
    wall is held where ``eta (1/d - 1/d0) / d^2 = zeta d*``, 1 unit in front of it.
    Repulsion between robots is off by default (the paper's robots are points, and with it
    on the robots shove each other into walls); ``robot_repulsion_gain > 0`` turns it on.
    """

    target: Point
    world: World
    v_max: float
    attraction_gain: float = 0.5             # zeta [1/iteration]
    attraction_radius: float = 2.0           # d*, quadratic inside, conic outside [units]
    repulsion_gain: float = 2.0              # eta [units^4/iteration]
    influence_distance: float = 2.0          # d0 [units]
    robot_repulsion_gain: float = 0.0        # [units^4/iteration]; 0 turns it off
    robot_influence_distance: float = 0.5    # [units]

    def __post_init__(self):
        """Refuse gains the field cannot be computed with."""
        for name in ('v_max', 'attraction_gain', 'attraction_radius', 'influence_distance',
                     'robot_influence_distance'):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f'{name} must be a positive number (got {value!r})')
        for name in ('repulsion_gain', 'robot_repulsion_gain'):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f'{name} must be a number >= 0 (got {value!r})')


@dataclass(frozen=True)
class FieldStep:
    """One move: the new position, the force that made it, and whether it was a contact."""

    position: Point
    force: Point
    contact: bool


def attraction(position: Point, params: FieldParameters) -> Point:
    """Return the attractive force at ``position`` [units/iteration]."""
    dx, dy = params.target[0] - position[0], params.target[1] - position[1]
    d = math.hypot(dx, dy)
    if d <= params.attraction_radius:
        return (params.attraction_gain * dx, params.attraction_gain * dy)
    scale = params.attraction_gain * params.attraction_radius / d
    return (scale * dx, scale * dy)


def nearest_point(rect: Rectangle, position: Point) -> Point:
    """Return the point of the closed rectangle nearest to ``position`` (itself if inside)."""
    return (min(max(position[0], rect.min_x), rect.max_x),
            min(max(position[1], rect.min_y), rect.max_y))


def point_repulsion(position: Point, source: Point, gain: float,
                    influence: float) -> Point:
    """
    Return Khatib's repulsive force at ``position`` from the point ``source``.

    ``gain (1/d - 1/influence) / d^2`` away from ``source`` for ``0 < d < influence``, zero
    at and beyond ``influence``; zero at ``d = 0`` too, where no direction is defined.
    Below :data:`NEAREST_DISTANCE` the magnitude is that at it, so forces stay finite
    (and so does their sum, capped to ``v_max`` anyway).
    """
    dx, dy = position[0] - source[0], position[1] - source[1]
    d = math.hypot(dx, dy)
    if d == 0.0 or d >= influence:
        return (0.0, 0.0)
    near = max(d, NEAREST_DISTANCE)
    magnitude = gain * (1.0 / near - 1.0 / influence) / (near * near)
    return (magnitude * dx / d, magnitude * dy / d)


def outward_normal(rect: Rectangle, position: Point) -> Point:
    """
    Return the outward normal of the edge(s) nearest ``position``, on or inside ``rect``.

    Edges at the same (least) depth add: at a corner the normal is the diagonal (not unit).
    """
    x, y = position
    depths = ((x - rect.min_x, (-1.0, 0.0)), (rect.max_x - x, (1.0, 0.0)),
              (y - rect.min_y, (0.0, -1.0)), (rect.max_y - y, (0.0, 1.0)))
    least = min(depth for depth, _ in depths)
    nx = sum(normal[0] for depth, normal in depths if depth == least)
    ny = sum(normal[1] for depth, normal in depths if depth == least)
    return (nx, ny)


def field_force(position: Point, known_obstacles: Sequence[Rectangle],
                other_robots: Sequence[Point], params: FieldParameters) -> Tuple[Point, bool]:
    """
    Return ``(force, contact)``: the total force at ``position`` and if it is a contact.

    A contact (``position`` on or inside a known obstacle) returns the summed outward
    normals instead of a force: the repulsion there is unbounded and decides alone.
    """
    contact: Optional[Point] = None
    fx, fy = attraction(position, params)
    for rect in known_obstacles:
        near = nearest_point(rect, position)
        if near == (position[0], position[1]):
            nx, ny = outward_normal(rect, position)
            contact = (nx, ny) if contact is None else (contact[0] + nx, contact[1] + ny)
            continue
        rx, ry = point_repulsion(position, near, params.repulsion_gain,
                                 params.influence_distance)
        fx, fy = fx + rx, fy + ry
    if contact is not None:
        return contact, True
    if params.robot_repulsion_gain > 0.0:
        for other in other_robots:
            rx, ry = point_repulsion(position, other, params.robot_repulsion_gain,
                                     params.robot_influence_distance)
            fx, fy = fx + rx, fy + ry
    return (fx, fy), False


def field_step(position: Point, known_obstacles: Sequence[Rectangle],
               other_robots: Sequence[Point], params: FieldParameters) -> FieldStep:
    """
    Move one robot one iteration down the field.

    ``other_robots`` are the other robots' positions the robot knows (the previous
    iteration's); the move is ``min(|F|, v_max)`` along ``F`` (``v_max`` along the normal
    for a contact), then clipped to the world.
    """
    force, contact = field_force(position, known_obstacles, other_robots, params)
    size = math.hypot(force[0], force[1])
    if size == 0.0:
        return FieldStep((position[0], position[1]), force, contact)
    length = params.v_max if contact else min(size, params.v_max)
    scale = length / size
    new = params.world.clip((position[0] + scale * force[0], position[1] + scale * force[1]))
    return FieldStep(new, force, contact)
