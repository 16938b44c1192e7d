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
The experiments' rows, per-cell statistics and ``report.md``, beside the paper's Tables I-II.

Pure module: standard library only. A *run* is one (scenario, planner, robots, drift angle,
seed); a *cell* is one (robots, drift angle) of one scenario and planner over seeds
``1..S``. Iteration statistics are over the runs that completed: a run that hit
``max_iterations`` has no iteration count to speak of, and the success rate says how many
those were. With several planners or scenarios, a side-by-side section compares them
(:func:`comparison_markdown`), each failure classified by :mod:`failure_modes`.
"""

from dataclasses import dataclass
import math
import statistics
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

from swarm_route_core.judge.failure_modes import (CLASSES, classify, CROSSING, ORBIT_RADII,
                                                  ORBITING, parse_failure, PROGRESS_STEPS,
                                                  TRAP_WINDOW, TRAPPED, UNFINISHED)

# No drift at all (the paper's Fig. 3 method, and every apf run), in the ``angle_deg`` column.
NO_DRIFT = 'none'
# The ``scenario`` column of the paper's setup when no scenario file is given.
DEFAULT_SCENARIO = 'default'

# runs.csv, one row a run, in this column order.
RUN_COLUMNS = (
    'scenario', 'planner', 'robots', 'angle_deg', 'seed', 'complete', 'iterations', 'wall_time_s',
    'mean_path_length', 'max_path_length', 'path_ratio', 'drifts', 'blocked',
    'inside_obstacle', 'segment_crossings', 'min_robot_distance', 'lower_bound_iterations',
    'reached', 'lost', 'failure', 'scenario_digest',
)
COLUMN_NOTES = {
    'scenario': 'name of the scenario (its file name without .yaml; default: the paper setup)',
    'planner': 'paper or safe (the PSO method under that profile), apf (potential field)',
    'robots': 'number of robots',
    'angle_deg': f'circular drift angle [deg], or {NO_DRIFT!r} for no drift',
    'seed': 'scenario seed (obstacles, starts, every robot stream)',
    'complete': '1 if every robot reached the completion disk, else 0',
    'iterations': 'PSO steps until completion (max_iterations if not complete) [iterations]',
    'wall_time_s': 'wall time of the run on this machine [s]',
    'mean_path_length': "mean of the robots' route lengths [units]",
    'max_path_length': 'longest route [units]',
    'path_ratio': 'mean over robots of route length / shortest obstacle-free route [1]',
    'drifts': 'circular drifts, all robots [steps]',
    'blocked': 'steps where both drift points were blocked, all robots [steps]',
    'inside_obstacle': 'route positions strictly inside a real obstacle',
    'segment_crossings': "route segments passing through a real obstacle's interior",
    'min_robot_distance': 'smallest distance of two robots at one iteration [units]',
    'lower_bound_iterations': 'straight-line bound for the farthest start [iterations]',
    'reached': 'robots within the completion disk at the end',
    'lost': 'robots dropped by the coordinator (ROS runs only)',
    'failure': f'failure classes joined by + ({", ".join(CLASSES)}; empty: none), '
               'see report.md',
    'scenario_digest': 'hash of the resolved scenario (equal layouts have equal digests '
                       'up to robots and drift)',
}

# The paper's Tables I (90 deg) and II (60 deg): robots -> (best-of-20 iterations, time [s]).
PAPER_TABLES: Dict[float, Dict[int, Tuple[int, float]]] = {
    90.0: {6: (44, 0.610527), 8: (38, 0.647956), 9: (37, 0.551106), 10: (33, 0.453307),
           12: (31, 0.436187)},
    60.0: {6: (60, 0.792262), 8: (39, 0.523014), 9: (35, 0.471768), 10: (32, 0.448400),
           12: (30, 0.426324)},
}
TABLE_NAMES = {90.0: 'Table I', 60.0: 'Table II'}


def angle_key(angle: Any) -> Any:
    """Return the cell key of a drift angle: a float in degrees, or :data:`NO_DRIFT`."""
    if angle is None or angle == NO_DRIFT:
        return NO_DRIFT
    return float(angle)


def angle_text(angle: Any) -> str:
    """Return ``'60'`` for 60.0 and ``'none'`` for no drift (the CSV spelling)."""
    key = angle_key(angle)
    return NO_DRIFT if key == NO_DRIFT else f'{key:g}'


def run_row(result: Mapping[str, Any], planner: str = 'paper',
            scenario: str = DEFAULT_SCENARIO) -> Dict[str, Any]:
    """Return the runs.csv row of one JSON result (see ``result.result_dict``)."""
    drift = result['scenario']['drift']
    robots = result['robots']
    lengths = [r['path_length'] for r in robots]
    ratios = [r['path_length'] / best for r, best in zip(robots, result['optimal_path_length'])
              if 0.0 < best < math.inf]
    violations = result['violations']
    return {
        'scenario': scenario,
        'planner': planner,
        'robots': len(robots),
        'angle_deg': angle_text(drift['angle_deg'] if drift['enabled'] else NO_DRIFT),
        'seed': result['seed'],
        'complete': int(bool(result['complete'])),
        'iterations': result['iterations'],
        'wall_time_s': result['wall_time_s'],
        'mean_path_length': sum(lengths) / len(lengths),
        'max_path_length': max(lengths),
        'path_ratio': sum(ratios) / len(ratios) if len(ratios) == len(robots) else None,
        'drifts': sum(r['drifts'] for r in robots),
        'blocked': sum(r['blocked'] for r in robots),
        'inside_obstacle': violations['inside_obstacle'],
        'segment_crossings': violations['segment_crossings'],
        'min_robot_distance': violations['min_robot_distance'],
        'lower_bound_iterations': result['lower_bound_iterations'],
        'reached': sum(1 for r in robots if r['reached']),
        'lost': sum(1 for r in robots if 'lost' in r),
        'failure': classify(result).text,
        'scenario_digest': result['scenario_digest'],
    }


def format_row(row: Mapping[str, Any]) -> List[str]:
    """Return a row's CSV fields as text, in :data:`RUN_COLUMNS` order (None -> empty)."""
    fields = []
    for column in RUN_COLUMNS:
        value = row[column]
        if value is None:
            fields.append('')
        elif isinstance(value, float):
            fields.append(repr(value))
        else:
            fields.append(str(value))
    return fields


