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
``report.md`` of the experiments, beside the paper's Tables I-II, and the planners side by side.

Pure module: standard library only. The report puts together one table and paragraph per
drift angle (:mod:`report_tables`, :mod:`report_sentences`, over the statistics of
:mod:`report_stats`) and, with several planners or scenarios, a side-by-side section
(:func:`comparison_markdown`), each failure classified by :mod:`failure_modes`.
"""

from typing import Any, Dict, List, Mapping, Sequence, Tuple

from swarm_route_core.judge.failure_modes import (CROSSING, ORBIT_RADII, ORBITING,
                                                  PROGRESS_STEPS, TRAP_WINDOW, TRAPPED,
                                                  UNFINISHED)

from .report_sentences import failure_sentence, summary_sentence, table_paragraph
from .report_stats import (cell_stats, planner_order, planner_stats, PlannerStats,
                           select_rows, TABLE_NAMES)
from .report_tables import comparison_table, table_markdown
from .run_rows import angle_key, COLUMN_NOTES, NO_DRIFT, RUN_COLUMNS

PLANNER_NOTES = {
    'paper': "the paper's method exactly (PSO, inertia 1.0, circular drift)",
    'safe': 'the PSO method with the safe profile',
    'apf': 'artificial potential field (Khatib), per robot, same knowledge and v_max',
}


def failure_classes_text() -> str:
    """Return the definition of every failure class (:mod:`failure_modes`), one paragraph."""
    return (f'A robot not within the completion radius *r* at the end is **{ORBITING}** if '
            f'it ends within {ORBIT_RADII:g} *r* of the target (it got there and circles or '
            f'hovers without settling); **{TRAPPED}** if it ends farther away and came no '
            f'{PROGRESS_STEPS:g} v_max closer to the target in the last {TRAP_WINDOW} '
            'iterations than it had been before (a local minimum in front of a wall or in '
            f'a U, or oscillation in place); **{UNFINISHED}** otherwise (far, still '
            f'approaching). A run is **{CROSSING}** if a route segment passes through a '
            "real obstacle's interior. A run may have several classes; a complete run "
            'without crossings has none.')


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
    out += ['### Failure classes', '', failure_classes_text(), '']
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
    else:
        # runs.csv's failure column names them: define them here too (issue 33).
        out += ['## Failure classes', '', failure_classes_text(), '']
    if figures:
        out += ['## Figures', '']
        out += [f'- `{name}`: {note}' for name, note in figures]
        out.append('')
    out += ['## runs.csv columns', '']
    out += [f'- `{column}`: {COLUMN_NOTES[column]}' for column in RUN_COLUMNS]
    out.append('')
    return '\n'.join(out)
