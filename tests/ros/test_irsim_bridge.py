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
The IR-SIM bridge node with real rclpy and real IR-SIM.

A robot commanded on ``cmd_vel`` moves in ``odom``; its scans see the scenario's rectangles
and its peer where geometry says; IR-SIM's own contact flags are counted per sample; a
missing or bad scenario ends the node with one line.
"""

import math
import subprocess
import sys

from geometry_msgs.msg import TwistStamped
from nav_msgs.msg import Odometry
import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from ros_support import spin_until

# A 10 x 10 world, one 2 x 2 rectangle [3, 5] x [0.5, 2.5], a LiDAR of 3 units.
SCENARIO = """
world: {width: 10.0, height: 10.0}
target: [9.0, 9.0]
start_region: {min: [0.0, 0.0], max: [2.0, 2.0]}
robots: 2
sensor_range: 3.0
obstacles:
  - {min: [3.0, 0.5], max: [5.0, 2.5]}
random_obstacles: {count: 0, size: [2.0, 2.0]}
"""
RADIUS = 0.15


def bridge(ros_context, tmp_path, starts, text=SCENARIO):
    """Return the IR-SIM bridge on ``text``'s world with robots at ``starts``, and a user."""
    from swarm_route_world.irsim_node import IrsimNode

    path = tmp_path / 'world.yaml'
    path.write_text(text)
    node = IrsimNode(context=ros_context, parameter_overrides=[
        Parameter('scenario_file', value=str(path)),
        Parameter('robot_starts', value=[float(v) for start in starts for v in start]),
        Parameter('robot_radius', value=RADIUS)])
    user = Node('user', context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)
    executor.add_node(user)
    return node, user, executor


def listen(user, robots):
    """Subscribe every robot's odometry and scans, and the contacts; return what comes."""
    from sensor_msgs.msg import LaserScan
    from swarm_route_msgs.msg import SimulatorContacts
    from swarm_route_util.interfaces import DRIVE_QOS, LATCHED_QOS, SCAN_QOS

    heard = {'odom': {r: [] for r in range(robots)}, 'scan': {r: [] for r in range(robots)},
             'contacts': []}
    for robot in range(robots):
        user.create_subscription(Odometry, f'/robot_{robot}/odom',
                                 lambda m, r=robot: heard['odom'][r].append(m), DRIVE_QOS)
        user.create_subscription(LaserScan, f'/robot_{robot}/scan',
                                 lambda m, r=robot: heard['scan'][r].append(m), SCAN_QOS)
    user.create_subscription(SimulatorContacts, '/irsim/contacts', heard['contacts'].append,
                             LATCHED_QOS)
    return heard


def beam(scan, angle):
    """Return the range of the beam of ``scan`` nearest ``angle`` [rad], and its angle."""
    index = round((angle - scan.angle_min) / scan.angle_increment)
    return scan.ranges[index], scan.angle_min + index * scan.angle_increment


def drive(user, executor, heard, robot, commands):
    """Run step 1 with ``robot`` alone: send ``commands`` then a stop, each on fresh odometry."""
    from swarm_route_msgs.msg import SwarmStatus
    from swarm_route_util.interfaces import DRIVE_QOS, LATCHED_QOS

    status = user.create_publisher(SwarmStatus, '/swarm/status', LATCHED_QOS)
    command = user.create_publisher(TwistStamped, f'/robot_{robot}/cmd_vel', DRIVE_QOS)
    spin_until(executor, lambda: command.get_subscription_count() > 0, what='cmd_vel matched')
    status.publish(SwarmStatus(phase=SwarmStatus.PHASE_RUNNING, iteration=1,
                               active_robots=[robot]))
    for tick, (linear, angular) in enumerate(commands + [(0.0, 0.0)], start=1):
        message = TwistStamped()
        message.twist.linear.x, message.twist.angular.z = linear, angular
        command.publish(message)
        if tick <= len(commands):
            spin_until(executor, lambda tick=tick: any(
                m.header.stamp.nanosec == tick * 100_000_000 for m in heard['odom'][robot]),
                what=f'odometry of tick {tick}')


