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
The experiments' pictures: iterations against robots, the paper's Figures 3-6, failures.

The route figures come from headless runs of the scenario's own robot count (9 in the
paper's setup) for seeds ``1..S``; the seed of each is chosen by a stated rule, and the
note returned with each figure says which seed it is and why. The close-ups reconstruct a
drift from the route alone: the step from ``P`` to ``Q`` is a drift about corner ``C`` by
``theta`` exactly when ``Q`` is one of ``drift_points(P, C, theta)``; nothing is drawn that
the route does not show. A failure picture shows the first run (by a stated order) of a
planner that has one failure class, beside the ``safe`` planner's routes on the same run.
"""

from dataclasses import dataclass, replace
import math
import os
import statistics
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple

import matplotlib
from swarm_route_core.judge.failure_modes import (classify, CROSSING, ORBITING, parse_failure,
                                                  TRAP_WINDOW, TRAPPED)
from swarm_route_core.method.drift import drift_points
from swarm_route_core.planners import run_planner
from swarm_route_core.result import result_dict
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.simulator import simulate
from swarm_route_core.world.geometry import distance, Point, Rectangle

from .plots import plot_routes, plot_side_by_side, scenario_label
from .report_stats import cell_stats, PAPER_TABLES
from .run_rows import angle_key, angle_text, NO_DRIFT

# A close-up wants a circle big enough to see and small enough to stay near its corner.
CLOSEUP_RADIUS = (0.4, 1.5)   # [units]
# How close the route's point must be to a drift point to count as that drift [units].
MATCH_TOLERANCE = 1e-6
# Fig. 4 looks this far for a clean seed when seeds 1..S have none [seeds].
FIGURE_SEED_LIMIT = 200


def _result(base: Scenario, seed: int, angle: Any) -> Dict[str, Any]:
    key = angle_key(angle)
    scenario = (replace(base, seed=seed, drift_enabled=False) if key == NO_DRIFT else
                replace(base, seed=seed, drift_enabled=True, drift_angle_deg=key))
    return result_dict(simulate(resolve(scenario)))


def _rectangles(result: Mapping[str, Any]) -> List[Rectangle]:
    return [Rectangle(o['id'], o['min'][0], o['min'][1], o['max'][0], o['max'][1])
            for o in result['obstacles']]


def _violations(result: Mapping[str, Any]) -> int:
    v = result['violations']
    return v['segment_crossings'] + v['inside_obstacle']


@dataclass(frozen=True)
class DriftEvent:
    """One drift reconstructed from a route: robot, step, corner, the two points, the choice."""

    robot: int
    step: int
    position: Point
    corner: Point
    candidates: Tuple[Point, Point]
    chosen: int
    obstacle: int

    @property
    def radius(self) -> float:
        """Return the virtual circle's radius [units]."""
        return distance(self.position, self.corner)


def drift_events(result: Mapping[str, Any]) -> List[DriftEvent]:
    """Return the drifts of ``result`` whose geometry the route confirms, in route order."""
    angle = math.radians(result['scenario']['drift']['angle_deg'])
    obstacles = _rectangles(result)
    events = []
    for robot in result['robots']:
        route = [tuple(p) for p in robot['route']]
        for k in robot['drift_steps']:
            position, landed = route[k - 1], route[k]
            for rect in obstacles:
                corner = min(rect.corners, key=lambda c: distance(position, c))
                candidates = drift_points(position, corner, angle)
                match = [i for i, c in enumerate(candidates)
                         if distance(c, landed) <= MATCH_TOLERANCE]
                if match:
                    events.append(DriftEvent(robot['id'], k, position, corner, candidates,
                                             match[0], rect.id))
                    break
    return events


