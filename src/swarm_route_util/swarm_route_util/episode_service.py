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
The reset service of an episode's peers (world, bases, robots), and answers that come later.

:func:`serve_episode_reset` gives a world, the stand-in bases or a robot its ``Reset`` service:
the node resolves the request's scenario itself (:func:`episode.episode_scenario`), refuses
what it cannot begin, compares its digest with the coordinator's and, unless ``check_only``,
hands the episode to the node. :class:`LaterAnswers` lets the coordinator's ``/swarm/reset`` answer
only once its peers have: the executors in use here (rclpy's EventsExecutor) do not await a
coroutine service callback, but both executors send a callback's response through the
service's ``send_response``, which is where the answer is held back until it is known.
"""

from typing import Callable, Dict, Optional

from rclpy.node import Node
from swarm_route_core.drive.follower import FollowerLimits
from swarm_route_core.episode import episode_refusal, episode_scenario
from swarm_route_core.scenario import ResolvedScenario, Scenario, ScenarioError
from swarm_route_msgs.srv import Reset

# The base of the stand-in world's robots.
DEFAULT_BASE = Scenario.base


def resolve_request(request: Reset.Request, robots: int, base: Optional[str] = DEFAULT_BASE,
                    limits: Optional[FollowerLimits] = None, sensing: Optional[str] = None,
                    sensors: Optional[Scenario] = None):
    """
    Return ``(resolved, None)`` for a reset a swarm of ``robots`` on ``base`` can take.

    Else ``(None, reason)``. ``base`` None takes the episode's (the world: whatever moves the
    robots, it holds the obstacles); ``limits``, the stand-in's, must be the episode's too,
    and so must ``sensing`` and ``sensors`` (episode.sensors_refusal), the node's (None:
    any).
    """
    try:
        resolved = episode_scenario(request.scenario, int(request.seed), request.options)
    except ScenarioError as error:
        return None, f'refused: {error}'
    s = resolved.scenario
    refusal = episode_refusal(robots, s.base if base is None else base, s, limits, sensing,
                              sensors)
    return (None, f'refused: {refusal}') if refusal else (resolved, None)


def serve_episode_reset(node: Node, name: str, robots: int,
                        begin: Callable[[ResolvedScenario], None],
                        base: Optional[str] = DEFAULT_BASE,
                        limits: Optional[FollowerLimits] = None, sensing: Optional[str] = None,
                        sensors: Optional[Scenario] = None):
    """
    Serve ``Reset`` on ``name`` for a world, the stand-in or a robot of a swarm of ``robots``.

    ``base``, ``limits``, ``sensing`` and ``sensors`` are the node's (see
    :func:`resolve_request`); ``begin(resolved)`` starts the episode. Return the service.
    """
    def reset_callback(request: Reset.Request, response: Reset.Response):
        resolved, reason = resolve_request(request, robots, base, limits, sensing, sensors)
        if resolved is None:
            response.success, response.reason = False, reason
            return response
        response.digest = resolved.digest()
        if request.digest and request.digest != response.digest:
            response.success = False
            response.reason = (f'refused: {node.get_fully_qualified_name()} resolved digest '
                               f'{response.digest}, the coordinator {request.digest} (another '
                               'version of swarm_route on this host?)')
            return response
        if not request.check_only:
            begin(resolved)
        response.success = True
        response.reason = f'{node.get_fully_qualified_name()}: episode {response.digest}'
        return response
    return node.create_service(Reset, name, reset_callback)


class LaterAnswers:
    """
    A service whose callback may leave a request to be answered later.

    The callback returns :meth:`later` for a request it answers afterwards with
    :meth:`answer`; any other response goes out at once, as usual.
    """

    def __init__(self, service):
        """Hold back the responses of ``service`` that :meth:`later` marks."""
        self._send = service.send_response
        # id(placeholder) -> [placeholder (kept alive), header once sent, answer if first]
        self._held: Dict[int, list] = {}
        service.send_response = self._send_response

    def later(self, response):
        """Mark ``response`` (the callback's) as answered later; return it from the callback."""
        self._held[id(response)] = [response, None, None]
        return response

    def _send_response(self, response, header):
        held = self._held.get(id(response))
        if held is None or held[0] is not response:
            self._send(response, header)
        elif held[2] is not None:   # answered already, inside the callback
            del self._held[id(response)]
            self._send(held[2], header)
        else:
            held[1] = header

    def answer(self, placeholder, response) -> None:
        """Send ``response`` to the request whose callback returned ``placeholder``."""
        held = self._held[id(placeholder)]
        if held[1] is None:
            held[2] = response
            return
        del self._held[id(placeholder)]
        self._send(response, held[1])
