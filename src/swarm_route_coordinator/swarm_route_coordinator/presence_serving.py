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
The coordinator's watch of the swarm's processes: each essential node's liveliness.

Every robot, the world and the stand-in bases hold a presence writer with a DDS liveliness
lease (:mod:`swarm_route_util.presence`); :class:`PresenceServing` watches them for
:class:`~swarm_route_coordinator.coordinator_node.CoordinatorNode`. A lease that lapses
while the swarm runs or is idle drops the robot, or fails the swarm for the world or the
bases, within the lease and its confirmation. Before the start a lapse is waited out: a
process starved of CPU while a large swarm starts (48 robots forked at once on 2 cores) missed
its 1 s lease and asserted again a moment later, and failing the start for it failed every
such run. A node still lost when the swarm has gathered ends the start as before, and the
startup timeout bounds the wait (the launcher names a process that died at once).
"""

from swarm_route_core.scenario import UNICYCLE_BASE
from swarm_route_msgs.action import NavigateSwarm
from swarm_route_msgs.msg import SwarmStatus
from swarm_route_util.interfaces import (BASES_NODE, BASES_PRESENCE_TOPIC, LIVELINESS_LEASE_S,
                                         PRESENCE_TOPIC, robot_topic, WORLD_NODE,
                                         WORLD_PRESENCE_TOPIC)
from swarm_route_util.presence import PresenceWatch

Result = NavigateSwarm.Result
GONE = (f'its liveliness was lost (no sign of its process within the {LIVELINESS_LEASE_S:g} s '
        f'lease)')


class PresenceServing:
    """The coordinator's side of liveliness: the watch, and what a lost node ends."""

    def watch_presence(self):
        """Start watching every node the swarm needs (see the module's docstring)."""
        watched = [(str(r), robot_topic(r, PRESENCE_TOPIC)) for r in range(self.robot_count)]
        watched.append((WORLD_NODE, WORLD_PRESENCE_TOPIC))
        if self.get_parameter('base').value == UNICYCLE_BASE:
            watched.append((BASES_NODE, BASES_PRESENCE_TOPIC))
        self._lapsed = set()   # names whose lease lapsed while waiting for the start
        self.presence = PresenceWatch(self, watched, self.presence_lost)

    def presence_lost(self, name: str):
        """Drop a robot whose process is gone; FAILED when the world's or the bases' is."""
        if self.finished:
            return
        if self.phase == SwarmStatus.PHASE_WAITING:
            self._lapsed.add(name)
            if name not in (WORLD_NODE, BASES_NODE):
                self._faults.setdefault(int(name), GONE)   # the startup timeout says why
            self.get_logger().warning(f'{_label(name)}: {GONE}; waiting for it until the start')
            return
        if name in (WORLD_NODE, BASES_NODE):
            self._lose_essential(f'{_label(name)} lost: {GONE}')
            return
        robot = int(name)
        if robot not in self.active:
            return
        self.get_logger().warning(f'robot {robot}: {GONE}')
        if self.phase == SwarmStatus.PHASE_RUNNING:
            self._drop([robot], f'robot {robot} dropped at iteration {self.iteration}: {GONE}')
        elif self.phase == SwarmStatus.PHASE_IDLE:
            self.active = [r for r in self.active if r != robot]
            self._publish(f'robot {robot} left while idle: {GONE}')

    def lost_at_start(self) -> bool:
        """End the start FAILED (and say so) if a node that lapsed while waiting is still gone."""
        gone = sorted(n for n in self._lapsed if not self.presence.alive.get(n))
        self._lapsed = set()
        essential = [n for n in gone if n in (WORLD_NODE, BASES_NODE)]
        if essential:
            self._lose_essential(f'{_label(essential[0])} lost: {GONE}')
        elif gone:
            self._finish(SwarmStatus.PHASE_FAILED, f'{_label(gone[0])} lost before the start: '
                                                   f'{GONE}')
        return bool(gone)

    def _lose_essential(self, reason: str):
        """End the swarm FAILED with ``reason``: a node it cannot do without is gone."""
        self.serving = False
        if self._next is not None:
            self._next.done.set_result(Result(outcome=Result.OUTCOME_FAILED, reason=reason))
            self._next = None
        if self.goal is not None:
            self._end(Result.OUTCOME_FAILED, reason)
        else:
            self._finish(SwarmStatus.PHASE_FAILED, reason)


def _label(name: str) -> str:
    """Return how the log and the reasons name a watched node."""
    if name == WORLD_NODE:
        return 'the world (sensing)'
    return 'the stand-in bases' if name == BASES_NODE else f'robot {name}'