def _pick_closeup(base: Scenario, seeds: int, angle: float):
    """Return ``(result, event, rank)``: the first ideal drift, else the best-ranked one."""
    best = None
    for seed in range(1, seeds + 1):
        result = _result(base, seed, angle)
        obstacles = _rectangles(result)
        for event in drift_events(result):
            clean = not any(rect.crossed_by(event.position, event.candidates[event.chosen])
                            for rect in obstacles)
            sized = CLOSEUP_RADIUS[0] <= event.radius <= CLOSEUP_RADIUS[1]
            rank = (not clean, not sized, not result['complete'])
            if not any(rank):
                return result, event, rank
            if best is None or rank < best[2]:
                best = (result, event, rank)
    return best


def _draw_drift(axes, event: DriftEvent, angle_deg: float) -> None:
    from matplotlib.patches import Arc, Circle
    cx, cy = event.corner
    r = event.radius
    axes.add_patch(Circle(event.corner, r, fill=False, linestyle='--', edgecolor='tab:blue',
                          linewidth=1.2, label='virtual circle'))
    axes.plot(cx, cy, 's', color='tab:orange', markersize=8, label='centre: nearest corner')
    chosen = event.candidates[event.chosen]
    other = event.candidates[1 - event.chosen]
    axes.plot(*event.position, 'o', color='black', markersize=8, label='P1: robot before')
    axes.plot(*chosen, 'o', color='tab:green', markersize=9, label='P2: chosen drift point')
    axes.plot(*other, 'o', markerfacecolor='none', markeredgecolor='tab:red', markersize=9,
              markeredgewidth=1.5, label='other candidate')
    for point in (event.position, chosen, other):
        axes.plot([cx, point[0]], [cy, point[1]], '-', color='gray', linewidth=0.8)
    start = math.degrees(math.atan2(event.position[1] - cy, event.position[0] - cx))
    end = math.degrees(math.atan2(chosen[1] - cy, chosen[0] - cx))
    sweep = (end - start + 540.0) % 360.0 - 180.0
    low = start if sweep >= 0 else start + sweep
    axes.add_patch(Arc(event.corner, 0.6 * r, 0.6 * r, theta1=low, theta2=low + abs(sweep),
                       color='tab:purple', linewidth=1.5))
    middle = math.radians(start + sweep / 2)
    # On its own background, above the routes: no route crosses the label out.
    axes.annotate(f'θ = {angle_deg:g}°', (cx + 0.45 * r * math.cos(middle),
                                          cy + 0.45 * r * math.sin(middle)),
                  color='tab:purple', fontsize=11, ha='center', va='center', zorder=7,
                  bbox={'boxstyle': 'round,pad=0.2', 'fc': 'white', 'ec': 'none',
                        'alpha': 0.85})
    axes.plot([event.position[0], chosen[0]], [event.position[1], chosen[1]], '-',
              color='tab:green', linewidth=2.0, label='the move (chord)')


def _closeup(base: Scenario, seeds: int, angle: float, path: str) -> str:
    picked = _pick_closeup(base, seeds, angle)
    if picked is None:
        return f'no drift at {angle:g}° in seeds 1..{seeds}: nothing to draw'
    result, event, (cuts, odd_size, incomplete) = picked
    half = max(1.6 * event.radius, 1.2)
    limits = ((event.corner[0] - half, event.corner[0] + half),
              (event.corner[1] - half, event.corner[1] + half))
    plot_routes(result, path, limits=limits,
                title=(f"{angle:g}° circular drift, seed {result['seed']}: robot "
                       f'{event.robot}, step {event.step}, around obstacle {event.obstacle}'),
                decorate=lambda axes: _draw_drift(axes, event, angle),
                name=scenario_label(base.source))
    if not (cuts or odd_size or incomplete):
        why = (f'the first drift (seeds in order) of a complete run with a radius in '
               f'[{CLOSEUP_RADIUS[0]}, {CLOSEUP_RADIUS[1]}] whose move cuts no obstacle')
    else:
        why = 'no ideal drift found; the best one shown' + ''.join(
            text for flag, text in ((cuts, ', its move cuts the obstacle'),
                                    (odd_size, ', its radius is outside '
                                     f'[{CLOSEUP_RADIUS[0]}, {CLOSEUP_RADIUS[1]}]'),
                                    (incomplete, ', its run does not complete')) if flag)
    return (f"seed {result['seed']} ({base.robots} robots), robot {event.robot}'s step "
            f'{event.step} around corner ({event.corner[0]:.2f}, {event.corner[1]:.2f}) of '
            f'obstacle {event.obstacle}, radius {event.radius:.2f}: {why}; circle, corner, '
            'candidates and θ are recomputed from the route with `drift_points`')


