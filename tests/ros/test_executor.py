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


"""The swarm's executor: timers, subscriptions and async service calls all work on it."""

import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from ros_support import spin_until
from swarm_route_msgs.srv import Sense
from swarm_route_tools.benchmarks.pingpong import measure_rtt
from swarm_route_util.node_main import create_executor, executor_kind, EXECUTOR_VARIABLE


@pytest.mark.parametrize('kind', ['events', 'single'])
def test_timer_and_async_service_call_with_done_callback(ros_context, monkeypatch, kind):
    monkeypatch.setenv(EXECUTOR_VARIABLE, kind)
    executor = create_executor(ros_context)
    assert isinstance(executor, SingleThreadedExecutor) == (kind == 'single')
    server = Node('server', context=ros_context)
    client_node = Node('client', context=ros_context)
    answers, ticks = [], []

    def serve(request, response):
        response.error_msg = f'robot {request.robot_id}'
        return response

    server.create_service(Sense, '/executor_test/sense', serve)
    client = client_node.create_client(Sense, '/executor_test/sense')
    client_node.create_timer(0.1, lambda: ticks.append(1))
    try:
        executor.add_node(server)
        executor.add_node(client_node)
        spin_until(executor, client.service_is_ready, what='the service')
        future = client.call_async(Sense.Request(robot_id=7))
        future.add_done_callback(lambda done: answers.append(done.result().error_msg))
        spin_until(executor, lambda: answers and len(ticks) >= 3,
                   what='the answer and three timer ticks')
        assert answers == ['robot 7']
    finally:
        executor.shutdown()
        server.destroy_node()
        client_node.destroy_node()


def test_the_default_executor_is_events_and_a_bad_choice_is_refused(monkeypatch):
    monkeypatch.delenv(EXECUTOR_VARIABLE, raising=False)
    assert executor_kind() == 'events'
    monkeypatch.setenv(EXECUTOR_VARIABLE, 'fast')
    with pytest.raises(ValueError, match=r'must be one of events, single \(got .fast.\)'):
        executor_kind()


def test_ping_pong_in_one_process_measures_a_round_trip(ros_domain_id):
    result = measure_rtt(rounds=50, across_processes=False, domain_id=ros_domain_id,
                         warmup=5)
    assert result['rounds'] == 50
    assert 0.0 < result['rtt_s'] < 1.0
