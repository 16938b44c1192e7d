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

"""Sense.srv request and response between two nodes over real DDS."""

import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from ros_support import message_to_dict, point, spin_until, square_obstacle, TIMEOUT
from swarm_route_msgs.srv import Sense

pytestmark = pytest.mark.ros

SERVICE = '/world/sense'
OBSTACLES = [square_obstacle(1, 4.0, 4.0, 2.0), square_obstacle(4, 5.5, 7.0, 2.0)]


def sense_callback(request, response):
    """Answer robot 3 with OBSTACLES and report any other robot as unknown."""
    if request.robot_id != 3:
        response.error_code = Sense.Response.ERROR_UNKNOWN_ROBOT
        response.error_msg = f'no robot {request.robot_id}'
        return response
    response.error_code = Sense.Response.ERROR_NONE
    response.obstacles = OBSTACLES
    return response


@pytest.fixture
def sense_pair(ros_context):
    """Yield (executor, client) with a Sense server on another node of the same executor."""
    server_node = client_node = None
    executor = SingleThreadedExecutor(context=ros_context)
    try:
        server_node = Node('world', context=ros_context)
        client_node = Node('robot', namespace='robot_3', context=ros_context)
        server_node.create_service(Sense, SERVICE, sense_callback)
        client = client_node.create_client(Sense, SERVICE)
        executor.add_node(server_node)
        executor.add_node(client_node)
        spin_until(executor, client.service_is_ready, what='the Sense service')
        yield executor, client
    finally:
        executor.shutdown()
        for node in (server_node, client_node):
            if node is not None:
                node.destroy_node()


def call(executor, client, request):
    """Call the service asynchronously and spin until the response arrives."""
    future = client.call_async(request)
    spin_until(executor, future.done, timeout=TIMEOUT, what='the Sense response')
    return future.result()


def test_sense_returns_obstacles(sense_pair):
    executor, client = sense_pair
    response = call(executor, client, Sense.Request(
        robot_id=3, iteration=5, position=point(5.0, 6.0)))
    assert response.error_code == Sense.Response.ERROR_NONE
    assert response.error_msg == ''
    assert [message_to_dict(o) for o in response.obstacles] == \
        [message_to_dict(o) for o in OBSTACLES]


def test_sense_reports_errors_in_band(sense_pair):
    executor, client = sense_pair
    response = call(executor, client, Sense.Request(robot_id=99, position=point(1.0, 1.0)))
    assert response.error_code == Sense.Response.ERROR_UNKNOWN_ROBOT
    assert response.error_msg == 'no robot 99'
    assert len(response.obstacles) == 0
