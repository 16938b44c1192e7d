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
  sent, so a broadcast costs the same late in a run as early. With it: the step's waypoint
  (``waypoint_<i>``: where the step sends the robot; on an ideal base where it is), every
  drift event (``drift_<i>_<n>``, a black cross where robot ``i`` began its ``n``-th circular
  drift), the global best (``global_best``, a gold sphere) and, on a driven base, the
  trajectory its base drove (``trajectory_<i>_<k>``, in pieces of :data:`ROUTE_CHUNK`
  samples). :meth:`LiveScene.moving_layer` is all of it, for a client that subscribes late.

Robot ``i``'s colour is :func:`swarm_route_util.palette.robot_rgb`, as in the markers and
the route plots.
"""

import math
from typing import Dict, Iterable, List, Optional, Sequence, Tuple

from foxglove.messages import (ArrowPrimitive, Color, CubePrimitive, CylinderPrimitive,
                               KeyValuePair, LinePrimitive, LinePrimitiveLineType, Point3,
                               Pose, Quaternion, SceneEntity, SceneEntityDeletion,
                               SceneEntityDeletionType, SceneUpdate, SpherePrimitive,
                               Vector3)
from swarm_route_util.palette import robot_rgb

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
GLOBAL_BEST = Color(r=1.0, g=0.8, b=0.0, a=1.0)
DRIFT = Color(r=0.0, g=0.0, b=0.0, a=1.0)
DRIFT_CROSS = 0.2        # [units] half the width of a drift event's cross


def robot_color(robot: int, alpha: float = 1.0) -> Color:
    """Return robot ``robot``'s colour (:mod:`swarm_route_util.palette`, as markers and plots)."""
    r, g, b = robot_rgb(robot)
    return Color(r=r, g=g, b=b, a=alpha)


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


def _metadata(**values) -> List[KeyValuePair]:
    return [KeyValuePair(key=key, value=str(value)) for key, value in values.items()]


def _deletion(name: str) -> SceneEntityDeletion:
    return SceneEntityDeletion(type=SceneEntityDeletionType.MatchingId, id=name)


