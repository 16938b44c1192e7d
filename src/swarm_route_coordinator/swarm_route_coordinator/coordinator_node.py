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

By default it runs one goal, the scenario's target, and exits when it ends. With ``serve``
it keeps the swarm up and serves the ``NavigateSwarm`` action on ``/swarm/navigate``: once
the swarm has gathered it is IDLE (robots hold still and keep their map) until a goal comes;
each goal runs the same lock-step towards its target; a newer goal preempts the running one
and a cancel ends it, both once the step in progress is done, so every robot stands where its
last broadcast says.
"""

from typing import Dict, List, NoReturn, Optional

from rclpy.action import ActionServer
from rclpy.node import Node
from std_msgs.msg import Header
from swarm_route_core.drive.follower import driven_step_deadline
from swarm_route_core.judge.whereabouts import method_whereabouts
from swarm_route_core.method.particle import ParticleState, retarget
from swarm_route_core.method.swarm import global_best, has_reached, is_complete
from swarm_route_core.sense.obstacle_map import ObstacleMap
from swarm_route_core.simulator import completion_reason
from swarm_route_core.world.geometry import Point
from swarm_route_msgs.action import NavigateSwarm
from swarm_route_msgs.msg import Fault, Obstacle, RobotState, SwarmStatus
from swarm_route_util.broadcast_judge import BroadcastJudge
from swarm_route_util.conversions import obstacles_to_msgs, point_to_msg, split_obstacles
from swarm_route_util.episode_reset import EpisodeReset
from swarm_route_util.interfaces import (BROADCAST_QOS, BROADCAST_TOPIC, COORDINATOR_NODE,
                                         FAULT_QOS, FAULT_TOPIC, FRAME_ID, LATCHED_QOS,
                                         NAVIGATE_ACTION, STALL_S, STATUS_TOPIC, WORLD_NODE)
from swarm_route_util.node_main import run_node
from swarm_route_util.node_parameters import (declare_base, declare_method,
                                              declare_scenario_digest, declare_swarm_check)
from swarm_route_util.parameters import declare
from swarm_route_util.process_end import end_process

from .episodes import EpisodeServing
from .goals import Goal, GoalServing
from .history import BroadcastHistory
from .presence_serving import PresenceServing

EXIT_FAILED = 1
Result = NavigateSwarm.Result
# The swarm gathers once the robots' broadcasts (taking an idle swarm over: their kept
# histories) have been quiet this long [s].
GATHER_QUIET_S = 0.5
# The startup timeout and the step deadline are checked this often [s] (a check STALL_S
# late: this process was not running meanwhile).
DEADLINE_CHECK_S = 0.1


class CoordinatorNode(GoalServing, EpisodeServing, PresenceServing, Node):
    """Drives the swarm's iterations, publishes the latched status, serves the goals."""

    def __init__(self, **kwargs):
        """Declare parameters, publish WAITING and listen to the swarm."""
        super().__init__(COORDINATOR_NODE, **kwargs)
        self.params = declare_method(self)
        self.judge = BroadcastJudge(self, declare_swarm_check(self, self.params))
        self.check = self.judge.check
        self.refused = self.judge.refused
        self.scenario_digest = declare_scenario_digest(self)
        self.robot_count = self.check.robot_count
        self.completion_radius = self.params.arrival_radius
        self.max_iterations = declare(self, 'max_iterations', 500,
                                      'FAILED after this many steps [iterations]', 1)
        self.startup_timeout = declare(self, 'startup_timeout_s', 60.0,
                                       'FAILED if a robot sent no initial state by then [s]', 0.1)
        # A driven base's step drives up to its step timeout before it is computed and sensed.
        self.step_deadline = driven_step_deadline(declare(
            self, 'step_deadline_s', 5.0, 'drop a robot whose step takes longer; a driven '
            "base's step timeout (drive.step_timeout_s) comes on top [s]", 0.01),
            declare_base(self, self.params.v_max)[1])
        self.observers = declare(
            self, 'observers', 0,
            'subscribers of /swarm/status besides the robots (monitors, recorders) to wait '
            'for before the first step, so they miss nothing [-]', 0)
        self.serving = declare(
            self, 'serve', False,
            f'keep the swarm up between goals and serve {NAVIGATE_ACTION}; false: run the '
            "scenario's target once and exit [-]")
        self.goal_count = declare(
            self, 'goals', 0,
            'serving: end the swarm (like a run without serve) when this many goals have '
            'ended; 0 serves until stopped [goals]', 0)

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
        self.target: Point = self.params.target        # the target robots step towards
        self.goal: Optional[Goal] = None               # the goal running
        self._next: Optional[Goal] = None              # the goal that preempts it
        self._accepted: Dict[bytes, Goal] = {}         # action goals not yet executed
        self._goals = 0                                # goals started so far
        self._began = self._phase_began = self._last_broadcast = self.get_clock().now()
        self._episode: Optional[str] = None            # the reset episode being begun
        self._fresh = False                            # a reset swarm, at its start
        self._status_pub = self.create_publisher(SwarmStatus, STATUS_TOPIC, LATCHED_QOS)
        self.create_subscription(RobotState, BROADCAST_TOPIC, self.broadcast_callback,
                                 BROADCAST_QOS)
        self.create_subscription(Fault, FAULT_TOPIC, self.fault_callback, FAULT_QOS)
        self._last_check = self._began
        self.create_timer(DEADLINE_CHECK_S, self.deadline_callback)
        self.history = BroadcastHistory(self, lambda: self.scenario_digest, declare(
            self, 'history_linger_s', 10.0,
            'after the outcome, serve the history until 1 s after a reader asked, or this '
            'long [s]', 0.0))
        self._serve()
        self.watch_presence()
        self._publish('waiting for the initial states')
        self.get_logger().info(
            f'coordinator ready: waiting for {self.robot_count} robots, at most '
            f'{self.max_iterations} iterations, step deadline {self.step_deadline:g} s'
            + (f', serving {NAVIGATE_ACTION}' if self.serving else ''))

    def _serve(self):
        """Create the NavigateSwarm action server and the episodes' reset when serving."""
        self._action = self._reset = None
        if self.serving:
            self._action = ActionServer(
                self, NavigateSwarm, NAVIGATE_ACTION, self.execute_callback,
                goal_callback=self.goal_callback,
                handle_accepted_callback=self.accepted_callback,
                cancel_callback=self.cancel_callback)
            self._reset = EpisodeReset(
                self, self.robot_count, self.step_deadline, self._episode_refusal,
                self.begin_episode, self.release_episode, base=self.get_parameter('base').value)

    def lingers(self) -> bool:
        """Tell whether the finished coordinator still serves its history (node_main)."""
        return self.history.lingers()

    def destroy_node(self):
        """Take the action server down with the node."""
        if self._action is not None:
            self._action.destroy()
            self._action = None
        super().destroy_node()

    # ------------------------------------------------------------ input

    def broadcast_callback(self, msg: RobotState):
        """Check a broadcast; collect the states of the iteration in progress."""
        if self.finished:
            return
        if self.judge.credible(msg) is None:
            return
        self.history.keep(msg)
        if self.phase == SwarmStatus.PHASE_WAITING:
            # A robot's latest state: its initial one, or (taking a swarm over) the last
            # of the history its broadcasts keep for late subscribers.
            if msg.robot_id not in self.active:
                return
        elif (msg.robot_id not in self.active or msg.iteration != self.iteration
                or self.phase != SwarmStatus.PHASE_RUNNING):
            return
        self._pending[msg.robot_id] = self.check.last_state(msg.robot_id)
        self._last_broadcast = self.get_clock().now()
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
        elif self.phase == SwarmStatus.PHASE_IDLE:
            self.active = [r for r in self.active if r != msg.robot_id]
            self._publish(f'robot {msg.robot_id} gave up while idle: {msg.reason}')
        elif self.phase == SwarmStatus.PHASE_WAITING and msg.robot_id not in self._pending:
            # It stopped before its initial state: the swarm can no longer gather, and
            # waiting out the startup timeout would only risk losing the reason.
            self._finish(SwarmStatus.PHASE_FAILED, f'robot {msg.robot_id} gave up before the '
                                                   f'start: {msg.reason}')

    def deadline_callback(self):
        """Fail a swarm that never gathers; drop robots that miss the step deadline."""
        if self.finished or self._episode is not None:
            return
        now = self.get_clock().now()
        stalled = now - self._last_check
        self._last_check = now
        if stalled.nanoseconds * 1e-9 > STALL_S:
            # This process itself did not run (a loaded host, a busy executor): the time it
            # could not watch is not held against the robots, and their broadcasts queued
            # meanwhile are taken before the next check.
            self._phase_began += stalled
            return
        waited = (now - self._phase_began).nanoseconds * 1e-9
        if self.phase == SwarmStatus.PHASE_WAITING:
            if waited > self.startup_timeout:
                missing = [r for r in self.active if r not in self._pending]
                subscribers = self._status_listeners()
                self._finish(SwarmStatus.PHASE_FAILED, (
                    f'startup timeout: robots {missing} sent no initial state' if missing
                    else f'startup timeout: {subscribers} of {self.robot_count} robots and '
                         f'{self.observers} observers subscribed to {STATUS_TOPIC}')
                    + f' within {self.startup_timeout:g} s'
                    + ''.join(f'; robot {r}: {self._faults[r]}' for r in missing
                              if r in self._faults))
            else:
                self._advance_if_ready()
        elif self.phase == SwarmStatus.PHASE_RUNNING and waited > self.step_deadline:
            missing = [r for r in self.active if r not in self._pending]
            self._drop(missing, f'robots {missing} dropped at iteration {self.iteration}: no '
                                f'broadcast within the {self.step_deadline:g} s step deadline')

    # ------------------------------------------------------------ lock-step

    def _status_listeners(self) -> int:
        """
        Return the status readers this node's writer has matched, the world's not counted.

        The world's reader (it draws the goal) is not waited for. The graph can show a reader
        before the writer has matched it, and a status published in between reaches that
        reader only as the latched latest one: a recorder, counted in the graph but not yet
        matched, lost the WAITING status of iteration 0 on a loaded host. So a reader counts
        once it is both in the graph and matched.
        """
        readers = self.get_subscriptions_info_by_topic(STATUS_TOPIC)
        listeners = sum(info.node_name != WORLD_NODE for info in readers)
        worlds = len(readers) - listeners
        return max(0, min(listeners, self._status_pub.get_subscription_count() - worlds))

    def _drop(self, robots: List[int], reason: str):
        self.active = [r for r in self.active if r not in robots]
        for robot in robots:
            self._pending.pop(robot, None)
        self.get_logger().warning(reason)
        if not self.active:
            self._end(Result.OUTCOME_FAILED, f'every robot was lost: {reason}')
        elif len(self._pending) == len(self.active):
            self._advance(reason)
        else:
            self._notes.append(reason)

    def _advance_if_ready(self):
        if len(self._pending) < len(self.active):
            return
        if self.phase == SwarmStatus.PHASE_WAITING:
            if self._status_listeners() < self.robot_count + self.observers:
                return   # the deadline timer checks again
            reached = {state.iteration for state in self._pending.values()}
            if len(reached) > 1:
                return   # a robot's history is still coming in
            # 0 for a new swarm; the swarm's iteration when taking over an idle one, once
            # the robots' histories have stopped coming in: all at one iteration mid-way
            # through the burst (at 0, say) is not yet the end, and a coordinator cannot
            # tell a new swarm's initial states from the start of such a burst.
            iteration = min(reached)
            quiet = (self.get_clock().now() - self._last_broadcast).nanoseconds * 1e-9
            if self._episode is not None or (quiet < GATHER_QUIET_S and not self._fresh):
                return   # the deadline timer (or the episode's release) checks again
            if self.lost_at_start():
                return
            # WAITING once more before leaving it, live to every listener (all matched now):
            # its latched copy (depth 1) reaches a reader matched last only if the next
            # status has not replaced it yet, and a recorder lost it so on a loaded host.
            self._status_pub.publish(self._last_status)
            self._fresh = False
            self.iteration = iteration
        self._advance()

    def _advance(self, note: str = ''):
        """Close iteration ``k``: end the goal or start ``k + 1``; go IDLE once gathered."""
        notes = self._notes + ([note] if note and note not in self._notes else [])
        self._notes = []
        self.states = dict(self._pending)
        self._pending = {}
        if self.phase != SwarmStatus.PHASE_WAITING:
            self._close(notes)
        elif self.serving:
            self.phase = SwarmStatus.PHASE_IDLE
            self._publish('; '.join(notes + ['the swarm has gathered; waiting for a goal']
                                    if not self.iteration else
                                    notes + [f'took the swarm over at iteration '
                                             f'{self.iteration}; waiting for a goal']))
            self.get_logger().info(f'{len(self.active)} robots gathered; IDLE, waiting for a '
                                   f'goal on {NAVIGATE_ACTION}')
        else:
            self._start(Goal(0, self.params.target, self.max_iterations), notes)

    def _start(self, goal: Goal, notes: List[str] = ()):
        """Aim the swarm at ``goal``'s target and close its iteration 0 (see retarget)."""
        self._goals += 1
        goal.number = self._goals
        goal.start = self.iteration
        self.goal = goal
        self.target = goal.target
        self.states = {r: retarget(s, goal.target, self.params)
                       for r, s in self.states.items()}
        self.check.retarget(goal.target)
        self.get_logger().info(f'{goal.describe()}: at most {goal.limit} iterations')
        self._close(list(notes))

    def _close(self, notes: List[str]):
        """Check the goal against the states of the iteration just closed."""
        goal = self.goal
        states = [self.states[r] for r in self.active]
        prefix = ''.join(f'{n}; ' for n in notes)
        taken = self.iteration - goal.start
        if is_complete(states, self.completion_radius):
            self._end(Result.OUTCOME_COMPLETE,
                      prefix + completion_reason(True, taken, goal.limit))
        elif goal.stop is not None:
            self._end(Result.OUTCOME_CANCELED,
                      prefix + f'{goal.stop} after {taken} iterations')
        elif taken >= goal.limit:
            self._end(Result.OUTCOME_MAX_ITERATIONS, prefix + completion_reason(
                False, taken, goal.limit), where=method_whereabouts(
                    [s.position for s in states], goal.target, self.params,
                    self.completion_radius))
        else:
            self.phase = SwarmStatus.PHASE_RUNNING
            self.iteration += 1
            status = self._publish('; '.join(notes))
            if goal.handle is not None:
                goal.handle.publish_feedback(NavigateSwarm.Feedback(
                    iteration=taken, robots_arrived=status.robots_reached,
                    robots_active=len(self.active), global_best=status.global_best,
                    global_best_fitness=status.global_best_fitness))

    def _end(self, outcome: int, reason: str, where: str = ''):
        """End the goal with ``outcome`` (the result says ``where`` the swarm is); go on."""
        goal = self.goal
        complete = outcome == Result.OUTCOME_COMPLETE
        arrived = sum(has_reached(self.states[r], self.completion_radius)
                      for r in self.active if r in self.states)
        if goal is None:   # every robot lost while idle
            self._publish(reason)
            return
        self.goal = None
        result = Result(outcome=outcome, iterations=self.iteration - goal.start,
                        robots_arrived=arrived, reason=reason + (f'; {where}' if where else ''))
        if not self.serving or (self.goal_count and goal.number >= self.goal_count):
            # The run's end: robots exit with it, as without serve (``run`` serves one goal).
            self.serving = False
            self._finish(SwarmStatus.PHASE_COMPLETE if complete else SwarmStatus.PHASE_FAILED,
                         reason, fault=outcome == Result.OUTCOME_FAILED)
            goal.done.set_result(result)
            return
        if outcome != Result.OUTCOME_CANCELED:
            self.phase = SwarmStatus.PHASE_COMPLETE if complete else SwarmStatus.PHASE_FAILED
            self._publish(reason)
        # One call site per severity: rclpy refuses to change a call site's severity.
        line = (f'{goal.describe()} ended at iteration {self.iteration} '
                f'({result.iterations} of its own): {reason}')
        if complete:
            self.get_logger().info(line)
        else:
            self.get_logger().warning(line)
        goal.done.set_result(result)
        following, self._next = self._next, None
        if following is not None:
            self._start(following, [f'{goal.describe()} {reason}'])
        else:
            self.phase = SwarmStatus.PHASE_IDLE
            self._publish(f'{goal.describe()} ended: {reason}; waiting for a goal')

    def _finish(self, phase: int, reason: str, fault: bool = True):
        # Running out of iterations is an outcome (a warning); a swarm that never gathered
        # or lost every robot is a fault (an error).
        self.phase = phase
        self._publish(reason)
        complete = phase == SwarmStatus.PHASE_COMPLETE
        line = f'{"COMPLETE" if complete else "FAILED"} at iteration {self.iteration}: {reason}'
        # One call site per severity: rclpy refuses to change a call site's severity.
        if complete:
            self.get_logger().info(line)
        elif fault:
            self.get_logger().error(line)
        else:
            self.get_logger().warning(line)
        if sum(self.refused.counts.values()):
            self.get_logger().warning(f'refused broadcasts by reason: {self.refused.counts}')
        self.finished = True
        self.history.end()
        self.exit_code = 0 if complete else EXIT_FAILED

    def _publish(self, reason: str) -> SwarmStatus:
        status = SwarmStatus(
            header=Header(stamp=self.get_clock().now().to_msg(), frame_id=FRAME_ID),
            iteration=self.iteration, phase=self.phase, active_robots=self.active,
            reason=reason, scenario_digest=self.scenario_digest,
            target=point_to_msg(self.target), goal=self._goals, serving=self.serving)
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
        self._last_status = status
        return status


def main(args=None) -> NoReturn:
    """Run the coordinator until the swarm's run is over."""
    end_process(run_node(CoordinatorNode, COORDINATOR_NODE, args))


if __name__ == '__main__':
    main()
