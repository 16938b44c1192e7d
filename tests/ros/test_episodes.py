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

"""Episodes over real DDS: /swarm/reset begins a new run in the same nodes, or is refused."""

import time

from action_msgs.msg import GoalStatus
import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from ros_support import spin_until, trace_difference
from swarm_route_core.episode import broadcast_check_for, scenario_text
from swarm_route_core.scenario import parse_scenario, resolve, Scenario
from swarm_route_core.simulator import simulate, simulate_goals
from swarm_route_msgs.action import NavigateSwarm
from swarm_route_msgs.msg import SwarmStatus
from swarm_route_msgs.srv import Reset
from swarm_route_tools.running.episodes import EpisodeSwarm
from swarm_route_tools.running.node_specs import create_nodes, swarm_nodes
from swarm_route_tools.running.run_end import LaunchError
from swarm_route_util.episode_reset import EpisodeReset
from swarm_route_util.episode_service import LaterAnswers, serve_episode_reset
from swarm_route_util.interfaces import RESET_SERVICE, robot_reset_service, WORLD_RESET_SERVICE
from test_driven_bases import EXTERNAL_SCENARIO
# The fixture of a serving swarm in one process, as the action's tests use it.
from test_navigate_action import served  # noqa: F401

pytestmark = pytest.mark.ros

Result = NavigateSwarm.Result

# The external bases' small world on the stand-in's bases: few ticks a step.
DRIVEN_SCENARIO = EXTERNAL_SCENARIO.replace('base: external', 'base: unicycle')


def call_reset(s, scenario='', seed=-1, options='', node=None):
    """Ask /swarm/reset (or a peer's reset) from the monitor; return the response."""
    client = s.monitor.create_client(Reset, node or RESET_SERVICE)
    try:
        s.spin_until(client.service_is_ready, node or RESET_SERVICE)
        future = client.call_async(Reset.Request(scenario=scenario, seed=seed,
                                                 options=options))
        s.spin_until(future.done, 'the reset answer')
        return future.result()
    finally:
        s.monitor.destroy_client(client)


def run_episode(s, resolved):
    """Send the scenario's goal; return the goal's result and the monitor's record."""
    status, result = s.result(s.send(*resolved.scenario.target,
                                     resolved.scenario.max_iterations))
    s.spin_until(lambda: s.monitor.finished, 'the last broadcasts')
    return status, result, s.monitor.record(resolved, 0.0)


def begin(s, resolved, **request):
    """Reset the swarm to ``resolved`` (restarting the monitor first); wait until IDLE."""
    s.monitor.restart(broadcast_check_for(resolved))
    answer = call_reset(s, **request)
    assert answer.success, answer.reason
    assert answer.digest == resolved.digest()
    s.wait_idle()
    return answer


def test_episodes_run_exactly_as_headless_and_repeat(served):  # noqa: F811
    first = resolve(Scenario(robots=5, seed=11, max_iterations=200))
    s = served(first)
    s.wait_idle()
    status, result, record = run_episode(s, first)
    expected = simulate(first)
    assert status == GoalStatus.STATUS_SUCCEEDED and record.routes == expected.routes
    counted = dict(s.nodes['world'].violations)   # the paper's method crosses corners

    # Another seed and drift angle, in the same nodes: the routes of a fresh headless run.
    second = resolve(Scenario(robots=5, seed=3, max_iterations=200, drift_angle_deg=90.0))
    answer = begin(s, second, scenario=scenario_text(Scenario(max_iterations=200)), seed=3,
                   options='{robots: 5, drift_angle_deg: 90}')
    assert 'seed 3' in answer.reason
    assert s.coordinator.iteration == 0 and s.coordinator.scenario_digest == second.digest()
    assert s.nodes['world'].resolved.digest() == second.digest()
    status, result, record = run_episode(s, second)
    expected = simulate(second)
    assert result.outcome == (Result.OUTCOME_COMPLETE if expected.complete
                              else Result.OUTCOME_MAX_ITERATIONS)
    assert result.iterations == expected.iterations and record.routes == expected.routes
    assert record.routes[0][0] == second.starts[0] != first.starts[0]

    # Back to the first: robots at their starts, no map, fresh streams: the same routes.
    begin(s, first, scenario=scenario_text(first.scenario))
    status, result, record = run_episode(s, first)
    assert record.routes == simulate(first).routes
    # The world counted this episode's violations alone: those of the first run again.
    assert s.nodes['world'].violations == counted