def test_a_robot_commanded_on_cmd_vel_moves_in_odom_and_its_scans_see_the_world(
        ros_context, tmp_path):
    node, user, executor = bridge(ros_context, tmp_path, [(1.0, 1.5), (1.0, 4.0)])
    heard = listen(user, 2)
    try:
        spin_until(executor, lambda: heard['scan'][0] and heard['scan'][1],
                   what='the scans at the start')
        first = heard['scan'][0][0]
        assert first.header.frame_id == 'robot_0/base_link' and first.header.stamp.sec == 0
        assert len(first.ranges) == 360 and first.range_max == 3.0
        # LaserScan holds float32: exact to some 1e-7 relative.
        # A full circle as the core's ray-caster spreads it: 1 degree apart from -pi (IR-SIM
        # casts 361 beams, its last at +pi, the first again, is left out).
        step = 2.0 * math.pi / 360
        assert (first.angle_min, first.angle_max) == pytest.approx((-math.pi, math.pi - step),
                                                                   abs=1e-6)
        assert first.angle_increment == pytest.approx(step, abs=1e-7)
        # Ahead (+x): the rectangle's face x = 3, 2 units off; up (+y): robot 1's disc;
        # behind: nothing within 3 units (REP 117: +inf).
        ahead, angle = beam(first, 0.0)
        assert ahead == pytest.approx(2.0 / math.cos(angle), abs=1e-5)
        assert beam(first, 0.5 * math.pi)[0] == pytest.approx(2.5 - RADIUS, abs=2e-3)
        assert beam(first, -math.pi)[0] == math.inf
        drive(user, executor, heard, 0, [(0.3, 0.0)] * 5)
        spin_until(executor, lambda: len(heard['scan'][0]) > 1, what='the scan at rest')
        odom = heard['odom'][0][-1]
        assert odom.header.frame_id == 'world'
        assert odom.pose.pose.position.x == pytest.approx(1.0 + 5 * 0.3 * 0.1, abs=1e-12)
        assert odom.pose.pose.position.y == 1.5
        rest = heard['scan'][0][-1]
        assert rest.header.stamp.nanosec == 500_000_000   # where tick 5 left the base
        ahead, angle = beam(rest, 0.0)
        assert ahead == pytest.approx((3.0 - 1.15) / math.cos(angle), abs=1e-5)
        # Robot 1 stood still, and scanned only at the start.
        assert len(heard['scan'][1]) == 1
        spin_until(executor, lambda: heard['contacts'] and heard['contacts'][-1].ticks == 5,
                   timeout=5.0, what='the contacts of 5 ticks')
        assert heard['contacts'][-1].robot_obstacle == heard['contacts'][-1].robot_robot == 0
    finally:
        node.destroy_node()
        user.destroy_node()
        executor.shutdown()


def test_irsims_contacts_are_counted_per_sample(ros_context, tmp_path):
    # Robot 1 overlaps robot 0 (0.25 apart, two radii 0.3); robot 0 drives towards the
    # rectangle: its disc reaches x = 3 at tick 2 (2.86 + 0.15).
    node, user, executor = bridge(ros_context, tmp_path, [(2.8, 1.5), (2.8, 1.75)])
    heard = listen(user, 2)
    try:
        drive(user, executor, heard, 0, [(0.3, 0.0)] * 3)
        spin_until(executor, lambda: heard['contacts'] and heard['contacts'][-1].ticks == 3,
                   timeout=5.0, what='the contacts of 3 ticks')
        said = heard['contacts'][-1]
        assert (said.simulator, said.ticks, said.robot_obstacle, said.robot_robot) == (
            'irsim', 3, 2, 3)
        assert list(said.robots_in_contact) == [0, 1]
        assert node.world.tally.as_dict() == {'ticks': 3, 'robot_obstacle': 2,
                                              'robot_robot': 3, 'robots_in_contact': [0, 1]}
    finally:
        node.destroy_node()
        user.destroy_node()
        executor.shutdown()


@pytest.mark.node_log_errors(r'\[irsim\]: .*missing\.yaml: cannot read scenario file')
def test_a_missing_or_unbuildable_scenario_is_refused_in_one_line(ros_context, tmp_path):
    from swarm_route_util.parameters import ParameterError
    from swarm_route_world.irsim_node import IrsimNode

    missing = tmp_path / 'missing.yaml'
    with pytest.raises(ParameterError, match='missing.yaml'):
        IrsimNode(context=ros_context, parameter_overrides=[
            Parameter('scenario_file', value=str(missing))])
    moving = tmp_path / 'moving.yaml'
    moving.write_text(SCENARIO + 'moving_obstacles:\n'
                      '  - {min: [6.0, 6.0], max: [7.0, 7.0], velocity: [0.5, 0.0]}\n')
    with pytest.raises(ParameterError, match='moving_obstacles: the IR-SIM bridge builds '
                                             'static obstacles only'):
        IrsimNode(context=ros_context, parameter_overrides=[
            Parameter('scenario_file', value=str(moving))])
    # The executable: exit status 2 and the reason in one line.
    done = subprocess.run(
        [sys.executable, '-m', 'swarm_route_world.irsim_node', '--ros-args', '-p',
         f'scenario_file:={missing}'], capture_output=True, text=True, timeout=120)
    assert done.returncode == 2, done.stderr
    lines = [line for line in (done.stdout + done.stderr).splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].endswith(
        f'{missing}: cannot read scenario file: No such file or directory'), lines


def test_irsims_own_drawing_of_the_run_is_written_as_a_gif(tmp_path):
    import imageio.v2 as imageio
    from swarm_route_core.scenario import parse_scenario, resolve
    from swarm_route_world.irsim_world import IrsimError, IrsimWorld, lidar_settings

    resolved = resolve(parse_scenario(SCENARIO + 'base: unicycle\n'))
    limits = resolved.scenario.drive_limits
    heard = []
    with pytest.raises(IrsimError, match=r"render_file must end in \.gif \(got 'run\.png'\)"):
        IrsimWorld(resolved, limits, lidar_settings(resolved), heard.append,
                   render_file='run.png')
    gif = tmp_path / 'drawn' / 'run.gif'
    gif.parent.mkdir()
    world = IrsimWorld(resolved, limits, lidar_settings(resolved),
                       lambda level, text: heard.append((level, text)), render_file=str(gif))
    try:
        for _ in range(2):
            world.move(world.poses(), [(0.3, 0.0), (0.0, 0.5)])
            world.draw()
    finally:
        world.shutdown()
    frames = imageio.mimread(str(gif))
    assert len(frames) == 2 and frames[0].shape[2] in (3, 4)
    assert not [line for line in heard if line[0] in ('warning', 'error')], heard
    assert list(gif.parent.iterdir()) == [gif]   # IR-SIM's frames are gone with it