_INTEGER_COLUMNS = ('robots', 'seed', 'complete', 'iterations', 'drifts', 'blocked',
                    'inside_obstacle', 'segment_crossings', 'lower_bound_iterations',
                    'reached', 'lost')
_FLOAT_COLUMNS = ('wall_time_s', 'mean_path_length', 'max_path_length', 'path_ratio',
                  'min_robot_distance')


def parse_row(fields: Mapping[str, str]) -> Dict[str, Any]:
    """Return a CSV row (column -> text) as typed values; raise ValueError naming the field."""
    row: Dict[str, Any] = {}
    for column in RUN_COLUMNS:
        text = fields.get(column)
        if text is None:
            raise ValueError(f'missing column {column!r}')
        try:
            if column in _INTEGER_COLUMNS:
                row[column] = int(text)
            elif column in _FLOAT_COLUMNS:
                row[column] = float(text) if text != '' else None
            elif column == 'angle_deg':
                row[column] = angle_text(text if text == NO_DRIFT else float(text))
            elif column == 'failure':
                parse_failure(text)
                row[column] = text
            else:
                row[column] = text
        except ValueError:
            raise ValueError(f'column {column!r}: not a valid value (got {text!r})') from None
    return row


def run_key(row: Mapping[str, Any]) -> Tuple[str, str, int, str, int]:
    """Return the identity of a run: ``(scenario, planner, robots, angle text, seed)``."""
    return (str(row['scenario']), str(row['planner']), int(row['robots']),
            angle_text(row['angle_deg']), int(row['seed']))


