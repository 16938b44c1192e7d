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
Measure the safe profile headless on unseen random static worlds of the five hard kinds.

Run in the project's environment: ``eval "$(./swarm-route env)"; python3
tools/measure_unseen.py [--worlds 200] [--world-seed 2026] [--kinds clutter,u_trap]
[--jobs 1] [--show-failures]``. Each kind's worlds come from their own fixed seed (the
first N worlds are the same for any N and any ``--kinds``), 20 x 20 units:

- clutter: 12-20 rectangles of 0.3-3 units along the diagonal, 0.7 or more apart;
- long_wall: a wall across the world, horizontal or vertical, 0.2-1 thick, with a 0.7-2
  gap anywhere along it;
- corridor: a corridor 0.6-1.2 wide through blocks 2-6 thick across the world, either way;
- u_trap: a U 3-7 deep, 3-8 tall and 0.2-0.8 thick opening towards a start region level
  with it, the target 1.5-4 behind its back;
- thin_walls: 2-4 walls 6-12 long and 0.1-0.3 thick near the diagonal, 1 or more apart.

Only worlds a robot of radius 0.16 can cross are kept: the start region and the target
outside every obstacle inflated by 0.16, and a route between them around the inflated
obstacles. Each world runs 3 times (seed 1 with 6 robots, seed 2 with 9, seed 3 with 12);
prints one Markdown row per kind: runs complete, runs with a route segment through an
obstacle, with a step longer than v_max, with a pair of robots closer than two radii,
median iterations, median iterations over the straight-line bound, and the longest run.
``--show-failures`` then prints each failing run's world as a one-line YAML scenario:
saved to a file, ``./swarm-route simulate --scenario FILE --profile safe`` repeats it.
"""

import argparse
import math
from multiprocessing import Pool
import statistics

import numpy as np
from swarm_route_core.judge.metrics import shortest_route_length
from swarm_route_core.result import result_dict
from swarm_route_core.scenario import resolve, Scenario, ScenarioError
from swarm_route_core.simulator import simulate
from swarm_route_core.world.geometry import Rectangle
import yaml

SIZE = 20.0
RUNS = ((6, 1), (9, 2), (12, 3))
# The radius a world must let through: a little more than the safe profile's 0.15.
CHECK_RADIUS = 0.16
# Slack on the step length and pair distance checks: float rounding, not motion.
TOLERANCE = 1e-9
# Tries to place one rectangle of a clutter or thin-walls world before drawing a new world.
TRIES = 200
# Outside the world on every side: no route around an obstacle's end beyond the edge.
BORDER = (Rectangle(-1, -1.0, -1.0, 0.0, SIZE + 1), Rectangle(-2, SIZE, -1.0, SIZE + 1, SIZE + 1),
          Rectangle(-3, -1.0, -1.0, SIZE + 1, 0.0), Rectangle(-4, -1.0, SIZE, SIZE + 1, SIZE + 1))


def draw(rng, low: float, high: float) -> float:
    """Return a uniform number in ``[low, high]`` to two decimals (exact in YAML)."""
    return round(float(rng.uniform(low, high)), 2)


def box(index: int, min_x: float, min_y: float, max_x: float, max_y: float,
        transpose: bool = False) -> Rectangle:
    """Return the rectangle (x and y swapped if ``transpose``) to three decimals."""
    values = [round(v, 3) for v in (min_x, min_y, max_x, max_y)]
    if transpose:
        values = [values[1], values[0], values[3], values[2]]
    return Rectangle(index, *values)


def fits(rect: Rectangle, placed, gap: float) -> bool:
    """Return True if ``rect`` lies in the world, ``gap`` from the others and the ends."""
    start = Rectangle(-1, 0.0, 0.0, 2.0, 2.0)
    return (0.0 <= rect.min_x and rect.max_x <= SIZE and 0.0 <= rect.min_y
            and rect.max_y <= SIZE and not rect.inflated(gap).overlaps(start)
            and rect.distance_to((18.0, 18.0)) > 1.0
            and not any(rect.inflated(gap).overlaps(other) for other in placed))


def along_diagonal(rng, offset: float):
    """Return a point near the diagonal from the start region's centre to the target."""
    t, side = float(rng.uniform(0.1, 0.9)), float(rng.uniform(-offset, offset))
    return 1.0 + 17.0 * t - side, 1.0 + 17.0 * t + side


