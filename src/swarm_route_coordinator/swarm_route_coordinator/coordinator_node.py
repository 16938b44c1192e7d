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
The coordinator node: runs the lock-step, tracks the global best, declares the outcome.

It waits (WAITING) until every expected robot has broadcast its initial state, then
publishes ``/swarm/status`` iteration 1 RUNNING with the global best. Each time it holds the
iteration ``k`` states of every active robot it checks the paper's completion criterion and
publishes iteration ``k + 1``, COMPLETE or FAILED, relaying in it the obstacles the robots
discovered at ``k`` and their positions: the status is all a robot hears of the swarm, so each
robot receives one message an iteration rather than one per peer. Every broadcast is checked
before it is believed (robots trust the coordinator, which does the checking for them). A
robot that misses the step deadline, or reports a fault on ``/swarm/faults``, is dropped from
the active set with the reason in the status and the log.
"""

import sys
from typing import Dict, List

from rclpy.node import Node
from std_msgs.msg import Header
from swarm_route_core.obstacle_map import ObstacleMap
from swarm_route_core.particle import ParticleState
from swarm_route_core.simulator import completion_reason
from swarm_route_core.swarm import global_best, has_reached, is_complete
from swarm_route_msgs.msg import Fault, Obstacle, RobotState, SwarmStatus
from swarm_route_util.broadcast_judge import BroadcastJudge
from swarm_route_util.conversions import obstacles_to_msgs, point_to_msg, split_obstacles
from swarm_route_util.interfaces import (BROADCAST_QOS, BROADCAST_TOPIC, COORDINATOR_NODE,
                                         FAULT_QOS, FAULT_TOPIC, FRAME_ID, LATCHED_QOS,
                                         STATUS_TOPIC)
from swarm_route_util.node_main import run_node
from swarm_route_util.node_parameters import (declare_method, declare_scenario_digest,
                                              declare_swarm_check)
from swarm_route_util.parameters import declare

EXIT_FAILED = 1


class CoordinatorNode(Node):
    """Drives the swarm's iterations and publishes the latched status."""

    def __init__(self, **kwargs):
        """Declare parameters, publish WAITING and listen to the swarm."""
        super().__init__(COORDINATOR_NODE, **kwargs)
        self.params = declare_method(self)
        self.judge = BroadcastJudge(self, declare_swarm_check(self, self.params))
        self.check = self.judge.check
        self.refused = self.judge.refused
        self.scenario_digest = declare_scenario_digest(self)
        self.robot_count = self.check.robot_count
        self.completion_radius = self.params.completion_radius
        self.max_iterations = declare(self, 'max_iterations', 500,
                                      'FAILED after this many steps [iterations]', 1)
        self.startup_timeout = declare(self, 'startup_timeout_s', 60.0,
                                       'FAILED if a robot sent no initial state by then [s]', 0.1)
        self.step_deadline = declare(self, 'step_deadline_s', 5.0,
                                     'drop a robot whose step takes longer [s]', 0.01)
        self.observers = declare(
            self, 'observers', 0,
            'subscribers of /swarm/status besides the robots (monitors, recorders) to wait '
            'for before the first step, so they miss nothing [-]', 0)

        self.finished = False
        self.exit_code = 0
        self.phase = SwarmStatus.PHASE_WAITING
        self.iteration = 0
        self.active: List[int] = list(range(self.robot_count))
        self.states: Dict[int, ParticleState] = {}     # the last full iteration's states
        self._pending: Dict[int, ParticleState] = {}   # states of the iteration in progress
        self._faults: Dict[int, str] = {}              # robot id -> the fault it reported
        self._notes: List[str] = []                    # drops to report with the next status
        self.known = ObstacleMap()                     # every obstacle the swarm discovered
        self._relay: List[Obstacle] = []               # discovered at k, sent in status k + 1
        self._began = self._phase_began = self.get_clock().now()
        self._status_pub = self.create_publisher(SwarmStatus, STATUS_TOPIC, LATCHED_QOS)
        self.create_subscription(RobotState, BROADCAST_TOPIC, self.broadcast_callback,
                                 BROADCAST_QOS)
        self.create_subscription(Fault, FAULT_TOPIC, self.fault_callback, FAULT_QOS)
        self.create_timer(0.1, self.deadline_callback)
        self._publish('waiting for the initial states')
        self.get_logger().info(
            f'coordinator ready: waiting for {self.robot_count} robots, at most '
            f'{self.max_iterations} iterations, step deadline {self.step_deadline:g} s')

    # ------------------------------------------------------------ input

    def broadcast_callback(self, msg: RobotState):
        """Check a broadcast; collect the states of the iteration in progress."""
        if self.finished:
            return
        if self.judge.credible(msg) is None:
            return
        if msg.robot_id not in self.active or msg.iteration != self.iteration:
            return
        self._pending[msg.robot_id] = self.check.last_state(msg.robot_id)
        if msg.discovered_obstacles:
            static, sightings = self.known.learn(
                *split_obstacles(msg.discovered_obstacles, msg.iteration))
            self._relay += obstacles_to_msgs(static, sightings)
        self._advance_if_ready()

    def fault_callback(self, msg: Fault):
        """Drop a robot that gave up, at once, with the reason it gave."""
        if self.finished or msg.robot_id not in self.active:
            return
        self._faults[msg.robot_id] = msg.reason
        self.get_logger().warning(f'robot {msg.robot_id} reported a fault: {msg.reason}')
        if self.phase == SwarmStatus.PHASE_RUNNING:
            self._drop([msg.robot_id], f'robot {msg.robot_id} gave up at iteration '
                                       f'{msg.iteration}: {msg.reason}')
        elif self.phase == SwarmStatus.PHASE_WAITING and msg.robot_id not in self._pending:
            # It stopped before its initial state: the swarm can no longer gather, and
            # waiting out the startup timeout would only risk losing the reason.
            self._finish(SwarmStatus.PHASE_FAILED, f'robot {msg.robot_id} gave up before the '
                                                   f'start: {msg.reason}')

    def deadline_callback(self):
        """Fail a swarm that never gathers; drop robots that miss the step deadline."""
        if self.finished:
            return
        waited = (self.get_clock().now() - self._phase_began).nanoseconds * 1e-9
        if self.phase == SwarmStatus.PHASE_WAITING:
            if waited > self.startup_timeout:
                missing = [r for r in self.active if r not in self._pending]
                subscribers = self._status_pub.get_subscription_count()
                self._finish(SwarmStatus.PHASE_FAILED, (
                    f'startup timeout: robots {missing} sent no initial state' if missing
                    else f'startup timeout: {subscribers} of {self.robot_count} robots and '
                         f'{self.observers} observers subscribed to {STATUS_TOPIC}')
                    + f' within {self.startup_timeout:g} s'
                    + ''.join(f'; robot {r}: {self._faults[r]}' for r in missing
                              if r in self._faults))
            else:
                self._advance_if_ready()
        elif waited > self.step_deadline:
            missing = [r for r in self.active if r not in self._pending]
            self._drop(missing, f'robots {missing} dropped at iteration {self.iteration}: no '
                                f'broadcast within the {self.step_deadline:g} s step deadline')

    # ------------------------------------------------------------ lock-step

    def _drop(self, robots: List[int], reason: str):
        self.active = [r for r in self.active if r not in robots]
        for robot in robots:
            self._pending.pop(robot, None)
        self.get_logger().warning(reason)
        if not self.active:
            self._finish(SwarmStatus.PHASE_FAILED, f'every robot was lost: {reason}')
        elif len(self._pending) == len(self.active):
            self._advance(reason)
        else:
            self._notes.append(reason)

    def _advance_if_ready(self):
        if len(self._pending) < len(self.active):
            return
        if (self.phase == SwarmStatus.PHASE_WAITING
                and self._status_pub.get_subscription_count()
                < self.robot_count + self.observers):
            return   # the deadline timer checks again
        self._advance()

    def _advance(self, note: str = ''):
        """Close iteration ``k``: complete, fail, or start ``k + 1``."""
        notes = self._notes + ([note] if note and note not in self._notes else [])
        self._notes = []
        self.states = dict(self._pending)
        self._pending = {}
        states = [self.states[r] for r in self.active]
        prefix = ''.join(f'{n}; ' for n in notes)
        if is_complete(states, self.completion_radius):
            self._finish(SwarmStatus.PHASE_COMPLETE, prefix + completion_reason(
                True, self.iteration, self.max_iterations))
        elif self.iteration >= self.max_iterations:
            self._finish(SwarmStatus.PHASE_FAILED, prefix + completion_reason(
                False, self.iteration, self.max_iterations), fault=False)
        else:
            self.phase = SwarmStatus.PHASE_RUNNING
            self.iteration += 1
            self._publish('; '.join(notes))

    def _finish(self, phase: int, reason: str, fault: bool = True):
        # Running out of iterations is an outcome (a warning); a swarm that never gathered
        # or lost every robot is a fault (an error).
        self.phase = phase
        self._publish(reason)
        complete = phase == SwarmStatus.PHASE_COMPLETE
        log = self.get_logger().info if complete else (
            self.get_logger().error if fault else self.get_logger().warning)
        log(f'{"COMPLETE" if complete else "FAILED"} at iteration {self.iteration}: {reason}')
        if sum(self.refused.counts.values()):
            self.get_logger().warning(f'refused broadcasts by reason: {self.refused.counts}')
        self.finished = True
        self.exit_code = 0 if complete else EXIT_FAILED

    def _publish(self, reason: str):
        status = SwarmStatus(
            header=Header(stamp=self.get_clock().now().to_msg(), frame_id=FRAME_ID),
            iteration=self.iteration, phase=self.phase, active_robots=self.active,
            reason=reason, scenario_digest=self.scenario_digest)
        states = [self.states[r] for r in self.active if r in self.states]
        if self.phase == SwarmStatus.PHASE_RUNNING:
            status.positions_x = [s.position[0] for s in states]
            status.positions_y = [s.position[1] for s in states]
            status.discovered_obstacles = self._relay
            self._relay = []
        if states:
            position, fitness, robot = global_best(states)
            status.global_best = point_to_msg(position)
            status.global_best_fitness = float(fitness)
            status.global_best_robot = robot
            status.robots_reached = sum(has_reached(s, self.completion_radius)
                                        for s in states)
        self._phase_began = self.get_clock().now()
        self._status_pub.publish(status)


def main(args=None):
    """Run the coordinator until the swarm's run is over."""
    return run_node(CoordinatorNode, COORDINATOR_NODE, args)


if __name__ == '__main__':
    sys.exit(main())