@dataclass(frozen=True)
class CellStats:
    """
    One cell's statistics over its runs; iteration figures over the complete runs only.

    Times are in seconds; ``None`` where there is nothing to compute (no complete run, or
    fewer than two for the standard deviation).
    """

    robots: int
    angle: Any
    runs: int
    complete: int
    best: Optional[int]
    best_seed: Optional[int]
    best_time_s: Optional[float]
    median: Optional[float]
    mean: Optional[float]
    std: Optional[float]
    median_time_s: Optional[float]
    median_path_ratio: Optional[float]
    median_lower_bound: Optional[float]
    runs_crossing: int
    runs_inside: int

    @property
    def success_rate(self) -> float:
        """Return the fraction of runs that completed (0 for a cell without runs)."""
        return self.complete / self.runs if self.runs else 0.0


def _median(values: Sequence[float]) -> Optional[float]:
    return statistics.median(values) if values else None


def cell_stats(rows: Iterable[Mapping[str, Any]], robots: int, angle: Any) -> CellStats:
    """Return the statistics of the cell ``(robots, angle)`` over the given rows."""
    angle = angle_text(angle)
    cell = [r for r in rows if int(r['robots']) == robots and angle_text(r['angle_deg']) == angle]
    done = [r for r in cell if int(r['complete'])]
    iterations = [int(r['iterations']) for r in done]
    best_row = min(done, key=lambda r: (int(r['iterations']), int(r['seed'])), default=None)
    ratios = [r['path_ratio'] for r in done if r['path_ratio'] is not None]
    return CellStats(
        robots=robots, angle=angle_key(angle), runs=len(cell), complete=len(done),
        best=min(iterations) if iterations else None,
        best_seed=int(best_row['seed']) if best_row else None,
        best_time_s=float(best_row['wall_time_s']) if best_row else None,
        median=_median(iterations),
        mean=statistics.fmean(iterations) if iterations else None,
        std=statistics.stdev(iterations) if len(iterations) > 1 else None,
        median_time_s=_median([float(r['wall_time_s']) for r in done]),
        median_path_ratio=_median(ratios),
        median_lower_bound=_median([int(r['lower_bound_iterations']) for r in cell]),
        runs_crossing=sum(1 for r in cell if int(r['segment_crossings']) > 0),
        runs_inside=sum(1 for r in cell if int(r['inside_obstacle']) > 0))


# ---------------------------------------------------------------- trends and text

def trend(values: Sequence[Tuple[int, Optional[float]]]) -> Tuple[str, List[str]]:
    """
    Classify a series ``[(robots, value), ...]`` (sorted by robots) as it runs.

    Return ``(kind, exceptions)``: kind is ``'strictly decreasing'``, ``'non-increasing'``,
    ``'not monotone'``, or ``'undefined'`` (fewer than two values); exceptions name each
    step where the value does not fall, like ``'8 -> 9 robots: 38 -> 40'``.
    """
    known = [(n, v) for n, v in values if v is not None]
    if len(known) < 2:
        return 'undefined', []
    exceptions = [f'{a} -> {b} robots: {_num(x)} -> {_num(y)}'
                  for (a, x), (b, y) in zip(known, known[1:]) if y >= x]
    if not exceptions:
        return 'strictly decreasing', []
    if all(y <= x for (_, x), (_, y) in zip(known, known[1:])):
        return 'non-increasing', exceptions
    return 'not monotone', exceptions


def _num(value: Optional[float], digits: int = 1) -> str:
    if value is None:
        return '–'
    if float(value).is_integer():
        return str(int(value))
    return f'{value:.{digits}f}'


def _ms(value: Optional[float]) -> str:
    return '–' if value is None else f'{value * 1000:.1f}'


def _paper(angle: Any, robots: int, paper_scenario: bool) -> Optional[Tuple[int, float]]:
    if not paper_scenario or angle == NO_DRIFT:
        return None
    return PAPER_TABLES.get(float(angle), {}).get(robots)


