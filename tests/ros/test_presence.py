#!/usr/bin/env python3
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
PresenceWatch: a watched writer that goes without a lapse (unmatched) is a loss too.

A killed process's presence writer is sometimes unmatched (Fast DDS dropped the dead
participant) before its lease lapses; the writer here is destroyed by a process that lives
on, which gives the coordinator the same event: alive count down, not-alive count unchanged.
"""

import os
from pathlib import Path
import signal
import subprocess
import sys
import time

import pytest
from rclpy.node import Node
from ros_support import spin_until
from swarm_route_util import presence
from swarm_route_util.node_main import create_executor
from swarm_route_util.signals import DeferredInterrupt

pytestmark = pytest.mark.ros

WRITER_SCRIPT = Path(__file__).with_name('presence_writer.py')
TOPIC = '/presence_test/presence'


@pytest.fixture
def watched(ros_context, ros_domain_id):
    """Yield (watch, lost names, executor, drop) with a writer alive in another process."""
    process = subprocess.Popen(
        [sys.executable, str(WRITER_SCRIPT), TOPIC], stdin=subprocess.PIPE,
        stdout=subprocess.PIPE, text=True, env=dict(os.environ, ROS_DOMAIN_ID=str(ros_domain_id)))
    node = Node('presence_watch', context=ros_context)
    executor = create_executor(ros_context)
    executor.add_node(node)
    lost = []
    watch = presence.PresenceWatch(node, [('w', TOPIC)], lost.append)

    def drop():
        process.stdin.write('drop\n')
        process.stdin.flush()
        assert process.stdout.readline().strip() == 'DROPPED'
    try:
        assert process.stdout.readline().strip() == 'READY'
        spin_until(executor, lambda: watch.alive.get('w'), what='the writer alive')
        yield watch, lost, executor, drop
    finally:
        process.stdin.close()
        process.wait(timeout=10)
        executor.shutdown()
        node.destroy_node()


def test_a_writer_unmatched_without_a_lapse_is_lost_after_the_confirmation(watched):
    watch, lost, executor, drop = watched
    drop()
    dropped = time.monotonic()
    spin_until(executor, lambda: lost, what='the loss')
    assert lost == ['w']
    assert time.monotonic() - dropped >= presence.CONFIRM_S
    assert watch.alive['w'] is False


def test_nothing_is_lost_in_a_process_asked_to_stop(watched, monkeypatch):
    # The whole swarm stopped (Ctrl-C): its nodes' writers go, and so does the coordinator.
    watch, lost, executor, drop = watched
    monkeypatch.setattr(DeferredInterrupt, 'caught', signal.SIGTERM)
    drop()
    spin_until(executor, lambda: watch.alive['w'] is False, what='the writer gone')
    # Past the confirmation (three times over), still nothing reported.
    deadline = time.monotonic() + 3 * presence.CONFIRM_S
    spin_until(executor, lambda: time.monotonic() > deadline or lost, what='the confirmation')
    assert lost == []
