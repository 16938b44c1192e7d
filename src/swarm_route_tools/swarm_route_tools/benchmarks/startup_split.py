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
Where a swarm's start-up goes, from its node processes' logs.

Every node process logs when it began, entered ``main`` (its imports done), was initialised
(``rclpy.init``) and had its node created (:mod:`swarm_route_util.startup_times`).
:func:`startup_split` lays those beside the launcher's own times: from the run's start (its
``began``) until every node process exists, each process's imports, ``rclpy.init`` and node
creation (medians over the processes), until the last node is ready, then DDS discovery and
the coordinator's gathering until the swarm is gathered (the first IDLE status the monitor
hears), and the goal until the first step (RUNNING).
"""

import glob
import os
import statistics
from typing import Any, Dict, List, Optional

from swarm_route_util.startup_times import parse_startup

# The split's parts, in order, with what the bench's table calls them.
PARTS = (('spawned_s', 'every process started'), ('imports_s', 'imports (median)'),
         ('init_s', 'rclpy.init (median)'), ('node_s', 'node created (median)'),
         ('ready_s', 'last node ready'), ('discovery_s', 'discovery until gathered'),
         ('goal_s', 'goal until the first step'))


def node_startups(log_dir: str) -> List[Dict[str, Optional[float]]]:
    """Return the start-up times of every node log in ``log_dir`` that has them."""
    found = []
    for path in sorted(glob.glob(os.path.join(log_dir, '*.log'))):
        with open(path, encoding='utf-8', errors='replace') as log:
            times = parse_startup(log.read())
        if times is not None and None not in times.values():
            found.append(times)
    return found


def _median(values: List[float]) -> Optional[float]:
    return statistics.median(values) if values else None


def startup_split(log_dir: str, began_epoch: float,
                  timing: Dict[str, float]) -> Dict[str, Any]:
    """
    Return the split of a run's start-up [s]: see :data:`PARTS`.

    ``began_epoch`` is the run's start [s since the epoch], ``timing`` the record's timing
    (``gathered_s`` and ``startup_s`` from the same start).
    """
    nodes = node_startups(log_dir)
    if not nodes or not timing:
        return {'processes': len(nodes)}
    ready = max(t['ready'] for t in nodes) - began_epoch
    gathered = timing.get('gathered_s', timing['startup_s'])
    return {
        'processes': len(nodes),
        'spawned_s': max(t['process'] for t in nodes) - began_epoch,
        'imports_s': _median([t['main'] - t['process'] for t in nodes]),
        'init_s': _median([t['initialised'] - t['main'] for t in nodes]),
        'node_s': _median([t['ready'] - t['initialised'] for t in nodes]),
        'ready_s': ready,
        'discovery_s': gathered - ready,
        'goal_s': timing['startup_s'] - gathered,
    }