def table_markdown(stats: Sequence[CellStats], seeds: int, paper_scenario: bool) -> str:
    """Return one angle's table in Markdown, the paper's columns first where it has them."""
    header = ['robots', 'paper: iterations', 'paper: time [s]', f'best of {seeds}',
              'time of best [ms]', 'success', 'median', 'mean ± std', 'median time [ms]',
              'median length / optimum', 'runs crossing obstacles']
    lines = ['| ' + ' | '.join(header) + ' |', '|' + '---|' * len(header)]
    for cell in stats:
        paper = _paper(cell.angle, cell.robots, paper_scenario)
        mean_std = '–' if cell.mean is None else (
            f'{cell.mean:.1f}' + ('' if cell.std is None else f' ± {cell.std:.1f}'))
        ratio = '–' if cell.median_path_ratio is None else f'{cell.median_path_ratio:.3f}'
        lines.append('| ' + ' | '.join([
            str(cell.robots),
            str(paper[0]) if paper else '–',
            f'{paper[1]:.3f}' if paper else '–',
            _num(cell.best) + (f' (seed {cell.best_seed})' if cell.best_seed else ''),
            _ms(cell.best_time_s),
            f'{cell.complete}/{cell.runs}',
            _num(cell.median),
            mean_std,
            _ms(cell.median_time_s),
            ratio,
            f'{cell.runs_crossing}/{cell.runs}',
        ]) + ' |')
    return '\n'.join(lines)


def table_paragraph(stats: Sequence[CellStats], seeds: int, paper_scenario: bool,
                    max_iterations: int) -> str:
    """Return the plain statement of what one angle's table shows, numbers only from it."""
    angle = stats[0].angle
    runs = sum(c.runs for c in stats)
    complete = sum(c.complete for c in stats)
    sentences = []
    rates = ', '.join(f'{c.robots}: {c.complete}/{c.runs}' for c in stats)
    sentences.append(
        f'{complete} of {runs} runs ({100.0 * complete / runs if runs else 0:.0f}%) completed '
        f'within {max_iterations} iterations (by robot count: {rates}); the paper reports '
        f'only the best of 20 and does not say how many of its runs failed.')
    for name, values in (('best-of-' + str(seeds), [(c.robots, c.best) for c in stats]),
                         ('median', [(c.robots, c.median) for c in stats])):
        kind, exceptions = trend(values)
        series = ', '.join(f'{n}: {_num(v)}' for n, v in values)
        if kind == 'undefined':
            sentences.append(f'The {name} iterations ({series}) are too few to show a trend.')
        elif kind == 'strictly decreasing':
            sentences.append(f'The {name} iterations fall with every added robot ({series}).')
        else:
            sentences.append(f'The {name} iterations are {kind} in the robot count ({series}); '
                             f'they do not fall at {"; ".join(exceptions)}.')
    compared = [(c, _paper(angle, c.robots, paper_scenario)) for c in stats]
    compared = [(c, p) for c, p in compared if p is not None and c.best is not None]
    if compared:
        lower = [c for c, p in compared if c.best < p[0]]
        higher = [c for c, p in compared if c.best > p[0]]
        equal = len(compared) - len(lower) - len(higher)
        differences = ', '.join(f'{c.robots}: {c.best - p[0]:+d}' for c, p in compared)
        sentences.append(
            f"Against the paper's iterations, our best-of-{seeds} is lower in {len(lower)}, "
            f'higher in {len(higher)} and equal in {equal} of {len(compared)} rows '
            f'(ours minus paper: {differences}).')
        paper_kind, _ = trend([(c.robots, p[0]) for c, p in compared])
        ours_kind, _ = trend([(c.robots, c.best) for c, _ in compared])
        verdict = ('is consistent with' if ours_kind == 'strictly decreasing'
                   else 'does not support')
        sentences.append(f"Over these robot counts the paper's series is {paper_kind} and "
                         f"ours is {ours_kind}, which {verdict} the paper's claim that "
                         'iterations decrease as robots are added.')
    bounds = [(c, c.median_lower_bound) for c in stats if c.best is not None]
    if bounds:
        gaps = ', '.join(f'{c.robots}: {c.best} vs {_num(b)}' for c, b in bounds)
        sentences.append(
            "The straight-line lower bound (median over the cell's seeds) for comparison "
            f'with the best run: {gaps}. A best-of-{seeds} is the most favourable of '
            f'{seeds} draws, so it sits near that bound and says little about a typical run; '
            'the median and the success rate do.')
    crossing = sum(c.runs_crossing for c in stats)
    if angle != NO_DRIFT:
        sentences.append(
            f'{crossing} of {runs} runs have at least one route segment through a real '
            'obstacle: the method checks only where a step ends, so a step can cut across '
            'an obstacle corner.' if crossing else
            f'No route segment of the {runs} runs passes through a real obstacle.')
    else:
        inside = sum(c.runs_inside for c in stats)
        sentences.append(
            f'Without drift, {crossing} of {runs} runs have a route segment through an '
            f'obstacle and {inside} have a position inside one: this is the behaviour the '
            "paper's Fig. 3 shows and the drift is meant to remove.")
    if paper_scenario and angle != NO_DRIFT:
        sentences.append(
            "Times are not comparable with the paper's (an AMD Athlon 3200+ and its own "
            'implementation); they are given for the relative cost of robot counts.')
    return ' '.join(sentences)


