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

"""A node's judge of broadcasts: check each one, count and log the refused, once per kind."""

from typing import List, Optional

from rclpy.node import Node
from swarm_route_core.judge.broadcast_check import BroadcastCheck, claim_of, RefusalTally, REPEAT
from swarm_route_core.world.geometry import Rectangle
from swarm_route_msgs.msg import RobotState


class BroadcastJudge:
    """Wraps a :class:`BroadcastCheck` with the counting and logging a node needs."""

    def __init__(self, node: Node, check: BroadcastCheck):
        """Judge for ``node`` by the rules of ``check``."""
        self.check = check
        self.refused = RefusalTally()
        self._logger = node.get_logger()

    def credible(self, msg: RobotState) -> Optional[List[Rectangle]]:
        """
        Return the obstacles of a new, credible broadcast; None if it is to be ignored.

        A repeat of a state already heard is ignored quietly; a refused broadcast is counted
        under its reason and logged the first time its claimed sender is refused for it.
        """
        reason, obstacles = self.check.check(claim_of(msg))
        if reason == REPEAT:
            return None
        if reason is not None:
            if self.refused.count(msg.robot_id, reason):
                self._logger.warning(
                    f'refused a broadcast claiming robot {msg.robot_id}, iteration '
                    f'{msg.iteration}: {reason} (further ones for this reason are counted, '
                    'not logged)')
            return None
        return obstacles
