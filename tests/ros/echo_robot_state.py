#!/usr/bin/env python3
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
Receive one RobotState on a topic and print it as JSON; run as a separate process.

Usage: echo_robot_state.py TOPIC TIMEOUT_S. Prints READY once a publisher is matched, then the
first message as one JSON line, and exits 0; exits 2 when TIMEOUT_S passes first. The domain
comes from ROS_DOMAIN_ID, set by the parent test.
"""

import json
import os
import sys
import time

import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from ros_support import message_to_dict, TEST_QOS
from swarm_route_msgs.msg import RobotState


def main():
    topic, timeout = sys.argv[1], float(sys.argv[2])
    deadline = time.monotonic() + timeout
    context = Context()
    rclpy.init(context=context, domain_id=int(os.environ['ROS_DOMAIN_ID']))
    node = None
    try:
        node = Node('echo_robot_state', context=context)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        received = []
        subscription = node.create_subscription(RobotState, topic, received.append, TEST_QOS)
        ready = False
        while not received:
            if time.monotonic() > deadline:
                print(f'no RobotState on {topic} within {timeout} s', file=sys.stderr)
                return 2
            if not ready and subscription.get_publisher_count() > 0:
                print('READY', flush=True)
                ready = True
            executor.spin_once(timeout_sec=0.05)
        print(json.dumps(message_to_dict(received[0])), flush=True)
        return 0
    finally:
        if node is not None:
            node.destroy_node()
        context.try_shutdown()


if __name__ == '__main__':
    sys.exit(main())