# ---------------------------------------------------------------- planners side by side

# The order planners are shown in, whatever order they were asked for.
PLANNER_ORDER = ('paper', 'safe', 'apf')
PLANNER_NOTES = {
    'paper': "the paper's method exactly (PSO, inertia 1.0, circular drift)",
    'safe': 'the PSO method with the safe profile',
    'apf': 'artificial potential field (Khatib), per robot, same knowledge and v_max',
}


def planner_order(planners: Iterable[str]) -> Tuple[str, ...]:
    """Return ``planners`` in :data:`PLANNER_ORDER` (unknown names last, by name)."""
    ranks = {name: rank for rank, name in enumerate(PLANNER_ORDER)}
    return tuple(sorted(set(planners), key=lambda p: (ranks.get(p, len(ranks)), p)))


@dataclass(frozen=True)
class PlannerStats:
    """
    One (scenario, planner, drift angle) over every robot count and seed.

    Iterations and route lengths are over the complete runs; ``failures`` counts runs by
    class (a run may have several); distances in units.
    """

    scenario: str
    planner: str
    angle: Any
    runs: int
    complete: int
    median_iterations: Optional[float]
    median_lower_bound: Optional[float]
    median_path_ratio: Optional[float]
    runs_crossing: int
    segments_crossing: int
    runs_inside: int
    least_robot_distance: Optional[float]
    median_robot_distance: Optional[float]
    failures: Dict[str, int]


def select_rows(rows: Iterable[Mapping[str, Any]], scenario: Optional[str] = None,
                planner: Optional[str] = None) -> List[Mapping[str, Any]]:
    """Return the rows of ``scenario`` and ``planner`` (None: any)."""
    return [r for r in rows if (scenario is None or r['scenario'] == scenario)
            and (planner is None or r['planner'] == planner)]


def planner_stats(rows: Iterable[Mapping[str, Any]], scenario: str, planner: str,
                  angle: Any) -> PlannerStats:
    """Return the statistics of one scenario, planner and drift angle over the rows."""
    angle = angle_text(angle)
    runs = [r for r in select_rows(rows, scenario, planner)
            if angle_text(r['angle_deg']) == angle]
    done = [r for r in runs if int(r['complete'])]
    distances = [r['min_robot_distance'] for r in runs if r['min_robot_distance'] is not None]
    failures = {name: 0 for name in CLASSES}
    for r in runs:
        for name in parse_failure(r['failure']):
            failures[name] += 1
    return PlannerStats(
        scenario=scenario, planner=planner, angle=angle_key(angle), runs=len(runs),
        complete=len(done),
        median_iterations=_median([int(r['iterations']) for r in done]),
        median_lower_bound=_median([int(r['lower_bound_iterations']) for r in runs]),
        median_path_ratio=_median([r['path_ratio'] for r in done
                                   if r['path_ratio'] is not None]),
        runs_crossing=sum(1 for r in runs if int(r['segment_crossings']) > 0),
        segments_crossing=sum(int(r['segment_crossings']) for r in runs),
        runs_inside=sum(1 for r in runs if int(r['inside_obstacle']) > 0),
        least_robot_distance=min(distances) if distances else None,
        median_robot_distance=_median(distances), failures=failures)


