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

"""The failure classifier: a hand-made route for each class and each rule's edge."""

import pytest
from swarm_route_core.judge.failure_modes import (classify, CROSSING, ORBITING, parse_failure,
                                                  robot_class, TRAP_WINDOW, TRAPPED, UNFINISHED)
from swarm_route_core.result import result_dict, RunRecord
from swarm_route_core.scenario import ResolvedScenario, Scenario
from swarm_route_core.world.geometry import Rectangle

TARGET = (18.0, 18.0)
RADIUS = 1.0   # completion radius and v_max of the paper's sensor range 2


def along_x(distances):
    """Return a route whose distances to TARGET along the line y = 18 are ``distances``."""
    return [(TARGET[0] - d, TARGET[1]) for d in distances]


def test_a_robot_ending_in_the_completion_disk_has_no_class():
    assert robot_class(along_x([5.0, 3.0, 1.0]), TARGET, RADIUS, 1.0) == ''


@pytest.mark.parametrize('end, kind', [(1.0 + 1e-9, ORBITING), (2.5, ORBITING),
                                       (3.0, ORBITING), (3.0 + 1e-9, TRAPPED)])
def test_a_robot_ending_within_three_radii_orbits(end, kind):
    # The route hovers at ``end`` for the whole window: orbiting up to 3 r, trapped beyond.
    route = along_x([10.0] + [end] * (TRAP_WINDOW + 5))
    assert robot_class(route, TARGET, RADIUS, 1.0) == kind


def test_a_robot_circling_the_target_orbits():
    circle = [(TARGET[0] + 2.0 * c, TARGET[1] + 2.0 * s)
              for c, s in [(1, 0), (0, 1), (-1, 0), (0, -1)] * 20]
    assert robot_class(circle, TARGET, RADIUS, 1.0) == ORBITING


def test_a_far_robot_without_progress_in_the_window_is_trapped():
    # It came to 8 units before the window and oscillates between 8 and 9 inside it.
    route = along_x([20.0, 14.0, 8.0] + [9.0, 8.0] * TRAP_WINDOW)
    assert robot_class(route, TARGET, RADIUS, 1.0) == TRAPPED


def test_a_far_robot_still_approaching_is_unfinished():
    route = along_x([10.0 + 0.1 * k for k in range(TRAP_WINDOW + 10)][::-1])
    assert robot_class(route, TARGET, RADIUS, 1.0) == UNFINISHED


@pytest.mark.parametrize('gain, kind', [(0.5, UNFINISHED), (0.5 - 1e-9, TRAPPED)])
def test_progress_of_half_a_step_in_the_window_is_the_edge(gain, kind):
    # Best before the window: 8; best inside it: 8 - gain.
    route = along_x([8.0] + [8.5] * (TRAP_WINDOW - 1) + [8.0 - gain])
    assert robot_class(route, TARGET, RADIUS, 1.0) == kind


def test_a_robot_that_never_moved_is_trapped():
    assert robot_class(along_x([10.0]), TARGET, RADIUS, 1.0) == TRAPPED
    assert robot_class(along_x([10.0] * 3), TARGET, RADIUS, 1.0) == TRAPPED


def _result(routes, obstacles=(), lost=None):
    scenario = Scenario(robots=len(routes), obstacles=tuple(obstacles),
                        random_obstacles=(0, 2.0, 2.0), max_iterations=len(routes[0]) - 1)
    resolved = ResolvedScenario(scenario, tuple(obstacles), tuple(r[0] for r in routes))
    complete = all(abs(r[-1][0] - TARGET[0]) + abs(r[-1][1] - TARGET[1]) <= RADIUS
                   for r in routes)
    record = RunRecord(resolved, complete, len(routes[0]) - 1, 'fixture', routes,
                       [[0] * (len(r) - 1) for r in routes], lost=lost or {})
    return result_dict(record)


def test_a_run_gathers_its_robots_classes_and_crossings_in_report_order():
    wall = Rectangle(0, 5.0, 17.0, 6.0, 19.0)
    crossing = along_x([14.0, 11.0, 9.0, 4.0, 0.0])      # x 4 -> 7 jumps the wall at x 5-6
    trapped = along_x([15.0, 16.0, 16.0, 16.0, 16.0])
    orbiting = along_x([5.0, 4.0, 3.0, 2.0, 2.0])
    failure = classify(_result([crossing, trapped, orbiting], [wall]))
    assert failure.classes == (TRAPPED, ORBITING, CROSSING)
    assert failure.robots == {1: TRAPPED, 2: ORBITING}
    assert failure.crossing_segments == 1
    assert failure.text == 'trapped+orbiting+crossing'
    assert parse_failure(failure.text) == failure.classes


def test_a_clean_complete_run_has_no_class_and_a_lost_robot_is_left_out():
    done = along_x([3.0, 2.0, 1.0, 0.5])
    assert classify(_result([done, done])).text == ''
    stuck = along_x([16.0] * 4)
    assert classify(_result([done, stuck])).classes == (TRAPPED,)
    assert classify(_result([done, stuck], lost={1: (2, 'stopped')})).classes == ()


def test_an_unknown_class_in_runs_csv_is_refused():
    assert parse_failure('') == ()
    with pytest.raises(ValueError, match="'stuck'"):
        parse_failure('trapped+stuck')
