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
What the bench's node processes use: peak memory (VmHWM) and CPU time, read from /proc.

:class:`ChildUsage` samples every descendant of this process in a thread while a run goes on;
:func:`cpu_per_iteration_ms` turns the samples into each node's CPU time per iteration.
Linux only (``/proc``); a process that cannot be read is skipped.
"""

import os
import statistics
import threading
import time
from typing import Any, Dict, List, Optional, Tuple

NODE_LABELS = ('coordinator', 'world', 'robot')   # the node processes the bench tells apart


class ChildUsage:
    """Sample this process's children while it runs: peak memory (VmHWM) and CPU time."""

    def __init__(self, period_s: float = 0.1):
        """Start sampling every ``period_s``."""
        self.peaks: Dict[int, Dict[str, Any]] = {}
        self._stop = threading.Event()
        self._period = period_s
        self._thread = threading.Thread(target=self._sample, daemon=True)
        self._thread.start()

    def stop(self) -> Dict[int, Dict[str, Any]]:
        """Stop sampling; return ``pid -> {'label', 'kib', 'cpu': [(time [s], CPU [s])]}``."""
        self._stop.set()
        self._thread.join()
        return self.peaks

    def _sample(self):
        while not self._stop.wait(self._period):
            now = time.monotonic()
            for pid in _children():
                peak, cpu = _vm_hwm_kib(pid), _cpu_s(pid)
                if peak is None or cpu is None:
                    continue
                entry = self.peaks.setdefault(pid, {'label': 'other', 'kib': 0, 'cpu': []})
                if entry['label'] == 'other':
                    # A forked node takes its name a moment after the fork.
                    entry['label'] = _label(pid)
                entry['kib'] = max(entry['kib'], peak)
                entry['cpu'].append((now, cpu))


def cpu_since(samples: List[Tuple[float, float]], since: float,
              until: Optional[float] = None) -> Optional[float]:
    """
    Return the CPU time [s] a process used from ``since`` to its last sample (by ``until``).

    ``samples`` are ``(time, CPU time)`` pairs in time order; the count starts at the last
    sample taken by ``since`` (the first, if none was) and ends at the first sample taken
    at or after ``until`` (the last, if none was, or without ``until``).
    """
    if not samples:
        return None
    before = [cpu for when, cpu in samples if when <= since]
    after = [cpu for when, cpu in samples if until is not None and when >= until]
    return (after[0] if after else samples[-1][1]) - (before[-1] if before else samples[0][1])


def _children(pid: str = 'self') -> List[int]:
    """Return the descendants of ``pid``: node processes forked by a fork server count."""
    pids = []
    try:
        for task in os.listdir(f'/proc/{pid}/task'):
            with open(f'/proc/{pid}/task/{task}/children') as children:
                pids += [int(child) for child in children.read().split()]
    except OSError:
        pass
    return pids + [grandchild for child in pids for grandchild in _children(str(child))]


def _vm_hwm_kib(pid: int) -> Optional[int]:
    try:
        with open(f'/proc/{pid}/status') as status:
            for line in status:
                if line.startswith('VmHWM:'):
                    return int(line.split()[1])
    except OSError:
        return None
    return None


def _cpu_s(pid: int) -> Optional[float]:
    """Return the user and system CPU time [s] of process ``pid`` so far."""
    try:
        with open(f'/proc/{pid}/stat') as stat:
            fields = stat.read().rsplit(')', 1)[1].split()
    except (OSError, IndexError):
        return None
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def _label(pid: int) -> str:
    """
    Return which node process ``pid`` is, by its name (``/proc/<pid>/comm``).

    A node run from its script has the script's name (``robot``); one forked by the fork
    server takes that name a moment after the fork.
    """
    try:
        with open(f'/proc/{pid}/comm') as comm:
            name = comm.read().strip()
    except OSError:
        return '?'
    return name if name in NODE_LABELS else 'other'


def cpu_per_iteration_ms(peaks: Dict[int, Dict[str, Any]], running_since: float,
                         iterations: int,
                         until: Optional[float] = None) -> Dict[str, Optional[float]]:
    """
    Return each node's CPU time per iteration [ms] from ``running_since`` (the first step).

    ``coordinator`` and ``world`` are their processes'; ``robot`` is the median robot's;
    ``all_processes`` the sum over every process sampled. The count ends at ``until`` (the
    outcome, so that the nodes' teardown is not counted), or at a process's last sample, at
    most a sampling period before it exited.
    """
    per: Dict[str, List[float]] = {label: [] for label in NODE_LABELS}
    total = 0.0
    for entry in peaks.values():
        used = cpu_since(entry['cpu'], running_since, until)
        if used is not None and iterations:
            total += used / iterations * 1e3
        if entry['label'] in per and used is not None and iterations:
            per[entry['label']].append(used / iterations * 1e3)
    return {**{label: median_known(values) for label, values in per.items()},
            'all_processes': total if iterations else None}


def median_known(values: List[Optional[float]]) -> Optional[float]:
    """Return the median of the values that are not None (None if there are none)."""
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else None
