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
Make each listed mutation of the core alone and name the tests that catch it.

Run in the project's environment: ``eval "$(./swarm-route env)"; python3
tools/check_mutations.py [--tests tests/core] [NAME ...]``. For each mutation it copies
``src/swarm_route_core/swarm_route_core`` into a temporary folder, changes one line there,
runs pytest with that copy first on the path (the workspace is never touched), and prints
one Markdown row: the mutation, what it breaks, and the tests that failed (``NOT CAUGHT``
if none did). A mutation whose text is no longer in the source is reported as such, so the
list cannot silently go stale. Exit status 1 if any mutation was not caught or no longer
applies.
"""

import argparse
import os
from pathlib import Path
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = Path(__file__).resolve().parents[1]
CORE = ROOT / 'src' / 'swarm_route_core' / 'swarm_route_core'

# (name, module, text, replacement, what the mutation breaks)
MUTATIONS = (
    ('neighbour_pairs', 'metrics.py', 'for b in here[i + 1:]:', 'for b in here[i + 1:i + 2]:',
     'min_robot_distance compares only neighbouring ids'),
    ('crossing_at_k_minus_1', 'metrics.py', 'enumerate(zip(route, route[1:]), 1)',
     'enumerate(zip(route, route[1:]))',
     "step k's crossing judged against the obstacles at k - 1"),
    ('inside_at_k_minus_1', 'metrics.py', 'if any(r.contains(p) for r in at(k)))',
     'if any(r.contains(p) for r in at(max(k - 1, 0))))',
     'position k judged against the obstacles at k - 1'),
    ('min_distance_skips_start', 'metrics.py', 'for k in range(max((len(r) for r in routes)',
     'for k in range(1, max((len(r) for r in routes)',
     'min_robot_distance ignores iteration 0'),
    ('touch_is_crossing', 'geometry.py',
     'return t_enter if self.contains((x0 + t_mid * dx, y0 + t_mid * dy)) else None',
     'return t_enter', 'a segment touching a corner or edge counts as crossing'),
    ('bound_ignores_disk', 'metrics.py', 'max(0.0, distance(s, target) - completion_radius)',
     'distance(s, target)', 'the lower bound counts to the target, not to the disk'),
    ('starts_in_moving_obstacles', 'scenario.py',
     'blocking = obstacles + [m.rect for m in moving]', 'blocking = obstacles',
     'start positions allowed inside a moving obstacle at iteration 0'),
    ('drift_tie_clockwise', 'drift.py', 'preferred = 0 if spread[0] >= spread[1] else 1',
     'preferred = 0 if spread[0] > spread[1] else 1',
     "the drift's tie goes clockwise"),
    ('toward_tie_clockwise', 'drift.py', 'return corner, candidates, 0 if gaps[0] <= gaps[1]',
     'return corner, candidates, 0 if gaps[0] < gaps[1]',
     "target attraction's drift tie goes clockwise"),
    ('attraction_to_target', 'particle.py',
     'attractor = arrival_slot(params.target, params.completion_radius, params.robot_radius,',
     'attractor = params.target or arrival_slot(params.target, params.completion_radius, '
     'params.robot_radius,', 'target attraction aims at the target, not the arrival slot'),
    ('streams_seed_plus_id', 'particle.py', 'return np.random.default_rng([seed, robot_id])',
     'return np.random.default_rng(seed + robot_id)', 'robot streams seed + id'),
    ('sensing_a_step_late', 'simulator.py',
     'known.learn(*resolved.sense(state.position, iteration))',
     'known.learn(*resolved.sense(state.position, iteration - 1))',
     'what a robot senses after step k is where moving obstacles were at k - 1'),
)


def parse_arguments(argv):
    """Return the command line's options."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('names', nargs='*', help='mutations to make (default: all)')
    parser.add_argument('--tests', default='tests/core',
                        help='pytest paths, space-separated (default: %(default)s)')
    return parser.parse_args(argv)


def failing_tests(output: str):
    """Return the test ids pytest's ``-rf`` summary lists as failed."""
    return sorted({match.group(1) for match in re.finditer(r'^FAILED (\S+)', output, re.M)})


def run_mutation(module: str, text: str, replacement: str, tests: str):
    """Return the failing tests with the mutation made, or None if it no longer applies."""
    with tempfile.TemporaryDirectory() as folder:
        copy = Path(folder) / 'swarm_route_core'
        shutil.copytree(CORE, copy)
        path = copy / module
        source = path.read_text(encoding='utf-8')
        if source.count(text) != 1:
            return None
        path.write_text(source.replace(text, replacement), encoding='utf-8')
        environment = dict(os.environ, PYTHONPATH=os.pathsep.join(
            [folder] + [p for p in os.environ.get('PYTHONPATH', '').split(os.pathsep) if p]))
        done = subprocess.run(
            [sys.executable, '-m', 'pytest', '-q', '-rf', '-p', 'no:cacheprovider',
             *tests.split()], cwd=ROOT, env=environment, stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT, text=True)
        return failing_tests(done.stdout)


def main(argv=None) -> int:
    """Make every chosen mutation and print the table."""
    args = parse_arguments(argv)
    chosen = [m for m in MUTATIONS if not args.names or m[0] in args.names]
    print('| mutation | breaks | caught by |\n| --- | --- | --- |')
    status = 0
    for name, module, text, replacement, breaks in chosen:
        failed = run_mutation(module, text, replacement, args.tests)
        if failed is None:
            caught, status = f'NO LONGER APPLIES (text not found once in {module})', 1
        elif not failed:
            caught, status = 'NOT CAUGHT', 1
        else:
            caught = ', '.join(f'`{test.split("::", 1)[1]}`' for test in failed)
        print(f'| {name} ({module}) | {breaks} | {caught} |', flush=True)
    return status


if __name__ == '__main__':
    sys.exit(main())
