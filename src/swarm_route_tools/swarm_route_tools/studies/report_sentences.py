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
The sentences of report.md: what a table shows, where each planner fails, in plain words.

Pure module: standard library only. Every number a sentence gives comes from the statistics
of :mod:`report_stats` that the table beside it shows.
"""

from typing import Dict, List, Mapping, Optional, Sequence, Tuple

from swarm_route_core.judge.failure_modes import CLASSES, ORBITING, TRAPPED, UNFINISHED

from .report_stats import CellStats, PlannerStats
from .report_tables import number_text, paper_cell
from .run_rows import NO_DRIFT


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
    exceptions = [f'{a} -> {b} robots: {number_text(x)} -> {number_text(y)}'
                  for (a, x), (b, y) in zip(known, known[1:]) if y >= x]
    if not exceptions:
        return 'strictly decreasing', []
    if all(y <= x for (_, x), (_, y) in zip(known, known[1:])):
        return 'non-increasing', exceptions
    return 'not monotone', exceptions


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
        series = ', '.join(f'{n}: {number_text(v)}' for n, v in values)
        if kind == 'undefined':
            sentences.append(f'The {name} iterations ({series}) are too few to show a trend.')
        elif kind == 'strictly decreasing':
            sentences.append(f'The {name} iterations fall with every added robot ({series}).')
        else:
            sentences.append(f'The {name} iterations are {kind} in the robot count ({series}); '
                             f'they do not fall at {"; ".join(exceptions)}.')
    compared = [(c, paper_cell(angle, c.robots, paper_scenario)) for c in stats]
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
        gaps = ', '.join(f'{c.robots}: {c.best} vs {number_text(b)}' for c, b in bounds)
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
