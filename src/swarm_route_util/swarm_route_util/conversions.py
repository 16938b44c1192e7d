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

"""Adapters between the core's pure records and ``swarm_route_msgs`` / geometry messages."""

from typing import Iterable, List, Tuple

from geometry_msgs.msg import Point as PointMsg
from geometry_msgs.msg import Vector3
from std_msgs.msg import Header
from swarm_route_core.method.particle import ParticleState
from swarm_route_core.world.geometry import Point, Rectangle
from swarm_route_core.world.moving import Sighting
from swarm_route_core.world.rectangles import rectangle_from_corners
from swarm_route_msgs.msg import Obstacle, RobotState


def point_to_msg(point: Point) -> PointMsg:
    """Return a ``geometry_msgs/Point`` at ``point`` (z = 0)."""
    return PointMsg(x=float(point[0]), y=float(point[1]), z=0.0)


def msg_to_point(msg) -> Point:
    """Return the ``(x, y)`` of a Point or Vector3 message."""
    return (msg.x, msg.y)


def rectangle_to_msg(rect: Rectangle) -> Obstacle:
    """Return the Obstacle message of ``rect``: its id and four corners."""
    return Obstacle(id=rect.id, corners=[point_to_msg(c) for c in rect.corners])


def sighting_to_msg(sighting: Sighting) -> Obstacle:
    """Return the Obstacle message of a moving obstacle's sighting, with its velocity."""
    msg = rectangle_to_msg(sighting.rect)
    msg.velocity = Vector3(x=float(sighting.velocity[0]), y=float(sighting.velocity[1]))
    return msg


def obstacles_to_msgs(static: Iterable[Rectangle],
                      sightings: Iterable[Sighting] = ()) -> List[Obstacle]:
    """Return the Obstacle messages of static rectangles, then of moving sightings."""
    return rectangles_to_msgs(static) + [sighting_to_msg(s) for s in sightings]


def is_moving(msg: Obstacle) -> bool:
    """Return True if an Obstacle message is a moving obstacle's (its velocity is not 0)."""
    return msg.velocity.x != 0.0 or msg.velocity.y != 0.0


def split_obstacles(msgs: Iterable[Obstacle],
                    iteration: int) -> Tuple[List[Rectangle], List[Sighting]]:
    """Return the static rectangles and the moving sightings (seen at ``iteration``)."""
    static, sightings = [], []
    for msg in msgs:
        if is_moving(msg):
            sightings.append(Sighting(msg_to_rectangle(msg), msg_to_point(msg.velocity),
                                      iteration))
        else:
            static.append(msg_to_rectangle(msg))
    return static, sightings


def msg_to_rectangle(msg: Obstacle) -> Rectangle:
    """Return the rectangle of an Obstacle message (ValueError if it is not one)."""
    return rectangle_from_corners(msg.id, [msg_to_point(c) for c in msg.corners])


def rectangles_to_msgs(rects: Iterable[Rectangle]) -> List[Obstacle]:
    """Return the Obstacle messages of ``rects``."""
    return [rectangle_to_msg(rect) for rect in rects]


def state_to_msg(state: ParticleState, header: Header, discovered: Iterable[Rectangle],
                 reached: bool, sightings: Iterable[Sighting] = ()) -> RobotState:
    """
    Return the broadcast of ``state``.

    It carries the static obstacles it newly discovered, then the moving ones it has just
    seen where they are now.
    """
    return RobotState(
        header=header, robot_id=state.robot_id, iteration=state.iteration,
        position=point_to_msg(state.position),
        velocity=Vector3(x=float(state.velocity[0]), y=float(state.velocity[1]), z=0.0),
        personal_best=point_to_msg(state.personal_best),
        personal_best_fitness=float(state.personal_best_fitness),
        fitness=float(state.fitness), avoidance=int(state.avoidance),
        discovered_obstacles=obstacles_to_msgs(discovered, sightings), reached=bool(reached))
