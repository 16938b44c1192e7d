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
The cost of seeing: a robot's scan and its perception, per robot-step (issue 28).

The paper scenario's routes of a run with scans (safe profile, 9 robots) are replayed:
at every iteration every robot scans at its position (its peers where they are then) and
perceives against its belief, exactly as the headless run does, timed on their own.
A calibration figure (the time of one numpy addition of 360 floats) says how loaded the
machine was. A benchmark: it prints, it asserts nothing.
"""

import statistics
import time
from typing import Any, Dict, List

import numpy as np

SEEDS = range(1, 6)


def _replay(resolved, routes) -> Dict[str, float]:
    # Time scan + perception along ``routes``: (seconds of casting, of perceiving, steps).
    from swarm_route_core.headless_sensing import Scans
    knowledge = Scans(resolved)   # the headless run's own sensors and beliefs
    cast_s = perceive_s = 0.0
    steps = 0
    cpu_began = time.process_time()
    for k in range(max(len(route) for route in routes)):
        at = knowledge.headings.poses(
            {i: route[min(k, len(route) - 1)] for i, route in enumerate(routes)})
        began = time.perf_counter()
        scans = knowledge.sensors.scans(k, at, resolved.obstacles_at(k))
        cast_s += time.perf_counter() - began
        began = time.perf_counter()
        knowledge.perceive(scans, at, k)
        perceive_s += time.perf_counter() - began
        steps += len(routes)
    # The CPU time of the whole replay (bookkeeping included): on a loaded machine the wall
    # time also counts the waits for a core, which the process time does not.
    return {'cast_s': cast_s, 'perceive_s': perceive_s, 'steps': steps,
            'cpu_s': time.process_time() - cpu_began}


def calibration_us() -> float:
    """Return the median time [us] of one numpy addition of 360 floats (the load's gauge)."""
    a = np.ones(360)
    times = []
    for _ in range(5):
        began = time.perf_counter()
        for _ in range(2000):
            a + a
        times.append((time.perf_counter() - began) / 2000 * 1e6)
    return statistics.median(times)


def run_scans(repeats: int, beams: int = 360, seeds: range = SEEDS) -> Dict[str, Any]:
    """Return the cost per robot-step [ms] of a scan, its perception and both."""
    from swarm_route_core.scenario import load_scenario, resolve
    from swarm_route_core.simulator import simulate
    base = load_scenario('scenarios/paper.yaml').with_profile('safe')
    base = base.with_overrides(sensing='scan', sensor_beams=beams)
    runs: List[Dict[str, float]] = []
    for seed in seeds:
        resolved = resolve(base, seed)
        routes = simulate(resolved).routes
        runs += [_replay(resolved, routes) for _ in range(repeats)]
    per_step = [(r['cast_s'] + r['perceive_s']) / r['steps'] * 1e3 for r in runs]
    return {'beams': beams, 'robots': base.robots, 'seeds': f'{seeds[0]}..{seeds[-1]}',
            'robot_steps': sum(r['steps'] for r in runs) // repeats, 'repeats': repeats,
            'cast_ms': statistics.median(r['cast_s'] / r['steps'] * 1e3 for r in runs),
            'perceive_ms': statistics.median(r['perceive_s'] / r['steps'] * 1e3 for r in runs),
            'per_robot_step_ms': statistics.median(per_step),
            'cpu_per_robot_step_ms': statistics.median(r['cpu_s'] / r['steps'] * 1e3
                                                       for r in runs),
            'calibration_us': calibration_us()}


def scans_table(result: Dict[str, Any]) -> str:
    """Return the section's lines."""
    return (f"scans ({result['beams']} beams, paper scenario, safe profile, "
            f"{result['robots']} robots, seeds {result['seeds']}, "
            f"{result['robot_steps']} robot-steps):\n"
            f"  scan + perception {result['per_robot_step_ms']:.3f} ms per robot-step "
            f"(cast {result['cast_ms']:.3f}, perception {result['perceive_ms']:.3f}), "
            f"CPU {result['cpu_per_robot_step_ms']:.3f} ms per robot-step with the replay's "
            f"bookkeeping; calibration: 360-float numpy add {result['calibration_us']:.2f} us")