def draw_figures(base: Scenario, seeds: int, out: str) -> List[Tuple[str, str]]:
    """Write Figures 3-6 into ``out``; return ``[(file name, note), ...]``."""
    notes = []
    # Fig. 3: the first seed whose no-drift routes go through obstacles (complete preferred).
    results = [_result(base, seed, NO_DRIFT) for seed in range(1, seeds + 1)]
    crossing = [r for r in results if _violations(r) > 0]
    chosen = next((r for r in crossing if r['complete']), crossing[0] if crossing else None)
    name = 'fig3_no_drift.png'
    if chosen is None:
        chosen = results[0]
        why = f'no seed in 1..{seeds} goes through an obstacle without drift; seed 1 shown'
    else:
        why = ('the first seed whose no-drift routes pass through obstacles'
               + (' and complete' if chosen['complete'] else ' (none of those complete)'))
    v = chosen['violations']
    plot_routes(chosen, os.path.join(out, name), name=scenario_label(base.source))
    notes.append((name, f"seed {chosen['seed']} ({base.robots} robots, no drift), {why}: "
                  f"{v['segment_crossings']} segments through obstacles (red), "
                  f"{v['inside_obstacle']} positions inside one"))
    # Fig. 4: 60 deg, complete, drifting, no ground-truth violation: the first such seed,
    # looking past 1..S if need be (a picture needs one seed, not a sample).
    name = 'fig4_drift60.png'
    chosen, looked = None, []
    for seed in range(1, max(seeds, FIGURE_SEED_LIMIT) + 1):
        result = _result(base, seed, 60.0)
        if result['complete'] and any(robot['drifts'] for robot in result['robots']):
            if _violations(result) == 0:
                chosen = result
                break
            looked.append(result)
    if chosen is not None:
        cutting = len(looked)
        beyond = (f" (beyond the experiment's seeds 1..{seeds}, which have none)"
                  if chosen['seed'] > seeds else '')
        why = ('the first seed that completes, drifts, and has no route segment through an '
               f'obstacle; the {cutting} complete drifting seeds before it each have a segment '
               'through or a position inside one (the method checks only where a step ends, '
               'so a step can cut a corner)'
               if cutting else 'the first seed that completes, drifts, and has no route '
               'segment through an obstacle') + beyond
    else:
        chosen = min(looked, key=lambda r: (_violations(r), r['seed']))
        why = (f'no complete drifting seed in 1..{max(seeds, FIGURE_SEED_LIMIT)} is free of '
               'segments through obstacles (the method checks only where a step ends); this '
               'one has the fewest')
    v = chosen['violations']
    plot_routes(chosen, os.path.join(out, name), name=scenario_label(base.source))
    notes.append((name, f"seed {chosen['seed']} ({base.robots} robots, 60° drift), {why}: "
                  f"{v['segment_crossings']} segments through obstacles, "
                  f"{v['inside_obstacle']} positions inside one, "
                  f"{sum(r['drifts'] for r in chosen['robots'])} drifts (x)"))
    for angle, name in ((90.0, 'fig5_drift90_closeup.png'), (60.0, 'fig6_drift60_closeup.png')):
        notes.append((name, _closeup(base, seeds, angle, os.path.join(out, name))))
    return notes


def _quartiles(rows: Sequence[Mapping[str, Any]], robots: int, key: Any):
    """Return the lower and upper quartile of a cell's complete runs' iterations, or None."""
    done = sorted(int(r['iterations']) for r in rows if int(r['robots']) == robots
                  and angle_text(r['angle_deg']) == angle_text(key) and int(r['complete']))
    if len(done) < 2:
        return None
    low, _, high = statistics.quantiles(done, n=4, method='inclusive')
    return low, high


