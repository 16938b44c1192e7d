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
No result with a gap: what is missed is recovered, or the run says what it lacks.

What the monitor missed comes back from the coordinator, or the run is not complete, naming
the robot and the iterations.

The live tests run real nodes in separate processes over real DDS, watched by a monitor that
throws away some broadcasts on purpose (as a reader starved of CPU, or a robot gone before its
last samples were acknowledged, loses them).
"""

from types import SimpleNamespace

import pytest
from swarm_harness import SwarmProcesses
from swarm_route_core.cli import EXIT_NOT_COMPLETE, exit_status
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.simulator import simulate
from swarm_route_tools.running.monitor import RunMonitor
from swarm_route_tools.running.run_log import (broadcast_check_for, PHASE_COMPLETE,
                                               PHASE_RUNNING, RunLog, spans)


SCENARIO = Scenario(robots=3, seed=2, max_iterations=150)   # COMPLETE headless


def _discarding(drop):
    """Return a monitor class that throws away the broadcasts ``drop(robot, iteration)``."""
    class DiscardingMonitor(RunMonitor):
        discarded = []

        def broadcast_callback(self, msg):
            if drop(int(msg.robot_id), int(msg.iteration)):
                self.discarded.append((int(msg.robot_id), int(msg.iteration)))
                return
            super().broadcast_callback(msg)
    return DiscardingMonitor


@pytest.fixture
def headless():
    resolved = resolve(SCENARIO)
    return resolved, simulate(resolved)


@pytest.mark.ros
def test_broadcasts_the_monitor_lost_come_back_from_the_coordinators_history(
        ros_context, tmp_path, headless):
    resolved, expected = headless
    last = expected.iterations
    # Robot 1 loses two iterations mid-run (what follows is held until they are back);
    # robot 0 its last two, after which nothing more of it comes.
    lost = {(1, 3), (1, 4), (0, last - 1), (0, last)}
    swarm = SwarmProcesses(ros_context, resolved, tmp_path,
                           monitor_factory=_discarding(lambda r, k: (r, k) in lost),
                           check=broadcast_check_for(resolved))
    try:
        swarm.start()
        swarm.spin_until(lambda: swarm.monitor.finished, 90.0, 'the whole run')
        record = swarm.monitor.record(resolved, 0.0)
    finally:
        swarm.close()
    # Robot 0's last two may still be on their way when the history has already filled
    # them in (the monitor then ends): every one thrown away by then was recovered.
    discarded = set(swarm.monitor.discarded)
    assert {(1, 3), (1, 4)} <= discarded <= lost
    assert swarm.monitor.recovered >= len(discarded)
    assert record.complete, record.reason
    assert record.routes == expected.routes
    assert record.avoidance == expected.avoidance


@pytest.mark.ros
def test_a_gap_nothing_fills_ends_the_run_not_complete_naming_robot_and_iterations(
        ros_context, tmp_path, headless):
    resolved, expected = headless

    class Unrecovered(_discarding(lambda r, k: r == 2 and 5 <= k <= 7)):

        def recover(self, also_asked=False):
            """Ask nobody: as if the coordinator had gone before the question."""

    swarm = SwarmProcesses(ros_context, resolved, tmp_path, monitor_factory=Unrecovered,
                           check=broadcast_check_for(resolved))
    try:
        swarm.start()
        monitor = swarm.monitor
        # Everything but the discarded has come: robot 2's later broadcasts are held.
        swarm.spin_until(lambda: monitor.final is not None and list(monitor.missing()) == [2]
                         and max(monitor.held[2], default=0) == expected.iterations,
                         90.0, 'the outcome and every broadcast not discarded')
        record = monitor.record(resolved, 0.0)
    finally:
        swarm.close()
    assert swarm.monitor.final.phase == PHASE_COMPLETE   # the swarm itself completed
    assert not swarm.monitor.finished
    assert not record.complete
    assert f'robot 2 lacks iterations 5-{expected.iterations}' in record.reason
    assert exit_status(record) == EXIT_NOT_COMPLETE
    assert len(record.routes[2]) == 5 and record.routes[:2] == expected.routes[:2]


def _state(robot, iteration, x):
    point = SimpleNamespace(x=x, y=1.0, z=0.0)
    return SimpleNamespace(robot_id=robot, iteration=iteration, position=point, avoidance=0,
                           discovered_obstacles=[],
                           header=SimpleNamespace(stamp=SimpleNamespace(sec=0, nanosec=0)))


def _status(iteration, phase, active):
    return SimpleNamespace(iteration=iteration, phase=phase, active_robots=active,
                           reason='complete after 6 iterations')


def test_a_log_with_a_gap_is_not_complete_and_says_what_it_lacks():
    # What inspect does with a bag that lost messages: no coordinator to ask.
    log = RunLog(2)
    for k in range(7):
        if k not in (2, 3, 6):
            log.add_broadcast(_state(0, k, 1.0 + k))
        log.add_broadcast(_state(1, k, 2.0 + k))
        log.add_status(_status(k + 1, PHASE_RUNNING, [0, 1]), float(k))
    log.add_status(_status(6, PHASE_COMPLETE, [0, 1]), 7.0)
    assert log.missing() == {0: [2, 3, 6]}
    record = log.record(resolve(Scenario(robots=2)), 1.0)
    assert not record.complete
    assert record.reason.startswith('not complete: the result has a gap (robot 0 lacks '
                                    'iterations 2-3, 6;')
    assert record.reason.endswith('the swarm said: complete after 6 iterations')
    assert len(record.routes[0]) == 2 and len(record.routes[1]) == 7
    # Filled in, the log is whole again.
    for k in (2, 3, 6):
        log.add_broadcast(_state(0, k, 1.0 + k), recovered=True)
    assert log.missing() == {} and log.gap_reason() is None and log.recovered == 3
    assert log.record(resolve(Scenario(robots=2)), 1.0).complete


def test_a_dropped_robot_owes_the_iterations_before_its_drop():
    log = RunLog(2)
    for k in range(4):
        log.add_broadcast(_state(0, k, 1.0 + k))
        if k < 2:
            log.add_broadcast(_state(1, k, 2.0 + k))
        log.add_status(_status(k + 1, PHASE_RUNNING, [0, 1] if k < 3 else [0]), float(k))
    log.add_status(_status(3, PHASE_COMPLETE, [0]), 5.0)
    # Dropped while iteration 3 ran: it owes 0-2 and lacks 2.
    assert log.lost[1][0] == 3
    assert log.missing() == {1: [2]}


def test_spans_reads_like_a_person_would_write_it():
    assert spans([9, 3, 4, 5]) == '3-5, 9'
    assert spans([7]) == '7'
    assert spans([]) == ''
