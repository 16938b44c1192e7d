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
tools/measure_safe.py [--seeds 1-20] [--jobs 2] [--ablation] [WORLD.yaml ...]``. Each world
runs with 6 to 12 robots and every seed; prints one Markdown row per world: runs complete,
runs with a route segment through an obstacle, with a step longer than v_max, with a pair of
robots closer than two radii, median iterations, median iterations over the straight-line
bound, and the median route length over the obstacle-free optimum (all robots of all runs).
With ``--ablation`` it prints instead one row per configuration on the first world: the
paper's method, the paper's method with each safe option alone, the safe profile, and the
safe profile without each option; there "spread" is the median over runs of the largest
distance of a robot from the target when the run ends, and a step counts as longer than
v_max without any rounding slack.
"""

import argparse
import math
from multiprocessing import Pool
import statistics

from swarm_route_core.result import result_dict
from swarm_route_core.scenario import load_scenario, PROFILE_OPTIONS, resolve
from swarm_route_core.simulator import simulate

WORLDS = ('scenarios/paper.yaml', 'scenarios/hard/clutter.yaml',
          'scenarios/hard/corridor.yaml', 'scenarios/hard/long_wall.yaml',
          'scenarios/hard/thin_walls.yaml', 'scenarios/hard/u_trap.yaml')
# Slack on the step length and pair distance checks: float rounding, not motion.
TOLERANCE = 1e-9


def seed_range(text: str) -> range:
    """Return the seeds of ``FIRST-LAST``."""
    first, _, last = text.partition('-')
    return range(int(first), int(last or first) + 1)


def configurations():
    """Return the ablation's configurations: (name, profile, safety options changed)."""
    paper, safe = PROFILE_OPTIONS['paper'], PROFILE_OPTIONS['safe']
    options = [key for key in paper if key != 'predict_motion']   # static worlds only
    names = {'robot_radius': 'robot_radius', 'convergence': 'convergence'}
    rows = [('paper', 'paper', {})]
    rows += [(f'paper + {names.get(k, k)}', 'paper', {k: safe[k]}) for k in options]
    rows += [('safe', 'safe', {})]
    rows += [(f'safe without {k}' + (' (inertia 1.0)' if k == 'convergence' else ''), 'safe',
              {k: paper[k]}) for k in options]
    return rows


def run(job):
    """Return one run's measures (see :func:`row` and :func:`ablation_row`)."""
    path, seed, robots, profile, changes = job
    scenario = load_scenario(path).with_overrides(robots=robots, seed=seed)
    scenario = scenario.with_profile(profile).with_overrides(**changes)
    result = result_dict(simulate(resolve(scenario)))
    v = result['violations']
    radius = scenario.robot_radius or scenario.with_profile('safe').robot_radius
    lengths = [robot['path_length'] / optimum for robot, optimum in
               zip(result['robots'], result['optimal_path_length']) if optimum > 0]
    longest = max(r['max_step'] for r in result['robots'])
    spread = max(math.dist(r['route'][-1], scenario.target) for r in result['robots'])
    return {'complete': result['complete'], 'crossing': v['segment_crossings'] > 0,
            'long_step': longest > scenario.v_max + TOLERANCE,
            'any_long_step': longest > scenario.v_max,
            'close_pair': v['min_robot_distance'] is not None
            and v['min_robot_distance'] < 2 * radius - TOLERANCE,
            'iterations': result['iterations'], 'bound': result['lower_bound_iterations'],
            'lengths': lengths, 'spread': spread}


def _count(runs, key: str) -> int:
    return sum(bool(r[key]) for r in runs)


def row(path: str, runs) -> str:
    """Return the Markdown row of one world's runs."""
    name = path.rsplit('/', 1)[-1].removesuffix('.yaml')
    lengths = [x for r in runs for x in r['lengths']]
    return (f'| {name} | {_count(runs, "complete")}/{len(runs)} | {_count(runs, "crossing")} '
            f'| {_count(runs, "long_step")} | {_count(runs, "close_pair")} '
            f'| {statistics.median(r["iterations"] for r in runs):g} '
            f'| {statistics.median(r["iterations"] / r["bound"] for r in runs):.3f} '
            f'| {statistics.median(lengths):.3f} |')


def ablation_row(name: str, runs) -> str:
    """Return the Markdown row of one configuration's runs."""
    done = [r['iterations'] for r in runs if r['complete']]
    return (f'| {name} | {_count(runs, "complete")}/{len(runs)} '
            f'| {statistics.median(done) if done else "-":g} '
            f'| {statistics.median(r["iterations"] / r["bound"] for r in runs):.2f} '
            f'| {_count(runs, "crossing")} | {_count(runs, "any_long_step")} '
            f'| {_count(runs, "close_pair")} '
            f'| {statistics.median(r["spread"] for r in runs):.2f} |')


def main() -> None:
    """Measure and print the rows."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('worlds', nargs='*', default=WORLDS, help='scenario files')
    parser.add_argument('--seeds', type=seed_range, default=seed_range('1-20'),
                        help='seeds FIRST-LAST (default 1-20)')
    parser.add_argument('--jobs', type=int, default=2, help='processes (default 2)')
    parser.add_argument('--ablation', action='store_true',
                        help='each option alone and the safe profile without each option')
    args = parser.parse_args()

    def jobs(path, profile='safe', changes=None):
        return [(path, seed, robots, profile, changes or {})
                for seed in args.seeds for robots in range(6, 13)]
    with Pool(args.jobs) as pool:
        if args.ablation:
            print('| configuration | complete | median iterations (complete) '
                  '| iterations / bound | runs with a crossing | runs with a step > v_max '
                  '| runs with a pair < 2r | spread |')
            print('| --- | --- | --- | --- | --- | --- | --- | --- |')
            for name, profile, changes in configurations():
                runs = pool.map(run, jobs(args.worlds[0], profile, changes))
                print(ablation_row(name, runs), flush=True)
            return
        print('| world | complete | runs with a crossing | runs with a step > v_max '
              '| runs with a pair < 2r | median iterations | median iterations / bound '
              '| median length / optimum |')
        print('| --- | --- | --- | --- | --- | --- | --- | --- |')
        for path in args.worlds:
            print(row(path, pool.map(run, jobs(path))), flush=True)


if __name__ == '__main__':
    main()
