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
Announce presence on a topic, drop the writer on request; run as a separate process.

Usage: presence_writer.py TOPIC. Announces (swarm_route_util.presence), prints READY, and on
the line ``drop`` from stdin destroys the presence writer while the process lives on (its
reader sees the writer unmatched, no lease lapse), prints DROPPED, and exits once stdin
closes. The domain comes from ROS_DOMAIN_ID, set by the parent test.
"""

import sys

import rclpy
from rclpy.context import Context
from rclpy.node import Node
from swarm_route_util.presence import announce_presence


def main():
    context = Context()
    rclpy.init(context=context)
    node = Node('presence_writer', context=context)
    try:
        publisher = announce_presence(node, sys.argv[1])
        print('READY', flush=True)
        for line in sys.stdin:
            if line.strip() == 'drop':
                node.destroy_publisher(publisher)
                print('DROPPED', flush=True)
    finally:
        node.destroy_node()
        context.try_shutdown()


if __name__ == '__main__':
    main()
