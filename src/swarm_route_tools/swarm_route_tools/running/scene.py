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
The live scene in Foxglove's own schemas: what the swarm says, as SceneUpdate entities.

Pure: the Foxglove SDK's message classes and the standard library, no ROS. :class:`LiveScene`
takes plain values (positions [units], obstacles as ``(min_x, min_y, max_x, max_y)``
rectangles [units]) and returns the SceneUpdates to show; :mod:`live_view` feeds it the
swarm's messages and serves what it returns. Two layers:

- the static layer (:data:`STATIC_ENTITIES`): the true obstacles not yet discovered (grey),
  those discovered (red), the target and its completion disk. It changes rarely, and is
  re-sent whole whenever it changes or a client subscribes (the SDK has no latching).
- the moving layer, one update per robot broadcast: robot ``i`` as a disc with an arrow
  along its velocity (entity ``robot_<i>``, its iteration in the metadata) and its route so
  far, in pieces of :data:`ROUTE_CHUNK` steps (entities ``route_<i>_<k>``, piece ``k`` from
  iteration ``k * ROUTE_CHUNK`` to ``(k + 1) * ROUTE_CHUNK``): only the piece that grew is
  sent, so a broadcast costs the same late in a run as early. :meth:`LiveScene.routes_layer`
  is every piece, for a client that subscribes late.
"""

import math
from typing import Dict, Iterable, List, Optional, Sequence, Tuple

from foxglove.messages import (ArrowPrimitive, Color, CubePrimitive, CylinderPrimitive,
                               KeyValuePair, LinePrimitive, LinePrimitiveLineType, Point3,
                               Pose, Quaternion, SceneEntity, SceneEntityDeletion,
                               SceneEntityDeletionType, SceneUpdate, Vector3)

Rectangle = Tuple[float, float, float, float]   # (min_x, min_y, max_x, max_y) [units]
Point = Tuple[float, float]

FRAME = 'world'
STATIC_ENTITIES = ('obstacles_unseen', 'obstacles_discovered', 'target')
UNSEEN = Color(r=0.55, g=0.55, b=0.55, a=0.35)
DISCOVERED = Color(r=0.85, g=0.2, b=0.15, a=0.9)
TARGET = Color(r=0.1, g=0.7, b=0.2, a=1.0)
DISK = Color(r=0.1, g=0.7, b=0.2, a=0.2)
OBSTACLE_HEIGHT = 0.5    # [units] how tall the obstacles are drawn
ROBOT_HEIGHT = 0.1       # [units]
ARROW_LENGTH = 1.0       # [units]
ROUTE_CHUNK = 50         # [iterations] steps of a route per entity


def robot_rgb(robot: int) -> Tuple[float, float, float]:
    """Return robot ``robot``'s colour (red, green, blue in 0..1): hues by the golden angle."""
    hue = (robot * 0.618033988749895) % 1.0
    sector, fraction = divmod(hue * 6.0, 1.0)
    rising, falling = fraction, 1.0 - fraction
    rgb = [(1, rising, 0), (falling, 1, 0), (0, 1, rising), (0, falling, 1),
           (rising, 0, 1), (1, 0, falling)][int(sector) % 6]
    return tuple(float(v) for v in rgb)


def robot_color(robot: int) -> Color:
    """Return robot ``robot``'s colour, opaque."""
    r, g, b = robot_rgb(robot)
    return Color(r=r, g=g, b=b, a=1.0)


def _yaw(angle: float) -> Quaternion:
    """Return the rotation by ``angle`` [rad] about z."""
    return Quaternion(x=0.0, y=0.0, z=math.sin(angle / 2.0), w=math.cos(angle / 2.0))


def _pose(x: float, y: float, z: float = 0.0, angle: float = 0.0) -> Pose:
    return Pose(position=Vector3(x=float(x), y=float(y), z=float(z)), orientation=_yaw(angle))


def cubes(rectangles: Iterable[Rectangle], color: Color) -> List[CubePrimitive]:
    """Return one cube per rectangle [units], standing on the ground."""
    return [CubePrimitive(pose=_pose((x0 + x1) / 2.0, (y0 + y1) / 2.0, OBSTACLE_HEIGHT / 2.0),
                          size=Vector3(x=float(x1 - x0), y=float(y1 - y0), z=OBSTACLE_HEIGHT),
                          color=color)
            for x0, y0, x1, y1 in rectangles]


def disc(x: float, y: float, radius: float, color: Color,
         height: float = ROBOT_HEIGHT) -> CylinderPrimitive:
    """Return a flat disc of ``radius`` [units] centred on ``(x, y)``."""
    return CylinderPrimitive(pose=_pose(x, y, height / 2.0),
                             size=Vector3(x=2.0 * radius, y=2.0 * radius, z=height),
                             bottom_scale=1.0, top_scale=1.0, color=color)


def _key(rectangle: Rectangle) -> Tuple[float, ...]:
    return tuple(round(float(v), 6) for v in rectangle)


