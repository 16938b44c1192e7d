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
The experiments' rows: one run a row of ``runs.csv``, its columns, their text and back.

Pure module: standard library only. A *run* is one (scenario, planner, robots, drift angle,
seed); :func:`run_row` makes its row from a run's JSON result, :func:`format_row` and
:func:`parse_row` write and read it, :func:`run_key` names it.
"""

import math
from typing import Any, Dict, List, Mapping, Tuple

from swarm_route_core.judge.failure_modes import CLASSES, classify, parse_failure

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
