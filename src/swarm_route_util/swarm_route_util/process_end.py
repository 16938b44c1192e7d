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
End a process whose work is done without the interpreter's own teardown.

Pure module: standard library only.

When a node's ``main`` or a ``swarm-route`` command returns, everything that needs an
orderly end has had it: the nodes are destroyed, their rclpy context is shut down, child
processes are stopped, files are closed. What Python would still do is finalize: collect
every object and clear some 600 modules (rclpy, numpy, scipy, ours). That costs 0.15-0.2 s
of CPU, which stretched to 2-4 s of wall time at load 8. It was the larger part of
``serve``'s 4-8.6 s from Ctrl-C to its exit, and it pushed node processes past their
launcher's grace.
"""

import logging
import os
import sys
from typing import NoReturn, Optional, Union


def end_process(status: Optional[Union[int, str]]) -> NoReturn:
    """
    Flush the output and end the process now with ``status``, as ``sys.exit`` would.

    ``None`` is status 0. A string is printed to stderr and gives status 1, as
    ``sys.exit`` does with one.
    """
    if isinstance(status, str):
        print(status, file=sys.stderr)
        status = 1
    logging.shutdown()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):   # closed, or a pipe whose reader is gone
            pass
    os._exit(status or 0)