def _angle_label(planner: str, angle: Any) -> str:
    if planner == 'apf':
        return '–'
    return 'none' if angle_key(angle) == NO_DRIFT else f'{angle_key(angle):g}°'


def comparison_table(stats: Sequence[PlannerStats]) -> str:
    """Return the side-by-side table in Markdown, one line per scenario, planner and drift."""
    header = ['scenario', 'planner', 'drift', 'success', 'median iterations',
              'lower bound', 'median length / optimum', 'runs crossing', 'segments crossing',
              'runs inside', 'min robot distance (least / median)', 'trapped', 'orbiting',
              'unfinished']
    lines = ['| ' + ' | '.join(header) + ' |', '|' + '---|' * len(header)]
    for c in stats:
        ratio = '–' if c.median_path_ratio is None else f'{c.median_path_ratio:.3f}'
        distance = '–' if c.least_robot_distance is None else (
            f'{c.least_robot_distance:.3f} / {c.median_robot_distance:.3f}')
        rate = f'{c.complete}/{c.runs}' + (f' ({100.0 * c.complete / c.runs:.0f}%)'
                                           if c.runs else '')
        lines.append('| ' + ' | '.join([
            f'`{c.scenario}`', f'`{c.planner}`', _angle_label(c.planner, c.angle), rate,
            _num(c.median_iterations), _num(c.median_lower_bound), ratio,
            f'{c.runs_crossing}/{c.runs}', str(c.segments_crossing),
            f'{c.runs_inside}/{c.runs}', distance,
            str(c.failures[TRAPPED]), str(c.failures[ORBITING]),
            str(c.failures[UNFINISHED])]) + ' |')
    return '\n'.join(lines)


def _pooled(stats: Sequence[PlannerStats]) -> Tuple[int, int, Dict[str, int], int]:
    runs = sum(c.runs for c in stats)
    complete = sum(c.complete for c in stats)
    failures = {name: sum(c.failures[name] for c in stats) for name in CLASSES}
    return runs, complete, failures, sum(c.runs_crossing for c in stats)


def failure_sentence(scenario: str, planner: str, stats: Sequence[PlannerStats]) -> str:
    """Return one plain sentence: how often ``planner`` fails on ``scenario``, and how."""
    runs, complete, failures, crossing = _pooled(stats)
    if not runs:
        return f'`{planner}` has no runs on `{scenario}`.'
    head = (f'`{planner}` on `{scenario}` completes {complete} of {runs} runs '
            f'({100.0 * complete / runs:.0f}%)')
    kinds = [f'{failures[name]} with a robot {name}' for name in (TRAPPED, ORBITING, UNFINISHED)
             if failures[name]]
    parts = []
    if runs - complete:
        parts.append(f'of the {runs - complete} that do not, '
                     + (', '.join(kinds) if kinds else 'none is classified'))
    parts.append(f'{crossing} of {runs} runs cross an obstacle' if crossing
                 else 'no run crosses an obstacle')
    return head + '; ' + '; '.join(parts) + '.'


