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
Run the paper's setup over several seeds as episodes of one served swarm; print a table.

Start a swarm first (``./swarm-route serve``, the same robot count), then, in the
environment of ``eval "$(./swarm-route env)"``::

    python examples/episodes_over_seeds.py --seeds 1 2 3

Each seed is a reset (``/swarm/reset``: new obstacles, starts and streams, the robots back
at their starts) and then the scenario's goal. Exit status 0 if every episode was COMPLETE.
"""

import argparse
import sys
import time

from swarm_route_core.scenario import resolve, Scenario
from swarm_route_tools.running.goal_client import outcome_name
from swarm_route_tools.running.navigator import SwarmNavigator


def main():
    """Run one episode per seed; print a row for each, then the mean iterations."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--seeds', nargs='+', type=int, default=[1, 2, 3])
    parser.add_argument('--robots', type=int, default=None,
                        help="the served swarm's robot count (default: the paper's)")
    parser.add_argument('--timeout', type=float, default=60.0,
                        help='how long to wait for the swarm [s]')
    args = parser.parse_args()
    rows = []
    with SwarmNavigator() as swarm:
        swarm.wait_until_ready(args.timeout)
        for seed in args.seeds:
            scenario = Scenario(seed=seed) if args.robots is None else \
                Scenario(seed=seed, robots=args.robots)
            target = resolve(scenario).scenario.target
            began = time.monotonic()
            swarm.reset(seed=seed, scenario=scenario, timeout=args.timeout)
            swarm.go_to(*target)
            while not swarm.is_task_complete():
                pass
            result = swarm.get_result()
            rows.append((seed, outcome_name(result), result.iterations, result.robots_arrived,
                         time.monotonic() - began))
    print(f'{"seed":>4}  {"outcome":<15}{"iterations":>10}{"arrived":>9}{"wall [s]":>10}')
    for seed, outcome, iterations, arrived, wall in rows:
        print(f'{seed:>4}  {outcome:<15}{iterations:>10}{arrived:>9}{wall:>10.1f}')
    mean = sum(row[2] for row in rows) / len(rows)
    print(f'mean iterations {mean:.1f} over {len(rows)} seeds')
    return 0 if all(row[1] == 'COMPLETE' for row in rows) else 1


if __name__ == '__main__':
    sys.exit(main())
