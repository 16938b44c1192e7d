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
The ROS tests' post-shutdown check: no FATAL, ERROR or traceback in any node log.

After every test and its fixtures have stopped what they started, every ``*.log`` under the
test's ``tmp_path`` (the node logs of the runs it made, the launcher's and the per-host
commands' alike, and rcl's own log files, which ``ROS_LOG_DIR`` puts there) and what the
test process itself printed (its in-process nodes) are scanned with
:mod:`swarm_route_tools.running.node_logs`. A test that makes a node fail on purpose names the
ERROR lines it expects with ``@pytest.mark.node_log_errors(regex, ...)``; FATAL lines and
tracebacks are never expected.
"""

import re
import sys

import pytest
from swarm_route_tools.running.node_logs import problems, problems_in_folder


@pytest.fixture(autouse=True)
def clean_node_logs(request, tmp_path, capfd, monkeypatch):
    """Fail the test if a node log it made shows a fault it did not cause on purpose."""
    monkeypatch.setenv('ROS_LOG_DIR', str(tmp_path / 'ros_log'))
    yield
    out, err = capfd.readouterr()
    # Back into the capture, so a failing test still shows them.
    sys.stdout.write(out)
    sys.stderr.write(err)
    allowed = [re.compile(pattern) for marker in request.node.iter_markers('node_log_errors')
               for pattern in marker.args]
    found = problems_in_folder(tmp_path, allowed)
    in_process = problems(out + err, allowed)
    if in_process:
        found['(this test process)'] = in_process
    if found:
        pytest.fail('post-shutdown check: ' + '; '.join(
            f'{path}: {lines[:3]}' for path, lines in found.items()), pytrace=False)