def test_bad_resets_are_refused_and_the_swarm_serves_on(served):  # noqa: F811
    resolved = resolve(Scenario(robots=4, seed=5))
    targets = [(18.0, 18.0), (10.0, 10.0)]
    _, outcomes = simulate_goals(resolved, [(t, 500) for t in targets])
    s = served(resolved, start_robots=False)
    answer = call_reset(s, seed=2, options='{robots: 4}')
    assert not answer.success and 'not gathered' in answer.reason
    s.start(*[label for label in s.specs if label.startswith('robot_')])
    s.wait_idle()
    status, result = s.result(s.send(*targets[0]))
    assert result.iterations == outcomes[0].iterations

    refusals = {
        'target: [18, 18': 'malformed YAML',
        'robots: 0': 'robots: must be at least 1',
        'drift: {angle_deg: 200}': 'drift.angle_deg',
        'random_obstacles: {count: 500}': 'could not place obstacle',
    }
    for text, reason in refusals.items():
        answer = call_reset(s, scenario=text, seed=1)
        assert not answer.success and reason in answer.reason, (text, answer.reason)
    for options, reason in {'{colour: red}': 'options.colour: unknown key',
                            '{robots: four}': 'options.robots: must be int',
                            '[1, 2]': 'options: must be a mapping',
                            '{robots: 9}': 'one swarm serves one robot count',
                            '{robots: 4, base: external}': 'only the stand-in world',
                            '{robots: 4, profile: fast}': 'profile: must be one of'}.items():
        answer = call_reset(s, options=options, seed=1)
        assert not answer.success and reason in answer.reason, (options, answer.reason)
    assert not call_reset(s, seed=-5, options='{robots: 4}').success
    # A robot asked with another digest than its own refuses and stays as it was.
    robot = s.nodes['robot_2']
    position = robot.state.position
    client = s.monitor.create_client(Reset, robot_reset_service(2))
    s.spin_until(client.service_is_ready, 'the robot reset')
    future = client.call_async(Reset.Request(seed=9, options='{robots: 4}',
                                             digest='0123456789abcdef'))
    s.spin_until(future.done, 'the robot answer')
    assert not future.result().success
    assert 'the coordinator 0123456789abcdef' in future.result().reason
    assert robot.state.position == position and robot.scenario_digest == resolved.digest()
    # While a goal runs, a reset is refused and the goal goes on.
    handle = s.send(*targets[1])
    s.spin_until(lambda: s.coordinator.phase == SwarmStatus.PHASE_RUNNING, 'RUNNING')
    answer = call_reset(s, seed=1, options='{robots: 4}')
    assert not answer.success and 'is running; cancel it first' in answer.reason
    status, result = s.result(handle)
    assert (result.outcome, result.iterations) == (Result.OUTCOME_COMPLETE,
                                                   outcomes[1].iterations)
    assert s.coordinator.scenario_digest == resolved.digest()


class Peers:
    """A coordinator's EpisodeReset with a real world and robot 0 peer, and robot 1 stale."""

    def __init__(self, context, robot_one):
        self.executor = SingleThreadedExecutor(context=context)
        self.nodes = [Node(name, context=context) for name in ('coord', 'world', 'robot_0',
                                                               'robot_1', 'caller')]
        for node in self.nodes:
            self.executor.add_node(node)
        coord, world, robot_0, robot_1, self.caller = self.nodes
        self.begun, self.released = [], []
        self.reset = EpisodeReset(coord, 2, 1.0, lambda: None, self.begun.append,
                                  self.released.append)
        serve_episode_reset(world, WORLD_RESET_SERVICE, 2, self.begun.append)
        serve_episode_reset(robot_0, robot_reset_service(0), 2, self.begun.append)
        self.stale = robot_1.create_service(Reset, robot_reset_service(1), robot_one)

    def call(self, request):
        client = self.caller.create_client(Reset, RESET_SERVICE)
        spin_until(self.executor, client.service_is_ready, what=RESET_SERVICE)
        spin_until(self.executor, lambda: all(
            c.service_is_ready() for c in self.reset._clients.values()), what='the peers')
        future = client.call_async(request)
        spin_until(self.executor, future.done, what='the reset answer')
        return future.result()

    def close(self):
        self.executor.shutdown()
        for node in self.nodes:
            node.destroy_node()


