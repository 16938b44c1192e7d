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
A finished run as one record, and its JSON result and text summary.

Pure module: standard library (the metrics use numpy and scipy). The headless simulator and
the ROS 2 run both fill a :class:`RunRecord`, so both write the very same JSON.
"""

from dataclasses import dataclass, field
import math
from typing import Any, Dict, List, Optional, Sequence

from .drive.follower import NANOSECONDS, Pose
from .judge.metrics import (count_crossings, count_inside, count_moving_contacts,
                            crossing_places, inside_places, longest_step,
                            lower_bound_iterations, min_robot_distance, path_length,
                            shortest_route_lengths, step_times, Truth)
from .judge.whereabouts import whereabouts
from .method.particle import Avoidance
from .safe.arrival import ARRIVAL_RULE
from .scenario import ResolvedScenario
from .sense.perception import ESTIMATE_ID_BLOCK
from .world.geometry import Point, Rectangle, World
from .world.visibility import sparse_graphs


@dataclass
class DriveTrace:
    """
    What the driven bases did, sampled every tick of the stand-in's clock.

    ``iterations[j]`` is the PSO iteration whose step tick ``j`` belongs to (0: the start);
    ``poses[i][j]`` is robot ``i``'s pose at tick ``j`` (a robot's list may end early where
    it was dropped). Tick ``j`` is at ``j * period_ns`` nanoseconds of simulated time.
    """

    period_ns: int
    iterations: List[int]
    poses: List[List[Pose]]

    @property
    def sim_time_s(self) -> float:
        """Return the simulated time of the last tick [s]."""
        return (len(self.iterations) - 1) * self.period_ns / NANOSECONDS

    def positions(self) -> List[List[Point]]:
        """Return every robot's sampled positions, tick by tick."""
        return [[(pose.x, pose.y) for pose in poses] for poses in self.poses]


@dataclass
class RunRecord:
    """
    What happened in a run.

    ``routes[i]`` is robot ``i``'s positions from iteration 0; ``avoidance[i][k]`` is what
    its step ``k + 1`` did; ``lost`` maps a dropped robot to ``(iteration, reason)``. A run
    of driven bases has their samples in ``drive``; the ground truth then counts those. A
    run with scans has the swarm's final belief (:func:`perception.uncovered` of every
    estimate made) in ``believed``.
    """

    resolved: ResolvedScenario
    complete: bool
    iterations: int
    reason: str
    routes: List[List[Point]]
    avoidance: List[List[int]]
    lost: Dict[int, Any] = field(default_factory=dict)
    wall_time_s: float = 0.0
    timing: Dict[str, float] = field(default_factory=dict)
    interrupted: bool = False
    drive: Optional[DriveTrace] = None
    believed: Optional[List[Rectangle]] = None
    # A simulator's own collision check (the IR-SIM bridge's): ``judge.contacts``'
    # ContactTally.as_dict() with the simulator's name under 'simulator'.
    simulator_contacts: Optional[Dict[str, Any]] = None


def import_result_modules() -> None:
    """
    Import what :func:`result_dict` imports on first use: scipy's graphs, for the shortest routes.

    Some 1 s of CPU (several seconds at load 8): a launcher calls it in the background while
    its swarm runs, so that the result of a run that ends, or is interrupted, waits for none.
    """
    sparse_graphs()


