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
An experiments folder: ``runs.csv`` (one row a run) and ``experiment.json`` (what they mean).

:func:`open_runs` opens a folder for appending and returns the rows it holds already, so a
rerun resumes; it refuses, naming the keys that differ, a folder whose runs were made with
other settings (:func:`merged_manifest`). A row the writer left half-written is dropped.
"""

import json
import os
from typing import Any, Dict, Iterable, List, Sequence, TextIO, Tuple

from swarm_route_core.method.readings import READING_KEYS
from swarm_route_core.scenario import Scenario, scenario_summary

from .experiment_plan import ExperimentError, ExperimentPlan
from .run_rows import parse_row, RUN_COLUMNS, run_key

RUNS_FILE = 'runs.csv'
MANIFEST_FILE = 'experiment.json'
MANIFEST_FORMAT = 2


def _summary(scenario: Scenario) -> Dict[str, Any]:
    summary = scenario_summary(scenario)
    for per_run in ('robots', 'seed', 'drift_enabled', 'drift_angle_deg', 'source'):
        summary.pop(per_run)
    if scenario.is_default_reading:
        # The default reading: a folder of runs made before the readings resumes as it did.
        for choice in READING_KEYS:
            summary.pop(choice)
    return summary


def manifest(plan: ExperimentPlan) -> Dict[str, Any]:
    """Return what the rows of ``plan.out`` depend on, as JSON data."""
    scenarios = {named.name: _summary(named.scenario) for named in plan.named}
    return json.loads(json.dumps({'format': MANIFEST_FORMAT, 'mode': plan.mode,
                                  'columns': list(RUN_COLUMNS), 'scenarios': scenarios}))


def merged_manifest(found: Dict[str, Any], wanted: Dict[str, Any]) -> Dict[str, Any]:
    """
    Return the manifest of a folder holding ``found`` that also takes the runs of ``wanted``.

    Raises ExperimentError naming the keys that differ: the format, mode or columns, or the
    content of a scenario both name. Scenarios only one of them names are all kept.
    """
    differing = sorted(key for key in ('format', 'mode', 'columns')
                       if found.get(key) != wanted[key])
    theirs = found.get('scenarios')
    if not isinstance(theirs, dict):
        differing.append('scenarios')
        theirs = {}
    for name in sorted(set(theirs) & set(wanted['scenarios'])):
        differing += sorted(_differences(theirs[name], wanted['scenarios'][name],
                                         f'scenarios.{name}.'))
    if differing:
        raise ExperimentError(f'holds runs made with other settings ({", ".join(differing)} '
                              'differ)')
    return {**wanted, 'scenarios': {**theirs, **wanted['scenarios']}}


def csv_line(fields: Sequence[str]) -> str:
    """Return one line of runs.csv: ``fields`` joined by commas, with its newline."""
    return ','.join(fields) + '\n'


def read_rows(path: str) -> List[Dict[str, Any]]:
    """
    Return the typed rows of a runs.csv, first occurrence of each run only.

    A last line without its newline (the writer was killed mid-row) is ignored; the caller
    truncates it before appending.
    """
    import csv
    with open(path, encoding='utf-8', newline='') as stream:
        text = stream.read()
    lines = text.splitlines(keepends=True)
    if lines and not lines[-1].endswith('\n'):
        lines = lines[:-1]
    reader = csv.reader(lines)
    header = next(reader, None)
    if header != list(RUN_COLUMNS):
        raise ExperimentError(f'{path}: unexpected header {header!r}; expected the columns '
                              f'{",".join(RUN_COLUMNS)}')
    rows, seen = [], set()
    for number, fields in enumerate(reader, start=2):
        try:
            row = parse_row(dict(zip(RUN_COLUMNS, fields)))
        except ValueError as error:
            raise ExperimentError(f'{path}:{number}: {error}') from None
        if run_key(row) not in seen:
            seen.add(run_key(row))
            rows.append(row)
    return rows


def _drop_partial_line(path: str) -> None:
    with open(path, 'rb+') as stream:
        data = stream.read()
        if data and not data.endswith(b'\n'):
            stream.truncate(data.rfind(b'\n') + 1)


def open_runs(plan: ExperimentPlan) -> Tuple[TextIO, List[Dict[str, Any]]]:
    """
    Open ``runs.csv`` of ``plan.out`` for appending; return it and the rows it already holds.

    Refuses (ExperimentError) a folder whose runs were made with another scenario or mode.
    """
    try:
        os.makedirs(plan.out, exist_ok=True)
    except OSError as error:
        raise ExperimentError(f'cannot create {plan.out}: {error.strerror}') from None
    runs_path = os.path.join(plan.out, RUNS_FILE)
    manifest_path = os.path.join(plan.out, MANIFEST_FILE)
    wanted = manifest(plan)
    rows: List[Dict[str, Any]] = []
    if os.path.exists(runs_path):
        try:
            with open(manifest_path, encoding='utf-8') as stream:
                found = json.load(stream)
        except (OSError, ValueError):
            raise ExperimentError(
                f'{runs_path} exists but {manifest_path} is missing or unreadable, so its runs '
                'cannot be matched to these settings; use another --out or remove '
                f'{plan.out}') from None
        try:
            merged = merged_manifest(found, wanted) if isinstance(found, dict) else None
        except ExperimentError as error:
            raise ExperimentError(f'{plan.out} {error}; use another --out or remove the '
                                  'folder') from None
        if merged is None:
            raise ExperimentError(f'{manifest_path} is not a manifest; use another --out or '
                                  f'remove {plan.out}')
        if merged != found:
            _write_manifest(manifest_path, merged)
        _drop_partial_line(runs_path)
        rows = read_rows(runs_path)
        stream = open(runs_path, 'a', encoding='utf-8', newline='')
    else:
        _write_manifest(manifest_path, wanted)
        stream = open(runs_path, 'w', encoding='utf-8', newline='')
        stream.write(csv_line(RUN_COLUMNS))
        stream.flush()
    return stream, rows


def _write_manifest(path: str, data: Dict[str, Any]) -> None:
    with open(path, 'w', encoding='utf-8') as out:
        json.dump(data, out, indent=1)
        out.write('\n')


def _differences(found: Any, wanted: Any, prefix: str = '') -> Iterable[str]:
    if isinstance(found, dict) and isinstance(wanted, dict):
        for key in set(found) | set(wanted):
            yield from _differences(found.get(key), wanted.get(key), f'{prefix}{key}.')
    elif found != wanted:
        yield prefix.rstrip('.') or 'manifest'
