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

"""A swarm of real node processes with a monitor in the test: start, kill, watch, clean up."""

import os
import signal
import time

from rclpy.executors import SingleThreadedExecutor
from ros_support import spin_until
from swarm_route_tools.running.monitor import RunMonitor
from swarm_route_tools.running.node_specs import Deadlines, swarm_nodes
from swarm_route_tools.running.processes import (start_processes, stop_processes,
                                                 use_discovery_profile)

# Long enough that a loaded 2-core machine drops no healthy robot; short enough for quick
# fault tests.
STEP_DEADLINE_S = 3.0


class SwarmProcesses:
    """World, coordinator and robots as processes, watched from the test's own node."""

    def __init__(self, context, resolved, log_dir, deadlines=None, robot_parameters=None):
        self.resolved = resolved
        self.log_dir = str(log_dir)
        deadlines = deadlines or Deadlines(startup_s=30.0, step_s=STEP_DEADLINE_S)
        self.specs = {spec.label: spec for spec in swarm_nodes(
            resolved, '', deadlines, observers=1)}
        for spec in self.specs.values():
            if spec.executable == 'robot':
                spec.parameters.update(robot_parameters or {})
        self.children = {}
        use_discovery_profile()
        # Gated: it subscribes to the status only once every robot's broadcast has matched,
        # and the coordinator waits for it, so a short run cannot end before it sees it all.
        self.monitor = RunMonitor(resolved.scenario.robots, gate=True, context=context)
        self.executor = SingleThreadedExecutor(context=context)
        self.executor.add_node(self.monitor)

    def start(self, *labels):
        """Start the named nodes (all not yet started if none are named)."""
        labels = labels or [label for label in self.specs if label not in self.children]
        for child in start_processes([self.specs[label] for label in labels], self.log_dir):
            self.children[child.spec.label] = child

    def spin_until(self, condition, timeout, what):
        spin_until(self.executor, condition, timeout=timeout, what=what)

    def iteration(self):
        """Return the iteration of the last status the monitor saw (0 before any)."""
        return self.monitor.statuses[-1][0] if self.monitor.statuses else 0

    def kill(self, label, sig=signal.SIGKILL):
        os.kill(self.children[label].process.pid, sig)

    def start_and_kill(self, label, at_iteration):
        """Start every node, let the run reach ``at_iteration``, then SIGKILL ``label``."""
        self.start()
        self.spin_until(lambda: self.iteration() >= at_iteration, 60.0,
                        f'iteration {at_iteration}')
        self.kill(label)

    def exited(self, label):
        return self.children[label].process.poll() is not None

    def wait_exit(self, labels, timeout):
        """Keep spinning until the named processes have exited on their own."""
        deadline = time.monotonic() + timeout
        while not all(self.exited(label) for label in labels):
            if time.monotonic() > deadline:
                alive = [label for label in labels if not self.exited(label)]
                raise AssertionError(f'still running after {timeout} s: {alive}')
            self.executor.spin_once(timeout_sec=0.05)

    def log(self, label):
        with open(self.children[label].log_path, encoding='utf-8') as stream:
            return stream.read()

    def close(self):
        stop_processes(list(self.children.values()))
        self.executor.shutdown()
        self.monitor.destroy_node()
