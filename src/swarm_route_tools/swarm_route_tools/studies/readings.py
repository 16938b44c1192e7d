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
``swarm-route experiments --readings``: which reading of the paper's open choices gives it.

A *reading* fixes each choice the paper leaves open (:mod:`swarm_route_core.method.readings`) one
way. The study runs the paper's grid under every combination of the chosen choices (all
seven by default: 128 readings), each reading one named scenario of the experiments, so
``runs.csv``, the resume, the progress bar, ``--jobs`` and ``--scheduler`` are the
experiments' own. It then scores each reading against the paper's Tables I and II: the mean
absolute difference of best-of-20 over the ten cells (a cell where no run completes counts
as ``max_iterations``), the trend of best-of-20 with robot count, and the success rate; and
writes ``readings.md`` (ranked, with a plain statement of which readings reproduce which of
the paper's claims), ``readings.csv`` (one row per reading and cell) and
``readings_best_of_20.png`` (the paper's curves against the three closest readings).
"""

from dataclasses import dataclass
import itertools
import math
import os
import statistics
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

from swarm_route_core.judge.metrics import (count_crossings, count_inside, lower_bound_iterations,
                                            path_length)
from swarm_route_core.method.particle import Avoidance
from swarm_route_core.method.readings import CHOICES_BY_FIELD, OPEN_CHOICES
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.simulator import simulate

from .report_sentences import trend
from .report_stats import cell_stats, CellStats, PAPER_TABLES, TABLE_NAMES
from .run_rows import angle_text, NO_DRIFT

READINGS_MD = 'readings.md'
READINGS_CSV = 'readings.csv'
READINGS_FIGURE = 'readings_best_of_20.png'
DEFAULT_LABEL = 'default'
# A reading reproduces the tables' values if its best-of-20 are within this many iterations
# of the paper's on average over the ten cells.
CLOSE_ITERATIONS = 5.0
# A reading reproduces the paper's silence about failures if this share of runs completes.
FULL_SUCCESS = 0.95
CLOSEST = 3
CSV_COLUMNS = ('rank', 'reading', *(choice.field for choice in OPEN_CHOICES), 'angle_deg',
               'robots', 'runs', 'complete', 'success_rate', 'best', 'median', 'paper_best',
               'distance_best', 'slope_60', 'slope_90', 'success_all')


def choice_fields(text: str) -> Tuple[str, ...]:
    """
    Return the choices a ``--readings`` value names: ``all``, or field names comma-separated.

    Raises ValueError naming an unknown choice and the known ones.
    """
    if text == 'all':
        return tuple(choice.field for choice in OPEN_CHOICES)
    fields = []
    for part in text.split(','):
        if part not in CHOICES_BY_FIELD:
            raise ValueError(f'--readings: unknown choice {part!r}; known: all, '
                             + ', '.join(CHOICES_BY_FIELD))
        if part not in fields:
            fields.append(part)
    return tuple(field for field in CHOICES_BY_FIELD if field in fields)


def all_readings(fields: Sequence[str]) -> List[Dict[str, str]]:
    """Return every combination of the readings of ``fields``, the others at their default."""
    readings = []
    for values in itertools.product(*(CHOICES_BY_FIELD[f].values for f in fields)):
        reading = {choice.field: choice.default for choice in OPEN_CHOICES}
        reading.update(zip(fields, values))
        readings.append(reading)
    return readings


def reading_label(reading: Mapping[str, str]) -> str:
    """Return a reading's name: its non-default values joined by ``+`` (or ``default``)."""
    changed = [reading[choice.field] for choice in OPEN_CHOICES
               if reading[choice.field] != choice.default]
    return '+'.join(changed) or DEFAULT_LABEL


def reading_of(scenario: Scenario) -> Dict[str, str]:
    """Return the reading a scenario runs: each open choice's value."""
    return {choice.field: getattr(scenario, choice.field) for choice in OPEN_CHOICES}


def reading_row(task: Tuple[str, str, Scenario]) -> Dict[str, Any]:
    """
    Run one run of a readings study headless; return its runs.csv row.

    ``task`` is ``(reading label, planner, scenario)`` as the experiments hand it out. The
    study needs only success and iterations, so the three costly columns of a plain
    experiments row are left empty (they took three quarters of a run's time): ``path_ratio``
    (the optimal route search), ``min_robot_distance`` and ``failure`` (not classified:
    empty here does not mean "no failure"; run a reading through plain experiments for them).
    """
    name, planner, scenario = task
    resolved = resolve(scenario)
    record = simulate(resolved)
    routes, radius, target = record.routes, scenario.arrival_radius, scenario.target
    lengths = [path_length(route) for route in routes]
    return {
        'scenario': name, 'planner': planner, 'robots': len(routes),
        'angle_deg': angle_text(scenario.drift_angle_deg if scenario.drift_enabled
                                else NO_DRIFT),
        'seed': scenario.seed, 'complete': int(record.complete),
        'iterations': record.iterations, 'wall_time_s': record.wall_time_s,
        'mean_path_length': sum(lengths) / len(lengths), 'max_path_length': max(lengths),
        'path_ratio': None,
        'drifts': sum(steps.count(Avoidance.DRIFT) for steps in record.avoidance),
        'blocked': sum(steps.count(Avoidance.BLOCKED) for steps in record.avoidance),
        'inside_obstacle': count_inside(routes, resolved.obstacles),
        'segment_crossings': count_crossings(routes, resolved.obstacles),
        'min_robot_distance': None,
        'lower_bound_iterations': lower_bound_iterations(resolved.starts, target, radius,
                                                         scenario.v_max),
        'reached': sum(1 for route in routes if math.dist(route[-1], target) <= radius),
        'lost': 0, 'failure': '', 'scenario_digest': resolved.digest(),
    }


@dataclass(frozen=True)
class ReadingScore:
    """One reading's cells and its distance to the paper's Tables I and II."""

    label: str
    reading: Dict[str, str]
    cells: Dict[Tuple[float, int], CellStats]
    distance_best: float        # mean |best-of-S - paper| over the paper's cells [iterations]
    slopes: Dict[float, Optional[float]]   # least-squares slope of best-of-S [iter./robot]
    trends: Dict[float, str]    # report.trend of best-of-S against robots
    success_rate: float         # over every run of the reading

    @property
    def values_match(self) -> bool:
        """Return True if best-of-S is within :data:`CLOSE_ITERATIONS` of the tables."""
        return self.distance_best <= CLOSE_ITERATIONS

    @property
    def falls(self) -> bool:
        """Return True if best-of-S falls with robot count (negative slope) at both angles."""
        return all(s is not None and s < 0 for s in self.slopes.values())

    @property
    def falls_strictly(self) -> bool:
        """Return True if best-of-S falls at every added robot, at both angles (the tables)."""
        return all(kind == 'strictly decreasing' for kind in self.trends.values())

    @property
    def completes(self) -> bool:
        """Return True if at least :data:`FULL_SUCCESS` of the runs complete."""
        return self.success_rate >= FULL_SUCCESS


def _slope(points: Sequence[Tuple[int, float]]) -> Optional[float]:
    if len(points) < 2:
        return None
    return statistics.linear_regression([p[0] for p in points], [p[1] for p in points]).slope


def score_readings(rows: Sequence[Mapping[str, Any]], scenarios: Mapping[str, Scenario],
                   robots: Sequence[int], seeds: int) -> List[ReadingScore]:
    """
    Return every reading's score, ranked: nearest the tables first (then most complete).

    ``scenarios`` maps a reading's label (its runs' ``scenario`` column) to its scenario;
    only the paper's angles (60, 90) and ``robots`` are scored, over seeds ``1..seeds``.
    """
    by_label: Dict[str, List[Mapping[str, Any]]] = {label: [] for label in scenarios}
    for row in rows:
        if row['scenario'] in by_label and 1 <= int(row['seed']) <= seeds:
            by_label[row['scenario']].append(row)
    scores = []
    for label, scenario in scenarios.items():
        mine = by_label[label]
        cells, gaps, slopes, trends = {}, [], {}, {}
        for angle, table in PAPER_TABLES.items():
            series = []
            for count in sorted(robots):
                stats = cell_stats(mine, count, angle)
                cells[(angle, count)] = stats
                if stats.best is not None:
                    series.append((count, float(stats.best)))
                if count in table:
                    best = stats.best if stats.best is not None else scenario.max_iterations
                    gaps.append(abs(best - table[count][0]))
            slopes[angle] = _slope(series)
            trends[angle] = trend(series)[0]
        runs = sum(c.runs for c in cells.values())
        done = sum(c.complete for c in cells.values())
        scores.append(ReadingScore(label, reading_of(scenario), cells,
                                   statistics.fmean(gaps) if gaps else math.inf, slopes,
                                   trends, done / runs if runs else 0.0))
    return sorted(scores, key=lambda s: (s.distance_best, -s.success_rate, s.label))


# The paper's claims, each with the test a reading must pass to reproduce it.
CLAIMS = (
    ('values', f"Tables I and II's best-of-20 iterations (within {CLOSE_ITERATIONS:g} "
     'iterations on average over the ten cells)', lambda s: s.values_match),
    ('trend', 'iterations decrease as robots are added, at both angles (negative slope of '
     'best-of-20 against robot count)', lambda s: s.falls),
    ('strict', 'iterations decrease at every added robot, at both angles, as in both tables',
     lambda s: s.falls_strictly),
    ('success', f'the runs complete (the paper reports no failure; here at least '
     f'{FULL_SUCCESS:.0%} of the runs)', lambda s: s.completes),
)


def _cell_text(value: Optional[float]) -> str:
    if value is None:
        return '-'
    return f'{value:g}' if float(value).is_integer() else f'{value:.1f}'


def _slope_text(value: Optional[float]) -> str:
    return '-' if value is None else f'{value:+.2f}'


def _choice_effects(scores: Sequence[ReadingScore]) -> List[str]:
    """Return the markdown rows of each choice's measured consequence (means over readings)."""
    lines = []
    for choice in OPEN_CHOICES:
        parts = []
        for value in choice.values:
            group = [s for s in scores if s.reading[choice.field] == value]
            if not group:
                parts.append(None)
                continue
            parts.append((statistics.fmean(s.success_rate for s in group),
                          statistics.fmean(s.distance_best for s in group),
                          sum(s.falls for s in group), len(group)))
        if None in parts or len(scores) < 2:
            continue
        (s0, d0, f0, n0), (s1, d1, f1, n1) = parts
        lines.append(f'| {choice.question} | `{choice.values[0]}`: {choice.readings[0]} | '
                     f'`{choice.values[1]}`: {choice.readings[1]} | {s0:.0%} -> {s1:.0%} | '
                     f'{d0:.1f} -> {d1:.1f} | {f0}/{n0} -> {f1}/{n1} |')
    return lines


def readings_markdown(scores: Sequence[ReadingScore], robots: Sequence[int], seeds: int,
                      settings: Mapping[str, Any]) -> str:
    """Return readings.md: the ranking, the closest readings' cells, the claims, the choices."""
    counts = sorted(robots)
    runs = sum(c.runs for s in scores for c in s.cells.values())
    lines = ['# Which reading of the paper reproduces it', '',
             f"{len(scores)} readings of the paper's open choices, each over robots "
             f"{', '.join(map(str, counts))}, drift 60° and 90°, seeds 1..{seeds}: {runs} runs "
             f"({settings.get('runs_now', 0)} made now, "
             f"{settings.get('duration_s', 0.0):.0f} s). Command: "
             f"`{settings.get('command') or './swarm-route experiments --readings'}`.", '',
             "A reading is named by the values in which it differs from today's defaults "
             '(`default`: none). *distance* is the mean absolute difference of best-of-'
             f'{seeds} from Tables I and II over the ten cells, a cell where no run completes '
             'counting as max_iterations; *slope* the least-squares slope of best-of-'
             f"{seeds} against robot count [iterations per robot] (the paper's: "
             f'{_paper_slope(90.0):+.2f} at 90°, {_paper_slope(60.0):+.2f} at 60°); *success* '
             'the share of all its runs that completed.', '', '## What the readings reproduce',
             '']
    for key, text, test in CLAIMS:
        passing = [s.label for s in scores if test(s)]
        if passing:
            shown = ', '.join(f'`{label}`' for label in passing[:8])
            more = f' and {len(passing) - 8} more' if len(passing) > 8 else ''
            lines.append(f'- **{text}**: {len(passing)} of {len(scores)} readings reproduce '
                         f'it: {shown}{more}.')
        else:
            lines.append(f'- **{text}**: no reading reproduces it.')
    every = [s.label for s in scores if all(test(s) for _, _, test in CLAIMS[:2])
             and s.completes]
    lines.append('- **The values, the trend and the success together**: '
                 + (f"{', '.join(f'`{x}`' for x in every)}." if every
                    else 'no reading reproduces all three.'))
    closest = scores[0] if scores else None
    if closest is not None:
        lines.append(f'- Closest reading: `{closest.label}`, {closest.distance_best:.1f} '
                     f'iterations from the tables on average, slopes '
                     f'{_slope_text(closest.slopes[90.0])} (90°) and '
                     f'{_slope_text(closest.slopes[60.0])} (60°), '
                     f'{closest.success_rate:.0%} of its runs complete.')
    lines += ['', '## Each choice, measured', '',
              'Means over the readings with each value (the other choices varied alike), '
              "the default's -> the other reading's: the share of runs that complete, "
              'the distance to the tables, and how many readings have best-of-20 falling '
              'with robot count at both angles.', '',
              '| choice | default | other reading | success | distance | falling |',
              '|---|---|---|---|---|---|']
    lines += _choice_effects(scores)
    lines += ['', '## The ranking', '',
              '| rank | reading | distance | slope 90° | slope 60° | success | claims |',
              '|---|---|---|---|---|---|---|']
    for rank, s in enumerate(scores, start=1):
        met = ', '.join(key for key, _, test in CLAIMS if test(s)) or '-'
        lines.append(f'| {rank} | `{s.label}` | {s.distance_best:.1f} | '
                     f'{_slope_text(s.slopes[90.0])} | {_slope_text(s.slopes[60.0])} | '
                     f'{s.success_rate:.0%} | {met} |')
    lines += ['', f'## The {min(CLOSEST, len(scores))} closest readings, cell by cell', '',
              f'![best of {seeds} against the paper]({READINGS_FIGURE})', '']
    for s in scores[:CLOSEST]:
        lines += [f'### `{s.label}`', '',
                  '| angle | robots | paper | best | median | success |',
                  '|---|---|---|---|---|---|']
        for angle in (90.0, 60.0):
            for count in counts:
                cell = s.cells[(angle, count)]
                paper = PAPER_TABLES[angle].get(count)
                lines.append(f'| {angle:g}° | {count} | {paper[0] if paper else "-"} | '
                             f'{_cell_text(cell.best)} | {_cell_text(cell.median)} | '
                             f'{cell.complete}/{cell.runs} |')
        lines.append('')
    lines += [f"`{READINGS_CSV}` holds every reading's cells (columns: "
              f"{', '.join(CSV_COLUMNS)}); `runs.csv` every run.", '']
    return '\n'.join(lines)


def _paper_slope(angle: float) -> float:
    table = PAPER_TABLES[angle]
    return _slope([(n, float(v[0])) for n, v in sorted(table.items())])


def readings_rows(scores: Sequence[ReadingScore]) -> List[List[str]]:
    """Return readings.csv's rows (header first), one per reading and cell."""
    out = [list(CSV_COLUMNS)]
    for rank, s in enumerate(scores, start=1):
        for (angle, count), cell in sorted(s.cells.items(), key=lambda i: (-i[0][0], i[0][1])):
            paper = PAPER_TABLES[angle].get(count)
            out.append([str(rank), s.label, *(s.reading[c.field] for c in OPEN_CHOICES),
                        f'{angle:g}', str(count), str(cell.runs), str(cell.complete),
                        repr(cell.success_rate), _csv(cell.best), _csv(cell.median),
                        _csv(paper[0] if paper else None), repr(s.distance_best),
                        _csv(s.slopes[60.0]), _csv(s.slopes[90.0]), repr(s.success_rate)])
    return out


def _csv(value: Optional[float]) -> str:
    return '' if value is None else repr(value)


def readings_figure(scores: Sequence[ReadingScore], robots: Sequence[int], seeds: int,
                    path: str) -> None:
    """Draw the paper's best-of-20 curves against the closest readings', one panel an angle."""
    import matplotlib
    matplotlib.use('Agg')   # files only: no display needed
    import matplotlib.pyplot as plt
    counts = sorted(robots)
    figure, panels = plt.subplots(1, 2, figsize=(11, 4.6), dpi=110, sharey=True)
    colours = plt.get_cmap('tab10')
    for axes, angle in zip(panels, (90.0, 60.0)):
        table = PAPER_TABLES[angle]
        axes.plot(list(table), [v[0] for v in table.values()], 'kx-', markersize=9,
                  markeredgewidth=2, label="paper's table")
        for index, s in enumerate(scores[:CLOSEST]):
            points = [(n, s.cells[(angle, n)].best) for n in counts
                      if s.cells[(angle, n)].best is not None]
            if points:
                # Markers and dashes of their own: readings often share a curve.
                axes.plot(*zip(*points), ('o-', 's--', '^:')[index % 3], color=colours(index),
                          markersize=8 - 2 * index, label=f'#{index + 1} {s.label}')
        axes.set_title(f'{TABLE_NAMES[angle]}: {angle:g}° drift')
        axes.set_xlabel('robots')
        axes.set_xticks(counts)
        axes.grid(alpha=0.3)
    panels[0].set_ylabel(f'best of {seeds} [iterations]')
    panels[1].legend(fontsize=7, loc='upper right')
    figure.suptitle("The paper's best-of-20 against the closest readings")
    figure.tight_layout()
    figure.savefig(path)
    plt.close(figure)


def write_readings(scores: Sequence[ReadingScore], robots: Sequence[int], seeds: int,
                   out: str, settings: Mapping[str, Any], figure: bool = True) -> List[str]:
    """Write readings.md, readings.csv and (unless ``figure`` is off) the figure."""
    import csv
    files = []
    path = os.path.join(out, READINGS_CSV)
    with open(path, 'w', encoding='utf-8', newline='') as stream:
        csv.writer(stream, lineterminator='\n').writerows(readings_rows(scores))
    files.append(path)
    if figure:
        path = os.path.join(out, READINGS_FIGURE)
        readings_figure(scores, robots, seeds, path)
        files.append(path)
    path = os.path.join(out, READINGS_MD)
    with open(path, 'w', encoding='utf-8') as stream:
        stream.write(readings_markdown(scores, robots, seeds, settings))
    return [path] + files
