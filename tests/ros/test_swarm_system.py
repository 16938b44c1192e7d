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

"""The swarm's nodes together in one process: lock-step, equality with headless, learning."""

import math

import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from ros_support import point, spin_until
from swarm_route_core.method.drift import circular_drift
from swarm_route_core.method.particle import (Avoidance, initial_state, MethodParameters,
                                              robot_generator, step)
from swarm_route_core.scenario import load_scenario, parse_scenario, resolve, Scenario
from swarm_route_core.simulator import simulate
from swarm_route_core.world.geometry import Rectangle, World
from swarm_route_msgs.msg import RobotState, SwarmStatus
from swarm_route_robot.robot_node import EXIT_FAILED, RobotNode
from swarm_route_tools.running.launcher import run_swarm
from swarm_route_tools.running.monitor import RunMonitor
from swarm_route_tools.running.node_specs import create_nodes, Deadlines, swarm_nodes
from swarm_route_util.conversions import rectangle_to_msg
from swarm_route_util.interfaces import BROADCAST_QOS, BROADCAST_TOPIC, LATCHED_QOS, STATUS_TOPIC
from swarm_route_util.parameters import ParameterError
from swarm_route_world.world_node import WorldNode

pytestmark = pytest.mark.ros

RUN_TIMEOUT = 60.0   # [s] bounded wait for a whole in-process run


def routes_close(a, b, tolerance=1e-9):
    """Tell whether two route lists agree point by point within ``tolerance``."""
    return len(a) == len(b) and all(
        len(ra) == len(rb) and all(math.dist(p, q) <= tolerance for p, q in zip(ra, rb))
        for ra, rb in zip(a, b))


def spin_nodes(context, nodes, condition, timeout=RUN_TIMEOUT, what='the run'):
    """Spin ``nodes`` on one executor until ``condition()``; clean up afterwards."""
    executor = SingleThreadedExecutor(context=context)
    try:
        for node in nodes:
            executor.add_node(node)
        spin_until(executor, condition, timeout=timeout, what=what)
    finally:
        executor.shutdown()
        for node in nodes:
            node.destroy_node()


def test_six_robots_reach_complete_in_lock_step(ros_context):
    resolved = resolve(Scenario(robots=6, seed=2))   # complete in 36 iterations headless
    nodes = create_nodes(swarm_nodes(resolved, ''), ros_context)
    monitor = RunMonitor(6, context=ros_context)
    spin_nodes(ros_context, nodes + [monitor], lambda: monitor.finished)

    assert monitor.final.phase == SwarmStatus.PHASE_COMPLETE
    iterations = monitor.final.iteration
    # Statuses go WAITING -> RUNNING 1, 2, ... -> COMPLETE, never backwards (the latched
    # WAITING may or may not be seen, depending on when the monitor matched).
    seen = [k for k, phase in monitor.statuses if phase == SwarmStatus.PHASE_RUNNING]
    assert seen == sorted(seen) and seen[-1] == iterations
    assert monitor.statuses[-1] == (iterations, SwarmStatus.PHASE_COMPLETE)
    # Every robot broadcast exactly once per iteration, 0 to the last.
    assert monitor.broadcasts == {(r, k): 1 for r in range(6) for k in range(iterations + 1)}
    assert all(math.dist(monitor.positions[r][iterations], (18.0, 18.0)) <= 1.0
               for r in range(6))


@pytest.mark.parametrize('robots, seed, angle', [(6, 2, 60.0), (9, 3, 90.0), (4, 1, 60.0)])
def test_one_process_run_equals_headless_simulator(ros_domain_id, robots, seed, angle):
    resolved = resolve(Scenario(robots=robots, seed=seed, drift_angle_deg=angle,
                                max_iterations=150))
    headless = simulate(resolved)
    distributed = run_swarm(resolved, '', True, log_dir='', domain_id=ros_domain_id)
    assert distributed.iterations == headless.iterations
    assert distributed.complete == headless.complete
    assert routes_close(distributed.routes, headless.routes)
    assert distributed.avoidance == headless.avoidance


@pytest.mark.parametrize('scenario_file, robots, seed', [
    ('', 6, 2), ('scenarios/hard/u_trap.yaml', 6, 1), ('scenarios/hard/corridor.yaml', 4, 3)])
def test_safe_profile_through_the_nodes_equals_headless(ros_domain_id, scenario_file, robots,
                                                        seed):
    # The robots keep apart with the peers' positions that the status relays.
    scenario = load_scenario(scenario_file) if scenario_file else Scenario()
    resolved = resolve(scenario.with_overrides(robots=robots, seed=seed, max_iterations=150)
                       .with_profile('safe'))
    headless = simulate(resolved)
    distributed = run_swarm(resolved, scenario_file, True, log_dir='', domain_id=ros_domain_id)
    assert headless.complete
    assert distributed.iterations == headless.iterations
    assert distributed.complete
    assert distributed.routes == headless.routes
    # The monitor judges every broadcast by the safe profile's rules: a refused one would
    # be missing from its routes.
    assert distributed.avoidance == headless.avoidance


