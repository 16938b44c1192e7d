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
The fork server's client: node processes forked from a server that imported their code.

:class:`ForkServer` starts ``python3 -m swarm_route_tools.running.fork_server`` (see there)
and asks it for node processes; each is a :class:`ForkedProcess`, which offers what the
launcher uses of ``subprocess.Popen`` (``pid``, ``poll``, ``wait``, ``send_signal``,
``returncode``), its exit code as the server saw it. The server is a fresh interpreter, so it
may be started from a process that already has an rclpy context (a test's, the launcher's
monitor): nothing of it is forked.
"""

import json
import os
import select
import shutil
import signal
import subprocess
import sys
import time
from typing import Dict, List, Optional

# How long the server may take to answer a request, its imports included [s] (some 1.2 s of
# CPU: at load 8 on 2 cores, several seconds).
ANSWER_TIMEOUT_S = 120.0
# How long the children of a server that died may take to end by their SIGTERM [s].
LOST_GRACE_S = 10.0

# The room the server's command line and environment keep for a node's [bytes]: a node's
# command line is some 3 kB at 48 robots.
ROOM_BYTES = 32768

# How node processes are started: forked by the fork server, or each its script run anew.
SPAWN_VARIABLE = 'SWARM_ROUTE_SPAWN'
SPAWNS = ('fork', 'exec')
# The executables every fork server loads (others, IR-SIM's bridge, only when asked for).
FORKED_ENTRIES = ('swarm_route_world/world', 'swarm_route_world/bases',
                  'swarm_route_coordinator/coordinator', 'swarm_route_robot/robot')
# Variables a node reads only once it runs (rclpy.init, its first participant): a fork
# server started under other values of these serves on. Any other change starts a new one.
LATE_VARIABLES = ('ROS_DOMAIN_ID', 'ROS_DISCOVERY_SERVER', 'ROS_AUTOMATIC_DISCOVERY_RANGE',
                  'ROS_STATIC_PEERS', 'ROS_LOCALHOST_ONLY', 'ROS_LOG_DIR',
                  'FASTRTPS_DEFAULT_PROFILES_FILE', 'FASTDDS_DEFAULT_PROFILES_FILE',
                  'SWARM_ROUTE_EXECUTOR', SPAWN_VARIABLE)
_fork_server: Optional['ForkServer'] = None


def spawn_kind() -> str:
    """Return how node processes are started: ``SWARM_ROUTE_SPAWN`` (default ``fork``)."""
    kind = os.environ.get(SPAWN_VARIABLE, '') or SPAWNS[0]
    if kind not in SPAWNS:
        raise ValueError(f'{SPAWN_VARIABLE} must be one of {", ".join(SPAWNS)} (got {kind!r})')
    return kind


def die_with_parent(command: List[str]) -> List[str]:
    """Prefix ``command`` so the child gets SIGTERM if this process dies, even by SIGKILL."""
    setpriv = shutil.which('setpriv')
    return [setpriv, '--pdeathsig', 'TERM', '--'] + command if setpriv else command


def node_environment(domain_id: Optional[int] = None) -> Dict[str, str]:
    """Return the environment of a node process: this one's, under ``-O``, on ``domain_id``."""
    # Without -O, every field assignment of a generated message runs an import and a type
    # check: deserialising one RobotState costs 76 us, 23 us with it (./swarm-route bench).
    # The nodes have no asserts; the tests run them in-process without -O.
    environment = dict(os.environ, PYTHONOPTIMIZE='1')
    if domain_id is not None:
        environment['ROS_DOMAIN_ID'] = str(domain_id)
    return environment


def fork_server(entries: List[str], environment: Dict[str, str]) -> 'ForkServer':
    """
    Return this process's fork server, loaded with ``entries``, for ``environment``.

    Kept for the next run (experiments, tests): one started under another environment (but
    for :data:`LATE_VARIABLES`), or without one of ``entries``, is closed and replaced.
    """
    global _fork_server
    wanted = set(FORKED_ENTRIES) | set(entries)
    steady = {k: v for k, v in environment.items() if k not in LATE_VARIABLES}
    server = _fork_server
    if server is not None and (not server.alive() or not wanted <= server.entries or steady != {
            k: v for k, v in server.environment.items() if k not in LATE_VARIABLES}):
        server.close()
        server = None
    if server is None:
        server = _fork_server = ForkServer(die_with_parent([]), sorted(wanted), environment)
    return server


def kept_server_pid() -> Optional[int]:
    """Return the pid of the fork server this process keeps for its next runs (None if none)."""
    return _fork_server.process.pid if _fork_server is not None else None


def prestart_fork_server(entries: List[str] = ()) -> None:
    """Start the fork server now (if node processes are forked): its imports take a while."""
    if spawn_kind() == 'fork':
        fork_server(list(entries), node_environment())


class ForkServerError(RuntimeError):
    """The fork server could not start a node process."""


