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
Send a served swarm to goals in a row and print each one's result.

Start a swarm first (``./swarm-route serve``), then, in the environment of
``eval "$(./swarm-route env)"``::

    python examples/goals_in_a_row.py 18,18 10,10 3,17

Each goal begins where the last one left the robots. Exit status 0 if every goal was
COMPLETE, 1 otherwise.
"""

import argparse
import sys

from swarm_route_tools.running.goal_client import outcome_name
from swarm_route_tools.running.navigator import GoalRefused, SwarmNavigator


def point(text):
    """Parse ``X,Y`` [units]."""
    x, y = text.split(',')
    return float(x), float(y)


def main():
    """Run the goals one after the other; print one line for each."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('goals', nargs='+', type=point, metavar='X,Y')
    parser.add_argument('--timeout', type=float, default=60.0,
                        help='how long to wait for the swarm [s]')
    args = parser.parse_args()
    complete = True
    with SwarmNavigator() as swarm:
        swarm.wait_until_ready(args.timeout)
        for x, y in args.goals:
            try:
                swarm.go_to(x, y)
            except GoalRefused as refused:
                print(f'goal ({x:g}, {y:g}): REJECTED: {refused.result.reason}')
                complete = False
                continue
            while not swarm.is_task_complete():
                pass
            result = swarm.get_result()
            print(f'goal ({x:g}, {y:g}): {outcome_name(result)} after {result.iterations} '
                  f'iterations, {result.robots_arrived} robots arrived')
            complete = complete and outcome_name(result) == 'COMPLETE'
    return 0 if complete else 1


if __name__ == '__main__':
    sys.exit(main())
