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
Liveliness: a node whose process dies is noticed within 1.5 s, by DDS, not by a deadline.

Real nodes in separate processes; the step deadline is 10 s, so a drop within 1.5 s of the
kill can only come from the liveliness lease (1 s). The time is measured from the kill to the
stamp of the coordinator's status that says so.
"""

import signal
import time

import pytest
from swarm_harness import SwarmProcesses
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_msgs.msg import SwarmStatus
from swarm_route_tools.running.launcher import Deadlines
from swarm_route_tools.running.monitor import RunMonitor
from swarm_route_util.interfaces import PRESENCE_TOPIC, robot_topic

pytestmark = pytest.mark.ros

NOTICED_WITHIN_S = 1.5
DEADLINES = Deadlines(startup_s=30.0, step_s=10.0)


class StampedMonitor(RunMonitor):
    """A run monitor that keeps every status with its stamp [s]."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.stamped = []

    def status_callback(self, msg):
        stamp = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        self.stamped.append((stamp, msg))
        super().status_callback(msg)


@pytest.fixture
def swarm(ros_context, tmp_path):
    made = []

    def make(scenario):
        made.append(SwarmProcesses(ros_context, resolve(scenario), tmp_path,
                                   deadlines=DEADLINES, monitor_factory=StampedMonitor))
        return made[-1]
    yield make
    for swarm in made:
        swarm.close()


def _kill_at(s, label, iteration):
    s.start()
    s.spin_until(lambda: s.iteration() >= iteration, 60.0, f'iteration {iteration}')
    s.kill(label)
    return time.time()


def test_a_killed_robot_is_dropped_within_1_5_s_for_its_lost_liveliness(swarm):
    s = swarm(Scenario(robots=4, seed=1, max_iterations=150))
    killed = _kill_at(s, 'robot_3', 5)
    s.spin_until(lambda: 3 in s.monitor.lost, 30.0, 'the drop of robot 3')
    dropped = next(stamp for stamp, msg in s.monitor.stamped if 3 not in msg.active_robots)
    assert dropped - killed < NOTICED_WITHIN_S
    lost_at, reason = s.monitor.lost[3]
    assert f'robot 3 dropped at iteration {lost_at}: its liveliness was lost' in reason
    s.spin_until(lambda: s.monitor.finished, 60.0, 'the end of the run')
    assert s.monitor.final.active_robots.tolist() == [0, 1, 2]
    s.wait_exit(['coordinator', 'robot_0', 'robot_1', 'robot_2'], 10.0)


@pytest.mark.node_log_errors(r'FAILED at iteration \d+: the world \(sensing\) lost',
                             r'sensing failed')
def test_a_killed_world_fails_the_run_within_1_5_s_naming_it(swarm):
    s = swarm(Scenario(robots=3, seed=4))
    killed = _kill_at(s, 'world', 3)
    s.spin_until(lambda: s.monitor.final is not None, 30.0, 'the outcome')
    stamp, final = s.monitor.stamped[-1]
    assert final.phase == SwarmStatus.PHASE_FAILED
    assert final.reason.startswith('the world (sensing) lost: its liveliness was lost')
    assert stamp - killed < NOTICED_WITHIN_S
    s.wait_exit(['coordinator', 'robot_0', 'robot_1', 'robot_2'], 10.0)


@pytest.mark.node_log_errors(r'FAILED at iteration \d+: the stand-in bases lost',
                             r'no odometry', r'odometry')
def test_killed_stand_in_bases_fail_the_run_within_1_5_s_naming_them(swarm):
    # Seed 3, the paper's method: not complete within 500 iterations on unicycles (seed 4,
    # or the safe profile, driven bases' default, completes in some 30, about 1 s).
    s = swarm(Scenario(robots=3, seed=3, base='unicycle').with_profile('paper'))
    killed = _kill_at(s, 'bases', 3)
    s.spin_until(lambda: s.monitor.final is not None, 30.0, 'the outcome')
    stamp, final = s.monitor.stamped[-1]
    assert final.phase == SwarmStatus.PHASE_FAILED
    assert final.reason.startswith('the stand-in bases lost: its liveliness was lost')
    assert stamp - killed < NOTICED_WITHIN_S


def _lapse_before_the_start(s, sig):
    # robot_2 is held back, so the swarm cannot gather; robot_1's lease lapses meanwhile.
    s.start('world', 'coordinator', 'robot_0', 'robot_1')
    topic = robot_topic(1, PRESENCE_TOPIC)
    s.spin_until(lambda: s.monitor.get_publishers_info_by_topic(topic)
                 and s.monitor.get_subscriptions_info_by_topic(topic), 60.0,
                 "robot 1's presence and the coordinator's watch of it")
    began = time.monotonic()
    s.spin_until(lambda: time.monotonic() - began > 1.0, 5.0, 'the match')
    s.kill('robot_1', sig)
    s.spin_until(lambda: 'robot 1: its liveliness was lost' in s.log('coordinator'), 10.0,
                 'the lapse of robot 1')
    assert 'waiting for it until the start' in s.log('coordinator')


def test_a_robot_stalled_before_the_start_is_waited_for(swarm):
    # A process starved of CPU while a large swarm starts misses its lease and asserts
    # again: the start goes on with it (SIGSTOP, then SIGCONT, stands in for the starving).
    s = swarm(Scenario(robots=3, seed=1, max_iterations=60))
    _lapse_before_the_start(s, signal.SIGSTOP)
    s.kill('robot_1', signal.SIGCONT)
    s.start('robot_2')
    s.spin_until(lambda: s.monitor.finished, 60.0, 'the end of the run')
    assert s.monitor.lost == {}
    assert s.monitor.final.active_robots.tolist() == [0, 1, 2]


@pytest.mark.node_log_errors(r'FAILED at iteration 0: robot 1 lost before the start')
def test_a_robot_dead_before_the_start_fails_it_once_the_others_are_in(swarm):
    s = swarm(Scenario(robots=3, seed=1, max_iterations=60))
    _lapse_before_the_start(s, signal.SIGKILL)
    s.start('robot_2')
    s.spin_until(lambda: s.monitor.final is not None, 30.0, 'the outcome')
    assert s.monitor.final.phase == SwarmStatus.PHASE_FAILED
    assert s.monitor.final.reason.startswith('robot 1 lost before the start: its liveliness')