def iterations_vs_robots(rows: Sequence[Mapping[str, Any]], robots: Sequence[int],
                         angles: Sequence[Any], seeds: int, path: str, paper: bool) -> None:
    """
    Plot iterations against robot count, and below it each cell's success rate.

    Above: best of S, median with the interquartile range of the complete runs, the
    paper's table and the median straight-line lower bound; each angle's points are set
    a little apart so no series hides another. Below: complete runs of all runs [%].
    """
    matplotlib.use('Agg')   # files only: no display needed
    import matplotlib.pyplot as plt
    rows = [r for r in rows if 1 <= int(r['seed']) <= seeds]
    figure, (axes, rates) = plt.subplots(2, 1, figsize=(9.5, 7), dpi=110, sharex=True,
                                         gridspec_kw={'height_ratios': (3, 1)})
    colours = plt.get_cmap('tab10')
    counts = sorted(robots)
    for index, angle in enumerate(angles):
        key = angle_key(angle)
        shift = 0.12 * (index - (len(angles) - 1) / 2)   # [robots]: the series side by side
        _angle_series(axes, rates, rows, counts, key, shift, colours(index), seeds, paper)
    bounds = [(n, cell_stats(rows, n, angle_key(angles[0])).median_lower_bound)
              for n in counts] if angles else []
    bounds = [(n, b) for n, b in bounds if b is not None]
    if bounds:
        axes.plot(*zip(*bounds), ':', color='black', linewidth=1.5,
                  label='lower bound (median, straight line)')
    axes.set_ylabel('iterations')
    axes.grid(alpha=0.3)
    axes.legend(fontsize=8, loc='upper left', bbox_to_anchor=(1.01, 1.0))
    axes.set_title('Iterations to complete against robot count (complete runs), and how '
                   'many runs completed', fontsize=10)
    rates.set_xlabel('robots')
    rates.set_ylabel('success [%]')
    rates.set_ylim(-5, 105)
    rates.set_xticks(counts)
    rates.grid(alpha=0.3)
    rates.legend(fontsize=8, loc='upper left', bbox_to_anchor=(1.01, 1.0))
    figure.tight_layout()
    figure.savefig(path)
    plt.close(figure)


def _angle_series(axes, rates, rows, counts: Sequence[int], key: Any, shift: float, colour,
                  seeds: int, paper: bool) -> None:
    """Draw one drift angle's series into both panels, ``shift`` robots to the side."""
    label = 'no drift' if key == NO_DRIFT else f'{key:g}°'
    stats = [cell_stats(rows, n, key) for n in counts]
    best = [(c.robots + shift, c.best) for c in stats if c.best is not None]
    if best:
        axes.plot(*zip(*best), 'o-', color=colour, label=f'{label}: best of {seeds}')
    median = [(c, _quartiles(rows, c.robots, key)) for c in stats if c.median is not None]
    if median:
        xs = [c.robots + shift for c, _ in median]
        ys = [c.median for c, _ in median]
        low = [c.median - q[0] if q else 0.0 for c, q in median]
        high = [q[1] - c.median if q else 0.0 for c, q in median]
        axes.errorbar(xs, ys, yerr=[low, high], fmt='s--', color=colour, alpha=0.7,
                      capsize=3, label=f'{label}: median, quartiles')
    table: Optional[Dict[int, Tuple[int, float]]] = (
        PAPER_TABLES.get(key) if paper and key != NO_DRIFT else None)
    if table:
        axes.plot([n + shift for n in table], [v[0] for v in table.values()], 'x:',
                  color=colour, markersize=9, markeredgewidth=2, label=f"{label}: paper's table")
    rates.plot([c.robots + shift for c in stats], [100.0 * c.success_rate for c in stats],
               'o-', color=colour, label=label)


# The planners whose failures are pictured, and the classes, in this order.
FAILING_PLANNERS = ('paper', 'apf')
PICTURED_CLASSES = (TRAPPED, CROSSING, ORBITING)


