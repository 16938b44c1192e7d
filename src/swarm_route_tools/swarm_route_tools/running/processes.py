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
Node processes: starting them, stopping them, saying how they ended; Fast DDS discovery.

Every node is its own process. By default (``SWARM_ROUTE_SPAWN`` ``fork``) it is forked by
a fork server (:mod:`fork_server`) that imported the nodes' code once, which saves each
process the 1.2 s of CPU its imports cost; ``SWARM_ROUTE_SPAWN=exec`` runs each node's
script as ``ros2 run`` would. Either way it runs the same entry point with the same command
line, gets SIGTERM if this process dies, even by SIGKILL, and :func:`stop_processes` ends
whatever still runs (SIGTERM, then SIGKILL).
:func:`use_discovery_profile` and :func:`start_discovery_server` set this process's
environment before its first participant, so that it and every node process it starts find
each other quickly.
"""

from dataclasses import dataclass
import os
import signal
import subprocess
import time
from typing import List, Optional, Union

from ament_index_python.packages import get_package_share_directory

from .node_forks import (die_with_parent, fork_server, ForkedProcess, node_environment,
                         prestart_fork_server, spawn_kind)
from .node_specs import NodeSpec

# SIGTERM, then SIGKILL: each gets this long to end a child [s].
STOP_GRACE_S = 2.0


@dataclass
class Child:
    """A started node process and its log file."""

    spec: NodeSpec
    process: Union[subprocess.Popen, ForkedProcess]
    log_path: str


def _entries(nodes: List[NodeSpec]) -> List[str]:
    return [f'{spec.package}/{spec.executable}' for spec in nodes]


def prestart(nodes: List[NodeSpec]) -> None:
    """
    Have the fork server for ``nodes`` start importing now (if node processes are forked).

    Called before this process's own ``rclpy.init`` and monitor, so that the server's
    imports overlap them; :func:`start_processes` then finds it ready or nearly.
    """
    prestart_fork_server(_entries(nodes))


def start_processes(nodes: List[NodeSpec], log_dir: str,
                    domain_id: Optional[int] = None) -> List[Child]:
    """
    Start every node as its own process, its output in ``log_dir/<label>.log``.

    With ``domain_id``, the processes join that ROS domain whatever ``ROS_DOMAIN_ID`` this
    process has (the caller's own participants are on it), else they inherit the variable.
    """
    os.makedirs(log_dir, exist_ok=True)
    environment = node_environment(domain_id)
    server = fork_server(_entries(nodes), environment) if spawn_kind() == 'fork' else None
    children = []
    try:
        for spec in nodes:
            log_path = os.path.join(log_dir, f'{spec.label}.log')
            if server is not None:
                process = server.start(f'{spec.package}/{spec.executable}', spec.command(),
                                       log_path, environment)
            else:
                with open(log_path, 'wb') as log:
                    process = subprocess.Popen(
                        die_with_parent(spec.command()), stdin=subprocess.DEVNULL,
                        stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
                        env=environment)
            children.append(Child(spec, process, log_path))
    except BaseException:
        stop_processes(children)
        raise
    return children


def stop_processes(children: List[Child]) -> None:
    """
    Stop every child still running: SIGTERM, then SIGKILL.

    A node handles SIGTERM like Ctrl-C (``node_main.run_node``); one still starting, before
    its handlers are installed, just ends, where SIGINT would raise KeyboardInterrupt in the
    middle of its imports and print a traceback.
    """
    for sig in (signal.SIGTERM, signal.SIGKILL):
        alive = [c for c in children if c.process.poll() is None]
        if not alive:
            return
        for child in alive:
            try:
                child.process.send_signal(sig)
            except ProcessLookupError:
                pass
        began = time.monotonic()
        for child in alive:
            # A node that writes a file as it stops (the IR-SIM bridge's drawing) asks for
            # longer after SIGTERM.
            grace = max(STOP_GRACE_S, child.spec.stop_grace_s) \
                if sig == signal.SIGTERM else STOP_GRACE_S
            try:
                child.process.wait(max(0.0, began + grace - time.monotonic()))
            except subprocess.TimeoutExpired:
                pass


def exit_text(code: int) -> str:
    """Return how a process ended: ``exited with status -9 (SIGKILL)``, ``... status 1``."""
    if code < 0:
        try:
            return f'exited with status {code} ({signal.Signals(-code).name})'
        except ValueError:
            return f'exited with status {code} (signal {-code})'
    return f'exited with status {code}'


PROFILES_VARIABLES = ('FASTRTPS_DEFAULT_PROFILES_FILE', 'FASTDDS_DEFAULT_PROFILES_FILE')


def use_discovery_profile() -> None:
    """
    Point Fast DDS at the swarm's discovery profile unless the user chose a profile.

    Set in this process's environment before its first participant, so that both this
    process and every node process it starts announce themselves quickly.
    """
    if any(os.environ.get(name) for name in PROFILES_VARIABLES):
        return
    path = os.path.join(get_package_share_directory('swarm_route_tools'), 'config',
                        'fastdds_discovery.xml')
    for name in PROFILES_VARIABLES:
        os.environ[name] = path


def start_discovery_server(log_dir: str) -> Child:
    """
    Start a Fast DDS discovery server on a free local port; point this process at it.

    Sets ``ROS_DISCOVERY_SERVER`` in this process's environment, so that the monitor and
    every node process started afterwards are its clients.
    """
    from .discovery import free_udp_port, server_command, server_variable
    os.makedirs(log_dir or '.', exist_ok=True)
    port = free_udp_port()
    log_path = os.path.join(log_dir, 'discovery_server.log')
    with open(log_path, 'wb') as log:
        process = subprocess.Popen(
            die_with_parent(server_command('127.0.0.1', port)), stdin=subprocess.DEVNULL,
            stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    os.environ['ROS_DISCOVERY_SERVER'] = server_variable('127.0.0.1', port)
    return Child(NodeSpec('fastdds', 'fast-discovery-server', 'discovery_server', {},
                          ends_with_run=False), process, log_path)
