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

"""Bootstrap's step 4: the bytecode of what the commands and nodes import, under -O too."""

import os
from pathlib import Path
import subprocess
import sys


def test_the_bytecode_of_the_nodes_and_commands_is_written_where_python_would_not(tmp_path):
    # PYTHONPYCACHEPREFIX puts every .pyc written into one tree of its own, so the test sees
    # what the step writes without touching the workspace's.
    environment = dict(os.environ, PYTHONPYCACHEPREFIX=str(tmp_path))
    environment.pop('PYTHONDONTWRITEBYTECODE', None)
    for flag in ('-O', None):
        done = subprocess.run([sys.executable] + ([flag] if flag else []) + [
            '-m', 'swarm_route_tools.running.bytecode'], env=environment, capture_output=True,
            text=True, timeout=300)
        assert done.returncode == 0, done.stderr
        assert done.stdout.startswith('bytecode' + (' -O' if flag else '') + ': ')
    written = {path.name for path in Path(tmp_path).rglob('*.pyc')}
    tag = f'cpython-{sys.version_info[0]}{sys.version_info[1]}'
    # Ours, rclpy's (node) and scipy's graphs (_laplacian), both ways.
    for module in ('robot_node', 'world_node', 'coordinator_node', 'bases_node', 'launcher',
                   'simulator', '_laplacian', 'node'):
        assert {f'{module}.{tag}.opt-1.pyc', f'{module}.{tag}.pyc'} <= written, module
