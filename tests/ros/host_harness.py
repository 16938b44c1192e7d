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
Test hosts: the per-host commands as processes, optionally each in its own network namespace.

:class:`Hosts` starts ``./swarm-route world|coordinator|robot`` (each execs its node) and the
watcher (``watch_run.py``, a RunMonitor that writes the run as JSON). :class:`NamespaceNet`
makes network namespaces joined by a bridge in a namespace of its own, so no address or
link ever appears in the host's namespace, and removes all of them on every way out.
"""

import json
import os
from pathlib import Path
import shutil
import signal
import subprocess
import sys
import time
import uuid

HERE = Path(__file__).resolve().parent
CLI = [sys.executable, '-m', 'swarm_route_tools.cli']
WATCHER = [sys.executable, str(HERE / 'watch_run.py')]
SUBNET = '10.231.0'   # /24, only ever inside the test's own namespaces
STOP_GRACE_S = 3.0
LOG_TAIL = 2000   # characters of each host's log printed after a test


def _die_with_parent(command):
    setpriv = shutil.which('setpriv')
    return [setpriv, '--pdeathsig', 'KILL', '--'] + command if setpriv else command


class Hosts:
    """Started host processes, their logs in ``log_dir``; :meth:`close` stops every one."""

    def __init__(self, log_dir, environment=None):
        self.log_dir = Path(log_dir)
        self.log_dir.mkdir(parents=True, exist_ok=True)
        self.environment = dict(os.environ, **(environment or {}))
        self.processes = {}

    def start(self, label, command, prefix=()):
        """Start ``prefix + command`` as ``label``; its output goes to ``label.log``."""
        with open(self.log_dir / f'{label}.log', 'wb') as log:
            self.processes[label] = subprocess.Popen(
                list(prefix) + _die_with_parent(list(command)), stdin=subprocess.DEVNULL,
                stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
                env=self.environment)
        return self.processes[label]

    def log(self, label):
        return (self.log_dir / f'{label}.log').read_text(encoding='utf-8', errors='replace')

    def wait(self, label, timeout):
        """Wait for ``label`` to exit; return its status (fail with its log after timeout)."""
        try:
            return self.processes[label].wait(timeout)
        except subprocess.TimeoutExpired:
            raise AssertionError(f'{label} still running after {timeout} s:\n'
                                 + self.log(label)[-3000:]) from None

    def close(self):
        """
        Stop every process still running: SIGINT, SIGTERM, then SIGKILL, by group.

        Each log's tail is printed afterwards; pytest shows it when the test failed.
        """
        self._stop()
        for label in self.processes:
            print(f'--- {label} (exit {self.processes[label].poll()}):\n'
                  + self.log(label)[-LOG_TAIL:])

    def _stop(self):
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            alive = [p for p in self.processes.values() if p.poll() is None]
            if not alive:
                return
            for process in alive:
                try:
                    os.killpg(process.pid, sig)
                except ProcessLookupError:
                    pass
            deadline = time.monotonic() + STOP_GRACE_S
            for process in alive:
                try:
                    process.wait(max(0.0, deadline - time.monotonic()))
                except subprocess.TimeoutExpired:
                    pass


def host_command(node, *arguments):
    """Return the command line of ``./swarm-route <node> ...`` (robot, world, coordinator)."""
    return CLI + [node, *arguments]


def watcher_command(out, *arguments):
    """Return the watcher's command line: it writes the run's JSON to ``out``."""
    return WATCHER + ['--out', str(out), *arguments]


def read_watch(out):
    with open(out, encoding='utf-8') as stream:
        return json.load(stream)


class NamespaceError(RuntimeError):
    """The network namespaces could not be made (not root, no iproute2, no netns support)."""


def _ip(*arguments, namespace=None):
    command = ['ip'] + (['-n', namespace] if namespace else []) + list(arguments)
    done = subprocess.run(command, capture_output=True, text=True, timeout=10)
    if done.returncode != 0:
        raise NamespaceError(f"`{' '.join(command)}` failed: {done.stderr.strip()}")


class NamespaceNet:
    """
    Network namespaces ``<tag>-h<i>`` joined by a bridge inside namespace ``<tag>-sw``.

    Each host namespace has one veth (``eth0``, address ``10.231.0.<i+1>/24``) whose peer is
    a port of the bridge; multicast is on and 224.0.0.0/4 routed over ``eth0``, so DDS's
    multicast discovery works between hosts. The host's own namespace gets nothing.
    """

    def __init__(self, hosts):
        if shutil.which('ip') is None:
            raise NamespaceError('iproute2 (ip) is not installed')
        if os.geteuid() != 0:
            raise NamespaceError('network namespaces need root')
        self.tag = 'sr' + uuid.uuid4().hex[:6]
        self.switch = f'{self.tag}-sw'
        self.names = [f'{self.tag}-h{i}' for i in range(hosts)]
        self.made = []
        try:
            self._make()
        except BaseException:
            self.close()
            raise

    def _add(self, name):
        _ip('netns', 'add', name)
        self.made.append(name)
        _ip('link', 'set', 'lo', 'up', namespace=name)

    def _make(self):
        self._add(self.switch)
        _ip('link', 'add', 'br0', 'type', 'bridge', namespace=self.switch)
        # No IGMP snooping: every port gets every multicast packet (there is no querier).
        _ip('link', 'set', 'br0', 'type', 'bridge', 'mcast_snooping', '0',
            namespace=self.switch)
        _ip('link', 'set', 'br0', 'up', namespace=self.switch)
        for index, name in enumerate(self.names):
            self._add(name)
            port = f'p{index}'
            # Made inside the host namespace, the peer moved into the switch namespace.
            _ip('link', 'add', 'eth0', 'type', 'veth', 'peer', 'name', port, 'netns',
                self.switch, namespace=name)
            _ip('link', 'set', port, 'master', 'br0', 'up', namespace=self.switch)
            _ip('addr', 'add', f'{self.address(index)}/24', 'dev', 'eth0', namespace=name)
            _ip('link', 'set', 'eth0', 'multicast', 'on', 'up', namespace=name)
            _ip('route', 'add', '224.0.0.0/4', 'dev', 'eth0', namespace=name)

    def address(self, index):
        return f'{SUBNET}.{index + 1}'

    def prefix(self, index):
        """Return the command prefix that runs a command in host namespace ``index``."""
        return ['ip', 'netns', 'exec', self.names[index]]

    def bridge_packets(self):
        """Return the packets the bridge's ports received so far (all hosts' sends)."""
        done = subprocess.run(['ip', '-n', self.switch, '-s', '-j', 'link', 'show'],
                              capture_output=True, text=True, timeout=10)
        links = json.loads(done.stdout or '[]')
        return sum(link.get('stats64', link.get('stats', {})).get('rx', {}).get('packets', 0)
                   for link in links if link.get('ifname', '').startswith('p'))

    def close(self):
        """Delete every namespace made (their veths and the bridge go with them)."""
        for name in reversed(self.made):
            subprocess.run(['ip', 'netns', 'delete', name], capture_output=True, timeout=10)
        self.made = []
