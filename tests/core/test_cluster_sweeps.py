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

"""``experiments --scheduler``: runs on a real dask.distributed cluster of two processes."""

import os
import signal
import threading
import time

from distributed import Client, LocalCluster
from experiments_support import csv_rows, run
import pytest
from swarm_route_tools.studies.run_rows import run_key

GRID = ['--robots', '6,9', '--angles', '60,90', '--seeds', '3', '--max-iterations', '150',
        '--no-figures']


def _without_time(path):
    return sorted(tuple(v for k, v in r.items() if k != 'wall_time_s') for r in csv_rows(path))


@pytest.fixture(scope='module')
def cluster():
    # Two worker processes (nannies restart a killed one), one thread each, on loopback.
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host='127.0.0.1',
                      dashboard_address=None) as local:
        yield local


@pytest.fixture(scope='module')
def local_rows(tmp_path_factory):
    out = tmp_path_factory.mktemp('jobs')
    assert run([*GRID, '--jobs', '2', '--out', str(out)]) == 0
    return _without_time(out / 'runs.csv')


def test_rows_through_the_scheduler_equal_the_local_rows(cluster, local_rows, tmp_path,
                                                         capfd):
    out = tmp_path / 'dask'
    assert run([*GRID, '--scheduler', cluster.scheduler_address, '--out', str(out)]) == 0
    assert _without_time(out / 'runs.csv') == local_rows
    assert '12 runs now, 0 reused' in capfd.readouterr().out
    assert '--scheduler ' + cluster.scheduler_address in (out / 'report.md').read_text()


def _kill_a_worker_once_rows_appear(address, runs_csv, killed):
    with Client(address, set_as_default=False) as client:
        pids = client.run(os.getpid)
        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline:
            lines = len(runs_csv.read_text().splitlines()) if runs_csv.exists() else 0
            if lines >= 3:
                os.kill(sorted(pids.values())[0], signal.SIGKILL)
                killed.append(lines - 1)   # the rows written when the worker died
                return
            time.sleep(0.02)


def test_a_killed_worker_loses_no_row_and_duplicates_none(cluster, local_rows, tmp_path):
    out = tmp_path / 'killed'
    killed = []
    killer = threading.Thread(target=_kill_a_worker_once_rows_appear,
                              args=(cluster.scheduler_address, out / 'runs.csv', killed))
    killer.start()
    try:
        assert run([*GRID, '--scheduler', cluster.scheduler_address, '--out', str(out)]) == 0
    finally:
        killer.join()
    assert killed and killed[0] < 12, 'no worker was killed while the sweep ran'
    rows = csv_rows(out / 'runs.csv')
    assert len(rows) == len({run_key(r) for r in rows}) == 12
    assert _without_time(out / 'runs.csv') == local_rows


def test_a_resumed_sweep_after_an_interruption_completes_without_duplicates(
        cluster, local_rows, tmp_path, capfd):
    out = tmp_path / 'resumed'
    first = ['--robots', '6,9', '--angles', '60,90', '--seeds', '1', '--max-iterations', '150',
             '--no-figures']
    assert run([*first, '--scheduler', cluster.scheduler_address, '--out', str(out)]) == 0
    # A writer killed mid-row leaves half a line; the resume drops it and runs the rest.
    with open(out / 'runs.csv', 'a', encoding='utf-8') as stream:
        stream.write('default,paper,9,60,2,1')
    capfd.readouterr()
    assert run([*GRID, '--scheduler', cluster.scheduler_address, '--out', str(out)]) == 0
    assert '8 runs now, 4 reused' in capfd.readouterr().out
    rows = csv_rows(out / 'runs.csv')
    assert len(rows) == len({run_key(r) for r in rows}) == 12
    assert _without_time(out / 'runs.csv') == local_rows


def test_an_unreachable_scheduler_is_named(tmp_path, monkeypatch, capfd):
    from swarm_route_tools.studies import cluster as cluster_module
    monkeypatch.setattr(cluster_module, 'CONNECT_TIMEOUT_S', 1.0)
    assert run([*GRID, '--scheduler', 'tcp://127.0.0.1:9', '--out', str(tmp_path)]) == 2
    err = capfd.readouterr().err
    assert 'error: --scheduler tcp://127.0.0.1:9: no dask scheduler answered there' in err


def test_a_readings_study_through_the_scheduler_has_the_local_rows(cluster, tmp_path):
    study = ['--readings', 'arrival,blocked', '--robots', '6', '--angles', '90', '--seeds', '2',
             '--max-iterations', '150', '--no-figures']
    assert run([*study, '--jobs', '2', '--out', str(tmp_path / 'jobs')]) == 0
    assert run([*study, '--scheduler', cluster.scheduler_address,
                '--out', str(tmp_path / 'dask')]) == 0
    assert len(csv_rows(tmp_path / 'dask' / 'runs.csv')) == 4 * 2
    assert _without_time(tmp_path / 'dask' / 'runs.csv') == _without_time(
        tmp_path / 'jobs' / 'runs.csv')
    assert csv_rows(tmp_path / 'dask' / 'readings.csv') == csv_rows(
        tmp_path / 'jobs' / 'readings.csv')
