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
A robot's driven base, as its robot node sees it: odometry in, commands out, a leg a step.

The robot node's ROS glue for ``base`` unicycle or external (docs/driving.md): the base's
``odom`` (frame ``world``), and ``cmd_vel`` (``drive_mode`` velocity: the path follower's
commands, :mod:`swarm_route_core.drive.lockstep`) or ``goal_pose`` (``drive_mode`` goal: the base
drives itself). Under the stand-in (unicycle) each fresh odometry is answered in lock-step
(:class:`driving.LockStepLeg`); an external base is commanded by a control timer at the
follower's rate from its latest pose, gently (:data:`APPROACH_SLACK`), and its step ends
within the goal tolerance or after the step timeout on the node's clock. Each step's
waypoint is also published, latched, on ``waypoint`` (``geometry_msgs/PoseStamped``, frame
``world``) for RViz, whatever the mode. When a leg is over, ``reached(pose, stamp)`` is
called; when the base cannot be driven, ``fail(reason)``. A new episode
(:meth:`DrivenBase.begin_episode`) forgets the leg and waits for the odometry that puts the
base back at its new start (the stand-in's reset), newer than the robot's last position.
"""

from dataclasses import replace
import math
from typing import Callable, Optional, Tuple

from geometry_msgs.msg import PoseStamped, Twist, TwistStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from swarm_route_core.drive.follower import arrived, command, FollowerLimits, Pose
from swarm_route_core.drive.lockstep import LockStepLeg, STOP
from swarm_route_core.scenario import UNICYCLE_BASE
from swarm_route_core.world.geometry import Point

from .drive_messages import goal_msg, odometry_pose, twist_msg
from .interfaces import (CMD_VEL_TOPIC, DRIVE_QOS, FRAME_ID, GOAL_POSE_TOPIC, LATCHED_QOS,
                         ODOM_TOPIC, WAYPOINT_TOPIC)

DRIVE_MODES = ('velocity', 'goal')
# An external base is commanded as if each command lasted this many control periods: the
# follower's last tick asks for the remaining distance in one period, which a command applied
# late (a control loop starved on a loaded host, a base that holds its last command) overshoots;
# at load 8 the swarm oscillated about its waypoints until every step timed out. Aiming a
# quarter of the way per period converges still when commands come up to 4 periods apart.
APPROACH_SLACK = 4.0

Odom = Tuple[Pose, int, bool]   # pose, stamp [ns], whether the base moved
# A settling base (``settle``) that still reports motion this long after its stop is taken
# where its odometry last put it [s].
SETTLE_TIMEOUT_S = 2.0


class DrivenBase:
    """One robot's base: where it is, and the leg it drives (see the module docstring)."""

    def __init__(self, node: Node, topic: Callable[[str], str], base: str,
                 limits: FollowerLimits, mode: str, stamped: bool, odom_timeout: float,
                 reached: Callable[[Pose, int], None], fail: Callable[[str], None],
                 settle: bool = False):
        """
        Subscribe ``odom`` and advertise the commands on the names ``topic`` gives.

        With ``settle`` a velocity-driven leg ends only once the base reports it stands
        still (odometry with a zero twist, newer than the stop), there: a base that applies
        commands on its own clock (an external base, a free-running stand-in or simulator)
        may still move after the stop, and the position the swarm plans its next step from
        (each robot's cell among its peers) must be where the base stays.
        """
        self.node, self.base, self.limits, self.mode = node, base, limits, mode
        self.odom_timeout = odom_timeout
        self.settle = settle and mode == 'velocity'
        self._settling: Optional[Tuple[int, object]] = None   # stop's odometry stamp, when
        self.odom: Optional[Odom] = None
        self._steady = node.steady
        self._odom_at = self._steady.now()
        self._reached, self._fail = reached, fail
        self._leg: Optional[LockStepLeg] = None   # the stand-in's lock-step leg
        self._waypoint: Optional[Point] = None      # an external base's, with its start
        self._leg_began = None
        self._episode: Optional[Tuple[Point, int]] = None   # new start, stamp to be newer than
        self._turning = True
        self._gentle = replace(limits, rate=limits.rate / APPROACH_SLACK,
                               step_timeout=max(limits.step_timeout,
                                                APPROACH_SLACK / limits.rate))
        self._stamped = stamped
        self._cmd_msg = None   # the last command, filled in again for the next
        self._cmd_pub = node.create_publisher(TwistStamped if stamped else Twist,
                                              topic(CMD_VEL_TOPIC), DRIVE_QOS)
        self._goal_pub = node.create_publisher(PoseStamped, topic(GOAL_POSE_TOPIC), DRIVE_QOS)
        self._waypoint_pub = node.create_publisher(PoseStamped, topic(WAYPOINT_TOPIC),
                                                   LATCHED_QOS)
        self._odom_sub = node.create_subscription(Odometry, topic(ODOM_TOPIC),
                                                  self.odom_callback, DRIVE_QOS)
        if base != UNICYCLE_BASE:
            node.create_timer(limits.period, self.control_callback)

    @property
    def odom_topic(self) -> str:
        """Return the odometry topic's full name (as remapped)."""
        return self._odom_sub.topic_name

    @property
    def driving(self) -> bool:
        """Return True while a leg is being driven (or its base is settling)."""
        return (self._leg is not None or self._waypoint is not None
                or self._settling is not None)

    def at_start(self, start: Point, waited: float, patience: float) -> Optional[int]:
        """
        Return the stamp of odometry that puts the base at ``start``, else None.

        Fails when no odometry came in ``patience`` [s] (``waited`` so far), or when the base
        is farther than the goal tolerance from its start.
        """
        if self._episode is not None:
            return self._back_at_start(waited, patience)
        if self.odom is None:
            if waited > patience:
                self._fail(f'no odometry on {self.odom_topic} after {patience:g} s: is the '
                           'base running?')
            return None
        pose, stamp, _ = self.odom
        off = math.hypot(pose.x - start[0], pose.y - start[1])
        if off > self.limits.goal_tolerance:
            self._fail(f'refused: the base is at ({pose.x:.3f}, {pose.y:.3f}), {off:.3f} units '
                       f'from its start ({start[0]:.3f}, {start[1]:.3f}); place it there')
            return None
        return stamp

    def begin_episode(self, start: Point, after: int) -> None:
        """
        Drive no leg; take the base's next start from odometry of a tick after ``after``.

        The stand-in's reset puts the base at ``start`` exactly, standing still, at a tick
        newer than any before; odometry of the last episode may still be on its way.
        """
        self._leg = self._waypoint = self._settling = None
        self._episode = ((float(start[0]), float(start[1])), after)

    def _back_at_start(self, waited: float, patience: float) -> Optional[int]:
        start, after = self._episode
        if self.odom is not None:
            pose, stamp, moved = self.odom
            if stamp > after and not moved and (pose.x, pose.y) == start:
                self._episode = None
                return stamp
        if waited > patience:
            where = ('none' if self.odom is None
                     else f'the last at ({self.odom[0].x:.3f}, {self.odom[0].y:.3f})')
            self._fail(f'no odometry on {self.odom_topic} put the base back at its new start '
                       f'({start[0]:.3f}, {start[1]:.3f}) within {patience:g} s of the reset '
                       f'({where}): does the stand-in serve /bases/reset?')
        return None

    def stale(self, step: int) -> Optional[str]:
        """Return why the base is given up while driving step ``step``, if it is."""
        if self._settling is not None and (
                self._steady.now() - self._settling[1]).nanoseconds * 1e-9 > SETTLE_TIMEOUT_S:
            self.node.get_logger().warning(
                f'the base still moves {SETTLE_TIMEOUT_S:g} s after its stop in step {step}: '
                'taken where its odometry last put it')
            self._settling = None
            self._reached(self.odom[0], self.odom[1])
        quiet = (self._steady.now() - self._odom_at).nanoseconds * 1e-9
        if self.driving and quiet > self.odom_timeout:
            return (f'stale odometry: nothing on {self.odom_topic} for {self.odom_timeout:g} s '
                    f'while driving step {step}')
        return None

    def odom_callback(self, msg: Odometry):
        """Take the base's pose; in lock-step, answer it with the next command."""
        if msg.header.frame_id != FRAME_ID:
            self._fail(f'odometry on {self.odom_topic} is in frame '
                       f"'{msg.header.frame_id}', not '{FRAME_ID}': remap odom to a pose "
                       f'source in the shared frame {FRAME_ID}')
            return
        self.odom = odometry_pose(msg)
        self._odom_at = self._steady.now()
        if self._settling is not None:
            pose, stamp, moved = self.odom
            if stamp > self._settling[0] and not moved:
                self._settling = None
                self._reached(pose, stamp)
            return
        leg = self._leg
        if leg is not None:
            move = leg.offer(*self.odom)
            if move is not None:
                self._command(move, self.odom[1])
            if leg.done:
                self._finish(leg.pose, leg.stamp, moved=leg.driver.commands > 0)

    def drive(self, waypoint: Point):
        """Drive the base from where it is to ``waypoint``."""
        pose, stamp, _ = self.odom
        goal = goal_msg(waypoint, stamp)
        self._waypoint_pub.publish(goal)
        if self.mode == 'goal':
            self._goal_pub.publish(goal)
        if self.base == UNICYCLE_BASE:
            self._leg = LockStepLeg(waypoint, self.limits, pose, stamp)
            self._command(self._leg.first, stamp)
            if self._leg.done:
                self._finish(pose, stamp)
        else:
            self._waypoint = waypoint
            self._turning = True
            self._leg_began = self.node.get_clock().now()
            self.control_callback()

    def stop(self):
        """Drive no more (the robot gave up)."""
        self._leg = self._waypoint = None

    def control_callback(self):
        """Command an external base from its latest pose, at the follower's rate."""
        waypoint = self._waypoint
        if waypoint is None:
            return
        pose, stamp, _ = self.odom
        now = self.node.get_clock().now()
        there = arrived(pose, waypoint, self.limits)
        timed_out = (now - self._leg_began).nanoseconds * 1e-9 >= self.limits.step_timeout
        if self.mode == 'velocity':
            if not (there or timed_out):
                linear, angular, self._turning = command(pose, waypoint, self._gentle,
                                                         self._turning)
                self._command((linear, angular), now.nanoseconds)
                return
            self._command(STOP, now.nanoseconds)
        elif not (there or timed_out):
            return
        elif not there:
            # Timed out: a goal where the base stands stops it.
            self._goal_pub.publish(goal_msg((pose.x, pose.y), now.nanoseconds))
        self._finish(pose, stamp, moved=True)

    def _command(self, move, stamp: int):
        if self.mode == 'velocity':
            self._cmd_msg = twist_msg(move[0], move[1], self._stamped, stamp, self._cmd_msg)
            self._cmd_pub.publish(self._cmd_msg)

    def _finish(self, pose: Pose, stamp: int, moved: bool = False):
        """End the leg at ``pose`` (odometry of ``stamp``); settling, once the base stands."""
        self._leg = self._waypoint = None
        if self.settle and moved:
            self._settling = (stamp, self._steady.now())
        else:
            self._reached(pose, stamp)
