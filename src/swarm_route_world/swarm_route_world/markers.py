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
Adapters from the world's geometry to RViz/Foxglove messages: markers and paths.

The scene on ``/world/markers`` (``visualization_msgs/MarkerArray``), one namespace per kind
of thing: ``obstacles`` (grey while no robot has reported them, orange once discovered) with
their ids in ``obstacle_ids``, ``target`` and its ``completion_disk``, ``start_region``,
``robots`` (one sphere per robot at its latest position) with ``robot_ids``. Each robot's
route is a ``nav_msgs/Path`` on ``/robot_<id>/path``. Everything is in the frame ``world``
(:data:`~swarm_route_world.interfaces.FRAME_ID`); the plane is z = 0.
"""

from typing import Collection, Mapping, Optional, Sequence

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point as PointMsg
from geometry_msgs.msg import Pose, PoseStamped, Quaternion, Vector3
from nav_msgs.msg import Path
from std_msgs.msg import ColorRGBA, Header
from swarm_route_core.scenario import ResolvedScenario
from swarm_route_core.world.geometry import Point, Rectangle
from swarm_route_util.drive_messages import pose_msg
from swarm_route_util.interfaces import FRAME_ID
from swarm_route_util.palette import ROBOT_RGB
from visualization_msgs.msg import Marker, MarkerArray

OBSTACLE_HEIGHT = 0.5    # [units], drawn height of an obstacle box
FLAT = 0.02              # [units], thickness of the disk and the start region
ROBOT_DIAMETER = 0.3     # [units]
LABEL_SIZE = 0.5         # [units], text height

UNKNOWN_COLOUR = ColorRGBA(r=0.55, g=0.55, b=0.55, a=1.0)
DISCOVERED_COLOUR = ColorRGBA(r=1.0, g=0.55, b=0.0, a=1.0)
TARGET_COLOUR = ColorRGBA(r=0.85, g=0.1, b=0.1, a=1.0)
DISK_COLOUR = ColorRGBA(r=0.85, g=0.1, b=0.1, a=0.25)
START_COLOUR = ColorRGBA(r=0.2, g=0.4, b=0.9, a=0.3)
TEXT_COLOUR = ColorRGBA(r=1.0, g=1.0, b=1.0, a=1.0)
# Robot i is drawn in ROBOT_COLOURS[i % 20], the palette of the live scene and the plots;
# the shipped RViz config colours /robot_<i>/path the same way (its first ten).
ROBOT_COLOURS = tuple(ColorRGBA(r=r, g=g, b=b, a=1.0) for r, g, b in ROBOT_RGB)


def _pose(point: Point, z: float = 0.0) -> Pose:
    return Pose(position=PointMsg(x=float(point[0]), y=float(point[1]), z=float(z)),
                orientation=Quaternion(w=1.0))


def _marker(ns: str, marker_id: int, kind: int, header: Header, pose: Pose,
            scale: Vector3, colour: ColorRGBA, text: str = '') -> Marker:
    return Marker(header=header, ns=ns, id=int(marker_id), type=kind, action=Marker.ADD,
                  pose=pose, scale=scale, color=colour, text=text, frame_locked=False)


def obstacle_markers(obstacles: Sequence[Rectangle], discovered: Collection[int],
                     header: Header) -> list:
    """Return a box and an id label per obstacle; discovered ones in DISCOVERED_COLOUR."""
    markers = []
    for rect in obstacles:
        centre = ((rect.min_x + rect.max_x) / 2, (rect.min_y + rect.max_y) / 2)
        colour = DISCOVERED_COLOUR if rect.id in discovered else UNKNOWN_COLOUR
        markers.append(_marker(
            'obstacles', rect.id, Marker.CUBE, header, _pose(centre, OBSTACLE_HEIGHT / 2),
            Vector3(x=rect.max_x - rect.min_x, y=rect.max_y - rect.min_y, z=OBSTACLE_HEIGHT),
            colour))
        markers.append(_marker(
            'obstacle_ids', rect.id, Marker.TEXT_VIEW_FACING, header,
            _pose(centre, OBSTACLE_HEIGHT + LABEL_SIZE), Vector3(z=LABEL_SIZE), TEXT_COLOUR,
            str(rect.id)))
    return markers


def scene_markers(resolved: ResolvedScenario, discovered: Collection[int],
                  positions: Mapping[int, Point], stamp: Time,
                  obstacles: Optional[Sequence[Rectangle]] = None,
                  target: Optional[Point] = None) -> MarkerArray:
    """
    Return the whole scene: obstacles, target, completion disk, start region and robots.

    ``discovered`` holds the ids of the obstacles some robot has sensed; ``positions`` maps a
    robot id to its latest position [units]; ``obstacles`` are where every obstacle is now
    (default: the resolved scenario's static ones); ``target`` is the current goal's target,
    drawn with its completion disk (default: the scenario's). The array opens with a
    DELETEALL so that a viewer drops whatever an earlier world drew.
    """
    s = resolved.scenario
    target = s.target if target is None else target
    header = Header(stamp=stamp, frame_id=FRAME_ID)
    markers = [Marker(header=header, action=Marker.DELETEALL)]
    markers += obstacle_markers(resolved.obstacles if obstacles is None else obstacles,
                                discovered, header)
    markers.append(_marker('target', 0, Marker.SPHERE, header, _pose(target),
                           Vector3(x=0.4, y=0.4, z=0.4), TARGET_COLOUR))
    diameter = 2 * s.arrival_radius
    markers.append(_marker('completion_disk', 0, Marker.CYLINDER, header,
                           _pose(target, FLAT / 2), Vector3(x=diameter, y=diameter, z=FLAT),
                           DISK_COLOUR))
    centre = ((s.start_min[0] + s.start_max[0]) / 2, (s.start_min[1] + s.start_max[1]) / 2)
    markers.append(_marker('start_region', 0, Marker.CUBE, header, _pose(centre, FLAT / 2),
                           Vector3(x=s.start_max[0] - s.start_min[0],
                                   y=s.start_max[1] - s.start_min[1], z=FLAT),
                           START_COLOUR))
    for robot, position in sorted(positions.items()):
        markers.append(_marker('robots', robot, Marker.SPHERE, header, _pose(position),
                               Vector3(x=ROBOT_DIAMETER, y=ROBOT_DIAMETER, z=ROBOT_DIAMETER),
                               ROBOT_COLOURS[robot % len(ROBOT_COLOURS)]))
        markers.append(_marker('robot_ids', robot, Marker.TEXT_VIEW_FACING, header,
                               _pose(position, LABEL_SIZE), Vector3(z=LABEL_SIZE),
                               TEXT_COLOUR, str(robot)))
    return MarkerArray(markers=markers)


def route_pose(point: Point, stamp: Time) -> PoseStamped:
    """Return one route position as a pose in the world frame (orientation: identity)."""
    return PoseStamped(header=Header(stamp=stamp, frame_id=FRAME_ID), pose=_pose(point))


def route_path(poses: Sequence[PoseStamped], stamp: Time) -> Path:
    """Return a robot's route, its positions from iteration 0 as ``poses``."""
    return Path(header=Header(stamp=stamp, frame_id=FRAME_ID), poses=list(poses))


BASE_ARROW = Vector3(x=0.4, y=0.08, z=0.08)   # [units], a base's arrow: length, shaft, head


def base_markers(poses: Sequence, header: Header) -> MarkerArray:
    """Return an arrow per driven base at its pose (``follower.Pose``), namespace ``bases``."""
    return MarkerArray(markers=[
        _marker('bases', robot, Marker.ARROW, header, pose_msg(pose), BASE_ARROW,
                ROBOT_COLOURS[robot % len(ROBOT_COLOURS)]) for robot, pose in enumerate(poses)])
