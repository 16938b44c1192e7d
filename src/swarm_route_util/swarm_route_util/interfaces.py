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
The swarm's ROS 2 names and QoS profiles, defined once for every node and tool.

Swarm-wide channels are absolute names; per-robot topics are relative to the robot's
namespace ``robot_<id>``. Publisher and subscriber of a channel use the same profile.
"""

import copy

from rclpy.duration import Duration
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile,
                       ReliabilityPolicy)

BROADCAST_TOPIC = '/swarm/broadcast'
STATUS_TOPIC = '/swarm/status'
FAULT_TOPIC = '/swarm/faults'
# The NavigateSwarm action of a serving coordinator: goals for the whole swarm.
NAVIGATE_ACTION = '/swarm/navigate'
# Episodes (swarm_route_msgs/srv/Reset): the coordinator's, which the user calls, and those it
# calls in turn on the world, on the stand-in's bases (base unicycle) and on every robot.
RESET_SERVICE = '/swarm/reset'
WORLD_RESET_SERVICE = '/world/reset'
BASES_RESET_SERVICE = '/bases/reset'
RESET_SERVICE_OF_ROBOT = 'reset'
# The coordinator's history of accepted broadcasts (swarm_route_msgs/srv/History), for a
# monitor or recorder that missed some.
HISTORY_SERVICE = '/swarm/history'
# Every node the swarm cannot do without keeps a writer on its presence topic, with a DDS
# liveliness lease: robot_<i>/presence (relative), /world/presence, /bases/presence.
PRESENCE_TOPIC = 'presence'
WORLD_PRESENCE_TOPIC = '/world/presence'
BASES_PRESENCE_TOPIC = '/bases/presence'
OBSTACLES_TOPIC = '/world/obstacles'
MARKERS_TOPIC = '/world/markers'
SENSE_SERVICE = '/world/sense'
SENSE_SERVICE_OF_ROBOT = 'sense'
PATH_TOPIC = 'path'
FRAME_ID = 'world'
# A driven base, in its robot's namespace (ROS conventions: diff_drive_controller, Nav2).
CMD_VEL_TOPIC = 'cmd_vel'
GOAL_POSE_TOPIC = 'goal_pose'
ODOM_TOPIC = 'odom'
CLOCK_TOPIC = '/clock'
# The stand-in's drawing: an arrow per base, each robot's driven trajectory.
BASES_MARKERS_TOPIC = '/bases/markers'
TRAJECTORY_TOPIC = 'trajectory'
# Each driven robot's current waypoint (latched), in its namespace.
WAYPOINT_TOPIC = 'waypoint'
BASE_FRAME = 'base_link'
# A robot's 2-D LiDAR (sensor_msgs/LaserScan, REP 117), in its namespace, frame
# robot_<i>/base_link.
SCAN_TOPIC = 'scan'
# A simulator bridge's own collision check (swarm_route_msgs/SimulatorContacts, latched).
SIM_CONTACTS_TOPIC = '/irsim/contacts'

WORLD_NODE = 'world'
BASES_NODE = 'bases'
IRSIM_NODE = 'irsim'
ROBOT_NODE = 'robot'
COORDINATOR_NODE = 'coordinator'


def robot_namespace(robot_id: int) -> str:
    """Return the namespace of robot ``robot_id``: ``robot_<id>``."""
    return f'robot_{robot_id}'


def robot_path_topic(robot_id: int) -> str:
    """Return the absolute name of robot ``robot_id``'s path: ``/robot_<id>/path``."""
    return f'/{robot_namespace(robot_id)}/{PATH_TOPIC}'


def robot_topic(robot_id: int, name: str) -> str:
    """Return the absolute name of topic ``name`` in robot ``robot_id``'s namespace."""
    return f'/{robot_namespace(robot_id)}/{name}'


def robot_sense_service(robot_id: int) -> str:
    """
    Return the absolute name of robot ``robot_id``'s own sense service: ``/robot_<id>/sense``.

    The world serves it besides ``/world/sense``. Every client of one service receives every
    response and drops those for others (one response topic per service), so a swarm on
    ``/world/sense`` would wake each robot for every robot's answer; one service per robot
    wakes only the robot asked for.
    """
    return f'/{robot_namespace(robot_id)}/{SENSE_SERVICE_OF_ROBOT}'


