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
The post-shutdown check of node logs: FATAL, ERROR and tracebacks, as launch_testing has it.

Pure module: standard library only. A node log is the output of a node process
(``log/run/<time>/<node>.log``, written by the launcher) or rcl's own log file of a process
(``ROS_LOG_DIR``). A line is a problem if it is logged FATAL or ERROR, opens a Python
traceback, reports a log message lost because its context had gone, or is a Fast DDS error;
ERROR lines that a run causes on purpose (a killed world makes its robots report
``sensing failed``) can be allowed by regular expression, the others never.
"""

from pathlib import Path
import re
from typing import Dict, Iterable, List, Pattern

PROBLEM = re.compile(r'\[(FATAL|ERROR)\]|Traceback \(most recent call last\)'
                     r'|Failed to publish log message to rosout|\[[A-Z_]+ Error\]')


def problems(text: str, allowed: Iterable[Pattern] = ()) -> List[str]:
    """Return the problem lines of ``text``; ERROR lines matching ``allowed`` are not."""
    allowed = list(allowed)
    found = []
    for line in text.splitlines():
        match = PROBLEM.search(line)
        if match is None:
            continue
        if match.group(1) == 'ERROR' and any(p.search(line) for p in allowed):
            continue
        found.append(line)
    return found


def problems_in_folder(folder: Path, allowed: Iterable[Pattern] = ()) -> Dict[str, List[str]]:
    """Return the problem lines of every ``*.log`` under ``folder``, by file."""
    allowed = list(allowed)
    found = {}
    for path in sorted(Path(folder).rglob('*.log')):
        lines = problems(path.read_text(encoding='utf-8', errors='replace'), allowed)
        if lines:
            found[str(path)] = lines
    return found
