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
Measure robots that see (issue 28) headless: scans against corners, and their price.

Run in the project's environment: ``eval "$(./swarm-route env)"; python3
tools/measure_scans.py [--seeds 1-20] [--hard-seeds 1-5] [--jobs 2] [--unseen N]
[--moving-seeds 1-10] [--only-moving] [--only-unseen]``. Prints Markdown tables
(docs/sensing.md shows them):

1. the paper scenario, 9 robots, the safe profile: corners, scans without noise, and scans
   with range noise sigma 0.02 and 5 % dropouts;
2. every static world of ``scenarios/hard/``, the safe profile, corners and scans;
3. the paper's profile (its method exactly) with corners and with scans;
4. with ``--unseen N``, the first N unseen worlds of each kind of ``measure_unseen.py``
   (seed 2, 9 robots, safe profile) with scans, without and with noise and dropouts;
5. with ``--moving-seeds``, every world of ``scenarios/hard/`` with moving obstacles, the
   safe profile, corners and scans (without and with noise and dropouts), with the steps
   that met a true moving obstacle on the way (``violations.moving_contacts``) besides;
   ``--only-moving`` prints this table alone (``--only-unseen`` the unseen worlds' alone).

Each row: runs complete, the median iterations (and its ratio to corners' median on the
same seeds), positions inside a true obstacle, route segments through one, and the closest
two robots came over every run.
"""

import argparse
from multiprocessing import Pool
import os
import statistics
import sys

from swarm_route_core.result import result_dict
from swarm_route_core.scenario import load_scenario, resolve
from swarm_route_core.simulator import simulate

PAPER = 'scenarios/paper.yaml'
# The static hard worlds (scans do not track moving obstacles: hard/moving.yaml is refused).
HARD = ('clutter', 'corridor', 'long_wall', 'thin_walls', 'u_trap')
MOVING = ('moving', 'moving_bars', 'moving_fast', 'moving_lanes')
NOISY = {'sensor_noise_sigma': 0.02, 'sensor_dropout': 0.05}


def seed_range(text: str) -> range:
    """Return the seeds of ``FIRST-LAST``."""
    first, _, last = text.partition('-')
    return range(int(first), int(last or first) + 1)


def run(job):
    """Return one run's measures: complete, iterations, inside, crossings, closest pair."""
    path, seed, profile, sensing, changes = job
    if isinstance(path, tuple):   # an unseen world: (kind, index)
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        from measure_unseen import unseen_worlds
        kind, index = path
        scenario = list(unseen_worlds(kind, index + 1))[index].with_profile(profile)
    else:
        scenario = load_scenario(path).with_profile(profile)
    scenario = scenario.with_overrides(seed=seed, robots=9, sensing=sensing, **changes)
    result = result_dict(simulate(resolve(scenario)))
    v = result['violations']
    return (result['complete'], result['iterations'], v['inside_obstacle'],
            v['segment_crossings'], v['min_robot_distance'], v.get('moving_contacts', 0))


def row(name, runs, reference=None, contacts=False):
    """Return one Markdown row of ``runs`` (and the median's ratio to ``reference``'s)."""
    median = statistics.median(r[1] for r in runs)
    ratio = f'{median / statistics.median(r[1] for r in reference):.2f}' if reference else '-'
    met = f' {sum(r[5] for r in runs)} |' if contacts else ''
    return (f'| {name} | {sum(r[0] for r in runs)}/{len(runs)} | {median:g} | {ratio} | '
            f'{sum(r[2] for r in runs)} | {sum(r[3] for r in runs)} |{met} '
            f'{min(r[4] for r in runs):.3f} |')


HEADER = ('| runs | complete | median iterations | x corners | positions inside | '
          'crossings | closest pair |\n| --- | --- | --- | --- | --- | --- | --- |')


def main():
    """Run every table's runs on a pool and print the tables."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--seeds', type=seed_range, default=seed_range('1-20'))
    parser.add_argument('--hard-seeds', type=seed_range, default=seed_range('1-5'))
    parser.add_argument('--jobs', type=int, default=2)
    parser.add_argument('--unseen', type=int, default=0, metavar='N')
    parser.add_argument('--moving-seeds', type=seed_range, default=None)
    parser.add_argument('--only-moving', action='store_true')
    parser.add_argument('--only-unseen', action='store_true')
    args = parser.parse_args()
    if args.only_moving:
        moving_table(args)
        return
    if args.only_unseen:
        unseen_table(args)
        return
    groups = {}
    for name, sensing, changes in (('corners', 'corners', {}), ('scan', 'scan', {}),
                                   ('scan, noise 0.02, 5 % dropouts', 'scan', NOISY)):
        groups[('safe', name)] = [(PAPER, s, 'safe', sensing, changes) for s in args.seeds]
        if name != 'scan, noise 0.02, 5 % dropouts':
            groups[('paper', name)] = [(PAPER, s, 'paper', sensing, changes)
                                       for s in args.seeds]
    for world in HARD:
        for sensing in ('corners', 'scan'):
            groups[(world, sensing)] = [(f'scenarios/hard/{world}.yaml', s, 'safe', sensing,
                                         {}) for s in args.hard_seeds]
    runs = run_groups(groups, args.jobs)
    print(f'Paper scenario, 9 robots, safe profile, seeds {args.seeds.start}-'
          f'{args.seeds.stop - 1}\n\n{HEADER}')
    for name in ('corners', 'scan', 'scan, noise 0.02, 5 % dropouts'):
        print(row(name, runs[('safe', name)], runs[('safe', 'corners')]))
    print(f'\nHard worlds, 9 robots, safe profile, seeds {args.hard_seeds.start}-'
          f'{args.hard_seeds.stop - 1}\n\n{HEADER}')
    for world in HARD:
        for sensing in ('corners', 'scan'):
            print(row(f'{world}, {sensing}', runs[(world, sensing)],
                      runs[(world, 'corners')]))
    print(f"\nThe paper's profile, 9 robots, seeds {args.seeds.start}-{args.seeds.stop - 1}"
          f'\n\n{HEADER}')
    for name in ('corners', 'scan'):
        print(row(name, runs[('paper', name)], runs[('paper', 'corners')]))
    if args.unseen:
        print()
        unseen_table(args)
    if args.moving_seeds:
        print()
        moving_table(args)


def run_groups(groups, jobs: int):
    """Run every group's jobs on a pool of ``jobs``; return each group's measures, by key."""
    every = [job for group in groups.values() for job in group]
    with Pool(jobs) as pool:
        results = iter(pool.map(run, every))
    return {key: [next(results) for _ in group] for key, group in groups.items()}


def unseen_table(args):
    """Run and print the unseen worlds' table alone (``--unseen N``, 20 unless told)."""
    count = args.unseen or 20
    groups = {(kind, name): [((kind, index), 2, 'safe', 'scan', changes)
                             for index in range(count)]
              for kind in HARD
              for name, changes in (('scan', {}), ('scan, noise 0.02, 5 % dropouts', NOISY))}
    runs = run_groups(groups, args.jobs)
    print(f'Unseen worlds (tools/measure_unseen.py), {count} of each kind, seed 2, '
          f'9 robots, safe profile\n\n{HEADER}')
    for kind, name in groups:
        print(row(f'{kind}, {name}', runs[(kind, name)]))


MOVING_HEADER = ('| runs | complete | median iterations | x corners | positions inside | '
                 'crossings | moving contacts | closest pair |\n'
                 '| --- | --- | --- | --- | --- | --- | --- | --- |')


def moving_table(args):
    """Run and print the worlds with moving obstacles: corners, scans, noisy scans."""
    seeds = args.moving_seeds or seed_range('1-10')
    kinds = (('corners', 'corners', {}), ('scan', 'scan', {}),
             ('scan, noise 0.02, 5 % dropouts', 'scan', NOISY))
    groups = {(world, name): [(f'scenarios/hard/{world}.yaml', s, 'safe', sensing, changes)
                              for s in seeds]
              for world in MOVING for name, sensing, changes in kinds}
    runs = run_groups(groups, args.jobs)
    print(f'Worlds with moving obstacles, 9 robots, safe profile, seeds {seeds.start}-'
          f'{seeds.stop - 1}\n\n{MOVING_HEADER}')
    for world in MOVING:
        for name, _, _ in kinds:
            print(row(f'{world}, {name}', runs[(world, name)], runs[(world, 'corners')],
                      contacts=True))


if __name__ == '__main__':
    main()
