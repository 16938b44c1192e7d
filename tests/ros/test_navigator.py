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

"""SwarmNavigator and the example scripts against ``./swarm-route serve``: real DDS."""

import math
from pathlib import Path
import subprocess
import sys
import time

from action_msgs.msg import GoalStatus
import pytest
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.simulator import simulate, simulate_goals
from swarm_route_tools.running.goal_client import outcome_name
from swarm_route_tools.running.navigator import (GoalRefused, NoSwarm, ResetRefused,
                                                 SwarmError, SwarmNavigator)
from test_serve_command import GOTO_TIMEOUT, serving

pytestmark = pytest.mark.ros

EXAMPLES = Path(__file__).resolve().parents[2] / 'examples'
SERVE_TIMEOUT = 90.0   # [s] from serve's start to an IDLE swarm on a loaded machine


def example(name, *arguments):
    return subprocess.run([sys.executable, str(EXAMPLES / name), *arguments],
                          capture_output=True, text=True, timeout=3 * GOTO_TIMEOUT)


def test_without_a_swarm_it_says_so_and_bad_input_is_refused_at_once(ros_domain_id):
    with SwarmNavigator(ros_domain_id) as swarm:
        began = time.monotonic()
        with pytest.raises(NoSwarm, match='no swarm serves /swarm/navigate'):
            swarm.wait_until_ready(timeout=1.0)
        assert 1.0 <= time.monotonic() - began < 5.0
        for x, y in ((math.nan, 1.0), (1.0, math.inf), ('3', 4.0)):
            with pytest.raises(ValueError, match='must be a finite number'):
                swarm.go_to(x, y)
        with pytest.raises(ValueError, match='max_iterations'):
            swarm.go_to(1.0, 1.0, max_iterations=-1)
        with pytest.raises(SwarmError, match='no goal was sent'):
            swarm.is_task_complete()
        assert swarm.get_result() is None and swarm.get_feedback() is None


def test_goals_feedback_refusal_and_reset(ros_domain_id, tmp_path):
    # serve runs the safe profile unless told otherwise (issue 33); a reset to a scenario
    # runs that scenario's own profile (the paper's here).
    resolved = resolve(Scenario(robots=6, seed=2).with_profile('safe'))
    _, (expected,) = simulate_goals(resolved, [((18.0, 18.0), 500)])
    seen = []
    with serving('--robots', '6', '--seed', '2', cwd=tmp_path) as (_, lines), \
            SwarmNavigator(ros_domain_id, feedback=seen.append) as swarm:
        swarm.wait_until_ready(SERVE_TIMEOUT)
        swarm.go_to(18.0, 18.0)
        while not swarm.is_task_complete():
            pass
        result = swarm.get_result()
        assert (outcome_name(result), result.iterations, result.robots_arrived) == \
            ('COMPLETE', expected.iterations, 6)
        assert [f.iteration for f in seen] == sorted(f.iteration for f in seen)
        assert swarm.get_feedback() is seen[-1] and seen[-1].robots_active == 6
        with pytest.raises(GoalRefused, match='lies outside the world') as refused:
            swarm.go_to(25.0, 3.0)
        assert outcome_name(refused.value.result) == 'REJECTED'
        # (A cancel: test_a_cancel_ends_the_goal_after_the_step_in_progress.)
        with pytest.raises(ResetRefused, match='one swarm serves one robot count'):
            swarm.reset(seed=4, scenario=Scenario(robots=7))
        # A new episode: the same run as a swarm started for seed 5.
        fresh = simulate(resolve(Scenario(robots=6, seed=5)))
        swarm.reset(seed=5, scenario=Scenario(robots=6, seed=5))
        swarm.go_to(18.0, 18.0)
        while not swarm.is_task_complete():
            pass
        assert swarm.get_result().iterations == fresh.iterations
        lines.wait_for('IDLE at iteration', 10.0)


def test_a_cancel_ends_the_goal_after_the_step_in_progress(ros_domain_id, tmp_path):
    # The cancel goes out right after the first feedback, which can come in before the
    # answer that accepted the goal: the client then sends it once that answer is in (it
    # was dropped, and every try ran on to COMPLETE). On the stand-in's bases at real time
    # a step takes seconds (0.3 units/s, steps of up to 1 unit), so the cancel reaches the
    # swarm within the goal's first steps however loaded the machine; an ideal swarm's
    # 15-step goal is over in 0.3 s.
    with serving('--robots', '3', '--seed', '2', '--base', 'unicycle',
                 '--real-time-factor', '1', cwd=tmp_path), \
            SwarmNavigator(ros_domain_id) as swarm:
        swarm.wait_until_ready(SERVE_TIMEOUT)
        swarm.go_to(18.0, 18.0)
        result = swarm.cancel()
        assert outcome_name(result) == 'CANCELED', result
        assert swarm.goal_status == GoalStatus.STATUS_CANCELED
        assert 'canceled by the client after' in result.reason and result.iterations < 10
        # The swarm is IDLE again and takes the next goal.
        swarm.go_to(4.0, 4.0, max_iterations=1)
        while not swarm.is_task_complete():
            pass
        after = swarm.get_result()
        assert outcome_name(after) in ('COMPLETE', 'MAX_ITERATIONS') and after.iterations <= 1


def test_the_examples_run_against_a_served_swarm(ros_domain_id, tmp_path):
    # serve runs the safe profile unless told otherwise (issue 33); a reset to a scenario
    # runs that scenario's own profile (the paper's here).
    resolved = resolve(Scenario(robots=6, seed=2).with_profile('safe'))
    targets = [(18.0, 18.0), (10.0, 10.0)]
    _, outcomes = simulate_goals(resolved, [(t, 500) for t in targets])
    seeds = (2, 5)   # both COMPLETE with 6 robots (1 and 3 reach max_iterations)
    fresh = [simulate(resolve(Scenario(robots=6, seed=seed))) for seed in seeds]
    with serving('--robots', '6', '--seed', '2', cwd=tmp_path) as (_, lines):
        lines.wait_for('IDLE at iteration 0', SERVE_TIMEOUT)
        goals = example('goals_in_a_row.py', '18,18', '10,10')
        assert goals.returncode == 0, goals.stdout + goals.stderr
        assert goals.stdout.splitlines() == [
            f'goal ({x:g}, {y:g}): COMPLETE after {o.iterations} iterations, 6 robots arrived'
            for (x, y), o in zip(targets, outcomes)]
        episodes = example('episodes_over_seeds.py', '--robots', '6', '--seeds',
                           *map(str, seeds))
        assert episodes.returncode == 0, episodes.stdout + episodes.stderr
        table = episodes.stdout.splitlines()
        assert table[0].split() == ['seed', 'outcome', 'iterations', 'arrived', 'wall', '[s]']
        rows = [line.split()[:4] for line in table[1:1 + len(seeds)]]
        assert rows == [[str(seed), 'COMPLETE', str(record.iterations), '6']
                        for seed, record in zip(seeds, fresh)]
        mean = sum(r.iterations for r in fresh) / len(fresh)
        assert table[-1] == f'mean iterations {mean:.1f} over {len(seeds)} seeds'
