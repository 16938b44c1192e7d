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
Measure the safe profile on driven unicycle bases headless (``simulate --base unicycle``).

Run in the project's environment: ``eval "$(./swarm-route env)"; python3
tools/measure_driven.py [--seeds 1-20] [--robots 9] [--hard-seeds FIRST-LAST] [--jobs 2]
[WORLD.yaml ...]``. The paper scenario runs every seed; each world of ``scenarios/hard/`` (or
each file named) runs as its file says, or with each of ``--hard-seeds``. Prints one Markdown
row per world: runs, runs complete, driven samples inside an obstacle, sample-to-sample
segments through one, the least distance between two robots at any sample over two radii,
the driven route length over the length along the iterations' positions (all robots of all
runs: least, median, largest), and the median simulated time.
Exit status 1 if any run misses a goal of issue 16 (not complete, a violation, a pair closer
than two radii, or a driven length more than 10 % off).
"""

import argparse
import glob
from multiprocessing import Pool
import statistics
import sys

from swarm_route_core.result import result_dict
from swarm_route_core.scenario import load_scenario, resolve, Scenario
from swarm_route_core.simulator import simulate

PAPER = 'paper (scenarios/paper.yaml)'


def seed_range(text: str) -> range:
    """Return the seeds of ``FIRST-LAST``."""
    first, _, last = text.partition('-')
    return range(int(first), int(last or first) + 1)


def measure(task):
    """Run one driven scenario; return the figures of its row."""
    name, scenario = task
    result = result_dict(simulate(resolve(scenario)))
    v = result['violations']
    return name, {
        'complete': result['complete'],
        'inside': v['inside_obstacle'],
        'crossings': v['segment_crossings'],
        'separation': v['min_robot_distance'] / (2 * scenario.robot_radius),
        'ratios': [r['path_length'] / r['route_length'] for r in result['robots']
                   if r['route_length'] > 0],
        'sim_time_s': result['sim_time_s'],
    }


def tasks(args):
    """Return every (world name, scenario) to run."""
    paper = load_scenario('scenarios/paper.yaml').with_profile('safe')
    runs = [(PAPER, paper.with_overrides(base='unicycle', seed=seed, robots=args.robots))
            for seed in seed_range(args.seeds)]
    for path in args.worlds or sorted(glob.glob('scenarios/hard/*.yaml')):
        scenario = load_scenario(path)
        if scenario.is_paper:
            scenario = scenario.with_profile('safe')
        seeds = seed_range(args.hard_seeds) if args.hard_seeds else [scenario.seed]
        runs += [(path, scenario.with_overrides(base='unicycle', seed=seed)) for seed in seeds]
    return runs


def main() -> int:
    """Measure and print the table; return 1 if a goal is missed."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--seeds', default='1-20', help='seeds of the paper scenario (1-20)')
    parser.add_argument('--robots', type=int, default=Scenario().robots,
                        help='robots on the paper scenario (9)')
    parser.add_argument('--hard-seeds', metavar='FIRST-LAST',
                        help="seeds of the other worlds (default: each file's own)")
    parser.add_argument('--jobs', type=int, default=2, help='runs at once (2)')
    parser.add_argument('worlds', nargs='*', help='worlds besides the paper scenario '
                        '(default: scenarios/hard/*.yaml)')
    args = parser.parse_args()
    with Pool(args.jobs) as pool:
        measured = pool.map(measure, tasks(args))
    print('| world | runs | complete | inside | crossings | least distance / two radii '
          '| driven / route length (min, median, max) | median simulated time [s] |')
    print('| --- | --- | --- | --- | --- | --- | --- | --- |')
    missed = False
    for name in dict.fromkeys(name for name, _ in measured):
        rows = [row for world, row in measured if world == name]
        ratios = [ratio for row in rows for ratio in row['ratios']]
        least = min(row['separation'] for row in rows)
        complete = sum(row['complete'] for row in rows)
        inside = sum(row['inside'] for row in rows)
        crossings = sum(row['crossings'] for row in rows)
        print(f'| {name} | {len(rows)} | {complete} | {inside} | {crossings} | {least:.3f} '
              f'| {min(ratios):.4f}, {statistics.median(ratios):.4f}, {max(ratios):.4f} '
              f"| {statistics.median(row['sim_time_s'] for row in rows):.0f} |")
        missed |= (complete < len(rows) or inside or crossings or least < 1.0
                   or max(abs(r - 1.0) for r in ratios) > 0.10)
    return 1 if missed else 0


if __name__ == '__main__':
    sys.exit(main())