def summary_sentence(planner: str, by_scenario: Mapping[str, Sequence[PlannerStats]]) -> str:
    """
    Return one sentence: the scenarios where ``planner`` fails, by class, and where not.

    A scenario counts as failed if a run is incomplete or crosses an obstacle.
    """
    failed, clean = [], []
    for scenario, stats in by_scenario.items():
        runs, complete, failures, crossing = _pooled(stats)
        if not runs:
            continue
        if complete == runs and not crossing:
            clean.append(f'`{scenario}`')
            continue
        kinds = ', '.join(f'{name} {failures[name]}' for name in CLASSES if failures[name])
        failed.append(f'`{scenario}` ({runs - complete} of {runs} runs incomplete; runs by '
                      f'class: {kinds})')
    if not failed:
        return (f'`{planner}` completes every run without crossing an obstacle on '
                f'{_and(clean)}.') if clean else f'`{planner}` has no runs.'
    return (f'`{planner}` fails on {_and(failed)}'
            + (f', and completes every run without crossing on {_and(clean)}' if clean
               else '') + '.')


def _and(items: Sequence[str]) -> str:
    return items[0] if len(items) == 1 else ', '.join(items[:-1]) + ' and ' + items[-1]


def comparison_markdown(rows: Sequence[Mapping[str, Any]], scenarios: Sequence[str],
                        planners: Sequence[str], angles: Sequence[Any],
                        figures: Sequence[Tuple[str, str]] = ()) -> str:
    """
    Return the side-by-side section: the table, where each planner fails, the pictures.

    PSO planners have a line per drift angle, ``apf`` one line (it has no drift).
    ``figures`` is ``[(file, note), ...]`` of the failure pictures.
    """
    planners = planner_order(planners)
    stats: Dict[Tuple[str, str], List[PlannerStats]] = {}
    for scenario in scenarios:
        for planner in planners:
            planner_angles = (NO_DRIFT,) if planner == 'apf' else angles
            stats[(scenario, planner)] = [planner_stats(rows, scenario, planner, a)
                                          for a in planner_angles]
    out = ['## Planners side by side', '']
    out += ['Every planner runs the same scenarios, robot counts and seeds: '
            + '; '.join(f'`{p}`: {PLANNER_NOTES.get(p, p)}' for p in planners) + '. '
            'A line pools every robot count. *success* is complete runs of all runs; median '
            'iterations and median length / optimum (the mean over robots of route length '
            'over the shortest obstacle-free route, by the visibility graph) are over the '
            'complete runs; *lower bound* is the median straight-line bound; *runs crossing* '
            'counts runs with a route segment through a real obstacle, *segments crossing* '
            'all such segments, *runs inside* runs with a position inside one; the robot '
            'distance is the least and the median over runs of the closest two robots came; '
            'the last three columns count runs with a robot of that class.', '']
    out += [comparison_table([c for key in stats for c in stats[key]]), '']
    out += ['### Failure classes', '',
            f'A robot not within the completion radius *r* at the end is **{ORBITING}** if '
            f'it ends within {ORBIT_RADII:g} *r* of the target (it got there and circles or '
            f'hovers without settling); **{TRAPPED}** if it ends farther away and came no '
            f'{PROGRESS_STEPS:g} v_max closer to the target in the last {TRAP_WINDOW} '
            'iterations than it had been before (a local minimum in front of a wall or in '
            f'a U, or oscillation in place); **{UNFINISHED}** otherwise (far, still '
            f'approaching). A run is **{CROSSING}** if a route segment passes through a '
            "real obstacle's interior. A run may have several classes.", '']
    out += ['### Where each planner fails', '']
    out += [' '.join(summary_sentence(planner, {s: stats[(s, planner)] for s in scenarios})
                     for planner in planners), '']
    for scenario in scenarios:
        for planner in planners:
            out.append('- ' + failure_sentence(scenario, planner, stats[(scenario, planner)]))
    out.append('')
    if figures:
        out += ['### Failure pictures', '']
        for name, note in figures:
            out += [f'![{name}]({name})', '', f'`{name}`: {note}', '']
    return '\n'.join(out)