def _draw_failure(result: Mapping[str, Any], kind: str):
    """Return a decorate function marking what makes ``result`` of class ``kind``."""
    failure = classify(result)
    robots = {robot['id']: robot for robot in result['robots']}

    def decorate(axes) -> None:
        if kind == CROSSING:
            return   # every routes picture marks its crossings
        label = f'{kind} robot' + (f': its last {TRAP_WINDOW} steps' if kind == ORBITING
                                   else ': where it ends')
        for robot_id, robot_kind in sorted(failure.robots.items()):
            if robot_kind != kind:
                continue
            route = robots[robot_id]['route']
            if kind == ORBITING:
                xs, ys = zip(*route[-TRAP_WINDOW - 1:])
                axes.plot(xs, ys, '-', color='red', linewidth=2.0, label=label)
            else:
                axes.plot(*route[-1], 'X', color='red', markersize=12, label=label)
            label = None
    return decorate


def _run_key(row: Mapping[str, Any], scenarios: Sequence[str]) -> Tuple:
    angle = angle_text(row['angle_deg'])
    return (scenarios.index(row['scenario']), int(row['robots']),
            (angle == NO_DRIFT, angle), int(row['seed']))


def draw_failure_figures(rows: Sequence[Mapping[str, Any]],
                         scenario_of: Callable[[Mapping[str, Any]], Scenario],
                         scenarios: Sequence[str], planners: Sequence[str],
                         safe_angle: Any, out: str) -> List[Tuple[str, str]]:
    """
    Write one picture per failing planner and class, beside ``safe``; return the notes.

    For ``paper`` and ``apf`` (those of ``planners``) and each of trapped, crossing and
    orbiting, the run shown is on the scenario where that planner has the most runs of the
    class (ties: the order given), the first there whose runs.csv ``failure`` has the class,
    in the order robots, drift angle, seed; it is re-run
    headless (``scenario_of(row)`` rebuilds its scenario) and drawn beside the ``safe``
    planner's run of the same scenario, robots and seed (with the same drift angle; an
    ``apf`` row has none, so ``safe`` takes ``safe_angle``). File names are
    ``failure_<planner>_<class>.png``.
    """
    notes = []
    for planner in (p for p in FAILING_PLANNERS if p in planners):
        mine = sorted((r for r in rows if r['planner'] == planner),
                      key=lambda r: _run_key(r, scenarios))
        for kind in PICTURED_CLASSES:
            failing = [r for r in mine if kind in parse_failure(r['failure'])]
            if not failing:
                continue
            counts = {name: sum(1 for r in failing if r['scenario'] == name)
                      for name in scenarios}
            most = max(scenarios, key=lambda name: (counts[name], -scenarios.index(name)))
            row = next(r for r in failing if r['scenario'] == most)
            scenario = scenario_of(row)
            failed = result_dict(run_planner(planner, scenario))
            safe_scenario = (scenario_of({**row, 'angle_deg': safe_angle}) if planner == 'apf'
                             else scenario)
            safe = result_dict(run_planner('safe', safe_scenario))
            name = f'failure_{planner}_{kind}.png'
            where = (f"`{row['scenario']}`, {row['robots']} robots, seed {row['seed']}"
                     + ('' if planner == 'apf' else f", drift {angle_text(row['angle_deg'])}"))
            plot_side_by_side(
                [(failed, f"{planner}: {kind} ({failed['iterations']} iterations, "
                  f"{'complete' if failed['complete'] else 'not complete'})",
                  _draw_failure(failed, kind)),
                 (safe, f"safe ({safe['iterations']} iterations, "
                  f"{'complete' if safe['complete'] else 'not complete'}, "
                  f"{safe['violations']['segment_crossings']} crossings)", None)],
                os.path.join(out, name), name=scenario_label(scenario.source))
            notes.append((name, f'{planner} {kind}, {where}: of its {len(failing)} runs of '
                          f'this class, {counts[most]} are on `{most}`, the most of any '
                          'scenario; the first of those (robots, angle, seed in order); right: '
                          'safe on the same run'))
    return notes
