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
tools/check_mutations.py [--tests PATHS] [--timeout S] [NAME ...]``. For each mutation it copies
``src/swarm_route_core/swarm_route_core`` into a temporary folder, changes one line there,
runs pytest with that copy first on the path (the workspace is never touched), and prints
one Markdown row: the mutation, what it breaks, and the tests that failed (``NOT CAUGHT``
if none did; a mutant whose tests run past the timeout counts as caught). Each mutation
runs the test files named with it, the ones meant to catch it; ``--tests tests/core`` runs
the whole core suite against every one instead (about 100 s a mutant). A mutation whose text
is no longer in the source is reported as such, so the list cannot silently go stale
(tests/test_check_mutations.py checks that on every test run, and makes a few of them).
Exit status 1 if any mutation was not caught or no longer applies.
"""

import argparse
import os
from pathlib import Path
import re
import shutil
import subprocess
import sys
import tempfile
import time
from typing import NamedTuple

ROOT = Path(__file__).resolve().parents[1]
CORE = ROOT / 'src' / 'swarm_route_core' / 'swarm_route_core'


class Mutation(NamedTuple):
    """One small bug: ``text`` in ``module`` (a path under the core) becomes ``replacement``."""

    name: str
    module: str
    text: str
    replacement: str
    breaks: str
    tests: str   # the test files meant to catch it, space-separated, from the repository root


def _core(*names):
    return ' '.join(f'tests/core/test_{name}.py' for name in names)


MUTATIONS = (
    # The metrics (judge/metrics.py, numpy and a k-d tree since the audit of issue 35).
    Mutation('neighbour_pairs', 'judge/metrics.py', 'apart = 4.0 * span + 1.0',
             'apart = 0.5 * span',
             "min_robot_distance's iterations too close in the k-d tree: a robot's nearest "
             'may be itself at another iteration, and its nearest peer goes unmeasured',
             _core('vectorised_metrics', 'metrics_reference')),
    Mutation('crossing_at_k_minus_1', 'judge/metrics.py',
             'crossings(before, here, rectangle_bounds(obstacles(k)))',
             'crossings(before, here, rectangle_bounds(obstacles(k - 1)))',
             "step k's crossing judged against the obstacles at k - 1",
             _core('metrics_reference')),
    Mutation('inside_at_k_minus_1', 'judge/metrics.py',
             '_strictly_inside(here, rectangle_bounds(obstacles(k)))',
             '_strictly_inside(here, rectangle_bounds(obstacles(max(k - 1, 0))))',
             'position k judged against the obstacles at k - 1',
             _core('metrics_reference')),
    Mutation('min_distance_skips_start', 'judge/metrics.py',
             'robot, iteration = np.nonzero(present)',
             'robot, iteration = np.nonzero(present & (np.arange(present.shape[1]) > 0))',
             'min_robot_distance ignores iteration 0',
             _core('vectorised_metrics', 'metrics_reference')),
    Mutation('touch_is_crossing', 'world/geometry.py',
             'return t_enter if self.contains((x0 + t_mid * dx, y0 + t_mid * dy)) else None',
             'return t_enter', 'a segment touching a corner or edge counts as crossing',
             _core('geometry_metrics', 'metrics_reference')),
    Mutation('bound_ignores_disk', 'judge/metrics.py',
             'max(0.0, distance(s, target) - completion_radius)', 'distance(s, target)',
             'the lower bound counts to the target, not to the disk',
             _core('geometry_metrics', 'metrics_reference')),
    Mutation('starts_in_moving_obstacles', 'scenario.py',
             'blocking = obstacles + [m.rect for m in moving]', 'blocking = obstacles',
             'start positions allowed inside a moving obstacle at iteration 0',
             _core('documented_rules')),
    Mutation('drift_tie_clockwise', 'method/drift.py',
             'preferred = 0 if spread[0] >= spread[1] else 1',
             'preferred = 0 if spread[0] > spread[1] else 1',
             "the drift's tie goes clockwise", _core('documented_rules')),
    Mutation('toward_tie_clockwise', 'method/drift.py',
             'return corner, candidates, 0 if gaps[0] <= gaps[1]',
             'return corner, candidates, 0 if gaps[0] < gaps[1]',
             "target attraction's drift tie goes clockwise", _core('documented_rules')),
    Mutation('attraction_to_target', 'method/particle.py',
             'attractor = arrival_slot(params.target, params.completion_radius, '
             'params.robot_radius,',
             'attractor = params.target or arrival_slot(params.target, '
             'params.completion_radius, params.robot_radius,',
             'target attraction aims at the target, not the arrival slot',
             _core('documented_rules')),
    Mutation('streams_seed_plus_id', 'method/particle.py',
             'return np.random.default_rng([seed, robot_id])',
             'return np.random.default_rng(seed + robot_id)', 'robot streams seed + id',
             _core('documented_rules')),
    Mutation('sensing_a_step_late', 'headless_sensing.py',
             'self.known.learn(*self.resolved.sense(state.position, iteration))',
             'self.known.learn(*self.resolved.sense(state.position, iteration - 1))',
             'what a robot senses after step k is where moving obstacles were at k - 1',
             _core('documented_rules', 'moving_obstacles')),
    # The twelve behaviours issue 35's audit found no test held.
    Mutation('follower_bound_unclamped', 'drive/follower.py',
             'off = tolerance - 0.5 * min(tolerance, limits.max_angular_speed * limits.period)',
             'off = 0.5 * tolerance',
             "the chord bound ignores a clamped heading correction (a tick's turn below the "
             'tolerance)', _core('follower')),
    Mutation('settle_not_clipped', 'drive/lockstep.py', 'position = world.clip(position)',
             'position = position', "a driven step's end a hair outside the world is kept",
             _core('follower')),
    Mutation('arrival_radius_slot_before_last', 'safe/arrival.py',
             'lattice_slot(robots, robot_radius, robots - 1)',
             'lattice_slot(robots, robot_radius, robots - 2)',
             'the crowded arrival disk through the last slot but one',
             _core('arrival')),
    Mutation('crossings_chunk_offset', 'world/visibility.py',
             'result[first + segment, obstacle]', 'result[segment, obstacle]',
             "crossings beyond the first chunk of 4096 segments land on the first chunk's rows",
             _core('vectorised_metrics')),
    Mutation('component_clamp_unchecked', 'judge/broadcast_check.py',
             'self.max_move = v_max * (math.sqrt(2.0) if velocity_clamp == CLAMP_COMPONENT '
             'else 1.0)', 'self.max_move = v_max',
             "the broadcast check refuses the component clamp's moves up to sqrt(2) v_max",
             _core('broadcast_check')),
    Mutation('run_check_no_drive_slack', 'episode.py',
             's.drive_limits.goal_tolerance if s.is_driven else 0.0,', '0.0,',
             "a run's broadcast check gives driven bases no goal tolerance as slack",
             _core('broadcast_check')),
    Mutation('episode_limits_unchecked', 'episode.py',
             'if limits is not None and episode.is_driven else None)', 'if False else None)',
             'an episode may drive with limits other than the bases were started with',
             _core('episode')),
    Mutation('retarget_draws_under_zero', 'method/particle.py',
             'velocity = state.velocity if rng is None else _first_velocity(params, rng)',
             'velocity = state.velocity if rng is None else initial_velocity(params.v_max, '
             'params.velocity_clamp, rng)',
             'a new goal draws a velocity under the reading initial_velocity: zero',
             _core('open_choices')),
    Mutation('crowded_slots_ignored', 'safe/move_checks.py',
             'if crowded(completion_radius, swarm_size, radius):', 'if False:',
             "a crowded swarm's robots share the completion disk's slots",
             _core('arrival')),
    Mutation('random_size_y_unchecked', 'scenario_checks.py',
             'if not (size_x > 0 and size_y > 0 and math.isfinite(size_x) and '
             'math.isfinite(size_y)):',
             'if not (size_x > 0 and math.isfinite(size_x) and math.isfinite(size_y)):',
             'random obstacles of height 0 are accepted', _core('scenario')),
    Mutation('moving_vy_unchecked', 'scenario_checks.py',
             'if not all(abs(v) <= s.sensor_range for v in moving.velocity):',
             'if not abs(moving.velocity[0]) <= s.sensor_range:',
             "a moving obstacle's y speed beyond the sensor range is accepted",
             _core('moving_obstacles')),
    Mutation('reached_completion_radius', 'result.py',
             "'reached': bool(route) and math.dist(route[-1], scenario.target) <= radius,",
             "'reached': bool(route) and math.dist(route[-1], scenario.target) <= "
             'scenario.completion_radius,',
             "the JSON's reached judged against the completion distance, not the arrival "
             'radius', _core('arrival')),
    Mutation('driven_path_length_of_route', 'result.py',
             "'path_length': path_length(occupied[robot_id]),",
             "'path_length': path_length(route),",
             "a driven robot's path_length along its chords, not its samples",
             _core('driven_simulation')),
    # The sensing modules (the ray-caster, perception, the scan belief, the swarm's sensors).
    Mutation('ray_edge_is_inside', 'world/raycast.py',
             'hit &= ((bounds[:, 0] < mx) & (mx < bounds[:, 2]) & (bounds[:, 1] < my)',
             'hit &= ((bounds[:, 0] <= mx) & (mx <= bounds[:, 2]) & (bounds[:, 1] <= my)',
             "a beam along an obstacle's edge counts as a hit", _core('raycast')),
    Mutation('disc_window_no_margin', 'world/raycast.py',
             'half = np.arcsin(np.minimum(radius / np.sqrt(square_distance), 1.0)) + increment',
             'half = np.arcsin(np.minimum(radius / np.sqrt(square_distance), 1.0))',
             "a peer's window without its beam of margin: a tangent beam (at the seam) missed",
             _core('raycast')),
    Mutation('range_max_not_a_miss', 'world/raycast.py',
             'ranges = np.where(ranges > sensor.range_max, np.inf, ranges).astype(np.float32)',
             'ranges = ranges.astype(np.float32)', 'ranges beyond range_max reported as hits',
             _core('raycast')),
    Mutation('noise_untruncated', 'world/raycast.py',
             'noise = np.clip(rng.standard_normal(sensor.beams), -bound, bound) * '
             'sensor.noise_sigma', 'noise = rng.standard_normal(sensor.beams) * '
             'sensor.noise_sigma', 'the range noise not cut at three sigma', _core('raycast')),
    Mutation('noise_negative_ranges', 'world/raycast.py',
             'ranges = np.maximum(ranges + noise, 0.0)', 'ranges = ranges + noise',
             'noise makes ranges negative', _core('raycast')),
    Mutation('heading_turns_backwards', 'world/raycast.py',
             'return cos * ch - sin * sh, sin * ch + cos * sh',
             'return cos * ch + sin * sh, sin * ch - cos * sh',
             'the beams turn clockwise with the heading', _core('raycast')),
    Mutation('peers_at_range_edge_unseen', 'world/raycast.py', 'reach += robot_radius',
             'reach += 0.0', 'a peer whose centre is beyond range but its disc within is unseen',
             _core('raycast')),
    Mutation('sensor_stream_is_obstacles', 'world/raycast.py', 'SENSOR_STREAM = 1_000_002',
             'SENSOR_STREAM = 1_000_000', "the sensor stream not docs/sensing.md's",
             _core('documented_rules')),
    Mutation('inside_peer_sees_nothing', 'world/raycast.py',
             'return np.zeros(sensor.beams)   # inside a peer: everything is there',
             'return np.full(sensor.beams, np.inf)', 'a robot inside a peer sees nothing',
             _core('raycast')),
    Mutation('narrow_view_no_wrap', 'world/raycast.py',
             'bearing = np.concatenate([bearing, bearing - turn, bearing + turn])',
             'bearing = np.concatenate([bearing, bearing, bearing])',
             "a narrower view's peer windows do not wrap a turn", _core('raycast')),
    Mutation('zero_range_is_hit', 'sense/perception.py',
             'valid = (ranges >= scan.range_min) & (ranges > 0.0) & (ranges <= scan.range_max)',
             'valid = (ranges >= scan.range_min) & (ranges <= scan.range_max)',
             "a range of 0 is a hit at the robot's own position", _core('perception')),
    Mutation('peer_noise_bound_ignored', 'sense/perception.py',
             'reach = radius + NOISE_BOUND_SIGMAS * sigma + _SLACK', 'reach = radius + _SLACK',
             'hits on a peer kept where noise put them beyond its radius', _core('perception')),
    Mutation('seam_not_joined', 'sense/perception.py',
             'if full_circle and len(pieces) > 1 and math.dist',
             'if False and len(pieces) > 1 and math.dist',
             "a full circle's segments not joined across the seam", _core('perception')),
    Mutation('growth_uncapped', 'sense/perception.py',
             'return np.maximum(ranges * min(increment, MAX_GROWTH), _SLACK)',
             'return np.maximum(ranges * increment, _SLACK)',
             'a hit of a sensor of few beams grown over the robot', _core('perception')),
    Mutation('merge_near_robots', 'sense/perception.py',
             'if view.allows(merged) and view.clear_of_robots(merged):',
             'if view.allows(merged):', 'a merge may come within a radius of a robot',
             _core('perception')),
    Mutation('split_at_nearest', 'sense/perception.py', 'deepest = int(np.argmax(ranges))',
             'deepest = int(np.argmin(ranges))',
             'a contradicted segment split at its nearest hit, not its deepest',
             _core('perception')),
    Mutation('equal_estimates_both_kept', 'sense/perception.py',
             'drops = covers & (~equal | (order[:, None] < order[None, :]))',
             'drops = covers & ~equal', 'of two equal estimates both stay in the belief',
             _core('perception')),
    Mutation('back_off_past_hits', 'sense/perception.py',
             'return min(bare_low, max(low, at + need)), high',
             'return max(low, at + need), high',
             'a box backs off a robot past its own hits', _core('perception')),
    Mutation('merged_keeps_parts', 'sense/perception.py',
             'return [k for k in made if k not in touching] + [merged]',
             'return made + [merged]', "a scan's boxes merged into another still reported",
             _core('perception')),
    Mutation('shrink_ignores_noise', 'sense/perception.py',
             '+ 2.0 * NOISE_BOUND_SIGMAS * sigma + _SLACK)', '+ _SLACK)',
             "a box's core ignores the noise: noisy beams contradict it", _core('perception')),
    Mutation('belief_not_uncovered', 'sense/scan_belief.py',
             'self._belief = uncovered(self.estimates.known)',
             'self._belief = list(self.estimates.known)',
             'the belief keeps estimates another covers', _core('scan_belief')),
    Mutation('perceive_without_belief', 'sense/scan_belief.py',
             'made = self.perception.perceive(scan, pose, peers, self.robot_radius, '
             'self._belief)', 'made = self.perception.perceive(scan, pose, peers, '
             'self.robot_radius, [])', 'a robot perceives each scan as if it believed nothing',
             _core('scan_belief')),
    Mutation('standing_still_faces_x', 'world/sensors.py',
             'return math.atan2(dy, dx) if (dx or dy) else heading',
             'return math.atan2(dy, dx)', 'an ideal base that stayed put turns to face +x',
             _core('scan_belief')),
    Mutation('scans_cast_again', 'world/sensors.py', 'if iteration != self._cast:',
             'if True:', "an iteration's scans cast again, drawing noise anew",
             _core('scan_belief')),
    Mutation('robot_sees_itself', 'world/sensors.py',
             '[p for other, p in at.items() if other != robot],', 'list(at.values()),',
             'a robot sees itself as a peer', _core('scan_belief')),
    Mutation('headings_forgotten', 'world/sensors.py', 'self._last.update(poses)',
             'self._last.clear()', "ideal bases' headings forgotten each iteration",
             _core('scan_belief')),
)


def parse_arguments(argv):
    """Return the command line's options."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('names', nargs='*', help='mutations to make (default: all)')
    parser.add_argument('--timeout', type=float, default=900.0,
                        help='seconds a mutant may make its tests run (default: %(default)s)')
    parser.add_argument('--tests', default=None,
                        help='pytest paths, space-separated, for every mutation (default: '
                        "each mutation's own test files)")
    return parser.parse_args(argv)


