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

"""The NavigateSwarm action of a serving swarm, in one process: goals, preemption, bad goals."""

import math
import time

from action_msgs.msg import GoalStatus, GoalStatusArray
from geometry_msgs.msg import Point
import pytest
from rclpy.action import ActionClient
from rclpy.executors import SingleThreadedExecutor
from ros_support import spin_until
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.simulator import simulate, simulate_goals
from swarm_route_msgs.action import NavigateSwarm
from swarm_route_msgs.msg import SwarmStatus
from swarm_route_tools.running.monitor import RunMonitor
from swarm_route_tools.running.node_specs import create_nodes, swarm_nodes
from swarm_route_util.interfaces import every_message, LATCHED_QOS, NAVIGATE_ACTION

pytestmark = pytest.mark.ros

Result = NavigateSwarm.Result
GOAL_TIMEOUT = 60.0   # [s] bounded wait for one goal on a loaded machine


class Served:
    """World, serving coordinator and robots on one executor, with a client and a monitor."""

    def __init__(self, context, resolved, start_robots=True):
        specs = swarm_nodes(resolved, '', observers=1, serve=True)
        self.specs = {spec.label: spec for spec in specs}
        self.context = context
        self.executor = SingleThreadedExecutor(context=context)
        self.nodes = {}
        self.monitor = RunMonitor(resolved.scenario.robots, context=context)
        self.executor.add_node(self.monitor)
        self.client = ActionClient(self.monitor, NavigateSwarm, NAVIGATE_ACTION)
        self.feedback = []
        self.start('world', 'coordinator')
        if start_robots:
            self.start(*[label for label in self.specs if label.startswith('robot_')])

    def start(self, *labels):
        for label, node in zip(labels, create_nodes([self.specs[x] for x in labels],
                                                    self.context)):
            self.nodes[label] = node
            self.executor.add_node(node)

    @property
    def coordinator(self):
        return self.nodes['coordinator']

    def spin_until(self, condition, what, timeout=GOAL_TIMEOUT):
        spin_until(self.executor, condition, timeout=timeout, what=what)

    def phases(self):
        return [phase for _, phase in self.monitor.statuses]

    def wait_idle(self):
        self.spin_until(lambda: self.coordinator.phase == SwarmStatus.PHASE_IDLE
                        and self.phases()[-1:] == [SwarmStatus.PHASE_IDLE], 'IDLE')

    def send(self, x, y, max_iterations=0):
        """Send a goal; return its goal handle once the server answered."""
        self.spin_until(self.client.server_is_ready, NAVIGATE_ACTION)
        goal = NavigateSwarm.Goal(target=Point(x=float(x), y=float(y)),
                                  max_iterations=max_iterations)
        sent = self.client.send_goal_async(
            goal, feedback_callback=lambda m: self.feedback.append(m.feedback))
        self.spin_until(sent.done, 'the goal response')
        handle = sent.result()
        assert handle.accepted
        return handle

    def result(self, handle):
        """Return the goal's (status, result) once it ended."""
        future = handle.get_result_async()
        self.spin_until(future.done, 'the goal result')
        return future.result().status, future.result().result

    def close(self):
        self.client.destroy()
        self.executor.shutdown()
        for node in list(self.nodes.values()) + [self.monitor]:
            node.destroy_node()


@pytest.fixture
def served(ros_context):
    made = []

    def make(resolved, **kwargs):
        made.append(Served(ros_context, resolved, **kwargs))
        return made[-1]
    yield make
    for s in made:
        s.close()


