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
Driven bases through ROS, the stand-in's and others.

The stand-in in lock-step equals headless; an external base we did not design is driven over
plain Twist and odom; bad odometry is a fault naming the robot.
"""

import json
import math
import os
from pathlib import Path
import re
import subprocess
import sys
import threading

from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from ros_support import spin_until
from swarm_route_core.scenario import load_scenario, resolve

pytestmark = pytest.mark.ros

CLI = [sys.executable, '-m', 'swarm_route_tools.cli']
TIMEOUT = 240.0   # [s]

# A small world, bases that turn and drive quickly: an external base runs in wall time.
EXTERNAL_SCENARIO = """\
world: {width: 8.0, height: 8.0}
target: [6.5, 6.5]
robots: 3
start_region: {min: [0.5, 0.5], max: [2.0, 2.0]}
obstacles:
  - {min: [3.5, 2.5], max: [4.5, 4.0]}
base: external
drive: {rate_hz: 20.0, max_linear_speed: 1.5, max_angular_speed: 6.0, goal_tolerance: 0.1,
        step_timeout_s: 4.0}
"""


def cli(*args, cwd):
    return subprocess.run(CLI + list(args), capture_output=True, text=True, timeout=TIMEOUT,
                          cwd=cwd)


def assert_equal_runs(ros_json: Path, headless_json: Path):
    a, b = json.loads(ros_json.read_text()), json.loads(headless_json.read_text())
    assert a['complete'] and b['complete'] and a['iterations'] == b['iterations']
    for ra, rb in zip(a['robots'], b['robots'], strict=True):
        assert ra['route'] == rb['route']
        assert ra['trajectory'] == rb['trajectory']   # every tick: time, x, y, heading
    for key in ('violations', 'sim_time_s', 'sample_period_s', 'base', 'scenario'):
        assert a[key] == b[key], key
    return a


def test_stand_in_processes_equal_the_headless_ticks(ros_domain_id, tmp_path):
    ros_json, headless_json = tmp_path / 'ros.json', tmp_path / 'headless.json'
    options = ['--base', 'unicycle', '--profile', 'safe', '--robots', '4', '--seed', '2']
    done = cli('run', *options, '--json', str(ros_json), cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    assert 'stand-in bases and 4 robots (7 processes)' in done.stdout
    headless = cli('simulate', *options, '--json', str(headless_json), cwd=tmp_path)
    assert headless.returncode == 0, headless.stderr
    result = assert_equal_runs(ros_json, headless_json)
    assert result['violations']['inside_obstacle'] == 0
    assert result['violations']['segment_crossings'] == 0


@pytest.mark.parametrize('mode', [['--drive-mode', 'goal'], ['--cmd-vel-twist']])
def test_goal_poses_and_plain_twist_equal_the_headless_ticks(mode, ros_domain_id, tmp_path):
    ros_json, headless_json = tmp_path / 'ros.json', tmp_path / 'headless.json'
    options = ['--base', 'unicycle', '--robots', '3', '--seed', '4']
    done = cli('run', *options, *mode, '--single-process', '--json', str(ros_json),
               cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    assert cli('simulate', *options, '--json', str(headless_json), cwd=tmp_path).returncode == 0
    assert_equal_runs(ros_json, headless_json)


class SlippyBases(Node):
    """
    A base written for this test only: Euler integration at 50 Hz, plain Twist, wheel slip.

    It shares nothing with swarm_route's stand-in: its own integrator, a 7 % loss of linear
    and 4 % of angular speed, odometry stamped with its own wall clock. ``frame`` is the
    odometry's frame; with ``mute_after`` commands from robot 0 (mid-drive), its odometry
    stops.
    """

    RATE = 50.0

    def __init__(self, starts, frame='world', mute_after=None, **kwargs):
        super().__init__('slippy_bases', **kwargs)
        self.poses = [[x, y, 0.0] for x, y in starts]
        self.commands = [(0.0, 0.0)] * len(starts)
        self.received = [0] * len(starts)
        self.frame, self.mute_after = frame, mute_after
        self.odom = [self.create_publisher(Odometry, f'/robot_{i}/odom', 10)
                     for i in range(len(starts))]
        for i in range(len(starts)):
            self.create_subscription(Twist, f'/robot_{i}/cmd_vel',
                                     lambda msg, i=i: self.take(i, msg), 10)
        self.create_timer(1.0 / self.RATE, self.tick)

    def take(self, robot, msg):
        self.commands[robot] = (msg.linear.x, msg.angular.z)
        self.received[robot] += 1

    def tick(self):
        now = self.get_clock().now()
        for robot, (pose, (v, w)) in enumerate(zip(self.poses, self.commands)):
            v, w = 0.93 * v, 0.96 * w
            pose[0] += v * math.cos(pose[2]) / self.RATE
            pose[1] += v * math.sin(pose[2]) / self.RATE
            pose[2] += w / self.RATE
            if robot == 0 and self.mute_after is not None and (
                    self.received[0] >= self.mute_after):
                continue
            msg = Odometry()
            msg.header.stamp, msg.header.frame_id = now.to_msg(), self.frame
            msg.pose.pose.position.x, msg.pose.pose.position.y = pose[0], pose[1]
            msg.pose.pose.orientation.z = math.sin(pose[2] / 2)
            msg.pose.pose.orientation.w = math.cos(pose[2] / 2)
            msg.twist.twist.linear.x, msg.twist.twist.angular.z = v, w
            self.odom[robot].publish(msg)


class Spinning:
    """Spin a node on its own context and thread while a test runs the swarm."""

    def __init__(self, make):
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=int(os.environ['ROS_DOMAIN_ID']))
        self.node = make(context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def _spin(self):
        while not self.stop.is_set():
            self.executor.spin_once(timeout_sec=0.05)

    def close(self):
        self.stop.set()
        self.thread.join(5.0)
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def external_run(tmp_path, **base_options):
    path = tmp_path / 'external.yaml'
    path.write_text(EXTERNAL_SCENARIO)
    starts = resolve(load_scenario(str(path))).starts
    bases = Spinning(lambda **kw: SlippyBases(starts, **base_options, **kw))
    try:
        # 14 iterations home, about a second each: a swarm that stops making progress (a
        # robot stuck a hair inside a margin once ran out 500 iterations, past TIMEOUT)
        # ends MAX_ITERATIONS with its whereabouts well within the test's time.
        done = cli('run', '--scenario', str(path), '--profile', 'safe', '--cmd-vel-twist',
                   '--startup-timeout', '30', '--max-iterations', '80',
                   '--json', str(tmp_path / 'out.json'), cwd=tmp_path)
    finally:
        bases.close()
    return done, bases.node, json.loads((tmp_path / 'out.json').read_text())


def test_an_external_base_we_did_not_design_drives_the_swarm_home(ros_domain_id, tmp_path):
    done, bases, result = external_run(tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    assert 'world, coordinator and 3 robots (5 processes)' in done.stdout   # no stand-in
    assert result['complete'] and result['violations']['segment_crossings'] == 0
    assert all(count > 0 for count in bases.received)   # every robot sent plain Twists
    for robot, pose in zip(result['robots'], bases.poses):
        # Each route's positions are where the slipping base got to, not the waypoints.
        assert math.dist(robot['route'][-1], pose[:2]) < 0.2
        route = robot['route']
        assert all(math.dist(p, q) <= 1.0 + 0.1 for p, q in zip(route, route[1:]))


@pytest.mark.node_log_errors(r"robot (\d): odometry on /robot_\1/odom is in frame 'odom'",
                             r'FAILED at iteration 0: robot \d gave up before the start: '
                             r"odometry on /robot_\d/odom is in frame 'odom'")
def test_odometry_in_another_frame_is_a_fault_naming_the_robot(ros_domain_id, tmp_path):
    done, _, result = external_run(tmp_path, frame='odom')
    assert done.returncode == 1, done.stdout + done.stderr
    # The run fails at once, naming the node that ended it (the robot, or the coordinator
    # that gave up on it before the start); the robot's own log says why.
    # Since a refused robot waits for the coordinator to hear its fault, the coordinator's
    # reason (which says why) usually ends the run before the launcher sees the exit.
    assert not result['complete'] and ('during start-up' in result['reason'] or re.match(
        r"robot \d+ gave up before the start: odometry on /robot_\d+/odom is in frame 'odom', "
        r"not 'world'", result['reason'])), result['reason']
    logs = {path.stem: path.read_text() for path in Path(tmp_path).glob('log/run/*/robot_*.log')}
    faulted = [label for label, text in logs.items() if (
        f"robot {label[6:]}: odometry on /{label}/odom is in frame 'odom', not 'world': remap "
        'odom to a pose source in the shared frame world') in text]
    assert faulted, logs


@pytest.mark.node_log_errors(r'robot 0: stale odometry: nothing on /robot_0/odom for 3 s')
def test_stale_odometry_is_a_fault_naming_the_robot(ros_domain_id, tmp_path):
    done, _, result = external_run(tmp_path, mute_after=30)
    lost = result['robots'][0].get('lost')
    assert lost is not None, done.stdout + done.stderr
    assert 'stale odometry: nothing on /robot_0/odom for 3 s' in lost['reason']
    assert all('lost' not in robot for robot in result['robots'][1:])


@pytest.mark.node_log_errors(r'parameter drive\.goal_tolerance: must be smaller than a step')
def test_limits_a_base_cannot_drive_with_are_refused_naming_the_parameter(ros_domain_id):
    from ament_index_python.packages import get_package_prefix
    robot = Path(get_package_prefix('swarm_route_robot')) / 'lib/swarm_route_robot/robot'
    done = subprocess.run([str(robot), '--ros-args', '-p', 'base:=unicycle',
                           '-p', 'drive.goal_tolerance:=2.0'],
                          capture_output=True, text=True, timeout=30)
    assert done.returncode == 2
    assert 'parameter drive.goal_tolerance: must be smaller than a step' in done.stderr
    assert 'Traceback' not in done.stderr


def stand_in(ros_context):
    """Return the stand-in of 2 bases at (1, 1) and (3, 1), a user node, their executor, odom."""
    from rclpy.parameter import Parameter
    from swarm_route_util.interfaces import DRIVE_QOS
    from swarm_route_world.bases_node import BasesNode

    bases = BasesNode(context=ros_context, parameter_overrides=[
        Parameter('robot_count', value=2), Parameter('robot_starts', value=[1.0, 1.0, 3.0, 1.0]),
        Parameter('base', value='unicycle')])
    user = Node('user', context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(bases)
    executor.add_node(user)
    odom = {0: [], 1: []}
    for robot in (0, 1):
        user.create_subscription(Odometry, f'/robot_{robot}/odom',
                                 lambda msg, robot=robot: odom[robot].append(msg), DRIVE_QOS)
    return bases, user, executor, odom


def test_the_stand_in_node_holds_still_counts_strangers_and_draws_the_bases(ros_context):
    from geometry_msgs.msg import TwistStamped
    from nav_msgs.msg import Path as PathMsg
    from swarm_route_msgs.msg import SwarmStatus
    from swarm_route_util.interfaces import DRIVE_QOS, LATCHED_QOS
    from visualization_msgs.msg import MarkerArray

    bases, user, executor, odom = stand_in(ros_context)
    drawn, paths = [], []
    user.create_subscription(MarkerArray, '/bases/markers', drawn.append, LATCHED_QOS)
    user.create_subscription(PathMsg, '/robot_0/trajectory', paths.append, LATCHED_QOS)
    status = user.create_publisher(SwarmStatus, '/swarm/status', LATCHED_QOS)
    command = user.create_publisher(TwistStamped, '/robot_0/cmd_vel', DRIVE_QOS)
    stranger = user.create_publisher(TwistStamped, '/robot_7/cmd_vel', DRIVE_QOS)
    try:
        # Every base says where it starts (the half-second republish), in frame world.
        spin_until(executor, lambda: odom[0] and odom[1], what='odometry of both bases')
        assert odom[1][-1].header.frame_id == 'world'
        assert (odom[1][-1].pose.pose.position.x, odom[1][-1].pose.pose.position.y) == (3.0, 1.0)
        # Step 1 with both robots: robot 0 drives one tick, robot 1 says nothing (yet).
        status.publish(SwarmStatus(phase=SwarmStatus.PHASE_RUNNING, iteration=1,
                                   active_robots=[0, 1]))
        spin_until(executor, lambda: command.get_subscription_count() > 0, what='matching')
        move = TwistStamped()
        move.twist.linear.x = 0.3
        command.publish(move)
        spin_until(executor, lambda: stranger.get_subscription_count() > 0, 10.0,
                   'the stand-in to listen to an unknown robot')
        stranger.publish(move)
        spin_until(executor, lambda: bases.ignored.get(7) == 1, what='the stranger counted')
        assert bases.bases.tick == 0      # lock-step: robot 1 has not answered tick 0
        # Robot 1 stops at once: the tick is made; robot 0 moved, robot 1 held still.
        stop = user.create_publisher(TwistStamped, '/robot_1/cmd_vel', DRIVE_QOS)
        spin_until(executor, lambda: stop.get_subscription_count() > 0, what='matching')
        stop.publish(TwistStamped())
        spin_until(executor, lambda: bases.bases.tick == 1, what='tick 1')
        spin_until(executor, lambda: any(m.header.stamp.nanosec == 100_000_000
                                         for m in odom[0]), what="robot 0's odometry of tick 1")
        moved = [m for m in odom[0] if m.header.stamp.nanosec == 100_000_000][0]
        assert moved.pose.pose.position.x == pytest.approx(1.0 + 0.3 * 0.1)
        assert moved.twist.twist.linear.x == 0.3
        assert bases.bases.poses[1] == (3.0, 1.0, 0.0)
        spin_until(executor, lambda: drawn and paths and paths[-1].poses,
                   what='arrows and a trajectory')
        assert paths[-1].poses[-1].pose.position.x == pytest.approx(1.0 + 0.3 * 0.1)
        assert {m.ns for m in drawn[-1].markers} == {'bases'} and len(drawn[-1].markers) == 2
        assert drawn[-1].markers[0].type == drawn[-1].markers[0].ARROW
    finally:
        executor.shutdown()
        user.destroy_node()
        bases.destroy_node()


def test_a_driven_base_answers_odometry_in_lock_step_and_shows_its_waypoint(ros_context):
    from geometry_msgs.msg import PoseStamped, TwistStamped
    from rclpy.clock import Clock, ClockType
    from swarm_route_core.drive.follower import FollowerLimits, Pose
    from swarm_route_util.drive_messages import odometry_msg
    from swarm_route_util.driven_base import DrivenBase
    from swarm_route_util.interfaces import DRIVE_QOS, LATCHED_QOS

    class Robot(Node):
        steady = Clock(clock_type=ClockType.STEADY_TIME)

    limits = FollowerLimits()
    robot = Robot('robot', namespace='robot_0', context=ros_context)
    reached = []
    base = DrivenBase(robot, lambda name: name, 'unicycle', limits, 'velocity', True, 5.0,
                      lambda pose, stamp: reached.append((pose, stamp)), pytest.fail)
    user = Node('user', context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(robot)
    executor.add_node(user)
    commands, waypoints = [], []
    user.create_subscription(TwistStamped, '/robot_0/cmd_vel', commands.append, DRIVE_QOS)
    user.create_subscription(PoseStamped, '/robot_0/waypoint', waypoints.append, LATCHED_QOS)
    odom = user.create_publisher(Odometry, '/robot_0/odom', DRIVE_QOS)
    try:
        spin_until(executor, lambda: odom.get_subscription_count() > 0, what='matching')
        odom.publish(odometry_msg(0, 0, Pose(1.0, 1.0, 0.0), (0.0, 0.0)))
        spin_until(executor, lambda: base.odom is not None, what='the first odometry')
        assert base.odom_topic == '/robot_0/odom'
        base.drive((1.0, 1.5))     # straight up: turn on the spot first
        spin_until(executor, lambda: commands and waypoints, what='a command and the waypoint')
        assert (waypoints[-1].pose.position.x, waypoints[-1].pose.position.y) == (1.0, 1.5)
        assert waypoints[-1].header.frame_id == 'world'
        first = commands[-1]
        assert (first.twist.linear.x, first.twist.angular.z) == (0.0, limits.max_angular_speed)
        # Odometry of a tick in which the base stood still is not answered; a fresh one is.
        odom.publish(odometry_msg(0, 100_000_000, Pose(1.0, 1.0, 0.0), (0.0, 0.0)))
        odom.publish(odometry_msg(0, 100_000_000, Pose(1.0, 1.0, 0.1),
                                  (0.0, limits.max_angular_speed)))
        spin_until(executor, lambda: len(commands) == 2, what='the answer to the fresh tick')
        assert commands[-1].header.stamp.nanosec == 100_000_000
        assert not reached and base.driving
    finally:
        executor.shutdown()
        user.destroy_node()
        robot.destroy_node()


def test_the_stand_in_resets_for_an_episode_and_refuses_other_limits(ros_context):
    from swarm_route_core.episode import scenario_text
    from swarm_route_core.scenario import Scenario
    from swarm_route_msgs.srv import Reset

    bases, user, executor, odom = stand_in(ros_context)
    client = user.create_client(Reset, '/bases/reset')

    def reset(scenario):
        future = client.call_async(Reset.Request(scenario=scenario_text(scenario), seed=4))
        spin_until(executor, future.done, what='the reset answer')
        return future.result()
    try:
        spin_until(executor, client.service_is_ready, what='/bases/reset')
        episode = resolve(Scenario(robots=2, base='unicycle', seed=4))
        bases.bases.tick = 7    # as after a run: the reset is the next tick
        answer = reset(episode.scenario)
        assert answer.success and answer.digest == episode.digest()
        assert bases.bases.tick == 8 and bases.bases.step == 0
        starts = [(pose.x, pose.y) for pose in bases.bases.poses]
        assert starts == [tuple(start) for start in episode.starts] != [(1.0, 1.0), (3.0, 1.0)]
        # Every base says at once where it stands, at the reset's tick, still.
        for robot in (0, 1):
            spin_until(executor, lambda robot=robot: any(
                m.header.stamp.nanosec == 800_000_000 for m in odom[robot]),
                what=f"robot {robot}'s odometry of the reset")
            msg = [m for m in odom[robot] if m.header.stamp.nanosec == 800_000_000][0]
            assert (msg.pose.pose.position.x, msg.pose.pose.position.y) == starts[robot]
            assert msg.twist.twist.linear.x == msg.twist.twist.angular.z == 0.0
        # Another base, robot count or drive limits: refused with the reason, nothing moved.
        for scenario, reason in (
                (Scenario(robots=2, seed=4), 'the episode runs base ideal, the swarm unicycle'),
                (Scenario(robots=3, base='unicycle'), 'the episode has 3 robots, the swarm 2'),
                (Scenario(robots=2, base='unicycle', drive_rate=20.0),
                 'the episode drives with drive.rate_hz 20 (ours 10)'),
                (Scenario(robots=2, base='unicycle', sensor_range=3.0),
                 'the episode drives with v_max 1.5 (ours 1)')):
            answer = reset(scenario)
            assert not answer.success and answer.reason.startswith('refused: ' + reason), (
                answer.reason)
        assert bases.bases.tick == 8
    finally:
        executor.shutdown()
        user.destroy_node()
        bases.destroy_node()


def test_a_reader_matched_late_is_given_the_ticks_it_missed(ros_context):
    # A reader's count of matched writers can rise before the writer has matched it, and a
    # volatile writer sends nothing to a reader it does not know yet: the run monitor once
    # missed a base's tick 1 that way. The stand-in keeps its ticks for such a reader.
    from geometry_msgs.msg import TwistStamped
    from swarm_route_msgs.msg import SwarmStatus
    from swarm_route_util.interfaces import DRIVE_QOS, keep_all, LATCHED_QOS, STAND_IN_ODOM_QOS

    bases, user, executor, odom = stand_in(ros_context)
    status = user.create_publisher(SwarmStatus, '/swarm/status', LATCHED_QOS)
    command = user.create_publisher(TwistStamped, '/robot_0/cmd_vel', DRIVE_QOS)
    try:
        status.publish(SwarmStatus(phase=SwarmStatus.PHASE_RUNNING, iteration=1,
                                   active_robots=[0]))
        spin_until(executor, lambda: command.get_subscription_count() > 0, what='matching')
        move = TwistStamped()
        move.twist.angular.z = -1.0
        command.publish(move)
        spin_until(executor, lambda: bases.bases.tick == 1, what='tick 1')
        late = []
        user.create_subscription(Odometry, '/robot_0/odom', late.append,
                                 keep_all(STAND_IN_ODOM_QOS))
        spin_until(executor, lambda: {0, 100_000_000} <= {m.header.stamp.nanosec for m in late},
                   what='ticks 0 and 1 for the late reader')
        first_tick = next(m for m in late if m.header.stamp.nanosec == 100_000_000)
        assert first_tick.twist.twist.angular.z == -1.0
        # The volatile readers (robots, Nav2, ros2 topic echo) match the same writer.
        assert user.count_subscribers('/robot_0/odom') == 2
    finally:
        executor.shutdown()
        user.destroy_node()
        bases.destroy_node()