def world(obstacles, **fields) -> Scenario:
    """Return the scenario of exactly ``obstacles`` (no random ones), 20 x 20 units."""
    return Scenario(obstacles=tuple(obstacles), random_obstacles=(0, 2.0, 2.0), **fields)


def clutter(rng) -> Scenario:
    """Return 12-20 rectangles of 0.3-3 units, 0.7 or more apart, along the diagonal."""
    rects = []
    for index in range(int(rng.integers(12, 21))):
        for _ in range(TRIES):
            width, height = draw(rng, 0.3, 3.0), draw(rng, 0.3, 3.0)
            x, y = along_diagonal(rng, 3.5)
            rect = box(index, x - width / 2, y - height / 2, x + width / 2, y + height / 2)
            if fits(rect, rects, 0.7):
                rects.append(rect)
                break
        else:
            raise ScenarioError(f'clutter: no room for rectangle {index}')
    return world(rects)


def long_wall(rng) -> Scenario:
    """Return a wall across the world, 0.2-1 thick, with a 0.7-2 gap anywhere along it."""
    thick, gap = draw(rng, 0.2, 1.0), draw(rng, 0.7, 2.0)
    at, opening = draw(rng, 5.0, 15.0 - thick), draw(rng, 0.0, SIZE - gap)
    vertical = bool(rng.random() < 0.5)
    pieces = [(low, high) for low, high in ((0.0, opening), (opening + gap, SIZE))
              if high - low > 1e-6]
    return world(box(i, low, at, high, at + thick, vertical)
                 for i, (low, high) in enumerate(pieces))


def corridor(rng) -> Scenario:
    """Return a corridor 0.6-1.2 wide through blocks 2-6 thick across the world."""
    thick, width = draw(rng, 2.0, 6.0), draw(rng, 0.6, 1.2)
    at, opening = draw(rng, 4.0, 16.0 - thick), draw(rng, 1.0, SIZE - 1.0 - width)
    vertical = bool(rng.random() < 0.5)
    return world((box(0, 0.0, at, opening, at + thick, vertical),
                  box(1, opening + width, at, SIZE, at + thick, vertical)))


def u_trap(rng) -> Scenario:
    """Return a U 3-7 deep, 3-8 tall, 0.2-0.8 thick, open towards the start, target behind."""
    depth, tall, thick = draw(rng, 3.0, 7.0), draw(rng, 3.0, 8.0), draw(rng, 0.2, 0.8)
    behind = draw(rng, 1.5, 4.0)
    mouth = draw(rng, 3.0, SIZE - 1.0 - depth - behind)
    middle = draw(rng, 1.0 + tall / 2, SIZE - 1.0 - tall / 2)
    back, low, high = mouth + depth, middle - tall / 2, middle + tall / 2
    target = (round(back + behind, 3), draw(rng, low + thick, high - thick))
    return world((box(0, mouth, high - thick, back, high), box(1, mouth, low, back, low + thick),
                  box(2, back - thick, low + thick, back, high - thick)),
                 target=target, start_min=(0.0, middle - 1.0), start_max=(2.0, middle + 1.0))


def thin_walls(rng) -> Scenario:
    """Return 2-4 walls 6-12 long and 0.1-0.3 thick near the diagonal, 1 or more apart."""
    rects = []
    for index in range(int(rng.integers(2, 5))):
        for _ in range(TRIES):
            length, thick = draw(rng, 6.0, 12.0), draw(rng, 0.1, 0.3)
            vertical = bool(rng.random() < 0.5)
            x, y = along_diagonal(rng, 2.0)
            if vertical:
                x, y = y, x
            low = min(max(x - length / 2, 0.0), SIZE - length)
            rect = box(index, low, y - thick / 2, low + length, y + thick / 2, vertical)
            if fits(rect, rects, 1.0):
                rects.append(rect)
                break
        else:
            raise ScenarioError(f'thin_walls: no room for wall {index}')
    return world(rects)


KINDS = {'clutter': clutter, 'long_wall': long_wall, 'corridor': corridor, 'u_trap': u_trap,
         'thin_walls': thin_walls}


def crossable(scenario: Scenario) -> bool:
    """Return True if a robot of radius CHECK_RADIUS can go from the start to the target."""
    inflated = [rect.inflated(CHECK_RADIUS) for rect in scenario.obstacles]
    start = Rectangle(-1, *scenario.start_min, *scenario.start_max)
    if any(rect.overlaps(start) or rect.contains(scenario.target) for rect in inflated):
        return False
    centre = tuple(0.5 * (a + b) for a, b in zip(scenario.start_min, scenario.start_max))
    return math.isfinite(shortest_route_length(centre, scenario.target,
                                               inflated + list(BORDER)))


