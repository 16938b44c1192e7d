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
Fast DDS discovery server: where its tool is, its command line, and starting one.

With ``ROS_DISCOVERY_SERVER=ADDR:PORT`` every participant talks to the server only, instead
of announcing itself by multicast to every other participant (traffic that grows with the
square of the swarm). The tool ships in the Fast DDS wheels as ``fast-discovery-server``.
"""

import os
import shutil
import sys
from typing import List, Optional

DEFAULT_PORT = 11811
TOOL = 'fast-discovery-server'


def server_tool() -> Optional[str]:
    """Return the path of ``fast-discovery-server`` (PATH, then this Python's bin), or None."""
    found = shutil.which(TOOL)
    if found:
        return found
    beside = os.path.join(os.path.dirname(sys.executable), TOOL)
    return beside if os.access(beside, os.X_OK) else None


def server_command(listen: str, port: int = DEFAULT_PORT) -> List[str]:
    """Return the command line of server 0 listening on ``listen:port`` (UDP)."""
    tool = server_tool()
    if tool is None:
        raise FileNotFoundError(f'{TOOL} not found (it ships in the Fast DDS wheels)')
    return [tool, '-i', '0', '-l', listen, '-p', str(port)]


def server_variable(listen: str, port: int = DEFAULT_PORT) -> str:
    """Return the ``ROS_DISCOVERY_SERVER`` value that points a node at the server."""
    return f'{listen}:{port}'


def free_udp_port(address: str = '127.0.0.1') -> int:
    """Return a UDP port free on ``address`` now (for a server of this run alone)."""
    import socket
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind((address, 0))
        return probe.getsockname()[1]
