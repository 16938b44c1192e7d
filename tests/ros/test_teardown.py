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
Every node process ends cleanly: COMPLETE, FAILED, Ctrl-C and SIGTERM.

Each test checks the exit statuses of the node processes themselves; the post-shutdown
check of ``conftest.py`` then finds no FATAL, ERROR or traceback in any of their logs.
"""

import signal
import subprocess
import sys

import pytest
from swarm_harness import SwarmProcesses
from swarm_route_coordinator.coordinator_node import EXIT_FAILED
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_msgs.msg import SwarmStatus

pytestmark = pytest.mark.ros

ROBOTS = ['robot_0', 'robot_1', 'robot_2']
# The run's own nodes exit by themselves within this of the outcome: the final status
# reaches them, then each waits at most 2 s for its last messages to be acknowledged [s].
OWN_EXIT_S = 20.0


@pytest.fixture
def swarm(ros_context, tmp_path):
    made = []

    def make(scenario):
        made.append(SwarmProcesses(ros_context, resolve(scenario), tmp_path))
        return made[-1]
    yield make
    for swarm in made:
        swarm.close()


def _stop(swarm, label, sig):
    swarm.kill(label, sig)
    swarm.wait_exit([label], 10.0)
    assert f'stopping on {sig.name}' in swarm.log(label)
    return swarm.children[label].process.returncode


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
def test_a_complete_run_ends_every_node_with_status_0(swarm, sig):
    s = swarm(Scenario(robots=3, seed=2, max_iterations=150))   # COMPLETE headless
    s.start()
    s.spin_until(lambda: s.monitor.finished, 60.0, 'the end of the run')
    assert s.monitor.final.phase == SwarmStatus.PHASE_COMPLETE
    s.wait_exit(['coordinator'] + ROBOTS, OWN_EXIT_S)
    assert [s.children[label].process.returncode for label in ['coordinator'] + ROBOTS] == [
        0, 0, 0, 0]
    for robot in ROBOTS:
        assert 'run COMPLETE at iteration' in s.log(robot)
    # The world runs until it is stopped.
    assert _stop(s, 'world', sig) == 0


def test_a_failed_run_ends_the_coordinator_with_status_1_and_the_robots_with_0(swarm):
    s = swarm(Scenario(robots=3, seed=4, max_iterations=5))   # not complete in 5 steps
    s.start()
    s.spin_until(lambda: s.monitor.finished, 60.0, 'the end of the run')
    assert s.monitor.final.phase == SwarmStatus.PHASE_FAILED
    s.wait_exit(['coordinator'] + ROBOTS, OWN_EXIT_S)
    assert s.children['coordinator'].process.returncode == EXIT_FAILED
    assert [s.children[robot].process.returncode for robot in ROBOTS] == [0, 0, 0]
    # Out of iterations is an outcome, logged as a warning, not an error.
    assert '[WARN]' in s.log('coordinator') and 'FAILED at iteration 5' in s.log('coordinator')
    assert _stop(s, 'world', signal.SIGINT) == 0


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
def test_a_stop_signal_mid_run_ends_every_node_with_status_0(swarm, sig):
    # As Ctrl-C in a terminal does: every node gets the signal at once, in the middle of
    # its callbacks and of its peers' messages.
    s = swarm(Scenario(robots=3, seed=4))   # not complete within 500 iterations
    s.start()
    s.spin_until(lambda: s.iteration() >= 5, 60.0, 'iteration 5')
    labels = ['world', 'coordinator'] + ROBOTS
    for label in labels:
        s.kill(label, sig)
    s.wait_exit(labels, 10.0)
    for label in labels:
        assert s.children[label].process.returncode == 0, s.log(label)
        assert f'stopping on {sig.name}' in s.log(label)


def test_a_finished_node_waits_for_the_reader_of_a_message_that_must_be_heard(ros_context):
    # A writer with no reader counts as acknowledged at once: a refused robot exited before
    # the coordinator had matched its fault writer (under load), and the fault was lost.
    # Here the reader comes half a second after the node has finished.
    import threading
    import time

    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from ros_support import spin_until
    from swarm_route_msgs.msg import Fault
    from swarm_route_util.interfaces import every_message, FAULT_QOS, FAULT_TOPIC
    from swarm_route_util.node_main import flush
    from swarm_route_util.signals import DeferredInterrupt

    robot = Node('robot', context=ros_context)
    faults = robot.create_publisher(Fault, FAULT_TOPIC, FAULT_QOS)
    faults.publish(Fault(robot_id=3, reason='refused: scenario digest'))
    robot.must_reach = [faults]
    coordinator = Node('coordinator', context=ros_context)
    heard = []

    def subscribe_later():
        time.sleep(0.5)
        coordinator.create_subscription(Fault, FAULT_TOPIC, heard.append,
                                        every_message(FAULT_QOS))
    later = threading.Thread(target=subscribe_later)
    later.start()
    flush(robot, DeferredInterrupt())
    robot.destroy_node()    # the process exits: its writer, and what it kept, are gone
    later.join()
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(coordinator)
    try:
        spin_until(executor, lambda: heard, what='the fault')
    finally:
        executor.shutdown()
        coordinator.destroy_node()
    assert heard[0].robot_id == 3 and heard[0].reason == 'refused: scenario digest'


@pytest.mark.parametrize('status, code, stderr', [
    (3, 3, ''), (None, 0, ''), ('bad input', 1, 'bad input')])
def test_end_process_keeps_the_output_and_skips_the_interpreters_teardown(
        status, code, stderr):
    # Every node's main and the swarm-route command end this way once their work is done.
    script = ('import atexit, sys\n'
              'from swarm_route_util.process_end import end_process\n'
              'atexit.register(print, "teardown ran")\n'
              'sys.stdout.write("buffered, not flushed")\n'
              f'end_process({status!r})\n')
    done = subprocess.run([sys.executable, '-c', script], capture_output=True, text=True,
                          timeout=60)
    assert (done.returncode, done.stdout, done.stderr.strip()) == (
        code, 'buffered, not flushed', stderr)


def test_a_finished_node_waits_for_the_readers_the_graph_shows_and_only_those(ros_context):
    # A watch found by discovery a moment before a short run ended had not yet matched two
    # robots' broadcast writers: they exited, their kept states went with them, and the
    # watch never drew their last positions. A finished node now waits (FLUSH_TIMEOUT_S)
    # for every reader the graph shows for its topics to match and acknowledge; a reader
    # whose QoS can never match is not waited for. (This checks the rule; the moment the
    # graph shows a reader not yet matched cannot be made on purpose: test_watch beside a
    # run at load 8 is where the loss showed.)
    import time

    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    import rclpy
    from ros_support import spin_until
    from swarm_route_msgs.msg import RobotState
    from swarm_route_util.interfaces import BROADCAST_QOS, BROADCAST_TOPIC
    from swarm_route_util.node_main import flush, FLUSH_TIMEOUT_S, unmatched_readers
    from swarm_route_util.signals import DeferredInterrupt

    watch_context = rclpy.Context()
    rclpy.init(context=watch_context, domain_id=ros_context.get_domain_id())
    robot = Node('robot', context=ros_context)
    watch = Node('watch', context=watch_context)
    executor = SingleThreadedExecutor(context=watch_context)
    executor.add_node(watch)
    try:
        states = robot.create_publisher(RobotState, BROADCAST_TOPIC, BROADCAST_QOS)
        volatile = robot.create_publisher(RobotState, '/volatile_states', QoSProfile(
            depth=10, reliability=ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.VOLATILE))
        for k in range(5):
            states.publish(RobotState(robot_id=1, iteration=k))
        heard = []
        watch.create_subscription(RobotState, BROADCAST_TOPIC, heard.append, BROADCAST_QOS)
        # Transient-local readers never match a volatile writer: not waited for.
        watch.create_subscription(RobotState, '/volatile_states', lambda _: None, QoSProfile(
            depth=10, reliability=ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.TRANSIENT_LOCAL))
        spin_until(executor, lambda: len(robot.get_subscriptions_info_by_topic(
            '/volatile_states')) == 1 and robot.get_subscriptions_info_by_topic(
            BROADCAST_TOPIC), what='both readers in the graph')
        assert unmatched_readers(robot, volatile) == 0
        began = time.monotonic()
        flush(robot, DeferredInterrupt())
        assert time.monotonic() - began < FLUSH_TIMEOUT_S
        assert unmatched_readers(robot, states) == 0
        robot.destroy_node()   # the process exits: what its writer kept is gone
        spin_until(executor, lambda: len(heard) == 5, what='every state kept')
        assert [m.iteration for m in heard] == list(range(5))
    finally:
        executor.shutdown()
        watch.destroy_node()
        rclpy.try_shutdown(context=watch_context)
