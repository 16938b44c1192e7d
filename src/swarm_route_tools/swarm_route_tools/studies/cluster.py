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
Headless runs on a dask.distributed cluster: ``swarm-route experiments --scheduler ADDRESS``.

dask.distributed (pinned in requirements.txt) is the engine because a sweep across machines
needs what it already does and tests: a scheduler that hands each run to a free worker,
notices a worker that dies or is killed and gives that worker's runs to the others, and
returns each result once. This module only submits the runs and yields their rows as they
finish, in any order; ``experiments`` writes each to ``runs.csv`` at once, so the resume and
the progress bar are those of ``--jobs``. A row is written only when its run has finished
on some worker, so a killed worker loses no row and, since every run is one future,
duplicates none.
"""

from typing import Any, Callable, Dict, Iterator, Optional, Sequence

# How long to wait for the scheduler to answer [s].
CONNECT_TIMEOUT_S = 20


class ClusterError(ValueError):
    """A scheduler that cannot be reached (the address names it)."""


def cluster_rows(run: Callable[[Any], Dict[str, Any]], tasks: Sequence[Any], address: str,
                 timeout_s: Optional[float] = None) -> Iterator[Dict[str, Any]]:
    """
    Run ``run(task)`` for every task on the workers of the scheduler at ``address``.

    Yield each result as its run finishes. The workers must import ``run``'s module (the
    same swarm_route install as here). Raises ClusterError when the scheduler does not
    answer within ``timeout_s`` (default :data:`CONNECT_TIMEOUT_S`); an exception of a
    run is raised here, as with ``--jobs``.
    Closing the generator (Ctrl-C, an error) cancels the runs not yet finished.
    """
    from distributed import as_completed, Client
    timeout_s = CONNECT_TIMEOUT_S if timeout_s is None else timeout_s
    try:
        client = Client(address, timeout=f'{timeout_s}s', set_as_default=False)
    except (OSError, TimeoutError, ValueError) as error:
        raise ClusterError(f'--scheduler {address}: no dask scheduler answered there within '
                           f'{timeout_s:g} s ({type(error).__name__}: {error}); start one '
                           'with `dask scheduler` and workers with `dask worker ADDRESS` '
                           '(docs/distributed-sweeps.md)') from None
    futures = []
    try:
        futures = client.map(run, list(tasks), pure=False)
        with client.as_current():   # as_completed finds its client there, not globally
            finished = as_completed(futures, with_results=True)
        for _, row in finished:
            yield row
    finally:
        if futures:
            client.cancel(futures)
        client.close()