class ForkedProcess:
    """A node process the fork server started, seen as ``subprocess.Popen`` would show it."""

    def __init__(self, server: 'ForkServer', pid: int, args: List[str]):
        """Belong to ``server``; ``args`` is the command line it stands for."""
        self._server = server
        self.pid = pid
        self.args = args
        self.returncode: Optional[int] = None

    def poll(self) -> Optional[int]:
        """Return the exit code if the process has ended, else None."""
        if self.returncode is None:
            self._server.collect(0.0)
        return self.returncode

    def wait(self, timeout: Optional[float] = None) -> int:
        """Wait for the end; return the exit code (``subprocess.TimeoutExpired`` on time)."""
        deadline = None if timeout is None else time.monotonic() + timeout
        while self.poll() is None:
            left = None if deadline is None else deadline - time.monotonic()
            if left is not None and left <= 0:
                raise subprocess.TimeoutExpired(self.args, timeout)
            self._server.collect(left)
        return self.returncode

    def send_signal(self, sig: int) -> None:
        """Send ``sig`` unless the process is known to have ended."""
        if self.poll() is None:
            os.kill(self.pid, sig)

    def terminate(self) -> None:
        """Send SIGTERM."""
        self.send_signal(signal.SIGTERM)

    def kill(self) -> None:
        """Send SIGKILL."""
        self.send_signal(signal.SIGKILL)


class ForkServer:
    """A running fork server loaded with some node executables."""

    def __init__(self, command: List[str], entries: List[str], environment: Dict[str, str]):
        """Start the server: ``command`` prefixes its own (``setpriv --pdeathsig``, ...)."""
        self.entries = set(entries)
        self.environment = dict(environment)
        # Room for each node's own command line and environment (fork_server.retitle).
        self.process = subprocess.Popen(
            command + [sys.executable, '-m', 'swarm_route_tools.running.fork_server',
                       *sorted(self.entries), '--room=' + '_' * ROOM_BYTES],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, start_new_session=True,
            env=dict(self.environment, SWARM_ROUTE_FORK_ROOM='_' * ROOM_BYTES))
        self._buffer = b''
        self._answers: List[dict] = []
        self._forked: Dict[int, ForkedProcess] = {}
        self.threads: Optional[int] = None   # the server's threads when it began forking

    def alive(self) -> bool:
        """Tell whether the server still runs and can fork."""
        return self.process.poll() is None and self.process.stdin is not None

    def start(self, entry: str, argv: List[str], log_path: str,
              environment: Dict[str, str]) -> ForkedProcess:
        """Fork the node ``entry`` (``PACKAGE/EXECUTABLE``) with ``argv`` as ``sys.argv``."""
        request = {'entry': entry.split('/'), 'argv': argv, 'log': log_path,
                   'env': environment}
        # The log is there (and empty) once this returns, as for a process run anew.
        open(log_path, 'wb').close()
        try:
            self.process.stdin.write((json.dumps(request) + '\n').encode())
            self.process.stdin.flush()
        except (BrokenPipeError, OSError) as error:
            raise ForkServerError(f'the fork server is gone ({error})') from None
        deadline = time.monotonic() + ANSWER_TIMEOUT_S
        while not self._answers:
            if not self.collect(deadline - time.monotonic()) and time.monotonic() > deadline:
                raise ForkServerError(f'the fork server did not answer within '
                                      f'{ANSWER_TIMEOUT_S:g} s')
        answer = self._answers.pop(0)
        if 'error' in answer:
            raise ForkServerError(answer['error'])
        forked = ForkedProcess(self, answer['pid'], argv)
        self._forked[forked.pid] = forked
        return forked

    def collect(self, timeout: Optional[float]) -> bool:
        """Take what the server said within ``timeout`` [s]; return True if anything came."""
        out = self.process.stdout
        if out is None:
            return False
        ready, _, _ = select.select([out], [], [], None if timeout is None
                                    else max(0.0, timeout))
        if not ready:
            return False
        chunk = os.read(out.fileno(), 65536)
        if not chunk:
            self._lost()
            return True
        self._buffer += chunk
        *lines, self._buffer = self._buffer.split(b'\n')
        for line in lines:
            event = json.loads(line)
            if 'exited' in event:
                forked = self._forked.pop(event['exited'], None)
                if forked is not None:
                    forked.returncode = event['code']
            elif 'ready' in event:
                self.threads = event['threads']
            else:
                self._answers.append(event)
        return True

    def _lost(self) -> None:
        """
        Take the server's end: its children got SIGTERM (their death signal) and end so.

        Their own exit statuses went with the server; each is reported as ended by SIGTERM.
        """
        self.process.stdout.close()
        self.process.stdout = None
        self._answers.append({'error': f'the fork server ended ({self.process.wait()})'})
        for forked in self._forked.values():
            deadline = time.monotonic() + LOST_GRACE_S
            while _exists(forked.pid) and time.monotonic() < deadline:
                time.sleep(0.05)
            if _exists(forked.pid):
                os.kill(forked.pid, signal.SIGKILL)
            forked.returncode = -signal.SIGTERM
        self._forked = {}

    def close(self) -> None:
        """Let the server end once its children have (no more requests)."""
        if self.process.stdin is not None:
            self.process.stdin.close()
            self.process.stdin = None


def _exists(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True
