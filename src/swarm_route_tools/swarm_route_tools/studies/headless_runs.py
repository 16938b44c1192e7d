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
The experiments' headless runs: one at a time, in a pool of local processes, or on a cluster.

A run is a :data:`Task` (scenario name, planner, the run's scenario); :func:`headless_rows`
yields each run's runs.csv row as it finishes, in any order (``--jobs``, or the workers of
a dask scheduler through :mod:`cluster`).
"""

import multiprocessing
import signal
from typing import Any, Callable, Dict, Iterable, List, Optional, Tuple

from swarm_route_core.planners import run_planner
from swarm_route_core.scenario import Scenario

from .run_rows import DEFAULT_SCENARIO, run_row


def headless_row(scenario: Scenario, planner: str = 'paper',
                 name: str = DEFAULT_SCENARIO) -> Dict[str, Any]:
    """Run one scenario headless with ``planner`` and return its runs.csv row."""
    from swarm_route_core.result import result_dict
    return run_row(result_dict(run_planner(planner, scenario)), planner, name)


# One run to make: (scenario name, planner, the run's scenario).
Task = Tuple[str, str, Scenario]


def task_row(task: Task) -> Dict[str, Any]:
    """Run one task headless and return its runs.csv row."""
    name, planner, scenario = task
    return headless_row(scenario, planner, name)


def _worker_init() -> None:
    # The parent alone handles Ctrl-C and SIGTERM and then terminates the pool.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def headless_rows(tasks: List[Task], jobs: int, scheduler: Optional[str] = None,
                  row: Callable[[Task], Dict[str, Any]] = task_row
                  ) -> Iterable[Dict[str, Any]]:
    """
    Yield ``row(task)`` of every task as it finishes, in any order.

    On the dask ``scheduler`` if given, else in ``jobs`` local processes (here, for one job
    or one task); closing the generator stops the pool.
    """
    if scheduler is not None:
        from .cluster import cluster_rows
        yield from cluster_rows(row, tasks, scheduler)
        return
    if jobs <= 1 or len(tasks) <= 1:
        for task in tasks:
            yield row(task)
        return
    pool = multiprocessing.get_context('spawn').Pool(min(jobs, len(tasks)),
                                                     initializer=_worker_init)
    try:
        yield from pool.imap_unordered(row, tasks, chunksize=1)
        pool.close()
    finally:
        pool.terminate()
        pool.join()
