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
Measure the safe profile headless on the paper scenario and the hard worlds.

Run in the project's environment: ``eval "$(./swarm-route env)"; python3
tools/measure_safe.py [--seeds 1-20] [--jobs 2] [WORLD.yaml ...]``. Each world runs with 6 to
12 robots and every seed; prints one Markdown row per world: runs complete, runs with a
route segment through an obstacle, with a step longer than v_max, with a pair of robots
closer than two radii, median iterations, median iterations over the straight-line bound,
and the median route length over the obstacle-free optimum (all robots of all runs).
"""

import argparse
from multiprocessing import Pool
import statistics

from swarm_route_coordinator.result import result_dict
from swarm_route_coordinator.simulator import simulate
from swarm_route_world.scenario import load_scenario, resolve

WORLDS = ('scenarios/paper.yaml', 'scenarios/hard/clutter.yaml',
          'scenarios/hard/corridor.yaml', 'scenarios/hard/long_wall.yaml',
          'scenarios/hard/thin_walls.yaml', 'scenarios/hard/u_trap.yaml')
# Slack on the step length and pair distance checks: float rounding, not motion.
TOLERANCE = 1e-9


def seed_range(text: str) -> range:
    """Return the seeds of ``FIRST-LAST``."""
    first, _, last = text.partition('-')
    return range(int(first), int(last or first) + 1)


def run(job):
    """Return one run: complete, crossing, long step, close pair, iterations, bound, ratios."""
    path, seed, robots = job
    scenario = load_scenario(path).with_overrides(robots=robots, seed=seed).with_profile('safe')
    result = result_dict(simulate(resolve(scenario)))
    v = result['violations']
    radius = scenario.robot_radius
    lengths = [robot['path_length'] / optimum for robot, optimum in
               zip(result['robots'], result['optimal_path_length']) if optimum > 0]
    return (result['complete'], v['segment_crossings'] > 0,
            max(r['max_step'] for r in result['robots']) > scenario.v_max + TOLERANCE,
            v['min_robot_distance'] is not None
            and v['min_robot_distance'] < 2 * radius - TOLERANCE,
            result['iterations'], result['lower_bound_iterations'], lengths)


def row(path: str, runs) -> str:
    """Return the Markdown row of one world's runs."""
    name = path.rsplit('/', 1)[-1].removesuffix('.yaml')
    lengths = [x for r in runs for x in r[6]]
    return (f'| {name} | {sum(r[0] for r in runs)}/{len(runs)} | {sum(r[1] for r in runs)} '
            f'| {sum(r[2] for r in runs)} | {sum(r[3] for r in runs)} '
            f'| {statistics.median(r[4] for r in runs):g} '
            f'| {statistics.median(r[4] / r[5] for r in runs):.3f} '
            f'| {statistics.median(lengths):.3f} |')


def main() -> None:
    """Measure and print the rows."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('worlds', nargs='*', default=WORLDS, help='scenario files')
    parser.add_argument('--seeds', type=seed_range, default=seed_range('1-20'),
                        help='seeds FIRST-LAST (default 1-20)')
    parser.add_argument('--jobs', type=int, default=2, help='processes (default 2)')
    args = parser.parse_args()
    print('| world | complete | runs with a crossing | runs with a step > v_max '
          '| runs with a pair < 2r | median iterations | median iterations / bound '
          '| median length / optimum |')
    print('| --- | --- | --- | --- | --- | --- | --- | --- |')
    with Pool(args.jobs) as pool:
        for path in args.worlds:
            jobs = [(path, seed, robots) for seed in args.seeds for robots in range(6, 13)]
            print(row(path, pool.map(run, jobs)), flush=True)


if __name__ == '__main__':
    main()
