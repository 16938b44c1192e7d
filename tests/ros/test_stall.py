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

"""A coordinator whose own process stalls past the step deadline drops no robot."""

import time

import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from ros_support import spin_until
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.simulator import simulate
from swarm_route_tools.running.monitor import RunMonitor
from swarm_route_tools.running.node_specs import create_nodes, Deadlines, swarm_nodes
from swarm_route_tools.running.run_log import broadcast_check_for

pytestmark = pytest.mark.ros

STEP_DEADLINE_S = 1.0


def test_a_stall_of_the_whole_process_drops_no_robot(ros_context):
    # On a host loaded far beyond its cores, a one-process swarm was seen to lose every robot
    # at once: its executor ran the deadline check before the broadcasts queued during the
    # stall. Here the stall is made on purpose: nobody spins for 2.5 step deadlines.
    resolved = resolve(Scenario(robots=4, seed=1, max_iterations=120))
    nodes = create_nodes(swarm_nodes(resolved, '', Deadlines(30.0, STEP_DEADLINE_S),
                                     observers=1), ros_context)
    monitor = RunMonitor(4, check=broadcast_check_for(resolved), context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    try:
        for node in nodes + [monitor]:
            executor.add_node(node)
        spin_until(executor, lambda: any(k >= 5 for k, _ in monitor.statuses), timeout=60.0,
                   what='iteration 5')
        assert not monitor.finished
        time.sleep(2.5 * STEP_DEADLINE_S)
        spin_until(executor, lambda: monitor.finished, timeout=90.0, what='the run')
    finally:
        executor.shutdown()
        for node in nodes + [monitor]:
            node.destroy_node()
    record = monitor.record(resolved, 0.0)
    assert record.lost == {}
    assert record.routes == simulate(resolved).routes


def test_the_swarm_waits_for_a_status_reader_its_writer_has_not_matched(ros_context):
    # The graph can show a reader before the coordinator's writer has matched it; a status
    # published in between reaches that reader only as the latched latest one (a recording
    # lost the WAITING status of iteration 0 on a loaded host). A reader that the writer can
    # never match (it asks for a deadline the writer does not offer) is in the graph for good:
    # counted as the observer, it would let the run begin unheard.
    from rclpy.duration import Duration
    from rclpy.qos import QoSProfile
    from swarm_route_msgs.msg import SwarmStatus
    from swarm_route_util.interfaces import LATCHED_QOS, STATUS_TOPIC

    resolved = resolve(Scenario(robots=1, seed=1, max_iterations=20))
    nodes = create_nodes(swarm_nodes(resolved, '', observers=1), ros_context)
    coordinator = next(node for node in nodes if node.get_name() == 'coordinator')
    executor = SingleThreadedExecutor(context=ros_context)
    unmatched = QoSProfile(depth=1, reliability=LATCHED_QOS.reliability,
                           durability=LATCHED_QOS.durability, deadline=Duration(seconds=1))
    stranger = Node('stranger', context=ros_context)
    stranger.create_subscription(SwarmStatus, STATUS_TOPIC, lambda _: None, unmatched)
    nodes.append(stranger)
    try:
        for node in nodes:
            executor.add_node(node)
        spin_until(executor, lambda: len(coordinator.get_subscriptions_info_by_topic(
            STATUS_TOPIC)) == 3, what='the readers of robot 0, the world and the stranger')
        end = time.monotonic() + 3.0
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.05)
        assert coordinator.phase == SwarmStatus.PHASE_WAITING and coordinator.iteration == 0
        # A reader the writer matches: the run begins, and this observer, matched last, hears
        # every status from the WAITING on (said again, live, before the swarm leaves it: its
        # latched copy was replaced by RUNNING before it reached this reader).
        monitor = RunMonitor(1, check=broadcast_check_for(resolved), context=ros_context)
        nodes.append(monitor)
        executor.add_node(monitor)
        spin_until(executor, lambda: monitor.finished, timeout=60.0, what='the run')
        assert monitor.statuses[0] == (0, SwarmStatus.PHASE_WAITING)
        running = [k for k, phase in monitor.statuses if phase == SwarmStatus.PHASE_RUNNING]
        assert running == list(range(1, len(running) + 1)) and running
    finally:
        executor.shutdown()
        for node in nodes:
            node.destroy_node()
    assert monitor.record(resolved, 0.0).routes == simulate(resolved).routes