def robot_reset_service(robot_id: int) -> str:
    """Return the absolute name of robot ``robot_id``'s reset service: ``/robot_<id>/reset``."""
    return f'/{robot_namespace(robot_id)}/{RESET_SERVICE_OF_ROBOT}'


# Latched: the last message reaches late subscribers (status, ground truth, markers).
LATCHED_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=1,
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)

# A writer's liveliness lease: DDS itself (AUTOMATIC: the process's DDS participant, not
# the node's callbacks) asserts it while the process lives; a reader with the same lease
# hears within it that a writer's process is gone (killed, crashed, its host off) [s].
LIVELINESS_LEASE_S = 1.0
LIVELINESS_LEASE = Duration(seconds=LIVELINESS_LEASE_S)

# Per-iteration broadcasts. Reliable, and transient-local so that a subscriber matched late
# (discovery is not instantaneous) still gets every state it needs: in lock-step no robot
# runs more than one iteration ahead of another, so a few states per writer are enough.
# The depth also holds a full iteration of a large swarm on the reading side. Each robot's
# writer carries the liveliness lease (a reader asking for none, or a longer one, matches).
BROADCAST_DEPTH = 1000
BROADCAST_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=BROADCAST_DEPTH,
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL,
    liveliness=LivelinessPolicy.AUTOMATIC, liveliness_lease_duration=LIVELINESS_LEASE)

# A node's presence (std_msgs/Header, stamped when it started, frame_id its name): latched,
# with the liveliness lease. Its only writer is that node, so a reader's liveliness events on
# it say which node's process is gone: a shared topic's (the broadcasts') count only how
# many of its writers are, not which (rmw gives no writer in the event).
PRESENCE_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=1,
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL,
    liveliness=LivelinessPolicy.AUTOMATIC, liveliness_lease_duration=LIVELINESS_LEASE)

# /world/sense and /robot_<id>/sense. All clients of a service share one response topic, so
# the world's response writer must keep a whole burst of answers: with the default depth of
# 10, more than 10 robots' requests at once on /world/sense let the writer overwrite answers
# not yet delivered.
SENSE_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=BROADCAST_DEPTH,
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)

# A robot giving up: reliable, and kept for a subscriber matched late.
FAULT_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=BROADCAST_DEPTH,
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)

# Odometry, velocity commands and goal poses of driven bases: reliable and volatile, as
# diff_drive_controller and Nav2 publish and subscribe them, with a writer history deep
# enough for a burst of ticks (the stand-in drives goal poses many ticks at once).
DRIVE_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=BROADCAST_DEPTH,
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)

# The stand-in's odometry: DRIVE_QOS, but its writer keeps the last BROADCAST_DEPTH ticks for
# a reader matched late. A reader's count of matched writers can rise before the writer has
# matched that reader, and a volatile writer sends nothing to a reader it has not matched
# yet: the run monitor missed tick 1 of a base that way. Offered transient-local suits every
# volatile reader (the robots, Nav2, ros2 topic echo); the monitor asks for it to be given
# the ticks it would have missed.
STAND_IN_ODOM_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=BROADCAST_DEPTH,
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)

# A simulated LiDAR's scans: as the stand-in's odometry (reliable, the last BROADCAST_DEPTH
# kept for a reader matched late), since in lock-step a robot senses from the scan taken
# where its step ended and must not miss it.
SCAN_QOS = STAND_IN_ODOM_QOS


def every_message(profile: QoSProfile) -> QoSProfile:
    """
    Return ``profile`` with a reader history deep enough to keep every message.

    A latched topic's writer keeps one message (depth 1) for late joiners; a reader with
    that depth too would let a new status overwrite one not yet taken when the executor is
    busy, losing e.g. the status that dropped a robot. The depth is local to the reader, so
    the profile stays compatible with the writer's.
    """
    deep = copy.copy(profile)
    deep.depth = max(profile.depth, BROADCAST_DEPTH)
    return deep


def keep_all(profile: QoSProfile) -> QoSProfile:
    """Return ``profile`` with a reader history that keeps every message until it is taken."""
    kept = copy.copy(profile)
    kept.history = HistoryPolicy.KEEP_ALL
    return kept


# A watchdog timer that fires more than this long after the one before [s]: its process was
# not running meanwhile (a loaded host, a busy executor); the time is held against nobody.
STALL_S = 1.0
