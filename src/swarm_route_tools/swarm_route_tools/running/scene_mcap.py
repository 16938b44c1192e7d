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
``inspect DIR --scene FILE.mcap``: the live scene of a recorded run, written into an MCAP file.

The bag's messages (``/world/obstacles``, ``/swarm/broadcast``, ``/swarm/status``, and each
robot's ``waypoint`` and ``odom`` where the bag has them, say one of ``ros2 bag record -a``)
are fed in their recorded order to the same :class:`scene_feed.SceneFeed` as the live view,
with a Foxglove SDK MCAP writer as the sink instead of a WebSocket server, each logged at its
recorded time. So the file holds the channels ``--foxglove`` serves, in the same schemas, and
the Foxglove app opens it offline (**Open local file**) with the shipped layout.
"""

import os
import re
from typing import Dict

import foxglove
from swarm_route_util.interfaces import (BROADCAST_TOPIC, OBSTACLES_TOPIC, ODOM_TOPIC,
                                         STATUS_TOPIC, WAYPOINT_TOPIC)

from .replay import BagError, read_messages
from .scene_feed import SceneFeed

_ROBOT_TOPIC = re.compile(rf'^/robot_(\d+)/({WAYPOINT_TOPIC}|{ODOM_TOPIC})$')


def _wanted(topic: str) -> bool:
    return topic in (BROADCAST_TOPIC, STATUS_TOPIC, OBSTACLES_TOPIC) or bool(
        _ROBOT_TOPIC.match(topic))


def write_scene(bag: str, path: str, resolved) -> Dict[str, int]:
    """
    Write the scene of the bag at ``bag`` into a new MCAP file ``path``.

    Return how many of the bag's messages were fed, per topic. ``resolved`` (the recorded run's
    scenario) gives the sizes drawn. Raises BagError if the bag cannot be read or ``path``
    exists (an MCAP file is never overwritten).
    """
    if os.path.exists(path):
        raise BagError(f'{path} exists already; the scene is never written over a file')
    messages = read_messages(bag, _wanted)
    context = foxglove.Context()
    writer = foxglove.open_mcap(path, context=context)
    counts: Dict[str, int] = {}
    try:
        s = resolved.scenario
        feed = SceneFeed(context, s.robot_radius, s.arrival_radius)
        for timestamp, topic, msg in messages:
            if topic == BROADCAST_TOPIC:
                feed.broadcast(msg, log_time=timestamp)
            elif topic == STATUS_TOPIC:
                feed.status(msg, log_time=timestamp)
            elif topic == OBSTACLES_TOPIC:
                feed.obstacles(msg, log_time=timestamp)
            else:
                robot, kind = _ROBOT_TOPIC.match(topic).groups()
                handler = feed.waypoint if kind == WAYPOINT_TOPIC else feed.odometry
                handler(int(robot), msg, log_time=timestamp)
            counts[topic] = counts.get(topic, 0) + 1
    finally:
        writer.close()
    return counts