def failing_tests(output: str):
    """Return the test ids pytest's ``-rf`` summary lists as failed (or with errors)."""
    # ``FAILED <node id> - <message>``; a parametrized id may hold spaces.
    return sorted({match.group(1) for match in re.finditer(
        r'^(?:FAILED|ERROR) (.+?)(?: - .*)?$', output, re.M)})


def applies(mutation: Mutation, core: Path = CORE) -> bool:
    """Tell whether the mutation's text occurs exactly once in its module."""
    path = core / mutation.module
    return path.is_file() and path.read_text(encoding='utf-8').count(mutation.text) == 1


def run_mutation(mutation: Mutation, tests: str, timeout: float = 900.0):
    """Return the failing tests with the mutation made, or None if it no longer applies."""
    if not applies(mutation):
        return None
    with tempfile.TemporaryDirectory() as folder:
        copy = Path(folder) / 'swarm_route_core'
        shutil.copytree(CORE, copy, ignore=shutil.ignore_patterns('__pycache__'))
        path = copy / mutation.module
        source = path.read_text(encoding='utf-8')
        path.write_text(source.replace(mutation.text, mutation.replacement), encoding='utf-8')
        # Hypothesis starts afresh for each mutant (its own example database): a failing
        # example saved by one run must not catch the next mutant, nor linger in .hypothesis.
        environment = dict(os.environ, HYPOTHESIS_STORAGE_DIRECTORY=str(Path(folder) / 'hyp'),
                           PYTHONPATH=os.pathsep.join(
                               [folder] + [p for p in os.environ.get('PYTHONPATH', '')
                                           .split(os.pathsep) if p]))
        try:
            done = subprocess.run(
                [sys.executable, '-m', 'pytest', '-q', '-rfE', '-p', 'no:cacheprovider',
                 *tests.split()], cwd=ROOT, env=environment, stdout=subprocess.PIPE,
                stderr=subprocess.STDOUT, text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            # A mutant that makes the tests hang (a run that never completes) is caught.
            return [f'{tests}::(timed out after {timeout:g} s)']
        failed = failing_tests(done.stdout)
        if not failed and done.returncode not in (0, 1):
            # Collection failed or pytest stopped: the mutant broke the import, not a test.
            failed = [f'{tests}::(pytest exit {done.returncode})']
        return failed


def main(argv=None) -> int:
    """Make every chosen mutation and print the table."""
    args = parse_arguments(argv)
    chosen = [m for m in MUTATIONS if not args.names or m.name in args.names]
    unknown = set(args.names) - {m.name for m in MUTATIONS}
    if unknown:
        print(f'unknown mutations: {", ".join(sorted(unknown))}', file=sys.stderr)
        return 2
    print('| mutation | breaks | caught by |\n| --- | --- | --- |')
    status, began, caught_count = 0, time.monotonic(), 0
    for mutation in chosen:
        failed = run_mutation(mutation, args.tests or mutation.tests, args.timeout)
        if failed is None:
            caught, status = f'NO LONGER APPLIES (text not found once in {mutation.module})', 1
        elif not failed:
            caught, status = 'NOT CAUGHT', 1
        else:
            caught_count += 1
            caught = ', '.join(f'`{test.split("::", 1)[-1]}`' for test in failed)
        print(f'| {mutation.name} ({mutation.module}) | {mutation.breaks} | {caught} |',
              flush=True)
    print(f'\n{caught_count} of {len(chosen)} mutants caught in '
          f'{time.monotonic() - began:.0f} s', flush=True)
    return status


if __name__ == '__main__':
    sys.exit(main())