@pytest.mark.parametrize('profile, seed', [('paper', 1), ('safe', 2)])
def test_moving_obstacles_through_the_nodes_equal_headless(ros_domain_id, profile, seed):
    # The world moves the obstacles by the iteration of each sense request; robots relay
    # their sightings through the coordinator, as the simulator's shared knowledge has it.
    path = 'scenarios/hard/moving.yaml'
    resolved = resolve(load_scenario(path).with_overrides(
        robots=6, seed=seed, max_iterations=120).with_profile(profile))
    headless = simulate(resolved)
    assert any(a for steps in headless.avoidance for a in steps)   # obstacles met
    distributed = run_swarm(resolved, path, True, log_dir='', domain_id=ros_domain_id)
    assert distributed.iterations == headless.iterations
    assert distributed.complete == headless.complete
    assert distributed.routes == headless.routes
    assert distributed.avoidance == headless.avoidance


def test_a_dropped_robot_is_named_and_the_run_goes_on(ros_context):
    resolved = resolve(Scenario(robots=3, seed=1))
    # A deadline the live robots keep at load 15 (at 0.5 s all three were dropped there): the
    # silent one is dropped 2 s after its last broadcast, the others go on.
    specs = swarm_nodes(resolved, '', Deadlines(startup_s=30.0, step_s=2.0))
    nodes = create_nodes(specs, ros_context)
    monitor = RunMonitor(3, context=ros_context)
    victim = nodes[-1]   # robot 2
    executor = SingleThreadedExecutor(context=ros_context)
    try:
        for node in nodes + [monitor]:
            executor.add_node(node)
        spin_until(executor, lambda: 3 in monitor.positions[2], what='iteration 3')
        executor.remove_node(victim)   # robot 2 falls silent, as if its host died
        spin_until(executor, lambda: monitor.finished, timeout=RUN_TIMEOUT, what='the end')
    finally:
        executor.shutdown()
        for node in nodes + [monitor]:
            node.destroy_node()
    assert 2 in monitor.lost
    lost_at, reason = monitor.lost[2]
    assert lost_at >= 3 and 'robots [2] dropped' in reason and 'step deadline' in reason
    assert list(monitor.final.active_robots) == [0, 1]
    assert monitor.final.phase in (SwarmStatus.PHASE_COMPLETE, SwarmStatus.PHASE_FAILED)


# A robot learns obstacles only by sensing and from the status, which relays what the others
# broadcast. Robot 1 stands at P beside
# the tall obstacle X; its PSO candidate lands inside X, so it drifts 90 degrees around X's
# lower-left corner. One drift point lies outside the world; the other is inside obstacle Y,
# which is more than a sensor range from P: robot 1 cannot sense Y, only hear of it.
X = Rectangle(0, 2.5, 2.0, 4.5, 8.0)
Y = Rectangle(1, 5.0, 2.0, 6.0, 3.5)
P = (1.8, 5.0)
LEARNING_SCENARIO = """
robots: 2
obstacles:
  - {min: [2.5, 2.0], max: [4.5, 8.0]}
  - {min: [5.0, 2.0], max: [6.0, 3.5]}
"""
GLOBAL_BEST = (10.0, 5.0)


def learning_parameters():
    return MethodParameters(target=(18.0, 18.0), world=World(20.0, 20.0), v_max=1.0,
                            inertia=0.0, drift_angle_deg=90.0)


def test_learning_fixture_is_what_it_claims():
    params = learning_parameters()
    assert Y.distance_to(P) > 2.0 >= X.distance_to(P)
    rng = robot_generator(1, 1)
    state = initial_state(1, P, params, rng)
    _, outcome = step(state, GLOBAL_BEST, [X], params, rng)
    assert X.contains(outcome.candidate)
    choice = circular_drift(P, X, [X], math.radians(90.0), World(20.0, 20.0))
    assert Y.contains(choice.point)


