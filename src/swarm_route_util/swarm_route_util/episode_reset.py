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
The coordinator's ``/swarm/reset``: a new episode for the whole swarm, or a refusal.

A reset is made in two rounds, so that a refused one leaves the swarm as it was. The
coordinator resolves the request's scenario itself and refuses what the swarm cannot take
(a broken scenario, another robot count or base, external bases, a goal running, a swarm not
gathered or short of robots). Then it asks the world, on the stand-in's unicycles (``base:
unicycle``) the bases (``/bases/reset``: they refuse other drive limits), and every robot to
resolve it too (``check_only``, with its digest): each answers the digest it resolved, and a
node that disagrees or does not answer within the deadline refuses the reset with its reason.
Only then does every node begin the episode: the coordinator first (quietly: it publishes
nothing until the others have begun), the world next (so that no robot senses the old world
from its new start), the bases next (so that every robot finds its base at its new start),
the robots last; the coordinator then publishes WAITING at iteration 0 with the new digest,
answers the caller, and goes IDLE once the robots' initial states are in.
"""

from dataclasses import dataclass, field
from typing import Callable, List, Optional, Set

from rclpy.node import Node
from swarm_route_core.scenario import IDEAL_BASE, ResolvedScenario, UNICYCLE_BASE
from swarm_route_msgs.srv import Reset

from .episode_service import LaterAnswers, resolve_request
from .interfaces import (BASES_RESET_SERVICE, RESET_SERVICE, robot_reset_service,
                         WORLD_RESET_SERVICE)

WORLD = 'world'
BASES = 'bases'
# The peers' answers are waited for in checks this often [s]; a check counts at most
# MAX_CHECK_S of waiting, so time this process itself could not run (a loaded host: the
# answers were queued, and a timer is taken before them) is not held against the peers.
CHECK_S = 0.1
MAX_CHECK_S = 2 * CHECK_S


@dataclass
class PendingReset:
    """A reset under way: its request, the caller's placeholder and who has not answered."""

    request: Reset.Request
    resolved: ResolvedScenario
    placeholder: Reset.Response
    checked: object                                # rclpy Time of the last check
    check_only: bool = True                        # the round: checking, then beginning
    waited_s: float = 0.0                          # of the round, while this process ran
    waiting: Set[str] = field(default_factory=set)
    stages: List[List[str]] = field(default_factory=list)   # who begins after them, in turn


