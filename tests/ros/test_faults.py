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

"""Faults with real processes and real signals: each ends clearly, and nothing is left."""

import pytest
from rclpy.node import Node
from rclpy.task import Future
from swarm_harness import STEP_DEADLINE_S, SwarmProcesses
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_msgs.msg import SwarmStatus
from swarm_route_msgs.srv import Sense
from swarm_route_robot.robot_node import SENSE_RETRIES
from swarm_route_tools.running.node_specs import Deadlines
from swarm_route_util.interfaces import robot_sense_service

pytestmark = pytest.mark.ros

# Seed 4 does not complete within 500 iterations: a run that is still going when we strike.
LONG = Scenario(robots=3, seed=4)


@pytest.fixture
def swarm(ros_context, tmp_path):
    made = []

    def make(scenario=LONG, **kwargs):
        made.append(SwarmProcesses(ros_context, resolve(scenario), tmp_path, **kwargs))
        return made[-1]
    yield make
    for swarm in made:
        swarm.close()
        assert all(c.process.poll() is not None for c in swarm.children.values())


def test_a_robot_asks_a_slow_world_until_the_startup_timeout_before_the_start(swarm,
                                                                              ros_context):
    # A world that holds its answers (as one answering 48 robots' first calls while 50
    # participants discover each other did for over 3 x 7.5 s): before the start the robot
    # asks on, where it once gave up after three asks (sensing failed, the start FAILED).
    s = swarm(robot_parameters={'sense_timeout_s': 0.2})
    world = Node('slow_world', context=ros_context)
    held = Future()

    async def never_answered(request, response):
        await held
        return response
    world.create_service(Sense, robot_sense_service(0), never_answered)
    s.executor.add_node(world)
    try:
        s.start('robot_0')
        s.spin_until(lambda: s.log('robot_0').count('asking again') > SENSE_RETRIES + 2, 30.0,
                     'more asks than a running robot makes')
        assert not s.exited('robot_0') and 'sensing failed' not in s.log('robot_0')
    finally:
        s.executor.remove_node(world)
        world.destroy_node()


def test_killed_robot_is_dropped_and_the_rest_finish(swarm):
    # While the robots shared /world/sense, the world was seen to answer no call for over
    # 2 s after a robot was killed; each robot has its own service now (see README), and the
    # others must finish within the same 3 s step deadline as every fault test.
    s = swarm(Scenario(robots=4, seed=1, max_iterations=150),
              deadlines=Deadlines(startup_s=30.0, step_s=3.0))
    s.start_and_kill('robot_3', at_iteration=5)
    s.spin_until(lambda: s.monitor.finished, 60.0, 'the end of the run')
    lost_at, reason = s.monitor.lost[3]
    # Its liveliness lease (1 s) runs out before the 3 s step deadline: see test_liveliness.
    assert lost_at >= 5 and f'robot 3 dropped at iteration {lost_at}: its liveliness' in reason
    assert s.monitor.final.active_robots.tolist() == [0, 1, 2]
    s.wait_exit(['coordinator', 'robot_0', 'robot_1', 'robot_2'], 10.0)


@pytest.mark.node_log_errors(r'sensing failed', r'FAILED at iteration \d+: the world')
def test_killed_world_fails_the_run_naming_the_world(swarm):
    # The world's liveliness lease (1 s) runs out before the robots' sense calls time out
    # (three asks of a quarter of the step deadline each): the run ends FAILED naming it.
    s = swarm(deadlines=Deadlines(startup_s=30.0, step_s=4.0))
    s.start_and_kill('world', at_iteration=3)
    s.spin_until(lambda: s.monitor.final is not None, 30.0, 'the outcome')
    final = s.monitor.final
    assert final.phase == SwarmStatus.PHASE_FAILED
    assert final.reason.startswith('the world (sensing) lost: its liveliness was lost')
    s.wait_exit(['coordinator', 'robot_0', 'robot_1', 'robot_2'], 10.0)


