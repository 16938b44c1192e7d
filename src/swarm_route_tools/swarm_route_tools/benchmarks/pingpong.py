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
The middleware's own floor: a bare rclpy publish/subscribe ping-pong.

One node publishes a ``RobotState`` on a ping topic, another answers each with the same
message on a pong topic, both with the swarm's broadcast QoS and on the swarm's executor
(:func:`node_main.create_executor`). Either both nodes share one executor in this process,
or the answering node runs in a child process (``python3 -m
swarm_route_tools.benchmarks.pingpong --pong``). The round-trip time is two deliveries: one hop
each way.
"""

import argparse
import os
import subprocess
import sys
import time
from typing import Dict, Optional

import rclpy
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from swarm_route_msgs.msg import RobotState
from swarm_route_util.interfaces import BROADCAST_QOS
from swarm_route_util.node_main import create_executor

PING_TOPIC = '/bench/ping'
PONG_TOPIC = '/bench/pong'
DISCOVERY_TIMEOUT_S = 30.0


class PongNode(Node):
    """Answer every ping with the same message."""

    def __init__(self, **kwargs):
        """Create the answering publisher and the ping subscription."""
        super().__init__('pong', **kwargs)
        self._publisher = self.create_publisher(RobotState, PONG_TOPIC, BROADCAST_QOS)
        self.create_subscription(RobotState, PING_TOPIC, self.ping_callback, BROADCAST_QOS)

    def ping_callback(self, msg: RobotState):
        """Send the ping straight back."""
        self._publisher.publish(msg)


class PingNode(Node):
    """Send a ping, wait for its pong, send the next one."""

    def __init__(self, **kwargs):
        """Create the ping publisher and the pong subscription."""
        super().__init__('ping', **kwargs)
        self.publisher = self.create_publisher(RobotState, PING_TOPIC, BROADCAST_QOS)
        self.subscription = self.create_subscription(RobotState, PONG_TOPIC,
                                                     self.pong_callback, BROADCAST_QOS)
        self.answered = 0
        self._msg = RobotState()

    def send(self):
        """Publish the next ping, numbered by ``iteration``."""
        self._msg.iteration = self.answered
        self.publisher.publish(self._msg)

    def pong_callback(self, msg: RobotState):
        """Count the answer and send the next ping."""
        if msg.iteration == self.answered:
            self.answered += 1
            self.send()


def _spin_until(executor, condition, timeout_s: float, what: str):
    deadline = time.monotonic() + timeout_s
    while not condition():
        if time.monotonic() > deadline:
            raise RuntimeError(f'ping-pong: {what} within {timeout_s:g} s')
        executor.spin_once(timeout_sec=0.05)


def measure_rtt(rounds: int, across_processes: bool, domain_id: int,
                warmup: int = 50) -> Dict[str, float]:
    """
    Return the median-free mean round-trip time [s] over ``rounds`` ping-pongs.

    ``across_processes`` puts the answering node in a child process on ``domain_id``.
    """
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain_id,
               signal_handler_options=SignalHandlerOptions.NO)
    executor = create_executor(context)
    child: Optional[subprocess.Popen] = None
    nodes = []
    try:
        ping = PingNode(context=context)
        nodes.append(ping)
        if across_processes:
            env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id))
            child = subprocess.Popen(
                [sys.executable, '-m', 'swarm_route_tools.benchmarks.pingpong', '--pong'],
                env=env, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL)
        else:
            nodes.append(PongNode(context=context))
        for node in nodes:
            executor.add_node(node)
        _spin_until(executor, lambda: (ping.publisher.get_subscription_count() > 0
                                       and ping.subscription.get_publisher_count() > 0),
                    DISCOVERY_TIMEOUT_S, 'the pong node was not discovered')
        # Discovery of both directions' endpoints is not yet delivery: keep pinging until
        # one answer came back.
        deadline = time.monotonic() + DISCOVERY_TIMEOUT_S
        while ping.answered == 0:
            ping.send()
            executor.spin_once(timeout_sec=0.1)
            if time.monotonic() > deadline:
                raise RuntimeError('ping-pong: no answer')
        _spin_until(executor, lambda: ping.answered >= warmup, DISCOVERY_TIMEOUT_S,
                    'warm-up did not finish')
        first, began = ping.answered, time.perf_counter()
        _spin_until(executor, lambda: ping.answered >= first + rounds, DISCOVERY_TIMEOUT_S,
                    'the rounds did not finish')
        rtt = (time.perf_counter() - began) / (ping.answered - first)
        return {'rtt_s': rtt, 'rounds': rounds}
    finally:
        if child is not None:
            child.terminate()
            try:
                child.wait(5.0)
            except subprocess.TimeoutExpired:
                child.kill()
                child.wait()
        for node in nodes:
            executor.remove_node(node)
            node.destroy_node()
        executor.shutdown()
        rclpy.try_shutdown(context=context)


def pong_main() -> int:
    """Answer pings until terminated (the child of a cross-process ping-pong)."""
    from swarm_route_util.signals import interrupt_on_sigterm
    interrupt_on_sigterm()
    rclpy.init()
    executor = create_executor()
    node = PongNode()
    executor.add_node(node)
    try:
        while rclpy.ok():
            executor.spin_once(timeout_sec=0.25)
    except KeyboardInterrupt:
        pass
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


def main(argv=None) -> int:
    """Run the answering side (``--pong``) or print one measurement."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--pong', action='store_true', help='answer pings until stopped')
    parser.add_argument('--across', action='store_true', help='answer from a child process')
    parser.add_argument('--rounds', type=int, default=1000)
    parser.add_argument('--domain', type=int, default=int(os.environ.get('ROS_DOMAIN_ID', 0)))
    args = parser.parse_args(argv)
    if args.pong:
        return pong_main()
    result = measure_rtt(args.rounds, args.across, args.domain)
    print(f'round trip {result["rtt_s"] * 1e6:.1f} us over {args.rounds} rounds')
    return 0


if __name__ == '__main__':
    sys.exit(main())
