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
Robots that see through the nodes: LaserScan in, estimates out, the headless routes to the bit.

In our simulation the world (ideal bases) or the stand-in (driven ones) casts every robot's
scan once the swarm has come to rest; a run equals ``simulate --sensing scan``, routes,
ticks and belief. A robot's scan that is in another frame, malformed, stale or missing is a
fault naming the topic.
"""

import json
import math
import pathlib
import re
import subprocess
import sys

from geometry_msgs.msg import Point
import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import qos_profile_sensor_data
from ros_support import spin_until
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Header
from swarm_route_msgs.msg import Fault, RobotState, SwarmStatus
from swarm_route_robot.robot_node import RobotNode
from swarm_route_util.interfaces import (BROADCAST_QOS, BROADCAST_TOPIC, FAULT_QOS, FAULT_TOPIC,
                                         LATCHED_QOS, STATUS_TOPIC)
from swarm_route_world.scan_source import rested_iteration

pytestmark = pytest.mark.ros

CLI = [sys.executable, '-m', 'swarm_route_tools.cli']
TIMEOUT = 300.0   # [s]

# A noisy laser that drops beams: the streams must line up node for node.
NOISY = """\
sensing: scan
sensor: {beams: 180, noise_sigma: 0.02, dropout: 0.05}
"""


def test_the_scans_of_a_rest_are_taken_once_on_its_running_status():
    def status(phase, iteration):
        return SwarmStatus(phase=phase, iteration=iteration)
    running = SwarmStatus.PHASE_RUNNING
    assert rested_iteration(status(running, 1), -1) == 0          # the start, before step 1
    assert rested_iteration(status(running, 8), 6) == 7
    assert rested_iteration(status(running, 8), 7) is None        # the same status again
    assert rested_iteration(status(running, 7), 7) is None        # a late, older one
    for phase in (SwarmStatus.PHASE_IDLE, SwarmStatus.PHASE_COMPLETE, SwarmStatus.PHASE_FAILED):
        assert rested_iteration(status(phase, 9), 7) is None


def cli(*args, cwd):
    return subprocess.run(CLI + list(args), capture_output=True, text=True, timeout=TIMEOUT,
                          cwd=cwd)


def equal_runs(tmp_path, *options, run=()):
    ros_json, headless_json = tmp_path / 'ros.json', tmp_path / 'headless.json'
    done = cli('run', *options, *run, '--json', str(ros_json), cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    assert cli('simulate', *options, '--json', str(headless_json), cwd=tmp_path).returncode == 0
    a, b = json.loads(ros_json.read_text()), json.loads(headless_json.read_text())
    assert a['complete'] and a['iterations'] == b['iterations']
    for ra, rb in zip(a['robots'], b['robots'], strict=True):
        assert ra['route'] == rb['route']
        assert ra.get('trajectory') == rb.get('trajectory')
        assert ra['believed'] == rb['believed']
    assert a['believed'] == b['believed'] and a['believed']
    assert a['violations'] == b['violations']
    return a


def test_a_noisy_scan_run_through_the_nodes_equals_headless(ros_domain_id, tmp_path):
    path = tmp_path / 'noisy.yaml'
    path.write_text(NOISY)
    result = equal_runs(tmp_path, '--scenario', str(path), '--profile', 'safe', '--seed', '4')
    assert result['violations']['inside_obstacle'] == 0
    assert result['violations']['segment_crossings'] == 0


def test_stand_in_bases_with_scans_equal_headless_tick_for_tick(ros_domain_id, tmp_path):
    equal_runs(tmp_path, '--sensing', 'scan', '--base', 'unicycle', '--profile', 'safe',
               '--robots', '4', '--seed', '2', run=['--single-process'])


def test_scans_among_moving_obstacles_through_the_nodes_equal_headless(
        ros_domain_id, tmp_path):
    # The robots track what moves: sightings of their own making, broadcast and relayed.
    world = pathlib.Path(__file__).resolve().parents[2] / 'scenarios' / 'hard' / 'moving.yaml'
    result = equal_runs(tmp_path, '--scenario', str(world), '--sensing', 'scan', '--profile',
                        'safe', '--robots', '4', '--seed', '1')
    v = result['violations']
    assert v['inside_obstacle'] == v['segment_crossings'] == v['moving_contacts'] == 0


class Swarm(Node):
    """Plays the coordinator and the laser for one robot: statuses and scans in, faults out."""

    def __init__(self, context):
        super().__init__('fake_swarm', context=context)
        self.status_pub = self.create_publisher(SwarmStatus, STATUS_TOPIC, LATCHED_QOS)
        self.scan_pub = self.create_publisher(LaserScan, '/robot_0/scan',
                                              qos_profile_sensor_data)
        self.faults, self.states = [], []
        self.create_subscription(Fault, FAULT_TOPIC, self.faults.append, FAULT_QOS)
        self.create_subscription(RobotState, BROADCAST_TOPIC, self.states.append,
                                 BROADCAST_QOS)

    def step_one(self, state):
        self.status_pub.publish(SwarmStatus(
            phase=SwarmStatus.PHASE_RUNNING, iteration=1, active_robots=[0],
            positions_x=[state.position.x], positions_y=[state.position.y], goal=1,
            global_best=state.position, target=Point(x=18.0, y=18.0)))

    def scan(self, frame='robot_0/base_link', ago=0.0, beams=8, angle_max=None):
        stamp = self.get_clock().now().nanoseconds - int(ago * 1e9)
        msg = LaserScan(header=Header(frame_id=frame))
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp, 10 ** 9)
        msg.angle_min, msg.angle_increment = -math.pi, 2 * math.pi / beams
        msg.angle_max = (msg.angle_min + (beams - 1) * msg.angle_increment
                         if angle_max is None else angle_max)
        msg.range_min, msg.range_max = 0.0, 2.0
        msg.ranges = [math.inf] * beams
        self.scan_pub.publish(msg)


@pytest.fixture
def one_robot(ros_context):
    robot = RobotNode(context=ros_context, namespace='robot_0', parameter_overrides=[
        Parameter('sensing', value='scan'), Parameter('robot_count', value=1),
        Parameter('scan_timeout_s', value=1.0)])
    swarm = Swarm(ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(robot)
    executor.add_node(swarm)
    try:
        spin_until(executor, lambda: swarm.states, what='the initial state')
        swarm.step_one(swarm.states[0])
        spin_until(executor, lambda: robot._scan_wait is not None, what='the wait for a scan')
        yield robot, swarm, executor
    finally:
        executor.shutdown()
        robot.destroy_node()
        swarm.destroy_node()


def fault_of(swarm, executor):
    spin_until(executor, lambda: swarm.faults, what='a fault')
    return swarm.faults[0].reason


@pytest.mark.node_log_errors(r"robot 0: /robot_0/scan: a scan in frame 'laser'")
def test_a_scan_in_another_frame_is_a_fault_naming_the_topic(one_robot):
    robot, swarm, executor = one_robot
    swarm.scan(frame='laser')
    assert fault_of(swarm, executor).startswith(
        "/robot_0/scan: a scan in frame 'laser', not 'robot_0/base_link'")


@pytest.mark.node_log_errors(r'robot 0: /robot_0/scan: 8 beams from angle_min')
def test_a_malformed_scan_is_a_fault_naming_the_topic(one_robot):
    robot, swarm, executor = one_robot
    swarm.scan(angle_max=1.0)
    assert fault_of(swarm, executor).startswith('/robot_0/scan: 8 beams from angle_min')


@pytest.mark.node_log_errors(r'robot 0: stale scans on /robot_0/scan')
def test_a_stale_scan_is_a_fault_naming_the_topic(one_robot):
    robot, swarm, executor = one_robot
    swarm.scan(ago=30.0)
    reason = fault_of(swarm, executor)
    stale = re.match(r'stale scans on /robot_0/scan: the newest is stamped ([\d.]+) s before '
                     r'the pose of iteration 0 \(none newer within 1 s\)$', reason)
    assert stale and 29.0 < float(stale[1]) <= 30.0, reason


@pytest.mark.node_log_errors(r'robot 0: no scan on /robot_0/scan within 1 s')
def test_a_silent_scan_topic_is_a_fault_within_the_scan_timeout(one_robot):
    robot, swarm, executor = one_robot
    assert fault_of(swarm, executor).startswith(
        'no scan on /robot_0/scan within 1 s at iteration 0')


def test_a_scan_taken_where_the_robot_rests_is_perceived_and_the_robot_steps(one_robot):
    robot, swarm, executor = one_robot
    swarm.scan()
    spin_until(executor, lambda: any(s.iteration == 1 for s in swarm.states),
               what='the broadcast of step 1')
    assert not swarm.faults and robot._perceived == 0


def test_the_launcher_gives_every_node_what_it_needs_to_see():
    from swarm_route_core.scenario import resolve, Scenario
    from swarm_route_tools.running.node_specs import Driving, swarm_nodes
    from swarm_route_util.parameters import ParameterError
    s = Scenario(sensing='scan', base='unicycle', robots=3).with_profile('safe')
    nodes = {n.label: n.parameters for n in swarm_nodes(resolve(s), '')}
    assert nodes['world']['sensing'] == 'scan' and nodes['world']['peer_radius'] == 0.15
    assert not nodes['world']['cast_scans']                     # the stand-in casts them
    assert nodes['bases']['cast_scans'] and nodes['bases']['peer_radius'] == 0.15
    assert nodes['robot_0']['sensing'] == 'scan' and nodes['robot_0']['scan_qos'] == 'reliable'
    assert nodes['robot_0']['scan_peer_radius'] == -1.0          # the stand-in's discs: 0.15
    specs = swarm_nodes(resolve(s), '', driving=Driving(sim='irsim'))
    irsim = {n.label: n.parameters for n in specs}
    assert irsim['irsim']['publish_scans'] and irsim['irsim']['scan_when'] == 'swarm'
    assert irsim['robot_0']['scan_peer_radius'] == s.planning_radius   # IR-SIM's discs
    with pytest.raises(ParameterError, match='sensing: scan on driven bases runs in lock-step'):
        swarm_nodes(resolve(s), '', driving=Driving(real_time_factor=2.0))


@pytest.mark.parametrize('text, cast, casts', [
    ('sensing: scan\n', True, True), ('sensing: scan\n', False, False),
    ('sensing: scan\nbase: unicycle\n', True, False), ('sensing: corners\n', True, False)])
def test_the_world_plays_the_lidars_of_ideal_bases_only(ros_context, tmp_path, text, cast,
                                                        casts):
    # Two sensors on one scan topic would race: a driven base's come from its simulator.
    from swarm_route_world.world_node import WorldNode
    path = tmp_path / 'world.yaml'
    path.write_text(text)
    world = WorldNode(context=ros_context, parameter_overrides=[
        Parameter('scenario_file', value=str(path)), Parameter('cast_scans', value=cast)])
    try:
        assert (world.scans is not None) == casts
        publishers = world.get_publisher_names_and_types_by_node('world', '/')
        assert any(name == '/robot_0/scan' for name, _ in publishers) == casts
    finally:
        world.destroy_node()


def test_a_serving_swarm_that_sees_runs_goals_and_episodes_as_headless(ros_domain_id,
                                                                       tmp_path):
    from swarm_route_core.scenario import resolve, Scenario
    from swarm_route_core.simulator import simulate, simulate_goals
    from swarm_route_tools.running.navigator import ResetRefused, SwarmNavigator
    from test_serve_command import goto, serving
    targets = [(18.0, 18.0), (3.0, 17.0)]
    scenario = Scenario(robots=3, seed=4, sensing='scan').with_profile('safe')
    _, outcomes = simulate_goals(resolve(scenario), [(t, 500) for t in targets])
    # A new episode forgets the belief and draws fresh sensor streams: the run of a swarm
    # started for seed 5. Its sensors stay as they were started (the robots perceive with
    # that noise): another noise is refused.
    episode = scenario.with_overrides(seed=5)
    fresh = simulate(resolve(episode))
    with serving('--sensing', 'scan', '--profile', 'safe', '--robots', '3', '--seed', '4',
                 '--single-process', cwd=tmp_path) as (_, lines):
        lines.wait_for('IDLE at iteration 0', 90.0)
        for (x, y), expected in zip(targets, outcomes):
            done = goto(str(x), str(y))
            assert done.returncode == 0, done.stdout + done.stderr
            assert done.stdout.startswith(f'COMPLETE after {expected.iterations} iterations'), (
                done.stdout)
        with SwarmNavigator(ros_domain_id) as swarm:
            swarm.wait_until_ready(30.0)
            with pytest.raises(ResetRefused, match='one swarm senses one way'):
                swarm.reset(scenario=Scenario(robots=3, seed=5).with_profile('safe'))
            with pytest.raises(ResetRefused, match='sensor.noise_sigma 0.02 .ours 0.'):
                swarm.reset(scenario=episode.with_overrides(sensor_noise_sigma=0.02))
            swarm.reset(scenario=episode)
            swarm.go_to(*episode.target)
            while not swarm.is_task_complete():
                pass
            result = swarm.get_result()
            assert (result.iterations, result.robots_arrived) == (fresh.iterations, 3)