class EpisodeReset:
    """Serves ``/swarm/reset`` for a coordinator and drives the two rounds."""

    def __init__(self, node: Node, robot_count: int, timeout_s: float,
                 refusal: Callable[[], Optional[str]],
                 begin: Callable[[ResolvedScenario], None], release: Callable[[str], None],
                 base: str = IDEAL_BASE):
        """
        Serve the reset of a swarm of ``robot_count`` robots on ``base`` on ``node``.

        ``refusal()`` says why the swarm cannot begin an episode now (None: it can);
        ``begin(resolved)`` starts the coordinator's own episode without publishing;
        ``release(reason)`` publishes it once every peer has begun. A peer gets
        ``timeout_s`` to answer each round.
        """
        self._node = node
        self._robot_count = robot_count
        self._base = base
        self._timeout_s = timeout_s
        self._refusal, self._begin, self._release = refusal, begin, release
        self._answers = LaterAnswers(node.create_service(Reset, RESET_SERVICE,
                                                         self.reset_callback))
        self._clients = {WORLD: node.create_client(Reset, WORLD_RESET_SERVICE)}
        if base == UNICYCLE_BASE:
            self._clients[BASES] = node.create_client(Reset, BASES_RESET_SERVICE)
        for robot in range(robot_count):
            self._clients[f'robot {robot}'] = node.create_client(Reset,
                                                                 robot_reset_service(robot))
        self.pending: Optional[PendingReset] = None
        node.create_timer(CHECK_S, self.timeout_callback)

    def reset_callback(self, request: Reset.Request, response: Reset.Response):
        """Refuse at once what cannot be begun; otherwise start the checking round."""
        resolved, reason = None, None
        if self.pending is not None:
            reason = 'refused: another reset is under way'
        else:
            # What the swarm can never take (external bases, another robot count) first.
            resolved, reason = resolve_request(request, self._robot_count, self._base)
        if reason is None:
            reason = self._refusal()
        if reason is None:
            missing = [name for name, client in self._clients.items()
                       if not client.service_is_ready()]
            if missing:
                reason = f'refused: no reset service of {", ".join(missing)}'
        if reason is not None:
            self._node.get_logger().warning(f'{RESET_SERVICE}: {reason}')
            response.success, response.reason = False, reason
            response.digest = resolved.digest() if resolved is not None else ''
            return response
        self.pending = PendingReset(request, resolved, self._answers.later(response),
                                    self._node.get_clock().now())
        self._ask(check_only=True)
        return self.pending.placeholder

    def _ask(self, check_only: bool, names=None) -> None:
        pending = self.pending
        pending.check_only = check_only
        pending.checked = self._node.get_clock().now()
        pending.waited_s = 0.0
        names = list(self._clients) if names is None else names
        pending.waiting = set(names)
        request = Reset.Request(scenario=pending.request.scenario, seed=pending.request.seed,
                                options=pending.request.options,
                                digest=pending.resolved.digest(), check_only=check_only)
        for name in names:
            future = self._clients[name].call_async(request)
            future.add_done_callback(
                lambda future, name=name, pending=pending: self.answer_callback(
                    future, name, pending))

    def answer_callback(self, future, name: str, pending: PendingReset) -> None:
        """Take a peer's answer; refuse on a disagreement; go on once every peer agreed."""
        if pending is not self.pending or name not in pending.waiting:
            return
        answer = future.result()
        if answer is None or not answer.success:
            reason = answer.reason if answer is not None else 'no answer'
            self._end(False, f'{name}: {reason}')
            return
        if answer.digest != pending.resolved.digest():
            self._end(False, f'{name} resolved digest {answer.digest or "(none)"}, the '
                             f'coordinator {pending.resolved.digest()}')
            return
        pending.waiting.discard(name)
        if pending.waiting:
            return
        if pending.check_only:
            # Every node agrees: begin, the coordinator first, then the world, the bases
            # and the robots, each once the ones before have begun.
            self._begin(pending.resolved)
            peers = [WORLD, BASES]
            pending.stages = [[n] for n in peers if n in self._clients] + [
                [n for n in self._clients if n not in peers]]
        if pending.stages:
            self._ask(check_only=False, names=pending.stages.pop(0))
        else:
            self._end(True, f'episode {pending.resolved.digest()}: seed '
                            f'{pending.resolved.scenario.seed}, {self._robot_count} robots '
                            'back at their starts')

    def timeout_callback(self) -> None:
        """Refuse a reset whose peers have not answered within the deadline."""
        pending = self.pending
        if pending is None:
            return
        now = self._node.get_clock().now()
        pending.waited_s += min((now - pending.checked).nanoseconds * 1e-9, MAX_CHECK_S)
        pending.checked = now
        if pending.waited_s > self._timeout_s:
            late = ', '.join(sorted(pending.waiting))
            self._end(False, f'{late} did not answer within {self._timeout_s:g} s')

    def _end(self, success: bool, reason: str) -> None:
        pending, self.pending = self.pending, None
        if success:
            self._release(reason)
            self._node.get_logger().info(f'{RESET_SERVICE}: {reason}')
        else:
            began = not pending.check_only
            reason = ('refused: ' if not began else 'the episode began only in part, restart '
                      'the swarm: ') + reason.replace('refused: ', '')
            if began:
                self._release(reason)
            self._node.get_logger().warning(f'{RESET_SERVICE}: {reason}')
        self._answers.answer(pending.placeholder, Reset.Response(
            success=success, reason=reason, digest=pending.resolved.digest()))