@pytest.mark.node_log_errors(r'no new status from the coordinator for 7 s')
def test_killed_coordinator_makes_robots_give_up_cleanly(swarm):
    s = swarm()
    s.start_and_kill('coordinator', at_iteration=3)
    # Robots give up after coordinator_timeout_s = 2 x step deadline + 1 = 7 s.
    s.wait_exit(['robot_0', 'robot_1', 'robot_2'], 25.0)
    for robot in ('robot_0', 'robot_1', 'robot_2'):
        assert s.children[robot].process.returncode == 1
        assert 'no new status from the coordinator for 7 s' in s.log(robot)
        assert 'Traceback' not in s.log(robot)


def test_late_robot_joins_within_the_startup_deadline(swarm):
    # What is tested is the order (robot 2 starts after the others sent their initial states,
    # within the coordinator's startup deadline), not how fast processes start: at load 9 the
    # first two robots' initial states took over 30 s, the harness's startup deadline, so
    # this swarm gets 120 s (each wait ends as soon as its condition holds).
    s = swarm(Scenario(robots=3, seed=1, max_iterations=150),
              deadlines=Deadlines(startup_s=120.0, step_s=STEP_DEADLINE_S))
    s.start('world', 'coordinator', 'robot_0', 'robot_1')
    s.spin_until(lambda: len(s.monitor.broadcasts) >= 2, 100.0, 'two initial states')
    assert s.monitor.final is None and s.iteration() == 0   # still waiting for robot 2
    s.start('robot_2')
    s.spin_until(lambda: s.monitor.finished, 60.0, 'the end of the run')
    assert s.monitor.final.active_robots.tolist() == [0, 1, 2] and not s.monitor.lost


@pytest.mark.node_log_errors(r'FAILED at iteration 0: startup timeout',
                             r'refused: no swarm to join')
def test_robot_after_the_startup_deadline_is_refused(swarm):
    # The coordinator waits 5 s for the robots; robots 0 and 1 wait for a run longer than it
    # does: with 2 s for all, a loaded host once let robot 0's own timeout run out first (the
    # run failed on its giving up), and once robot 1's start-up outlast the coordinator's.
    s = swarm(Scenario(robots=3, seed=1), deadlines=Deadlines(startup_s=5.0, step_s=3.0),
              robot_parameters={'startup_timeout_s': 60.0})
    s.start('world', 'coordinator', 'robot_0', 'robot_1')
    # The coordinator gives up after 5 s and exits (its log says why: the monitor may not
    # have discovered it in so short a life).
    s.wait_exit(['coordinator'], 30.0)
    assert 'startup timeout: robots [2] sent no initial state' in s.log('coordinator')
    # The coordinator has given up and gone; the late robot waits its own startup
    # deadline (2 s) for a run to join, then stops with the reason.
    s.specs['robot_2'].parameters['startup_timeout_s'] = 2.0
    s.start('robot_2')
    s.wait_exit(['robot_2'], 60.0)
    assert s.children['robot_2'].process.returncode == 1
    assert 'refused: no swarm to join' in s.log('robot_2')


# A robot whose broadcast is lost is dropped: it hears so, or (the status having moved on
# before it looks) finds it fell behind; either is the loss this test injects.
@pytest.mark.node_log_errors(r'dropped from the swarm at iteration', r'fell behind the swarm',
                             r'FAILED at iteration \d+: every robot was lost')
def test_lost_broadcasts_end_the_run_with_what_was_lost(swarm):
    s = swarm(Scenario(robots=4, seed=1, max_iterations=60),
              robot_parameters={'fault_broadcast_loss': 0.05})
    s.start()
    s.spin_until(lambda: s.monitor.finished, 90.0, 'the end of the run')
    final = s.monitor.final
    assert final.phase in (SwarmStatus.PHASE_COMPLETE, SwarmStatus.PHASE_FAILED)
    assert final.reason
    assert s.monitor.lost, 'a 5 % loss over 60 iterations of 4 robots lost nothing'
    for robot, (iteration, reason) in s.monitor.lost.items():
        assert f'robots [{robot}]' in reason or f'robot {robot} ' in reason
        assert 'fault injection' in s.log(f'robot_{robot}')