class LiveScene:
    """The scene so far; each method takes what the swarm said and returns what to show."""

    def __init__(self, robot_radius: float, completion_radius: float):
        """Draw robots as discs of ``robot_radius`` and the completion disk [units]."""
        if robot_radius <= 0 or completion_radius <= 0:
            raise ValueError(f'radii must be > 0, not {robot_radius!r}, {completion_radius!r}')
        self.robot_radius = robot_radius
        self.completion_radius = completion_radius
        self.true_obstacles: Dict[Tuple[float, ...], Rectangle] = {}
        self.discovered: Dict[Tuple[float, ...], Rectangle] = {}
        self.target: Optional[Point] = None
        self.routes: Dict[int, List[Point]] = {}
        self.iterations: Dict[int, int] = {}

    def set_true_obstacles(self, rectangles: Iterable[Rectangle]) -> Optional[SceneUpdate]:
        """Take the world's obstacles; return the static layer if it changed."""
        known = {_key(r): tuple(map(float, r)) for r in rectangles}
        if known == self.true_obstacles:
            return None
        self.true_obstacles = known
        return self.static_layer()

    def discover(self, rectangles: Iterable[Rectangle]) -> Optional[SceneUpdate]:
        """Take obstacles a robot found; return the static layer if any was new."""
        new = {_key(r): tuple(map(float, r)) for r in rectangles}
        if new.keys() <= self.discovered.keys():
            return None
        self.discovered.update(new)
        return self.static_layer()

    def set_target(self, target: Point) -> Optional[SceneUpdate]:
        """Take the goal's target [units]; return the static layer if it moved."""
        target = (float(target[0]), float(target[1]))
        if target == self.target:
            return None
        self.target = target
        return self.static_layer()

    def restart(self) -> None:
        """Forget the routes and discoveries (a new episode); the true obstacles stay."""
        self.routes, self.iterations, self.discovered = {}, {}, {}

    def static_layer(self) -> SceneUpdate:
        """Return the whole static layer: obstacles unseen and discovered, the target."""
        unseen = [r for k, r in self.true_obstacles.items() if k not in self.discovered]
        entities = [self._entity('obstacles_unseen', cubes=cubes(unseen, UNSEEN)),
                    self._entity('obstacles_discovered',
                                 cubes=cubes(self.discovered.values(), DISCOVERED))]
        if self.target is not None:
            x, y = self.target
            entities.append(self._entity('target', cylinders=[
                disc(x, y, self.completion_radius, DISK, height=0.02),
                disc(x, y, self.robot_radius / 2.0, TARGET, height=0.3)]))
        return SceneUpdate(entities=entities)

    def robot_moved(self, robot: int, iteration: int, position: Point,
                    velocity: Sequence[float] = (0.0, 0.0),
                    draw: bool = True) -> Optional[SceneUpdate]:
        """
        Take robot ``robot``'s position at ``iteration``; return its disc and route's end.

        With ``draw`` False, only keep the position (no client listens) and return None.
        """
        x, y = float(position[0]), float(position[1])
        route = self.routes.setdefault(robot, [])
        deletions = []
        if iteration < self.iterations.get(robot, -1):
            # A new episode's first state: the old route's pieces go.
            deletions = [SceneEntityDeletion(type=SceneEntityDeletionType.MatchingId,
                                             id=f'route_{robot}_{k}')
                         for k in range(1, self._pieces(len(route)))]
            route.clear()
        route.append((x, y))
        self.iterations[robot] = iteration
        if not draw:
            return None
        color = robot_color(robot)
        vx, vy = float(velocity[0]), float(velocity[1])
        arrows = [] if vx == 0.0 and vy == 0.0 else [ArrowPrimitive(
            pose=_pose(x, y, ROBOT_HEIGHT, math.atan2(vy, vx)), shaft_length=ARROW_LENGTH,
            shaft_diameter=0.08, head_length=0.25, head_diameter=0.2, color=color)]
        body = self._entity(f'robot_{robot}', cylinders=[disc(x, y, self.robot_radius, color)],
                            arrows=arrows,
                            metadata=[KeyValuePair(key='iteration', value=str(iteration))])
        # The newest point ends one piece and, on a piece's boundary, begins the next.
        last = len(route) - 1
        pieces = {last // ROUTE_CHUNK, max(0, (last - 1) // ROUTE_CHUNK)}
        lines = [self._route_piece(robot, k) for k in sorted(pieces)]
        return SceneUpdate(deletions=deletions, entities=[body, *lines])

    @staticmethod
    def _pieces(points: int) -> int:
        """Return how many pieces a route of ``points`` points is drawn in."""
        return max(1, (points - 1) // ROUTE_CHUNK + 1)

    def _route_piece(self, robot: int, k: int) -> SceneEntity:
        """Return piece ``k`` of robot ``robot``'s route: points ``k * ROUTE_CHUNK`` on."""
        points = self.routes[robot][k * ROUTE_CHUNK:(k + 1) * ROUTE_CHUNK + 1]
        return self._entity(f'route_{robot}_{k}', lines=[LinePrimitive(
            type=LinePrimitiveLineType.LineStrip, thickness=0.06, color=robot_color(robot),
            points=[Point3(x=px, y=py, z=0.02) for px, py in points])])

    def routes_layer(self) -> SceneUpdate:
        """Return every piece of every route so far (for a client that subscribes late)."""
        return SceneUpdate(entities=[
            self._route_piece(robot, k) for robot, route in sorted(self.routes.items())
            for k in range(self._pieces(len(route)))])

    @staticmethod
    def _entity(name: str, **primitives) -> SceneEntity:
        return SceneEntity(frame_id=FRAME, id=name, **primitives)
