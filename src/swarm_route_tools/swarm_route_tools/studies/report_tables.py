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
The tables of report.md in Markdown: one per drift angle beside the paper's, and the planners'.

Pure module: standard library only. A missing value is a dash (``–``); times are in
milliseconds.
"""

from typing import Any, Optional, Sequence, Tuple

from swarm_route_core.judge.failure_modes import ORBITING, TRAPPED, UNFINISHED

from .report_stats import CellStats, PAPER_TABLES, PlannerStats
from .run_rows import angle_key, NO_DRIFT


def number_text(value: Optional[float], digits: int = 1) -> str:
    """Return ``value`` as report text: a whole number bare, else ``digits`` decimals."""
    if value is None:
        return '–'
    if float(value).is_integer():
        return str(int(value))
    return f'{value:.{digits}f}'


def _ms(value: Optional[float]) -> str:
    return '–' if value is None else f'{value * 1000:.1f}'


def paper_cell(angle: Any, robots: int, paper_scenario: bool) -> Optional[Tuple[int, float]]:
    """Return the paper's (iterations, time [s]) of a cell, None where it has none."""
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
        paper = paper_cell(cell.angle, cell.robots, paper_scenario)
        mean_std = '–' if cell.mean is None else (
            f'{cell.mean:.1f}' + ('' if cell.std is None else f' ± {cell.std:.1f}'))
        ratio = '–' if cell.median_path_ratio is None else f'{cell.median_path_ratio:.3f}'
        lines.append('| ' + ' | '.join([
            str(cell.robots),
            str(paper[0]) if paper else '–',
            f'{paper[1]:.3f}' if paper else '–',
            number_text(cell.best) + (f' (seed {cell.best_seed})' if cell.best_seed else ''),
            _ms(cell.best_time_s),
            f'{cell.complete}/{cell.runs}',
            number_text(cell.median),
            mean_std,
            _ms(cell.median_time_s),
            ratio,
            f'{cell.runs_crossing}/{cell.runs}',
        ]) + ' |')
    return '\n'.join(lines)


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
            number_text(c.median_iterations), number_text(c.median_lower_bound), ratio,
            f'{c.runs_crossing}/{c.runs}', str(c.segments_crossing),
            f'{c.runs_inside}/{c.runs}', distance,
            str(c.failures[TRAPPED]), str(c.failures[ORBITING]),
            str(c.failures[UNFINISHED])]) + ' |')
    return '\n'.join(lines)
