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
Measure both profiles among moving obstacles, headless: the shipped world and unseen ones.

Run in the project's environment: ``eval "$(./swarm-route env)"; python3
tools/measure_moving.py [--unseen N] [--world-seed S] [--profile P]``. The shipped worlds are
``scenarios/hard/moving*.yaml``, each with 6, 9 and 12 robots and seeds 1-20; each unseen world
(random, from the generator seed ``S``, 2026 unless told) has 3 static 2 x 2 obstacles and
3-5 moving rectangles of 1-2.5 units at up to 0.6 units per iteration per axis, run with 6
robots (seed 1), 9 (seed 2) and 12 (seed 3). Prints one Markdown table row per world kind
and profile (``--profile`` measures only the profiles named): where each step ends (a
position inside, a segment crossing, against the obstacles then), and in continuous time
(a step meeting a moving obstacle on the way, ``violations.moving_contacts``).
"""

import argparse
import glob
from multiprocessing import Pool
import statistics

import numpy as np
from swarm_route_core.result import result_dict
from swarm_route_core.scenario import load_scenario, resolve, Scenario, ScenarioError
from swarm_route_core.simulator import simulate
from swarm_route_core.world.geometry import Rectangle
from swarm_route_core.world.moving import MovingObstacle

PROFILES = ('paper', 'safe')


def unseen_worlds(count: int, seed: int = 2026):
    """Yield ``count`` valid random scenarios with moving obstacles."""
    rng = np.random.default_rng(seed)
    made = 0
    while made < count:
        moving = []
        for index in range(int(rng.integers(3, 6))):
            width, height = (float(v) for v in rng.uniform(1.0, 2.5, 2))
            x, y = float(rng.uniform(3.0, 17.0 - width)), float(rng.uniform(3.0, 17.0 - height))
            velocity = tuple(float(v) for v in rng.uniform(-0.6, 0.6, 2))
            moving.append(MovingObstacle(Rectangle(index, x, y, x + width, y + height),
                                         velocity))
        try:
            yield Scenario(random_obstacles=(3, 2.0, 2.0), moving_obstacles=tuple(moving),
                           max_iterations=300)
        except ScenarioError:
            continue
        made += 1


def run(scenario: Scenario) -> dict:
    """Return the result of one run, as :func:`result_dict` gives it."""
    return result_dict(simulate(resolve(scenario)))


def row(name: str, profile: str, results) -> str:
    """Return the Markdown table row of ``results``."""
    v = [r['violations'] for r in results]
    steps = max(max(b['max_step'] for b in r['robots']) for r in results)
    return (f'| {name} | {profile} | {sum(r["complete"] for r in results)}/{len(results)} '
            f'| {sum(x["inside_obstacle"] > 0 for x in v)} '
            f'({sum(x["inside_obstacle"] for x in v)}) '
            f'| {sum(x["segment_crossings"] > 0 for x in v)} '
            f'({sum(x["segment_crossings"] for x in v)}) '
            f'| {sum(x["moving_contacts"] > 0 for x in v)} '
            f'({sum(x["moving_contacts"] for x in v)}) '
            f'| {min(x["min_robot_distance"] for x in v):.3f} '
            f'| {sum(x["min_robot_distance"] < 0.3 - 1e-9 for x in v)} | {steps:.3f} '
            f'| {statistics.median(r["iterations"] for r in results):g} |')


def main() -> None:
    """Measure and print the rows."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--unseen', type=int, default=60, help='unseen worlds (default 60)')
    parser.add_argument('--world-seed', type=int, default=2026,
                        help="the unseen worlds' generator seed (default 2026)")
    parser.add_argument('--profile', choices=PROFILES, action='append',
                        help='measure only this profile (repeatable; default both)')
    parser.add_argument('--jobs', type=int, default=1, help='processes (default 1)')
    args = parser.parse_args()
    kinds = {path.split('/')[-1]: [load_scenario(path).with_overrides(robots=robots, seed=seed)
                                   for robots in (6, 9, 12) for seed in range(1, 21)]
             for path in sorted(glob.glob('scenarios/hard/moving*.yaml'))}
    kinds['unseen'] = [world.with_overrides(robots=robots, seed=seed)
                       for world in unseen_worlds(args.unseen, args.world_seed)
                       for robots, seed in ((6, 1), (9, 2), (12, 3))]
    with Pool(args.jobs) as pool:
        for name, scenarios in kinds.items():
            for profile in args.profile or PROFILES:
                results = pool.map(run, [s.with_profile(profile) for s in scenarios])
                print(row(name, profile, results), flush=True)


if __name__ == '__main__':
    main()