def test_a_running_goal_is_accepted_until_it_ends_then_executing_and_succeeded(served):
    # The action's execute callback runs once the goal has ended: awaiting the end in it, a
    # coroutine, kept rclpy's EventsExecutor resuming it without pause (a core of CPU for
    # the whole goal). Clients see ACCEPTED while it runs, as documented.
    s = served(resolve(Scenario(robots=6, seed=2)))
    s.wait_idle()
    statuses = []
    s.monitor.create_subscription(GoalStatusArray, NAVIGATE_ACTION + '/_action/status',
                                  lambda m: statuses.extend(g.status for g in m.status_list),
                                  every_message(LATCHED_QOS))
    handle = s.send(18.0, 18.0)
    s.spin_until(lambda: len(s.feedback) >= 3, 'feedback')
    assert handle.status == GoalStatus.STATUS_ACCEPTED
    status, result = s.result(handle)
    assert (status, result.outcome) == (GoalStatus.STATUS_SUCCEEDED, Result.OUTCOME_COMPLETE)
    s.spin_until(lambda: GoalStatus.STATUS_SUCCEEDED in statuses, 'the final status')
    order = [x for i, x in enumerate(statuses) if i == 0 or statuses[i - 1] != x]
    assert order == [GoalStatus.STATUS_ACCEPTED, GoalStatus.STATUS_EXECUTING,
                     GoalStatus.STATUS_SUCCEEDED]


def test_goals_in_a_row_repeat_the_headless_goals_bit_for_bit(served):
    resolved = resolve(Scenario(robots=6, seed=2))
    targets = [(18.0, 18.0), (10.0, 10.0), (3.0, 17.0), (17.0, 3.0)]
    headless, outcomes = simulate_goals(resolved, [(t, 500) for t in targets])
    assert all(o.complete for o in outcomes)   # chosen so: each goal completes headless
    assert simulate(resolved).routes == [route[:outcomes[0].iterations + 1]
                                         for route in headless.routes]
    s = served(resolved)
    s.wait_idle()
    assert SwarmStatus.PHASE_RUNNING not in s.phases()

    for target, expected in zip(targets, outcomes):
        s.feedback.clear()
        status, result = s.result(s.send(*target))
        assert (status, result.outcome) == (GoalStatus.STATUS_SUCCEEDED,
                                            Result.OUTCOME_COMPLETE), result.reason
        assert result.iterations == expected.iterations and result.robots_arrived == 6
        # Feedback once an iteration, in order, counted from the goal's start.
        iterations = [f.iteration for f in s.feedback]
        assert iterations == sorted(set(iterations)) and iterations[-1] == result.iterations - 1
        assert all(f.robots_active == 6 for f in s.feedback)
        s.wait_idle()
    # The routes over all four goals are the headless ones, to the last bit.
    last = headless.iterations
    s.spin_until(lambda: all(last in s.monitor.positions[r] for r in range(6)), 'the routes')
    assert [[s.monitor.positions[r][k] for k in range(last + 1)] for r in range(6)] \
        == headless.routes
    assert s.coordinator.iteration == last


def test_a_goal_ends_at_its_own_iteration_limit(served):
    s = served(resolve(Scenario(robots=3, seed=1)))
    s.wait_idle()
    status, result = s.result(s.send(18.0, 18.0, max_iterations=4))
    assert (status, result.outcome) == (GoalStatus.STATUS_ABORTED,
                                        Result.OUTCOME_MAX_ITERATIONS)
    assert result.iterations == 4 and 'max_iterations (4)' in result.reason
    s.wait_idle()