def run_robot_one(ros_context, tmp_path, relayed_obstacles):
    """Run robot 1 for one step with a hand-driven status; return its broadcast."""
    scenario_file = tmp_path / 'learning.yaml'
    scenario_file.write_text(LEARNING_SCENARIO)
    world = WorldNode(context=ros_context, parameter_overrides=[
        Parameter('scenario_file', value=str(scenario_file))])
    robot = RobotNode(context=ros_context, namespace='robot_1', parameter_overrides=[
        Parameter('robot_id', value=1), Parameter('start', value=list(P)),
        Parameter('inertia', value=0.0), Parameter('drift_angle_deg', value=90.0)])
    driver = Node('driver', context=ros_context)
    states = {}
    driver.create_subscription(RobotState, BROADCAST_TOPIC,
                               lambda m: states.setdefault((m.robot_id, m.iteration), m),
                               BROADCAST_QOS)
    status = driver.create_publisher(SwarmStatus, STATUS_TOPIC, LATCHED_QOS)
    status.publish(SwarmStatus(phase=SwarmStatus.PHASE_WAITING))   # as a coordinator would
    executor = SingleThreadedExecutor(context=ros_context)
    try:
        for node in (world, robot, driver):
            executor.add_node(node)
        spin_until(executor, lambda: (1, 0) in states, what="robot 1's initial state")
        sensed = {o.id for o in states[(1, 0)].discovered_obstacles}
        # As the coordinator would: robot 0 (elsewhere) discovered what is relayed.
        status.publish(SwarmStatus(iteration=1, phase=SwarmStatus.PHASE_RUNNING,
                                   global_best=point(*GLOBAL_BEST), active_robots=[0, 1],
                                   positions_x=[15.0, P[0]], positions_y=[1.0, P[1]],
                                   discovered_obstacles=relayed_obstacles))
        spin_until(executor, lambda: (1, 1) in states, what="robot 1's step 1")
        return sensed, states[(1, 1)]
    finally:
        executor.shutdown()
        for node in (world, robot, driver):
            node.destroy_node()


def test_robot_avoids_an_obstacle_it_only_heard_of(ros_context, tmp_path):
    sensed, moved = run_robot_one(ros_context, tmp_path, [rectangle_to_msg(Y)])
    assert sensed == {X.id}               # it never sensed Y ...
    assert moved.avoidance == Avoidance.BLOCKED   # ... yet refuses the drift point in Y
    assert (moved.position.x, moved.position.y) == P


def test_robot_without_the_relay_drifts_into_it(ros_context, tmp_path):
    sensed, moved = run_robot_one(ros_context, tmp_path, [])
    assert sensed == {X.id}
    assert moved.avoidance == Avoidance.DRIFT
    assert Y.contains((moved.position.x, moved.position.y))   # the world's ground truth


@pytest.mark.parametrize('name, value, message', [
    ('sensor_range', -1.0, 'parameter sensor_range'),
    ('drift_angle_deg', 200.0, 'parameter drift_angle_deg'),
    ('drift_angle_deg', 180.0, 'must lie strictly between 0 and 180'),
    ('velocity_clamp', 'diagonal', 'must be norm or component'),
    ('start', [25.0, 1.0], 'parameter start: must be [x, y] inside the world'),
    ('sensor_range', 2, 'wrong type'),
    ('convergence', 'spiral', 'must be none or constriction'),
    ('robot_radius', -0.1, 'parameter robot_radius'),
])
def test_bad_robot_parameters_are_refused_with_a_reason(ros_context, name, value, message):
    with pytest.raises(ParameterError, match=message.replace('[', r'\[').replace(']', r'\]')):
        RobotNode(context=ros_context, namespace='robot_0',
                  parameter_overrides=[Parameter(name, value=value)])


def test_runtime_parameter_change_is_refused(ros_context):
    robot = RobotNode(context=ros_context, namespace='robot_0')
    try:
        result = robot.set_parameters([Parameter('sensor_range', value=3.0)])[0]
        assert not result.successful and 'read-only' in result.reason
        assert robot.get_parameter('sensor_range').value == 2.0
    finally:
        robot.destroy_node()


@pytest.mark.node_log_errors(r'robot 3: sensing failed at iteration 0: another robot uses id 3')
def test_robot_id_clash_is_detected(ros_context):
    scenario = parse_scenario('robots: 4')
    world = WorldNode(context=ros_context, parameter_overrides=[
        Parameter('robots', value=scenario.robots)])
    twins = [RobotNode(context=ros_context, namespace=namespace, parameter_overrides=[
        Parameter('robot_id', value=3), Parameter('start', value=start)])
        for namespace, start in (('robot_3', [1.0, 1.0]), ('/', [1.5, 0.5]))]
    # The world refuses the twin that senses second under id 3 at another start; it gives
    # up, and the other carries on as robot 3.
    spin_nodes(ros_context, [world] + twins, lambda: any(t.finished for t in twins),
               what='a robot 3 to notice the other')
    refused = [twin for twin in twins if twin.finished]
    assert len(refused) == 1
    assert refused[0].exit_code == EXIT_FAILED
    assert 'another robot uses id 3' in refused[0].failure
    assert 'robot ids must be unique' in refused[0].failure


def test_robot_id_must_match_its_namespace(ros_context):
    with pytest.raises(ParameterError, match='start robot 3 with -r __ns:=/robot_3'):
        RobotNode(context=ros_context, namespace='robot_4',
                  parameter_overrides=[Parameter('robot_id', value=3)])