def _pieces(points: int) -> int:
    """Return how many pieces a line of ``points`` points is drawn in."""
    return max(1, (points - 1) // ROUTE_CHUNK + 1)


def _grown(points: int) -> List[int]:
    """Return the pieces a line's newest point changed: its own, and the one it ends."""
    last = points - 1
    return sorted({last // ROUTE_CHUNK, max(0, (last - 1) // ROUTE_CHUNK)})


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
        self.restart()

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
        """Forget what the swarm did and discovered (a new episode); the true obstacles stay."""
        self.routes: Dict[int, List[Point]] = {}
        self.iterations: Dict[int, int] = {}
        self.discovered = {}
        self.bodies: Dict[int, SceneEntity] = {}
        self.waypoints: Dict[int, SceneEntity] = {}
        self.drifts: Dict[int, List[SceneEntity]] = {}
        self.trajectories: Dict[int, List[Point]] = {}
        self.global_best: Optional[Tuple[Point, float, int]] = None
        self._global_best_entity: Optional[SceneEntity] = None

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
                    velocity: Sequence[float] = (0.0, 0.0), draw: bool = True,
                    drifted: bool = False, waypoint: bool = False) -> Optional[SceneUpdate]:
        """
        Take robot ``robot``'s position at ``iteration``; return its disc and route's end.

        ``drifted``: the step to ``iteration`` was a circular drift, begun where the robot
        was before it (a drift event). ``waypoint``: the step's waypoint is where the robot
        is (an ideal base), sent in the same update. With ``draw`` False, only keep what was
        said (no client listens) and return None.
        """
        x, y = float(position[0]), float(position[1])
        route = self.routes.setdefault(robot, [])
        deletions = []
        if iteration < self.iterations.get(robot, -1):
            deletions = self._forget(robot)
        events = []
        if drifted and route:
            events.append(self._drift(robot, iteration, route[-1]))
        route.append((x, y))
        self.iterations[robot] = iteration
        color = robot_color(robot)
        vx, vy = float(velocity[0]), float(velocity[1])
        arrows = [] if vx == 0.0 and vy == 0.0 else [ArrowPrimitive(
            pose=_pose(x, y, ROBOT_HEIGHT, math.atan2(vy, vx)), shaft_length=ARROW_LENGTH,
            shaft_diameter=0.08, head_length=0.25, head_diameter=0.2, color=color)]
        self.bodies[robot] = self._entity(
            f'robot_{robot}', cylinders=[disc(x, y, self.robot_radius, color)], arrows=arrows,
            metadata=_metadata(iteration=iteration))
        if waypoint:
            events.append(self._waypoint(robot, iteration, (x, y)))
        if not draw:
            return None
        lines = [self._piece('route', robot, k) for k in _grown(len(route))]
        return SceneUpdate(deletions=deletions, entities=[self.bodies[robot], *lines, *events])

    def _forget(self, robot: int) -> List[SceneEntityDeletion]:
        """Forget robot ``robot``'s last episode (its first state came); return the deletions."""
        deletions = [_deletion(f'route_{robot}_{k}')
                     for k in range(1, _pieces(len(self.routes[robot])))]
        trajectory = self.trajectories.pop(robot, [])
        deletions += [_deletion(f'trajectory_{robot}_{k}')
                      for k in range(_pieces(len(trajectory)) if trajectory else 0)]
        deletions += [_deletion(f'drift_{robot}_{n}')
                      for n in range(len(self.drifts.pop(robot, [])))]
        if self.waypoints.pop(robot, None) is not None:
            deletions.append(_deletion(f'waypoint_{robot}'))
        self.routes[robot].clear()
        return deletions

    def _drift(self, robot: int, iteration: int, start: Point) -> SceneEntity:
        """Keep and return a drift event: a cross where robot ``robot`` began a drift."""
        events = self.drifts.setdefault(robot, [])
        x, y, d = start[0], start[1], DRIFT_CROSS
        cross = LinePrimitive(type=LinePrimitiveLineType.LineList, thickness=0.05, color=DRIFT,
                              points=[Point3(x=x - d, y=y - d, z=0.05),
                                      Point3(x=x + d, y=y + d, z=0.05),
                                      Point3(x=x - d, y=y + d, z=0.05),
                                      Point3(x=x + d, y=y - d, z=0.05)])
        events.append(self._entity(f'drift_{robot}_{len(events)}', lines=[cross],
                                   metadata=_metadata(robot=robot, iteration=iteration)))
        return events[-1]

    def set_waypoint(self, robot: int, iteration: int, waypoint: Point,
                     draw: bool = True) -> Optional[SceneUpdate]:
        """Take the waypoint [units] of robot ``robot``'s step ``iteration``; return it."""
        entity = self._waypoint(robot, iteration, waypoint)
        return SceneUpdate(entities=[entity]) if draw else None

    def _waypoint(self, robot: int, iteration: int, waypoint: Point) -> SceneEntity:
        """Keep and return robot ``robot``'s waypoint of step ``iteration``: a flat square."""
        x, y = float(waypoint[0]), float(waypoint[1])
        side = self.robot_radius
        self.waypoints[robot] = self._entity(
            f'waypoint_{robot}', metadata=_metadata(iteration=iteration),
            cubes=[CubePrimitive(pose=_pose(x, y, 0.01), size=Vector3(x=side, y=side, z=0.02),
                                 color=robot_color(robot, alpha=0.5))])
        return self.waypoints[robot]

    def set_global_best(self, best: Point, fitness: float, robot: int, iteration: int,
                        draw: bool = True) -> Optional[SceneUpdate]:
        """Take the global best [units] and its fitness [units]; return it if it changed."""
        value = ((float(best[0]), float(best[1])), float(fitness), int(robot))
        if value == self.global_best:
            return None
        self.global_best = value
        (x, y), fitness, robot = value
        self._global_best_entity = self._entity(
            'global_best', metadata=_metadata(fitness=fitness, robot=robot, iteration=iteration),
            spheres=[SpherePrimitive(pose=_pose(x, y, 0.15),
                                     size=Vector3(x=0.3, y=0.3, z=0.3), color=GLOBAL_BEST)])
        return SceneUpdate(entities=[self._global_best_entity]) if draw else None

    def base_moved(self, robot: int, position: Point,
                   draw: bool = True) -> Optional[SceneUpdate]:
        """Take where robot ``robot``'s driven base is [units]; return its trajectory's end."""
        point = (float(position[0]), float(position[1]))
        trajectory = self.trajectories.setdefault(robot, [])
        if trajectory and trajectory[-1] == point:
            return None   # a base at rest
        trajectory.append(point)
        if not draw:
            return None
        return SceneUpdate(entities=[self._piece('trajectory', robot, k)
                                     for k in _grown(len(trajectory))])

    def _piece(self, kind: str, robot: int, k: int) -> SceneEntity:
        """Return piece ``k`` of robot ``robot``'s route or trajectory (``kind``)."""
        line = (self.routes if kind == 'route' else self.trajectories)[robot]
        points = line[k * ROUTE_CHUNK:(k + 1) * ROUTE_CHUNK + 1]
        route = kind == 'route'
        return self._entity(f'{kind}_{robot}_{k}', lines=[LinePrimitive(
            type=LinePrimitiveLineType.LineStrip, thickness=0.06 if route else 0.03,
            color=robot_color(robot, alpha=1.0 if route else 0.6),
            points=[Point3(x=px, y=py, z=0.02 if route else 0.03) for px, py in points])])

    def moving_layer(self) -> SceneUpdate:
        """Return the whole moving layer so far, for a client that subscribes late."""
        entities = [self._piece(kind, robot, k)
                    for kind, lines in (('route', self.routes),
                                        ('trajectory', self.trajectories))
                    for robot, line in sorted(lines.items()) for k in range(_pieces(len(line)))]
        entities += [self.bodies[r] for r in sorted(self.bodies)]
        entities += [self.waypoints[r] for r in sorted(self.waypoints)]
        entities += [e for r in sorted(self.drifts) for e in self.drifts[r]]
        if self._global_best_entity is not None:
            entities.append(self._global_best_entity)
        return SceneUpdate(entities=entities)

    @staticmethod
    def _entity(name: str, **primitives) -> SceneEntity:
        return SceneEntity(frame_id=FRAME, id=name, **primitives)
