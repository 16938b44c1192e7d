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
Write the bytecode of what the swarm's processes import, once, at bootstrap.

Every ``swarm-route`` command and node process runs under ``python3 -O`` (the generated
message classes then skip a per-field check, :mod:`node_forks`), which reads a module's
``.opt-1.pyc``; the tests run without ``-O`` and read the plain ``.pyc``. Python writes them
on a module's first import, but never where ``PYTHONDONTWRITEBYTECODE`` is set (many
container images set it): then every process compiled every module it imports again, about
1.0 s of CPU for a node's imports against 0.45 s with their bytecode. Bootstrap runs
``python3 [-O] -m swarm_route_tools.running.bytecode`` with that variable unset: it imports
the node executables (as the fork server does) and the commands' modules, and so writes
their bytecode into ``.venv`` and ``build/``.
"""

import importlib
import sys

from .fork_server import entry_point
from .node_forks import FORKED_ENTRIES

# What the commands import besides the nodes: the launcher and its monitor, the headless
# simulator and the result (scipy's graphs for the shortest routes, its k-d tree for large
# runs), the recorder and the plots.
COMMAND_MODULES = ('swarm_route_tools.cli', 'swarm_route_tools.running.launcher',
                   'swarm_route_tools.running.fork_server', 'swarm_route_tools.running.recorder',
                   'swarm_route_core.simulator', 'swarm_route_core.result',
                   'scipy.sparse.csgraph', 'scipy.spatial', 'swarm_route_tools.studies.plots')


def main() -> int:
    """Import every node executable and command module; print how many modules that took."""
    for entry in FORKED_ENTRIES:
        entry_point(*entry.split('/'))
    for name in COMMAND_MODULES:
        importlib.import_module(name)
    flag = ' -O' if sys.flags.optimize else ''
    print(f'bytecode{flag}: {len(sys.modules)} modules imported', flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
