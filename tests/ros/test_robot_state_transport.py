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

"""RobotState (with nested Obstacle[]) over real DDS: across processes and within one."""

import json
import os
from pathlib import Path
import queue
import subprocess
import sys
import threading
import time

import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from ros_support import message_to_dict, sample_robot_state, spin_until, TEST_QOS, TIMEOUT
from swarm_route_msgs.msg import Obstacle, RobotState

pytestmark = pytest.mark.ros

ECHO_SCRIPT = Path(__file__).with_name('echo_robot_state.py')
TOPIC = '/swarm/broadcast'


def expected_state():
    """Return the sample state as plain data, checking the conversion misses no field."""
    state = sample_robot_state()
    data = message_to_dict(state)
    assert set(data) == set(RobotState.get_fields_and_field_types())
    assert len(data['discovered_obstacles']) == 3
    assert set(data['discovered_obstacles'][0]) == set(Obstacle.get_fields_and_field_types())
    assert data['discovered_obstacles'][1]['corners'][2] == {'x': 12.5, 'y': 5.0, 'z': 0.0}
    return data


def _read_lines(stream, lines):
    for line in stream:
        lines.put(line.rstrip('\n'))
    lines.put(None)


def _next_line(lines, deadline, process):
    remaining = deadline - time.monotonic()
    if remaining <= 0:
        raise AssertionError('timed out waiting for the subprocess')
    try:
        line = lines.get(timeout=remaining)
    except queue.Empty:
        raise AssertionError('timed out waiting for the subprocess') from None
    if line is None:
        raise AssertionError(
            f'subprocess ended early (rc={process.wait()}): {process.stderr.read()}')
    return line


def test_robot_state_reaches_another_process(ros_context, ros_domain_id):
    env = dict(os.environ, ROS_DOMAIN_ID=str(ros_domain_id))
    process = subprocess.Popen(
        [sys.executable, str(ECHO_SCRIPT), TOPIC, str(TIMEOUT)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    node = None
    try:
        lines = queue.Queue()
        threading.Thread(target=_read_lines, args=(process.stdout, lines), daemon=True).start()
        node = Node('robot_state_sender', context=ros_context)
        executor = SingleThreadedExecutor(context=ros_context)
        executor.add_node(node)
        publisher = node.create_publisher(RobotState, TOPIC, TEST_QOS)
        deadline = time.monotonic() + TIMEOUT
        # Both sides must have matched before the one message goes out.
        assert _next_line(lines, deadline, process) == 'READY'
        spin_until(executor, lambda: publisher.get_subscription_count() > 0,
                   what='the subprocess to subscribe')
        publisher.publish(sample_robot_state())
        received = json.loads(_next_line(lines, deadline, process))
        assert process.wait(timeout=max(0.1, deadline - time.monotonic())) == 0
        assert received == expected_state()
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
        if node is not None:
            node.destroy_node()


def test_robot_state_between_two_nodes_on_one_executor(ros_context):
    sender = receiver = None
    executor = SingleThreadedExecutor(context=ros_context)
    try:
        sender = Node('robot_state_sender', context=ros_context)
        receiver = Node('robot_state_receiver', context=ros_context)
        executor.add_node(sender)
        executor.add_node(receiver)
        received = []
        subscription = receiver.create_subscription(
            RobotState, TOPIC, received.append, TEST_QOS)
        publisher = sender.create_publisher(RobotState, TOPIC, TEST_QOS)
        spin_until(executor, lambda: publisher.get_subscription_count() > 0
                   and subscription.get_publisher_count() > 0, what='discovery')
        publisher.publish(sample_robot_state())
        spin_until(executor, lambda: received, what='the RobotState')
        assert len(received) == 1
        assert message_to_dict(received[0]) == expected_state()
        assert received[0].avoidance == RobotState.AVOIDANCE_DRIFT
    finally:
        executor.shutdown()
        for node in (sender, receiver):
            if node is not None:
                node.destroy_node()