def result_dict(record: RunRecord) -> Dict[str, Any]:
    """Return the run's JSON result (the format of ``simulate`` and ``run``)."""
    resolved = record.resolved
    scenario = resolved.scenario
    radius = scenario.arrival_radius
    obstacles = resolved.obstacles
    # Ground truth over time: moving obstacles where they are at each iteration.
    truth = resolved.obstacles_at if resolved.moving else obstacles
    # What the robots occupied: their positions at each iteration, or a driven base's samples.
    occupied = record.routes
    drive = record.drive
    times = None     # of the positions occupied: the iterations, or a driven base's samples
    if drive is not None:
        occupied = drive.positions()
        if resolved.moving:
            truth = _sampled_truth(resolved, drive.iterations)
            times = step_times(drive.iterations)
    robots = []
    for robot_id, route in enumerate(record.routes):
        steps = record.avoidance[robot_id]
        robots.append({
            'id': robot_id,
            'route': [list(p) for p in route],
            'path_length': path_length(occupied[robot_id]),
            'reached': bool(route) and math.dist(route[-1], scenario.target) <= radius,
            'drifts': sum(1 for a in steps if a == Avoidance.DRIFT),
            'blocked': sum(1 for a in steps if a == Avoidance.BLOCKED),
            'drift_steps': [k + 1 for k, a in enumerate(steps) if a == Avoidance.DRIFT],
            'max_step': longest_step(route),
        })
        if drive is not None:
            robots[-1]['route_length'] = path_length(route)
            robots[-1]['trajectory'] = _trajectory(drive, robot_id)
    for robot_id, (iteration, reason) in sorted(record.lost.items()):
        robots[robot_id]['lost'] = {'iteration': iteration, 'reason': reason}
    believed = None
    if record.believed is not None:
        # What the swarm believed at the end, beside what was there; each robot's own part.
        believed = [_estimate_dict(rect) for rect in record.believed]
        for robot in robots:
            robot['believed'] = [e for e in believed if e['robot'] == robot['id']]
    min_distance = min_robot_distance(occupied)
    driven = {} if drive is None else {
        'base': scenario.base, 'sim_time_s': drive.sim_time_s,
        'sample_period_s': drive.period_ns / NANOSECONDS}
    return {
        'complete': record.complete,
        'interrupted': record.interrupted,
        'iterations': record.iterations,
        'reason': record.reason,
        'seed': scenario.seed,
        'scenario': resolved.to_dict(),
        'scenario_digest': resolved.digest(),
        'target': list(scenario.target),
        'obstacles': [{'id': r.id, 'min': [r.min_x, r.min_y], 'max': [r.max_x, r.max_y]}
                      for r in obstacles],
        'moving_obstacles': [{'id': m.id, 'min': [m.rect.min_x, m.rect.min_y],
                              'max': [m.rect.max_x, m.rect.max_y],
                              'velocity': list(m.velocity)} for m in resolved.moving],
        'robots': robots,
        **({} if believed is None else {'believed': believed}),
        'violations': _violations(record, occupied, truth, times, min_distance),
        # Where every robot must be for the run to complete (arrival.ARRIVAL_RULE).
        'arrival': {'radius': radius, 'rule': ARRIVAL_RULE},
        'lower_bound_iterations': lower_bound_iterations(
            resolved.starts, scenario.target, radius, scenario.v_max),
        # Among the static obstacles (moving ones have no fixed optimum).
        'optimal_path_length': shortest_route_lengths(resolved.starts, scenario.target,
                                                      obstacles),
        'wall_time_s': record.wall_time_s,
        'timing': record.timing,
        **driven,
    }


def _violations(record: RunRecord, occupied: Sequence[Sequence[Point]], truth: Truth,
                times: Optional[Sequence[float]], min_distance: float) -> Dict[str, Any]:
    # The ground truth of what the robots occupied (at ``times``, None: the iterations).
    resolved = record.resolved
    scenario = resolved.scenario
    return {
        # Where each step ends (the paper's comparison), against the obstacles then.
        'inside_obstacle': count_inside(occupied, truth),
        'segment_crossings': count_crossings(occupied, truth),
        # Steps in which the robot's body meets a moving obstacle on the way.
        'moving_contacts': count_moving_contacts(occupied, resolved.moving, scenario.world,
                                                 scenario.robot_radius, times),
        'min_robot_distance': None if math.isinf(min_distance) else min_distance,
        # Where each is: robot, iteration, the obstacles, the positions.
        **_places(occupied, truth, record.drive),
        **({} if record.simulator_contacts is None
           else {'simulator': dict(record.simulator_contacts)}),
    }


def _places(occupied: List[List[Point]], truth, drive: Optional[DriveTrace]) -> Dict[str, Any]:
    # A driven base's positions are its samples: a sample's iteration is its step's.
    def iteration(k: int) -> int:
        return k if drive is None else drive.iterations[k]
    return {
        'crossings': [{'robot': robot, 'iteration': iteration(k), 'obstacles': list(ids),
                       'from': list(occupied[robot][k - 1]), 'to': list(occupied[robot][k])}
                      for robot, k, ids in crossing_places(occupied, truth)],
        'inside_positions': [{'robot': robot, 'iteration': iteration(k), 'obstacles': list(ids),
                              'position': list(occupied[robot][k])}
                             for robot, k, ids in inside_places(occupied, truth)],
    }


def _estimate_dict(rect: Rectangle) -> Dict[str, Any]:
    return {'id': rect.id, 'robot': rect.id // ESTIMATE_ID_BLOCK,
            'min': [rect.min_x, rect.min_y], 'max': [rect.max_x, rect.max_y]}


