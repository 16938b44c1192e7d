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

"""Workspace-wide pytest fixtures: an isolated ROS 2 domain for every test that asks."""

import itertools
import os

import pytest

# Domain ids handed out to tests, one per test, in turn from SWARM_ROUTE_TEST_DOMAIN_BASE up to
# 101 (ids 0..101 are the ones valid on every host), so that no two tests share a DDS domain.
# An id whose ports some process on this host holds (a lingering participant of an earlier
# test, another session's test, a run of ./swarm-route) is skipped; so once the range is used
# up, it starts again from its base: the suite needs more ids than the range holds.
_DOMAIN_BASE = int(os.environ.get('SWARM_ROUTE_TEST_DOMAIN_BASE', '30'))
_DOMAIN_LIMIT = 101
_domain_ids = itertools.cycle(range(_DOMAIN_BASE, _DOMAIN_LIMIT + 1))
# RTPS's well-known ports: domain d's participants bind UDP ports in
# [PORT_BASE + DOMAIN_GAIN d, PORT_BASE + DOMAIN_GAIN (d + 1)).
_PORT_BASE, _DOMAIN_GAIN = 7400, 250


def _bound_udp_ports():
    """Return the local UDP ports bound on this host (from /proc/net/udp and udp6)."""
    ports = set()
    for table in ('/proc/net/udp', '/proc/net/udp6'):
        try:
            with open(table, encoding='ascii') as stream:
                lines = stream.readlines()[1:]
        except OSError:
            continue
        ports.update(int(line.split()[1].rsplit(':', 1)[1], 16) for line in lines)
    return ports


def _in_use(domain_id, ports):
    low = _PORT_BASE + _DOMAIN_GAIN * domain_id
    return any(low <= port < low + _DOMAIN_GAIN for port in ports)


@pytest.fixture
def ros_domain_id(monkeypatch):
    """Return a domain id no other test uses; discovery stays on this host."""
    ports = _bound_udp_ports()
    free = (d for d in itertools.islice(_domain_ids, max(0, _DOMAIN_LIMIT + 1 - _DOMAIN_BASE))
            if not _in_use(d, ports))
    domain_id = next(free, None)
    if domain_id is None:
        pytest.fail(f'every ROS domain id {_DOMAIN_BASE}..{_DOMAIN_LIMIT} is in use on this '
                    f'host; set SWARM_ROUTE_TEST_DOMAIN_BASE lower (now {_DOMAIN_BASE})')
    # Subprocesses inherit both; the parent passes domain_id to rclpy.init explicitly.
    monkeypatch.setenv('ROS_DOMAIN_ID', str(domain_id))
    monkeypatch.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    return domain_id


@pytest.fixture
def ros_context(ros_domain_id):
    """Return a fresh, initialised rclpy Context on the test's own domain; shut down after."""
    import rclpy
    from rclpy.context import Context

    context = Context()
    rclpy.init(context=context, domain_id=ros_domain_id)
    try:
        yield context
    finally:
        context.try_shutdown()
