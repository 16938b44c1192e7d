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
``swarm-route bench``'s scale section: headless runs of 25 to 200 robots in a large world.

The world is ``scenarios/scale/large.yaml`` (60 x 60, 30 random 3 x 3 obstacles placed from
the run's seed, an 8 x 8 start region, the target at (55, 55)). Each run is one
``python3 -m swarm_route_core simulate --json`` in a fresh process, timed from outside
(the whole command: interpreter, imports, simulation, metrics, JSON) and from inside (the
simulation's own ``wall_time_s``); the cost per robot-step is the simulation's time over
robots x iterations. Safe runs are capped at a number of iterations (a full safe run of 200
robots takes minutes), paper runs go to completion or ``max_iterations``. Medians of the
repetitions (seeds 1, 2, ...); the growth exponent is the log-log slope of the cost per
robot-step from the smallest to the largest swarm. On a shared machine the wall times
carry the other processes' load, so each row also gives the whole command's CPU time (user
plus system, of the child process) and the load average when it ended
(:func:`scale_load_table`). It prints; it asserts nothing.
"""

import json
import math
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from typing import Any, Dict, List, Optional

SCALE_SCENARIO = os.path.join('scenarios', 'scale', 'large.yaml')
SCALE_ROBOTS = (25, 50, 100, 200)
# Per bench profile: repetitions (seeds 1..n) and the safe runs' iteration cap.
SCALE_PROFILES = {'quick': {'repeats': 1, 'safe_iterations': 10},
                  'full': {'repeats': 3, 'safe_iterations': 30}}
RUN_TIMEOUT_S = 1800.0


def scale_run(scenario: str, robots: int, profile: str, seed: int,
              max_iterations: Optional[int]) -> Dict[str, Any]:
    """Run one headless simulation in a fresh process; return its timings and outcome."""
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, 'result.json')
        command = [sys.executable, '-m', 'swarm_route_core', 'simulate', '--scenario',
                   scenario, '--robots', str(robots), '--profile', profile, '--seed',
                   str(seed), '--json', path]
        if max_iterations is not None:
            command += ['--max-iterations', str(max_iterations)]
        began, used = time.perf_counter(), _children_cpu()
        done = subprocess.run(command, capture_output=True, text=True, timeout=RUN_TIMEOUT_S)
        whole, cpu = time.perf_counter() - began, _children_cpu() - used
        if done.returncode not in (0, 1):
            raise RuntimeError(f'{" ".join(command)}: exit {done.returncode}: '
                               f'{done.stderr.strip()[-300:]}')
        with open(path) as stream:
            result = json.load(stream)
    v = result['violations']
    steps = robots * result['iterations']
    return {'whole_s': whole, 'whole_cpu_s': cpu, 'simulation_s': result['wall_time_s'],
            'per_robot_step_s': result['wall_time_s'] / steps if steps else None,
            'iterations': result['iterations'], 'complete': result['complete'],
            'crossings': v['segment_crossings'], 'min_robot_distance': v['min_robot_distance'],
            'longest_step': max(r['max_step'] for r in result['robots'])}


def _children_cpu() -> float:
    # The CPU time [s] (user and system) of this process's finished children so far.
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def scale_rows(scenario: str, profile: Dict[str, Any], progress) -> List[Dict[str, Any]]:
    """Return one row of medians per method profile and robot count."""
    rows = []
    for method in ('paper', 'safe'):
        cap = profile['safe_iterations'] if method == 'safe' else None
        for robots in SCALE_ROBOTS:
            runs = [scale_run(scenario, robots, method, seed, cap)
                    for seed in range(1, profile['repeats'] + 1)]
            row = {'profile': method, 'robots': robots, 'runs': len(runs),
                   'max_iterations': cap,
                   'complete': sum(r['complete'] for r in runs),
                   'crossings': sum(r['crossings'] for r in runs),
                   'min_robot_distance': min((r['min_robot_distance'] for r in runs
                                              if r['min_robot_distance'] is not None),
                                             default=None),
                   'longest_step': max(r['longest_step'] for r in runs)}
            for key in ('whole_s', 'whole_cpu_s', 'simulation_s', 'per_robot_step_s',
                        'iterations'):
                row[key] = statistics.median(r[key] for r in runs)
            row['load_average'] = os.getloadavg()[0]
            row['whole_over_simulation'] = row['whole_s'] / row['simulation_s']
            rows.append(row)
            progress(f'scale {method} {robots} robots: {row["per_robot_step_s"] * 1e6:.0f} us '
                     f'per robot-step, whole command {row["whole_s"]:.2f} s')
    return rows


def cost_growth(rows: List[Dict[str, Any]], method: str) -> Optional[float]:
    """Return the log-log slope of the cost per robot-step, smallest to largest swarm."""
    points = sorted((r for r in rows if r['profile'] == method and r['per_robot_step_s']),
                    key=lambda r: r['robots'])
    if len(points) < 2:
        return None
    a, b = points[0], points[-1]
    return (math.log(b['per_robot_step_s'] / a['per_robot_step_s'])
            / math.log(b['robots'] / a['robots']))


def run_scale(quick: bool, progress=print, scenario: str = SCALE_SCENARIO) -> Dict[str, Any]:
    """Run the scale section; return its JSON part."""
    profile = SCALE_PROFILES['quick' if quick else 'full']
    rows = scale_rows(scenario, profile, progress)
    return {'scenario': scenario, 'repeats': profile['repeats'],
            'safe_iterations': profile['safe_iterations'], 'rows': rows,
            'growth_exponent': {m: cost_growth(rows, m) for m in ('paper', 'safe')}}


def scale_table(section: Dict[str, Any]) -> str:
    """Return the scale section as a Markdown table and the growth line."""
    lines = [f'scale: {section["scenario"]}, medians of {section["repeats"]} run(s) '
             f'(seeds 1..{section["repeats"]}), safe runs capped at '
             f'{section["safe_iterations"]} iterations', '',
             '| profile | robots | iterations | complete | simulation [s] '
             '| per robot-step [us] | whole command [s] | whole / simulation | crossings '
             '| closest pair | longest step |',
             '|---|---|---|---|---|---|---|---|---|---|---|']
    for r in section['rows']:
        pair = '-' if r['min_robot_distance'] is None else f'{r["min_robot_distance"]:.3f}'
        lines.append(
            f'| {r["profile"]} | {r["robots"]} | {r["iterations"]:g} | '
            f'{r["complete"]}/{r["runs"]} | {r["simulation_s"]:.3f} | '
            f'{r["per_robot_step_s"] * 1e6:.0f} | {r["whole_s"]:.2f} | '
            f'{r["whole_over_simulation"]:.1f} | {r["crossings"]} | {pair} | '
            f'{r["longest_step"]:.3f} |')
    growth = section['growth_exponent']
    lines.append('cost per robot-step ~ robots^' + ', robots^'.join(
        '-' if growth[m] is None else f'{growth[m]:.2f} ({m})' for m in ('paper', 'safe')))
    return '\n'.join(lines)


def scale_load_table(section: Dict[str, Any]) -> str:
    """Return each row's whole command in CPU time beside its wall time, and the load."""
    lines = ['| profile | robots | whole command [s] | whole command CPU [s] '
             '| whole command CPU per robot-step [us] | load average |',
             '|---|---|---|---|---|---|']
    for r in section['rows']:
        cpu, steps = r.get('whole_cpu_s'), r['robots'] * r['iterations']
        per = '-' if cpu is None or not steps else f'{cpu / steps * 1e6:.0f}'
        lines.append(f'| {r["profile"]} | {r["robots"]} | {r["whole_s"]:.2f} | '
                     f'{"-" if cpu is None else f"{cpu:.2f}"} | {per} | '
                     f'{r.get("load_average", math.nan):.1f} |')
    return '\n'.join(lines)
