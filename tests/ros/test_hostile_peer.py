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

"""A hostile peer on the swarm's domain: every kind of forged broadcast, the run unchanged."""

import math

import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from ros_support import point, spin_until
from swarm_route_core.judge import broadcast_check as bc
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.simulator import simulate
from swarm_route_msgs.msg import Obstacle, RobotState
from swarm_route_tools.running.monitor import RunMonitor
from swarm_route_tools.running.node_specs import create_nodes, swarm_nodes
from swarm_route_tools.running.run_log import broadcast_check_for
from swarm_route_util.interfaces import BROADCAST_QOS, BROADCAST_TOPIC

pytestmark = pytest.mark.ros

VICTIM = 1          # the robot whose states are forged
AT = 3              # forged right after its genuine iteration AT is heard
TARGET = (18.0, 18.0)


def copy(msg, **changes):
    """Return a copy of a RobotState with some fields replaced."""
    forged = RobotState()
    for name in msg.get_fields_and_field_types():
        setattr(forged, name, getattr(msg, name))
    for name, value in changes.items():
        setattr(forged, name, value)
    return forged


def square(obstacle_id, x, y, size=1.0):
    return Obstacle(id=obstacle_id, corners=[point(x, y), point(x + size, y),
                                             point(x + size, y + size), point(x, y + size)])


class HostileNode(Node):
    """Publishes one forged broadcast of each kind, all in the victim's name but one."""

    def __init__(self, **kwargs):
        super().__init__('hostile', **kwargs)
        self.publisher = self.create_publisher(RobotState, BROADCAST_TOPIC, BROADCAST_QOS)
        self.create_subscription(RobotState, BROADCAST_TOPIC, self.genuine_callback,
                                 BROADCAST_QOS)
        self.sent = set()
        self.forged = []
        self.obstacles = {}
        self.previous = None
        # Before anyone else: an initial state of robot 2 that is not at its start.
        start = (0.5, 0.5)
        self.publish(RobotState(
            robot_id=2, iteration=0, position=point(*start), personal_best=point(*start),
            fitness=math.dist(start, TARGET), personal_best_fitness=math.dist(start, TARGET)))
        self.sent.add(bc.BAD_START)

    def publish(self, forged):
        self.forged.append(forged)
        self.publisher.publish(forged)

    def genuine_callback(self, msg):
        if msg.robot_id >= 4 or msg in self.forged:   # it hears its own forgeries too
            return
        if (self.obstacles and bc.OBSTACLE_CONFLICT not in self.sent
                and self.previous is not None):
            # An old state again, carrying an obstacle everyone knows, with other corners.
            known = next(iter(self.obstacles.values()))
            wrong = square(known.id, known.corners[0].x + 0.25, known.corners[0].y)
            self.publish(copy(self.previous, discovered_obstacles=[wrong]))
            self.sent.add(bc.OBSTACLE_CONFLICT)
        for obstacle in msg.discovered_obstacles:
            self.obstacles.setdefault(obstacle.id, obstacle)
        if msg.robot_id == VICTIM:
            self.previous = msg
        if msg.robot_id != VICTIM or msg.iteration != AT or bc.TOO_FAST in self.sent:
            return
        g = msg
        here = (g.position.x, g.position.y)
        step = (here[0] + 0.5, here[1])
        nxt = AT + 1
        pb_far = (here[0] + 0.3, here[1])
        forgeries = {
            bc.NOT_FINITE: copy(g, iteration=nxt, position=point(math.nan, 1.0)),
            bc.BAD_AVOIDANCE: copy(g, iteration=nxt, avoidance=7),
            bc.UNKNOWN_ROBOT: copy(g, robot_id=99),
            bc.OUTSIDE_WORLD: copy(g, iteration=nxt, position=point(25.0, 1.0)),
            bc.NOT_RECTANGLE: copy(g, iteration=nxt, discovered_obstacles=[Obstacle(
                id=50, corners=[point(1, 1), point(2, 1), point(2, 2), point(1.5, 2)])]),
            bc.FITNESS_MISMATCH: copy(g, iteration=nxt, fitness=0.0, avoidance=0),
            bc.DUPLICATE: copy(g, velocity=copy(g).velocity.__class__(x=0.0, y=0.0, z=0.0)),
            bc.OUT_OF_SEQUENCE: copy(g, iteration=AT + 5),
            # The spoofed global best: at the target, fitness 0, without travelling there.
            bc.TOO_FAST: copy(g, iteration=nxt, position=point(*TARGET), fitness=0.0,
                              personal_best=point(*TARGET), personal_best_fitness=0.0,
                              avoidance=0, reached=True),
            bc.BAD_DRIFT: copy(g, iteration=nxt, position=point(*step), avoidance=1,
                               fitness=math.dist(step, TARGET)),
            bc.BAD_BLOCKED: copy(g, iteration=nxt, position=point(*step), avoidance=2,
                                 fitness=math.dist(step, TARGET)),
            bc.PERSONAL_BEST_NOT_VISITED: copy(
                g, iteration=nxt, avoidance=0, personal_best=point(*pb_far),
                personal_best_fitness=math.dist(pb_far, TARGET)),
        }
        for reason, forged in forgeries.items():
            self.publish(forged)
            self.sent.add(reason)


def run(ros_context, hostile):
    resolved = resolve(Scenario(robots=4, seed=1, max_iterations=120))
    nodes = create_nodes(swarm_nodes(resolved, '', observers=1), ros_context)
    extra = [HostileNode(context=ros_context)] if hostile else []
    monitor = RunMonitor(4, check=broadcast_check_for(resolved), context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    try:
        for node in extra + nodes + [monitor]:
            executor.add_node(node)
        spin_until(executor, lambda: monitor.finished, timeout=90.0, what='the run')
        return resolved, nodes, extra, monitor
    finally:
        executor.shutdown()
        for node in extra + nodes + [monitor]:
            node.destroy_node()


def test_forged_broadcasts_are_refused_and_change_nothing(ros_context):
    resolved, nodes, (hostile,), monitor = run(ros_context, hostile=True)
    record = monitor.record(resolved, 0.0)
    headless = simulate(resolved)
    assert record.complete == headless.complete
    assert record.iterations == headless.iterations
    assert record.routes == headless.routes
    assert record.lost == {}
    assert hostile.sent == set(bc.REASONS)
    coordinator, robots = nodes[1], nodes[2:]
    for name, judge in [('coordinator', coordinator), ('monitor', monitor)]:
        assert set(judge.refused.counts) == set(bc.REASONS), (name, judge.refused.counts)
        assert all(judge.refused.counts[r] >= 1 for r in bc.REASONS)
        assert judge.refused.counts[bc.TOO_FAST] >= 1   # the spoofed global best
    # Robots hear the swarm only through the coordinator's status: nothing forged reaches
    # them, and none gave up.
    for robot in robots:
        assert BROADCAST_TOPIC not in {sub.topic_name for sub in robot.subscriptions}
        assert not robot.failure
    # The spoof never became the global best: no status named a fitness of 0 before the end.
    assert min(state.fitness for state in coordinator.states.values()) > 0.0