def test_a_peer_with_another_digest_or_no_answer_refuses_the_reset(ros_context):
    def other_version(request, response):
        # A robot of another version: it resolves the scenario to another digest.
        response.success, response.digest = True, 'ffffffffffffffff'
        return response
    peers = Peers(ros_context, other_version)
    try:
        answer = peers.call(Reset.Request(seed=4, options='{robots: 2}'))
        assert not answer.success and answer.reason.startswith('refused: robot 1')
        assert peers.begun == [] and peers.released == []
        # But a reset every peer agrees on begins in every node.
        peers.stale.destroy()
        peers.stale = peers.nodes[3].create_service(
            Reset, robot_reset_service(1),
            lambda request, response: Reset.Response(success=True, digest=request.digest))
        answer = peers.call(Reset.Request(seed=4, options='{robots: 2}'))
        assert answer.success, answer.reason
        digest = resolve(Scenario(robots=2, seed=4)).digest()
        assert answer.digest == digest and [r.digest() for r in peers.begun] == [digest] * 3
        assert len(peers.released) == 1
    finally:
        peers.close()


def test_a_stall_of_the_whole_process_does_not_refuse_a_reset_its_peers_answered(ros_context):
    # Robot 1's handler holds the one executor of every node for 1.5 s, longer than the 1 s
    # the peers get: as a loaded host stalls a process. Its answer is queued by then, and the
    # time the coordinator could not run is not held against it.
    def stalling(request, response):
        time.sleep(1.5)
        response.success, response.digest = True, request.digest
        return response
    peers = Peers(ros_context, stalling)
    try:
        answer = peers.call(Reset.Request(seed=4, options='{robots: 2}'))
        assert answer.success, answer.reason
        assert len(peers.begun) == 3 and len(peers.released) == 1
    finally:
        peers.close()


def test_a_peer_that_never_answers_refuses_the_reset(ros_context):
    held = []

    def silent(request, response):
        return held[0].later(response)
    peers = Peers(ros_context, silent)
    held.append(LaterAnswers(peers.stale))
    try:
        answer = peers.call(Reset.Request(seed=4, options='{robots: 2}'))
        assert not answer.success
        assert answer.reason == 'refused: robot 1 did not answer within 1 s'
        assert peers.begun == [] and peers.released == []
    finally:
        peers.close()


def test_driven_episodes_equal_the_headless_driven_runs(tmp_path, ros_domain_id):
    scenario = parse_scenario(DRIVEN_SCENARIO)
    runs = [resolve(scenario.with_overrides(seed=seed)) for seed in (1, 2, 1)]
    swarm = EpisodeSwarm(runs[0], single_process=True, log_dir=str(tmp_path / 'logs'),
                         domain_id=ros_domain_id)
    try:
        bases = next(node for node in swarm.created if node.get_name() == 'bases')
        ticks = []
        for resolved in runs:
            record = swarm.run(resolved)
            expected = simulate(resolved)
            assert (record.complete, record.iterations) == (expected.complete,
                                                            expected.iterations)
            assert record.routes == expected.routes
            # Every tick of every base, from the episode's first: the headless trace.
            difference = trace_difference(record.drive, expected.drive)
            assert difference is None, difference
            assert len(record.drive.iterations) > 20
            ticks.append(bases.bases.tick)
        # One clock over the episodes: it never went back.
        assert ticks[0] < ticks[1] < ticks[2]
        assert runs[1].starts != runs[0].starts

        # Other drive limits: the stand-in refuses, the swarm serves the next episode on.
        slower = resolve(scenario.with_overrides(seed=3, max_linear_speed=1.0))
        with pytest.raises(LaunchError) as refused:
            swarm.run(slower)
        assert str(refused.value) == (
            '/swarm/reset: refused: bases: the episode drives with drive.max_linear_speed 1 '
            '(ours 1.5): the bases keep the limits they were started with; start another '
            'swarm for these')
        difference = trace_difference(swarm.run(runs[1]).drive, simulate(runs[1]).drive)
        assert difference is None, difference
    finally:
        swarm.close()


def test_a_reset_on_external_bases_is_refused_with_the_reason(ros_context):
    resolved = resolve(parse_scenario(DRIVEN_SCENARIO.replace('base: unicycle',
                                                              'base: external')))
    spec = next(s for s in swarm_nodes(resolved, '', serve=True) if s.label == 'coordinator')
    (coordinator,) = create_nodes([spec], ros_context)
    caller = Node('caller', context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    for node in (coordinator, caller):
        executor.add_node(node)
    client = caller.create_client(Reset, RESET_SERVICE)
    try:
        spin_until(executor, client.service_is_ready, what=RESET_SERVICE)
        future = client.call_async(Reset.Request(scenario=DRIVEN_SCENARIO, seed=2))
        spin_until(executor, future.done, what='the reset answer')
        answer = future.result()
        assert not answer.success
        assert answer.reason == ('refused: base external: only the stand-in world can put '
                                 'the robots back at their starts; restart the swarm instead')
        assert coordinator.scenario_digest == resolved.digest()
    finally:
        executor.shutdown()
        caller.destroy_node()
        coordinator.destroy_node()
