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
The kinematic stand-in node (``bases``): every robot's differential-drive base, and /clock.

For robot ``i`` it subscribes ``/robot_<i>/cmd_vel`` (``geometry_msgs/TwistStamped``, or plain
``Twist`` with ``cmd_vel_stamped:=false``) and ``/robot_<i>/goal_pose``
(``geometry_msgs/PoseStamped``), integrates the unicycles
(:mod:`swarm_route_core.drive.stand_in`) and publishes ``/robot_<i>/odom``
(``nav_msgs/Odometry`` in frame ``world``) for every base that moved in a tick and ``/clock``
(``rosgraph_msgs/Clock``) every tick. For RViz: an arrow per base at its pose on ``/bases/markers``
(``visualization_msgs/MarkerArray``, at most every 0.1 s) and each robot's driven trajectory
on ``/robot_<i>/trajectory`` (``nav_msgs/Path``, at most every second), both latched.

``real_time_factor`` 0 (the default) runs in lock-step with the robots: a tick is made as
soon as every robot driving the current step has answered the last one, so a run is as fast
as the robots keep up and gives the same ticks on any machine, exactly the headless
simulator's. It follows ``/swarm/status`` to know when a step begins. A positive factor ticks
at that multiple of real time, applying the latest commands, for watching. Every half second the
bases' current odometry is published again (for a robot that came late; a base standing
still says so with a zero twist). Commands on the topics of a robot id the stand-in does not
have are counted, logged and ignored. With ``cast_scans`` (a scenario on ``sensing: scan``, in
lock-step) it also plays every robot's LiDAR where its base rests (:mod:`.scan_source`).

