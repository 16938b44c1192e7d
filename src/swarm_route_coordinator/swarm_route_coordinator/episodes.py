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
The coordinator's episodes: a serving swarm begins a new scenario on ``/swarm/reset``.

:class:`EpisodeServing` holds what the coordinator does for
:class:`~swarm_route_util.episode_reset.EpisodeReset`: refuse while it cannot, begin the
episode at iteration 0 without a word, then release it.
"""

from typing import Optional

from swarm_route_core.episode import broadcast_check_for
from swarm_route_core.scenario import ResolvedScenario
from swarm_route_core.sense.obstacle_map import ObstacleMap
from swarm_route_core.simulator import method_parameters
from swarm_route_msgs.msg import SwarmStatus
from swarm_route_util.broadcast_judge import BroadcastJudge


class EpisodeServing:
    """The episodes' callbacks, mixed into the coordinator node (its state is the node's)."""

    def _episode_refusal(self) -> Optional[str]:
        """Return why the swarm cannot begin a new episode now (None: it can)."""
        if self.finished:
            return 'refused: the swarm has ended'
        if self.goal is not None or self._next is not None:
            return f'refused: {self.goal.describe()} is running; cancel it first'
        if self.phase == SwarmStatus.PHASE_WAITING:
            return 'refused: the swarm has not gathered yet'
        lost = [r for r in range(self.robot_count) if r not in self.active]
        if lost:
            return (f'refused: robots {lost} left the swarm; an episode needs all '
                    f'{self.robot_count}: restart the swarm')
        return None

    def begin_episode(self, resolved: ResolvedScenario) -> None:
        """Begin ``resolved`` at iteration 0, WAITING, but publish nothing until released."""
        s = resolved.scenario
        self._episode = resolved.digest()
        self.params = method_parameters(s)
        self.judge = BroadcastJudge(self, broadcast_check_for(resolved))
        self.check, self.refused = self.judge.check, self.judge.refused
        self.scenario_digest = resolved.digest()
        self.completion_radius = s.arrival_radius
        self.max_iterations = s.max_iterations
        self.phase, self.iteration = SwarmStatus.PHASE_WAITING, 0
        self.active = list(range(self.robot_count))
        self.states, self._pending, self._faults, self._notes = {}, {}, {}, []
        self.known, self._relay = ObstacleMap(), []
        self.target, self._goals = s.target, 0
        self.history.forget()

    def release_episode(self, reason: str) -> None:
        """Publish the episode begun: WAITING at iteration 0 for the initial states."""
        self._episode, self._fresh = None, True
        self._publish(reason)
        self._advance_if_ready()