def report_markdown(rows: Sequence[Mapping[str, Any]], robots: Sequence[int],
                    angles: Sequence[Any], seeds: int, settings: Mapping[str, Any],
                    figures: Sequence[Tuple[str, str]] = (),
                    failure_figures: Sequence[Tuple[str, str]] = ()) -> str:
    """
    Return ``report.md``: one table and paragraph per angle, the planners, the figures.

    ``angles`` may hold :data:`NO_DRIFT` for the baseline; ``settings`` needs ``mode`` and
    ``scenarios``, ``[(name, is the paper's setup, description, max_iterations), ...]``,
    and may hold ``planners`` (default ``('paper',)``), ``command`` and
    ``duration_s``. The Tables I-II part is over the ``paper`` planner's rows of each
    scenario; with more than one planner or scenario the side-by-side section follows.
    ``figures`` and ``failure_figures`` are ``[(file, note), ...]``. Only rows of seeds
    ``1..seeds`` and of the given scenarios and planners count.
    """
    scenarios = list(settings['scenarios'])
    planners = planner_order(settings.get('planners', ('paper',)))
    names = [name for name, _, _, _ in scenarios]
    limits = {name: limit for name, _, _, limit in scenarios}
    rows = [r for r in rows if 1 <= int(r['seed']) <= seeds and r['scenario'] in names
            and r['planner'] in planners]
    several = len(scenarios) > 1
    out = ['# Reproducing Mulpuru & Kollu, Tables I and II'
           + (', and the planners side by side' if planners != ('paper',) else ''), '']
    if settings.get('command'):
        out += [f"Command: `{settings['command']}`", '']
    duration = settings.get('duration_s')
    described = '; '.join((f'`{name}`: ' if several else '') + text
                          for name, _, text, _ in scenarios)
    limit = (f'at most {scenarios[0][3]} iterations a run' if len(set(limits.values())) == 1
             else 'at most ' + ', '.join(f'{limits[n]} (`{n}`)' for n in names)
             + ' iterations a run')
    out += [f'Scenario{"s" if several else ""}: {described}; runs {settings["mode"]}; '
            f'planners {", ".join(planners)}; seeds 1..{seeds} in '
            'every cell (the same obstacle layouts and start draws for every robot count, '
            'angle and planner'
            + ('; the safe profile redraws a start that its robot radius forbids'
               if 'safe' in planners else '') + f'); {limit}'
            + (f'; {len(rows)} runs, this invocation took {duration:.1f} s.' if duration
               is not None else '.'), '']
    if 'paper' in planners:
        out += ['Columns: *best of S* is the fewest iterations among the complete runs (the '
                "paper's statistic, with the seed that gave it); *success* is complete runs of "
                'all runs; median, mean and standard deviation of iterations, median time and '
                'median route length relative to the shortest obstacle-free route are over '
                'the complete runs; *runs crossing obstacles* counts runs with a route segment '
                'through a real obstacle (ground truth, which the robots never see).', '']
    order = sorted(angles, key=lambda a: (a == NO_DRIFT, -float(a) if a != NO_DRIFT else 0))
    for name, paper, _, _ in (scenarios if 'paper' in planners else ()):
        cell_rows = select_rows(rows, name, 'paper')
        prefix = f'`{name}`, ' if several else ''
        for angle in order:
            key = angle_key(angle)
            stats = [cell_stats(cell_rows, n, key) for n in sorted(robots)]
            if key == NO_DRIFT:
                title = 'Baseline: no circular drift'
            else:
                table = TABLE_NAMES.get(key) if paper else None
                title = (f'{table}: {key:g}° angular drift' if table
                         else f'{key:g}° angular drift')
            out += [f'## {prefix}{title}', '', table_markdown(stats, seeds, paper), '',
                    table_paragraph(stats, seeds, paper, limits[name]), '']
        if not paper:
            out += [f"The scenario{f' `{name}`' if several else ''} is not the paper's "
                    "setup, so the paper's numbers are left out.", '']
    if planners != ('paper',) or several:
        out += [comparison_markdown(rows, names, planners, angles, failure_figures), '']
    if figures:
        out += ['## Figures', '']
        out += [f'- `{name}`: {note}' for name, note in figures]
        out.append('')
    out += ['## runs.csv columns', '']
    out += [f'- `{column}`: {COLUMN_NOTES[column]}' for column in RUN_COLUMNS]
    out.append('')
    return '\n'.join(out)
