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
A node process's start-up, as one line of its log: when it began, imported, initialised.

Pure module: standard library only.

``node_main.run_node`` logs :func:`startup_text`; ``swarm-route bench`` reads it back with
:func:`parse_startup` to split a swarm's start-up into imports, ``rclpy.init``, node
creation and discovery. The times are wall-clock times [s since the epoch], so that the
processes' and the launcher's can be compared.
"""

import os
import re
import time
from typing import Dict, Optional

PREFIX = 'start-up [s since the epoch]:'
FIELDS = ('process', 'main', 'initialised', 'ready')
_PATTERN = re.compile(re.escape(PREFIX) + ''.join(rf' {name} (\S+)' for name in FIELDS))


def process_began() -> Optional[float]:
    """Return when this process began [s since the epoch] (Linux, to 10 ms; else None)."""
    try:
        with open('/proc/self/stat') as stat:
            ticks = int(stat.read().rsplit(')', 1)[1].split()[19])
        with open('/proc/uptime') as uptime:
            up = float(uptime.read().split()[0])
    except (OSError, ValueError, IndexError):
        return None
    # Its age: the time since boot now, less the time since boot it began at.
    return time.time() - (up - ticks / os.sysconf('SC_CLK_TCK'))


def startup_text(times: Dict[str, Optional[float]]) -> str:
    """Return the log line of ``times`` (one per name of :data:`FIELDS`; None is ``-``)."""
    return PREFIX + ''.join(
        f' {name} {"-" if times.get(name) is None else format(times[name], ".3f")}'
        for name in FIELDS)


def parse_startup(text: str) -> Optional[Dict[str, Optional[float]]]:
    """Return the times of the first start-up line in ``text`` (None if it has none)."""
    found = _PATTERN.search(text)
    if found is None:
        return None
    return {name: None if value == '-' else float(value)
            for name, value in zip(FIELDS, found.groups())}
