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
A driven base's messages: odometry, velocity commands and goal poses, to and from the core.

``nav_msgs/Odometry`` carries the pose in the shared frame (``world``) with the heading as a
quaternion about z, and the twist the base moved with in its last tick; velocity commands are
``geometry_msgs/TwistStamped`` (Jazzy's diff_drive_controller) or plain ``Twist``; goal poses
``geometry_msgs/PoseStamped`` (Nav2's convention).
"""

from typing import Optional, Tuple

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Pose as PoseMsg, PoseStamped, Quaternion, Twist, TwistStamped
from nav_msgs.msg import Odometry
from std_msgs.msg import Header
from swarm_route_core.drive.follower import NANOSECONDS, Pose
from swarm_route_core.drive.unicycle import heading_quaternion, quaternion_heading
from swarm_route_core.world.geometry import Point

from .interfaces import BASE_FRAME, FRAME_ID, robot_namespace


def time_msg(nanoseconds: int) -> Time:
    """Return ``nanoseconds`` as a ``builtin_interfaces/Time``."""
    return Time(sec=nanoseconds // NANOSECONDS, nanosec=nanoseconds % NANOSECONDS)


def stamp_ns(stamp: Time) -> int:
    """Return a ``builtin_interfaces/Time`` in nanoseconds."""
    return stamp.sec * NANOSECONDS + stamp.nanosec


def pose_msg(pose: Pose) -> PoseMsg:
    """Return ``pose`` as a ``geometry_msgs/Pose`` (z = 0, the heading about z)."""
    z, w = heading_quaternion(pose.heading)
    msg = PoseMsg(orientation=Quaternion(z=z, w=w))
    msg.position.x, msg.position.y = pose.x, pose.y
    return msg


def odometry_msg(robot_id: int, nanoseconds: int, pose: Pose, twist: Tuple[float, float],
                 msg: Optional[Odometry] = None) -> Odometry:
    """
    Return robot ``robot_id``'s odometry at ``nanoseconds``: its pose and last twist.

    Given ``msg`` (this robot's odometry of an earlier tick), it is filled in again instead
    of building a new one: a generated message is costly to build, and the stand-in sends
    one per base and tick (``publish`` serialises it at once, so it may be reused).
    """
    if msg is None:
        msg = Odometry(header=Header(frame_id=FRAME_ID),
                       child_frame_id=f'{robot_namespace(robot_id)}/{BASE_FRAME}')
    stamp, p, t = msg.header.stamp, msg.pose.pose, msg.twist.twist
    stamp.sec, stamp.nanosec = divmod(nanoseconds, NANOSECONDS)
    p.position.x, p.position.y = pose.x, pose.y
    p.orientation.z, p.orientation.w = heading_quaternion(pose.heading)
    t.linear.x, t.angular.z = float(twist[0]), float(twist[1])
    return msg


def odometry_pose(msg: Odometry) -> Tuple[Pose, int, bool]:
    """Return an odometry's pose (heading from its quaternion), stamp [ns] and if it moved."""
    p, q, t = msg.pose.pose.position, msg.pose.pose.orientation, msg.twist.twist
    moved = (t.linear.x, t.linear.y, t.angular.z) != (0.0, 0.0, 0.0)
    return (Pose(float(p.x), float(p.y), quaternion_heading(q.z, q.w)),
            stamp_ns(msg.header.stamp), moved)


def twist_msg(linear: float, angular: float, stamped: bool, nanoseconds: int = 0, msg=None):
    """
    Return a velocity command: ``TwistStamped`` at ``nanoseconds`` if ``stamped``.

    Given ``msg`` (an earlier command of the same type), it is filled in again.
    """
    if msg is None:
        msg = TwistStamped(header=Header(frame_id=BASE_FRAME)) if stamped else Twist()
    twist = msg.twist if stamped else msg
    twist.linear.x, twist.angular.z = float(linear), float(angular)
    if stamped:
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(nanoseconds, NANOSECONDS)
    return msg


def command_of(msg) -> Tuple[float, float]:
    """Return ``(linear.x, angular.z)`` of a ``Twist`` or ``TwistStamped``."""
    twist = msg.twist if isinstance(msg, TwistStamped) else msg
    return float(twist.linear.x), float(twist.angular.z)


def goal_msg(waypoint: Point, nanoseconds: int) -> PoseStamped:
    """Return a goal pose at ``waypoint`` in frame ``world`` (no heading asked: identity)."""
    msg = PoseStamped(header=Header(stamp=time_msg(nanoseconds), frame_id=FRAME_ID))
    msg.pose.position.x, msg.pose.position.y = float(waypoint[0]), float(waypoint[1])
    msg.pose.orientation.w = 1.0
    return msg