def test_bad_goals_are_refused_with_the_reason_and_the_swarm_serves_on(served):
    resolved = resolve(Scenario(robots=6, seed=2))   # goals as in the test above
    s = served(resolved, start_robots=False)
    # Before the swarm has gathered.
    status, result = s.result(s.send(18.0, 18.0))
    assert (status, result.outcome) == (GoalStatus.STATUS_ABORTED, Result.OUTCOME_REJECTED)
    assert 'not gathered' in result.reason and 'robots [0, 1, 2, 3, 4, 5]' in result.reason
    s.start(*[f'robot_{r}' for r in range(6)])
    s.wait_idle()
    for (x, y), words in (((25.0, 3.0), 'outside the world'),
                          ((math.nan, 3.0), 'malformed goal'),
                          ((3.0, -0.5), 'outside the world')):
        status, result = s.result(s.send(x, y))
        assert result.outcome == Result.OUTCOME_REJECTED and words in result.reason, result
        assert result.iterations == 0
    assert s.coordinator.phase == SwarmStatus.PHASE_IDLE and s.coordinator.iteration == 0
    # A target inside an obstacle the swarm knows is refused; the map survives the goal.
    _, result = s.result(s.send(18.0, 18.0))
    assert result.outcome == Result.OUTCOME_COMPLETE, result.reason
    known = s.coordinator.known.known
    assert known, 'the swarm discovered no obstacle on its way'
    inside = known[0]
    centre = ((inside.min_x + inside.max_x) / 2, (inside.min_y + inside.max_y) / 2)
    _, result = s.result(s.send(*centre))
    assert result.outcome == Result.OUTCOME_REJECTED
    assert f'inside known obstacle {inside.id}' in result.reason
    # Still serving: the next good goal runs.
    _, result = s.result(s.send(10.0, 10.0))
    assert result.outcome == Result.OUTCOME_COMPLETE, result.reason
    assert result.iterations == 16   # as headless: the refused goals changed nothing


def test_a_new_goal_preempts_the_running_one_and_a_cancel_stops_the_robots(served):
    resolved = resolve(Scenario(robots=4, seed=3))
    s = served(resolved)
    s.wait_idle()
    first = s.send(18.0, 18.0)
    s.spin_until(lambda: s.feedback and s.feedback[-1].iteration >= 3, 'three steps')
    second = s.send(2.0, 18.0)
    status, result = s.result(first)
    assert (status, result.outcome) == (GoalStatus.STATUS_ABORTED, Result.OUTCOME_CANCELED)
    assert 'preempted by the goal to (2, 18)' in result.reason and result.iterations >= 3
    switched = result.iterations   # goal 1 began at iteration 0; goal 2 begins here
    s.spin_until(lambda: s.coordinator.iteration >= switched + 3, 'three steps of goal 2')
    cancel = second.cancel_goal_async()
    s.spin_until(cancel.done, 'the cancel response')
    status, result = s.result(second)
    assert (status, result.outcome) == (GoalStatus.STATUS_CANCELED, Result.OUTCOME_CANCELED)
    assert 'canceled by the client' in result.reason
    s.wait_idle()
    stopped = s.coordinator.iteration
    assert result.iterations == stopped - switched
    # Every robot holds still where the last step left it: no further step comes.
    s.spin_until(lambda: all(stopped in s.monitor.positions[r] for r in range(4)),
                 'the last broadcasts')
    quiet_until = time.monotonic() + 1.0
    s.spin_until(lambda: time.monotonic() > quiet_until, 'a quiet second')
    assert all(max(s.monitor.positions[r]) == stopped for r in range(4))
    assert s.coordinator.phase == SwarmStatus.PHASE_IDLE


def test_a_new_coordinator_takes_an_idle_swarm_over_and_runs_the_next_goal(served):
    resolved = resolve(Scenario(robots=6, seed=2))
    targets = [(18.0, 18.0), (10.0, 10.0)]
    _, outcomes = simulate_goals(resolved, [(t, 500) for t in targets])
    s = served(resolved)
    s.wait_idle()
    _, result = s.result(s.send(*targets[0]))
    assert result.outcome == Result.OUTCOME_COMPLETE
    s.wait_idle()
    # The coordinator goes (robots and world stay up, IDLE); a new one starts.
    old = s.nodes.pop('coordinator')
    s.executor.remove_node(old)
    old.destroy_node()
    s.start('coordinator')
    s.spin_until(lambda: s.coordinator.phase == SwarmStatus.PHASE_IDLE, 'the take-over')
    assert s.coordinator.iteration == outcomes[0].iterations
    status, result = s.result(s.send(*targets[1]))
    assert result.outcome == Result.OUTCOME_COMPLETE, result.reason
    # The same goal as if the first coordinator had stayed.
    assert result.iterations == outcomes[1].iterations