def unseen_worlds(kind: str, count: int, seed: int = 2026):
    """Yield ``count`` valid crossable random scenarios of ``kind``."""
    rng = np.random.default_rng([seed, list(KINDS).index(kind)])
    made = 0
    while made < count:
        try:
            scenario = KINDS[kind](rng)
        except ScenarioError:
            continue
        if crossable(scenario):
            made += 1
            yield scenario


def run(scenario: Scenario):
    """Return one safe run: complete, crossing, long step, close pair, iterations, bound."""
    scenario = scenario.with_profile('safe')
    result = result_dict(simulate(resolve(scenario)))
    v = result['violations']
    return (result['complete'], v['segment_crossings'] > 0,
            max(r['max_step'] for r in result['robots']) > scenario.v_max + TOLERANCE,
            v['min_robot_distance'] is not None
            and v['min_robot_distance'] < 2 * scenario.robot_radius - TOLERANCE,
            result['iterations'], result['lower_bound_iterations'])


def row(kind: str, runs) -> str:
    """Return the Markdown row of one kind's runs."""
    return (f'| {kind} | {sum(r[0] for r in runs)}/{len(runs)} | {sum(r[1] for r in runs)} '
            f'| {sum(r[2] for r in runs)} | {sum(r[3] for r in runs)} '
            f'| {statistics.median(r[4] for r in runs):g} '
            f'| {statistics.median(r[4] / r[5] for r in runs):.3f} '
            f'| {max(r[4] for r in runs)} |')


def failure(kind: str, index: int, scenario: Scenario, outcome) -> str:
    """Return a failing run's problems and its world as a one-line YAML scenario."""
    problems = [text for text, bad in zip(('not complete', 'crossing', 'step > v_max',
                                           'pair < 2r'), (not outcome[0],) + outcome[1:4])
                if bad]
    data = {'target': list(scenario.target),
            'start_region': {'min': list(scenario.start_min), 'max': list(scenario.start_max)},
            'obstacles': [{'min': [r.min_x, r.min_y], 'max': [r.max_x, r.max_y]}
                          for r in scenario.obstacles],
            'robots': scenario.robots, 'seed': scenario.seed}
    text = yaml.safe_dump(data, default_flow_style=True, sort_keys=False, width=math.inf)
    return (f'{kind} world {index} ({scenario.robots} robots, seed {scenario.seed}, '
            f'{outcome[4]} iterations): {", ".join(problems)}\n  {text.strip()}')


def main() -> None:
    """Measure and print the rows (and the failing runs)."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--worlds', type=int, default=200, help='worlds per kind (default 200)')
    parser.add_argument('--world-seed', type=int, default=2026,
                        help='seed of the worlds (default 2026)')
    parser.add_argument('--kinds', type=lambda text: text.split(','), default=list(KINDS),
                        help=f'comma-separated kinds (default {",".join(KINDS)})')
    parser.add_argument('--jobs', type=int, default=1, help='processes (default 1)')
    parser.add_argument('--show-failures', action='store_true',
                        help='print each failing run and its world after the table')
    args = parser.parse_args()
    unknown = set(args.kinds) - set(KINDS)
    if unknown:
        parser.error(f'unknown kinds {", ".join(sorted(unknown))}; known: {", ".join(KINDS)}')
    print('| kind | complete | runs with a crossing | runs with a step > v_max '
          '| runs with a pair < 2r | median iterations | median iterations / bound '
          '| longest run |')
    print('| --- | --- | --- | --- | --- | --- | --- | --- |')
    failures = []
    with Pool(args.jobs) as pool:
        for kind in args.kinds:
            scenarios = [(index, base.with_overrides(robots=robots, seed=seed))
                         for index, base in enumerate(
                             unseen_worlds(kind, args.worlds, args.world_seed))
                         for robots, seed in RUNS]
            runs = pool.map(run, [scenario for _, scenario in scenarios])
            print(row(kind, runs), flush=True)
            failures += [failure(kind, index, scenario, outcome)
                         for (index, scenario), outcome in zip(scenarios, runs)
                         if not outcome[0] or any(outcome[1:4])]
    if args.show_failures:
        print(f'\n{len(failures)} failing runs', *failures, sep='\n')


if __name__ == '__main__':
    main()