Episodes: ``/bases/reset`` (``swarm_route_msgs/srv/Reset``, from the coordinator's
``/swarm/reset``) puts every base back at the new episode's start, heading +x and still, with
no step named or command queued, and refuses an episode of another robot count, base or drive
limits with the reason. The clock does not go back (the robots follow it): the reset is a
tick of its own, one after the last, at which every base's odometry is published.
"""

from collections import deque
import re
from typing import Deque, Dict, List, NoReturn, Optional, Set, Tuple

from geometry_msgs.msg import PoseStamped, Twist, TwistStamped
from nav_msgs.msg import Odometry, Path
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rosgraph_msgs.msg import Clock as ClockMsg
from std_msgs.msg import Header
from swarm_route_core.drive.follower import FollowerLimits, Pose
from swarm_route_core.drive.lockstep import STOP
from swarm_route_core.drive.stand_in import FreeBases, Goal, LockStepBases, Motion, Tick
from swarm_route_core.scenario import ResolvedScenario, SCAN
from swarm_route_core.world.geometry import Point
from swarm_route_msgs.msg import SwarmStatus
from swarm_route_util.drive_messages import command_of, odometry_msg, pose_msg, time_msg
from swarm_route_util.episode_service import serve_episode_reset
from swarm_route_util.interfaces import (BASES_MARKERS_TOPIC, BASES_NODE, BASES_PRESENCE_TOPIC,
                                         BASES_RESET_SERVICE,
                                         CLOCK_TOPIC, CMD_VEL_TOPIC, DRIVE_QOS, every_message,
                                         FRAME_ID, GOAL_POSE_TOPIC, LATCHED_QOS, ODOM_TOPIC,
                                         robot_topic, STAND_IN_ODOM_QOS, STATUS_TOPIC,
                                         TRAJECTORY_TOPIC)
from swarm_route_util.node_main import run_node
from swarm_route_util.node_parameters import declare_base, declare_robot_count
from swarm_route_util.parameters import declare, require
from swarm_route_util.presence import announce_presence
from swarm_route_util.process_end import end_process
from visualization_msgs.msg import MarkerArray

from .markers import base_markers
from .scan_source import ScanSource

REPUBLISH_PERIOD_S = 0.5     # the current odometry again, for late or waiting robots [s]
SCAN_PERIOD_S = 1.0          # how often the graph is searched for unknown robots' topics [s]
DRAW_PERIOD_S = 0.1          # the arrows at most this often [s]
TRAJECTORY_PERIOD_S = 1.0    # the driven trajectories at most this often [s]
TRAJECTORY_POSES = 10_000    # the latest poses a drawn trajectory keeps
ROBOT_TOPIC = re.compile(r'^/robot_(\d+)/(cmd_vel|goal_pose)$')


class BasesNode(Node):
    """The robots' bases: commands in, odometry and the clock out."""

    def __init__(self, node_name: str = BASES_NODE, **kwargs):
        """Place every base at its start and listen for commands."""
        super().__init__(node_name, **kwargs)
        starts, base, limits = self.declare_bases()
        count = len(starts)
        self.real_time_factor = declare(
            self, 'real_time_factor', 0.0,
            '0: lock-step with the robots (deterministic); > 0: ticks at this multiple of '
            'real time [-]', 0.0, 1000.0)
        stamped = declare(self, 'cmd_vel_stamped', True,
                          'cmd_vel is geometry_msgs/TwistStamped (false: plain Twist) [-]')
        self.limits = limits
        self.scans = self._scan_source()
        motion = self.build_motion(starts, limits)
        self.bases = (FreeBases(starts, limits, motion) if self.real_time_factor > 0
                      else LockStepBases(starts, limits, motion))
        self.ignored: Dict[int, int] = {}        # unknown robot id -> commands ignored
        self._watched: Set[str] = set()
        self._command_type = TwistStamped if stamped else Twist
        self._clock_pub = self.create_publisher(ClockMsg, CLOCK_TOPIC, DRIVE_QOS)
        self._markers_pub = self.create_publisher(MarkerArray, BASES_MARKERS_TOPIC, LATCHED_QOS)
        announce_presence(self, BASES_PRESENCE_TOPIC)   # its liveliness: see presence
        self._trajectory_pubs = [self.create_publisher(Path, robot_topic(i, TRAJECTORY_TOPIC),
                                                       LATCHED_QOS) for i in range(count)]
        # Each base's driven samples (stamp [ns], pose), and those drawn as PoseStamped: a
        # sample becomes a message only once someone watches.
        self._samples: List[Deque[Tuple[int, Pose]]] = [
            deque(maxlen=TRAJECTORY_POSES) for _ in range(count)]
        self._drawn_poses: List[Deque[PoseStamped]] = [
            deque(maxlen=TRAJECTORY_POSES) for _ in range(count)]
        self._odom_msgs: List[Optional[Odometry]] = [None] * count
        self._drawn = {'markers': 0.0, 'trajectories': 0.0}
        self._odom_pubs = [self.create_publisher(Odometry, robot_topic(i, ODOM_TOPIC),
                                                 STAND_IN_ODOM_QOS) for i in range(count)]
        for robot in range(count):
            self.create_subscription(
                self._command_type, robot_topic(robot, CMD_VEL_TOPIC),
                lambda msg, robot=robot: self._take(robot, command_of(msg)), DRIVE_QOS)
            self.create_subscription(
                PoseStamped, robot_topic(robot, GOAL_POSE_TOPIC),
                lambda msg, robot=robot: self._take(
                    robot, Goal((msg.pose.position.x, msg.pose.position.y))), DRIVE_QOS)
        steady = self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        if self.real_time_factor > 0:
            self.create_timer(limits.period / self.real_time_factor, self.tick_callback,
                              clock=steady)
        else:
            # Every status: the robots may end steps without a move faster than this node
            # takes their statuses, and each step named must begin in turn.
            self.create_subscription(SwarmStatus, STATUS_TOPIC, self.status_callback,
                                     every_message(LATCHED_QOS))
        self.create_timer(REPUBLISH_PERIOD_S, self.republish_callback, clock=steady)
        self.create_timer(SCAN_PERIOD_S, self.scan_callback, clock=steady)
        # Casting scans, the bases take scan episodes only (the world and robots check too).
        serve_episode_reset(self, BASES_RESET_SERVICE, count, self.begin_episode, base, limits,
                            sensing=SCAN if self.scans is not None else None)
        self._publish(self.bases.snapshot())
        mode = ('lock-step' if self.real_time_factor == 0
                else f'{self.real_time_factor:g} x real time')
        self.get_logger().info(
            f'{self.get_name()} ready: {count} {self.BODIES} at {limits.rate:g} Hz, {mode}, '
            f'v <= {limits.max_linear_speed:g} units/s, w <= {limits.max_angular_speed:g} '
            f'rad/s, cmd_vel as {self._command_type.__name__}')

    # What the ready line calls the bases.
    BODIES = 'unicycles'

    def declare_bases(self) -> Tuple[List[Point], str, FollowerLimits]:
        """Declare where the bases start and how they drive; return starts, base and limits."""
        count = declare_robot_count(self)
        flat = declare(self, 'robot_starts', [1.0, 1.0] * count,
                       "every robot's start as [x0, y0, x1, y1, ...] [units]")
        require(len(flat) == 2 * count, 'robot_starts',
                f'must hold 2 x robot_count = {2 * count} numbers', list(flat))
        v_max = 0.5 * declare(self, 'sensor_range', 2.0,
                              'sensing radius; v_max, the longest step, is half of it [units]',
                              1e-6)
        base, limits = declare_base(self, v_max)
        require(limits is not None, 'base', 'must be a driven base for the stand-in', base)
        return [(flat[2 * i], flat[2 * i + 1]) for i in range(count)], base, limits

    def _scan_source(self) -> Optional[ScanSource]:
        """With ``cast_scans``, play every robot's LiDAR (scan_source) in the scenario's world."""
        if not declare(self, 'cast_scans', False,
                       "sensing: scan: publish each robot's scan on /robot_<i>/scan where its "
                       'base rests, once the swarm goes on (needs scenario_file, seed, robots) '
                       '[-]'):
            return None
        from .world_node import declare_scenario
        return ScanSource(self, declare_scenario(self), ideal=False)

    def build_motion(self, starts: List[Point], limits: FollowerLimits) -> Optional[Motion]:
        """
        Return what moves the bases: None, the stand-in's own unicycle.

        A simulator bridge returns its simulator (called once, before anything is published).
        """
        return None

    def begin_episode(self, resolved: ResolvedScenario) -> None:
        """Put every base back at ``resolved``'s starts, a tick on; say where they stand."""
        tick = self.bases.restart(resolved.starts)
        if self.scans is not None:
            self.scans.begin_episode(resolved)
        for samples, drawn in zip(self._samples, self._drawn_poses):
            samples.clear()
            drawn.clear()
        self._publish(tick, every=True)
        self.get_logger().info(f'bases: new episode {resolved.digest()} at tick {tick.number}, '
                               'every base back at its start')

    def _take(self, robot: int, given) -> None:
        self.bases.add(robot, given)
        if isinstance(self.bases, LockStepBases):
            self._advance()

    def status_callback(self, msg: SwarmStatus) -> None:
        """Begin the step a RUNNING status names, once the one before is driven."""
        if msg.phase == SwarmStatus.PHASE_RUNNING:
            if self.scans is not None:
                # Every base rests where step k took it: the scans of k are taken now.
                tick = self.bases.snapshot()
                self.scans.status(msg, {r: (p.x, p.y, p.heading) for r, p in enumerate(
                    tick.poses)}, time_msg(tick.number * self.limits.period_ns))
            self.bases.begin(int(msg.iteration), [int(r) for r in msg.active_robots])
            self._advance()

    def _advance(self) -> None:
        for tick in self.bases.advance():
            self._publish(tick)

    def tick_callback(self) -> None:
        """Real-time mode: one tick of the latest commands."""
        self._publish(self.bases.advance())

    def republish_callback(self) -> None:
        """Say again where every base is (a base standing still with a zero twist)."""
        self._publish(self.bases.snapshot(), again=True)

    def _publish(self, tick: Tick, again: bool = False, every: bool = False) -> None:
        """
        Publish a tick: /clock, and the odometry of every base that moved in it.

        In lock-step a base that stood still is not published again each tick (its robot
        waits for none, the run monitor holds its last sample): the half-second republish
        says where it stands. In real time, when republishing, at the first tick and at an
        episode's (``every``), every base is.
        """
        nanoseconds = tick.number * self.limits.period_ns
        if not again:
            self._clock_pub.publish(ClockMsg(clock=time_msg(nanoseconds)))
        every = every or again or tick.number == 0 or isinstance(self.bases, FreeBases)
        for robot, publisher in enumerate(self._odom_pubs):
            twist = tick.twists[robot]
            if every or twist != STOP:
                self._odom_msgs[robot] = odometry_msg(robot, nanoseconds, tick.poses[robot],
                                                      twist, self._odom_msgs[robot])
                publisher.publish(self._odom_msgs[robot])
            if twist != STOP and not again:
                self._samples[robot].append((nanoseconds, tick.poses[robot]))
        self._draw(tick, nanoseconds, force=again)

    def _draw(self, tick: Tick, nanoseconds: int, force: bool) -> None:
        now = self._steady.now().nanoseconds * 1e-9
        if (force or now - self._drawn['markers'] >= DRAW_PERIOD_S) and (
                self._markers_pub.get_subscription_count()):
            self._drawn['markers'] = now
            self._markers_pub.publish(base_markers(
                tick.poses, Header(stamp=time_msg(nanoseconds), frame_id=FRAME_ID)))
        if not force and now - self._drawn['trajectories'] < TRAJECTORY_PERIOD_S:
            return
        self._drawn['trajectories'] = now
        header = Header(stamp=time_msg(nanoseconds), frame_id=FRAME_ID)
        for publisher, samples, drawn in zip(self._trajectory_pubs, self._samples,
                                             self._drawn_poses):
            if not publisher.get_subscription_count():
                continue
            while samples:
                stamp, pose = samples.popleft()
                drawn.append(PoseStamped(header=Header(stamp=time_msg(stamp), frame_id=FRAME_ID),
                                         pose=pose_msg(pose)))
            publisher.publish(Path(header=header, poses=list(drawn)))

    def scan_callback(self) -> None:
        """Count (and ignore) commands to robots the stand-in does not have."""
        for name, types in self.get_topic_names_and_types():
            match = ROBOT_TOPIC.match(name)
            if not match or name in self._watched or int(match[1]) < self.bases.count:
                continue
            self._watched.add(name)
            robot = int(match[1])
            kind = PoseStamped if match[2] == GOAL_POSE_TOPIC else self._command_type
            self.create_subscription(kind, name,
                                     lambda _msg, robot=robot: self._ignore(robot), DRIVE_QOS)

    def _ignore(self, robot: int) -> None:
        self.ignored[robot] = self.ignored.get(robot, 0) + 1
        count = self.ignored[robot]
        if count & (count - 1) == 0:   # 1, 2, 4, 8, ...: said, not flooded
            self.get_logger().warning(
                f'robot {robot} is not one of the {self.bases.count} bases: {count} '
                f'command(s) to it ignored')


def main(args=None) -> NoReturn:
    """Run the stand-in bases until shutdown."""
    end_process(run_node(BasesNode, BASES_NODE, args))


if __name__ == '__main__':
    main()