def _trajectory(drive: DriveTrace, robot_id: int) -> List[List[float]]:
    # [t [s], x, y, heading [rad]] at every tick.
    period = drive.period_ns
    return [[j * period / NANOSECONDS, pose.x, pose.y, pose.heading]
            for j, pose in enumerate(drive.poses[robot_id])]


def _sampled_truth(resolved: ResolvedScenario, iterations: Sequence[int]):
    # The real obstacles at each sample: where they are in the iteration it belongs to.
    return lambda j: resolved.obstacles_at(iterations[j])


def where_text(result: Dict[str, Any]) -> str:
    """Return where the robots of a JSON result ended, and what to try (:mod:`whereabouts`)."""
    scenario = result['scenario']
    world = World(scenario['world']['width'], scenario['world']['height'])
    radius = result.get('arrival', {}).get('radius', 0.5 * scenario['sensor_range'])
    safety = scenario.get('safety', {})
    safe = all(value for key, value in safety.items() if key != 'convergence') and bool(
        safety) and safety.get('convergence') != 'none'
    positions = [tuple(r['route'][-1]) for r in result['robots']
                 if r['route'] and 'lost' not in r]
    return whereabouts(positions, tuple(result['target']), world, radius, safe)


def summary_text(result: Dict[str, Any]) -> str:
    """Return a short human summary of a JSON result."""
    scenario = result['scenario']
    robots = result['robots']
    drift = scenario['drift']
    method = f"drift {drift['angle_deg']:g} deg" if drift['enabled'] else 'no drift'
    outcome = 'COMPLETE' if result['complete'] else (
        'INTERRUPTED' if result.get('interrupted') else 'NOT COMPLETE')
    count = len(result.get('moving_obstacles', ()))
    moving = f' and {count} moving' if count else ''
    lines = [
        f"{outcome} after {result['iterations']} iterations: {result['reason']}",
        f"  {len(robots)} robots, {len(result['obstacles'])} obstacles{moving}, {method}, "
        f"seed {result['seed']}, lower bound {result['lower_bound_iterations']} iterations",
        f"  reached {sum(r['reached'] for r in robots)}/{len(robots)}, "
        f"drifts {sum(r['drifts'] for r in robots)}, "
        f"blocked {sum(r['blocked'] for r in robots)}, "
        f"mean path {sum(r['path_length'] for r in robots) / len(robots):.2f} units",
    ]
    if not result['complete'] and not result.get('interrupted'):
        lines.insert(1, f'  where: {where_text(result)}')
    if 'believed' in result:
        sensor = scenario['sensor']
        lines.append(f"  sensing by scans ({sensor['beams']} beams, {sensor['fov_deg']:g} deg, "
                     f"range {sensor['range_max']:g}): {len(result['believed'])} estimates "
                     'believed at the end')
    v = result['violations']
    distance_text = 'n/a' if v['min_robot_distance'] is None else (
        f"{v['min_robot_distance']:.3f}")
    moving_text = (f", {v['moving_contacts']} steps meeting a moving obstacle on the way"
                   if count and 'moving_contacts' in v else '')
    lines.append(f"  ground truth: {v['inside_obstacle']} positions inside obstacles, "
                 f"{v['segment_crossings']} segments crossing obstacles{moving_text}, "
                 f'min robot distance {distance_text}')
    sim = v.get('simulator')
    if sim is not None:
        lines.append(f"  {sim['simulator']}'s own check: {sim['robot_obstacle']} robot-obstacle "
                     f"and {sim['robot_robot']} robot-robot contact samples in "
                     f"{sim['ticks']} ticks")
    for robot in robots:
        if 'lost' in robot:
            lines.append(f"  robot {robot['id']} lost at iteration "
                         f"{robot['lost']['iteration']}: {robot['lost']['reason']}")
    timing = result.get('timing')
    if timing:
        lines.append(f"  wall time {result['wall_time_s']:.2f} s: start-up "
                     f"{timing['startup_s']:.2f} s, iterations {timing['iterations_s']:.2f} s "
                     f"({timing['per_iteration_s'] * 1000:.1f} ms each)")
    else:
        lines.append(f"  wall time {result['wall_time_s'] * 1000:.1f} ms")
    if 'sim_time_s' in result:
        driven = sum(r['path_length'] for r in robots)
        route = sum(r['route_length'] for r in robots)
        lines.append(f"  {result['base']} bases: {result['sim_time_s']:.1f} s simulated, "
                     f'driven {driven:.2f} units against {route:.2f} along the positions of '
                     'the iterations; ground truth on every sample')
    return '\n'.join(lines)
