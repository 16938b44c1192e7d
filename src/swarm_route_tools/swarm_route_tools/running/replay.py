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
A recorded run rebuilt from a rosbag2 bag: what ``./swarm-route inspect`` prints and writes.

Needs neither rclpy nor our generated message classes: messages are decoded with the
definitions stored in the bag itself (a typestore built from them alone), so a bag of
``ros2 bag record`` from another machine reads the same as ours. The run comes from
``/swarm/broadcast`` and ``/swarm/status`` through the same :class:`RunLog` as the live
monitor; the ground truth from ``/world/obstacles``.

The JSON result also needs the resolved scenario (target, sensor range, method parameters,
seed), which no message carries. Our recorder stores it in the bag's ``custom_data``; for a
bag without it the caller supplies a scenario (the options ``run`` takes), and it is
accepted only if its obstacles and start positions are exactly those in the bag.
"""

from dataclasses import dataclass, field
import json
import math
import os
from typing import Callable, Dict, List, Optional, Tuple

from rosbags.interfaces import MessageDefinitionFormat
from rosbags.rosbag2 import Reader
from rosbags.rosbag2.errors import ReaderError
from rosbags.typesys import get_types_from_idl, get_types_from_msg, get_typestore, Stores
from swarm_route_core.result import RunRecord
from swarm_route_core.scenario import (numbered_moving, ResolvedScenario, scenario_from_dict,
                                       ScenarioError)
from swarm_route_util.interfaces import BROADCAST_TOPIC, OBSTACLES_TOPIC, STATUS_TOPIC
import yaml

from .run_log import broadcast_check_for, RunLog

# The bag's custom_data keys our recorder writes.
SCENARIO_KEY = 'swarm_route.resolved_scenario'   # JSON of ResolvedScenario.to_dict()
DIGEST_KEY = 'swarm_route.scenario_digest'
_IDL_SEPARATOR = '=' * 80 + '\n'


class BagError(ValueError):
    """A bag that cannot be read, or does not hold the run it should."""


@dataclass
class BagRun:
    """A run read back from a bag, with where its scenario came from."""

    record: RunRecord
    scenario_source: str
    message_counts: Dict[str, int] = field(default_factory=dict)


def stored_typestore(connections):
    """Return a typestore holding only the message definitions stored in the bag."""
    typestore = get_typestore(Stores.EMPTY)
    types = {}
    for connection in connections:
        definition = connection.msgdef
        if definition.format == MessageDefinitionFormat.MSG:
            types.update(get_types_from_msg(definition.data, connection.msgtype))
        elif definition.format == MessageDefinitionFormat.IDL:
            parts = definition.data.split(_IDL_SEPARATOR)
            for part in (parts[1:] if definition.data.startswith(_IDL_SEPARATOR) else parts):
                types.update(get_types_from_idl(part.split('\n', 1)[1]
                                                if part.startswith('IDL: ') else part))
        else:
            raise BagError(f'topic {connection.topic}: the bag stores no message definition '
                           f'of {connection.msgtype}')
    typestore.register(types)
    return typestore


def _custom_data(path: str) -> Dict[str, str]:
    """Return the ``custom_data`` of the bag's ``metadata.yaml`` (rosbag2 format 6 and up)."""
    with open(os.path.join(path, 'metadata.yaml'), encoding='utf-8') as stream:
        metadata = yaml.safe_load(stream) or {}
    return (metadata.get('rosbag2_bagfile_information') or {}).get('custom_data') or {}


def resolved_from_dict(data: dict, source: str) -> ResolvedScenario:
    """Return the ResolvedScenario whose ``to_dict()`` is ``data``."""
    data = dict(data)
    starts = tuple(tuple(float(c) for c in p) for p in data.pop('starts'))
    scenario = scenario_from_dict(data, source)
    return ResolvedScenario(scenario, scenario.obstacles, starts,
                            numbered_moving(scenario, len(scenario.obstacles)))


def read_messages(path: str, wanted: Callable[[str], bool]) -> List[Tuple[int, str, object]]:
    """
    Return ``(timestamp [ns], topic, message)`` of the bag's topics ``wanted``, in time order.

    Raises BagError if the bag cannot be read or has none of those topics.
    """
    try:
        with Reader(path) as reader:
            connections = [c for c in reader.connections if wanted(c.topic)]
            if not connections:
                raise BagError(f'{path}: the bag has none of the topics {BROADCAST_TOPIC}, '
                               f'{STATUS_TOPIC}, {OBSTACLES_TOPIC}')
            typestore = stored_typestore(connections)
            messages = [(timestamp, connection.topic,
                         typestore.deserialize_cdr(raw, connection.msgtype))
                        for connection, timestamp, raw in reader.messages(connections)]
    except (ReaderError, OSError) as error:
        raise BagError(f'{path}: cannot read the bag: {error}') from None
    messages.sort(key=lambda item: item[0])   # stable: receive order within a timestamp
    return messages


def read_run(path: str, fallback: Optional[Callable[[int], ResolvedScenario]] = None) -> BagRun:
    """
    Rebuild the run recorded in the bag at ``path``.

    ``fallback(robot_count)`` gives the scenario of a bag without our ``custom_data``.
    Raises BagError if the bag cannot be read, lacks the swarm's topics, or its obstacles
    or starts contradict the scenario.
    """
    messages = read_messages(path, (BROADCAST_TOPIC, STATUS_TOPIC, OBSTACLES_TOPIC).__contains__)
    try:
        custom = _custom_data(path)
    except (OSError, yaml.YAMLError) as error:
        raise BagError(f'{path}: cannot read the bag: {error}') from None
    counts: Dict[str, int] = {}
    for _, topic, _ in messages:
        counts[topic] = counts.get(topic, 0) + 1
    for topic in (BROADCAST_TOPIC, STATUS_TOPIC):
        if not counts.get(topic):
            raise BagError(f'{path}: the bag holds no {topic} messages')
    broadcasts = [m for _, topic, m in messages if topic == BROADCAST_TOPIC]
    if SCENARIO_KEY in custom:
        try:
            resolved = resolved_from_dict(json.loads(custom[SCENARIO_KEY]), f'{path} metadata')
        except (ValueError, KeyError, TypeError, ScenarioError) as error:
            raise BagError(f'{path}: unreadable {SCENARIO_KEY} in the metadata: {error}') \
                from None
        if custom.get(DIGEST_KEY, resolved.digest()) != resolved.digest():
            raise BagError(f'{path}: the stored scenario does not match its digest '
                           f'{custom[DIGEST_KEY]}')
        source = f'the bag metadata (digest {resolved.digest()})'
    elif fallback is not None:
        resolved = fallback(max(int(m.robot_id) for m in broadcasts) + 1)
        source = (f'{resolved.scenario.source}, seed {resolved.scenario.seed} (the bag has '
                  'no swarm_route metadata; obstacles and starts checked against the bag)')
    else:
        raise BagError(f'{path}: the bag has no {SCENARIO_KEY} metadata; give the scenario '
                       'of the recorded run')
    log = RunLog(resolved.scenario.robots, broadcast_check_for(resolved))
    for timestamp, topic, msg in messages:
        if topic == BROADCAST_TOPIC:
            log.add_broadcast(msg)
        elif topic == STATUS_TOPIC:
            log.add_status(msg, timestamp * 1e-9)
    _check_ground_truth(path, resolved, log, [m for _, t, m in messages if t == OBSTACLES_TOPIC])
    first, last = messages[0][0] * 1e-9, messages[-1][0] * 1e-9
    record = log.record(resolved, last - first)
    record.timing = log.timing(first)
    return BagRun(record, source, counts)


def _check_ground_truth(path: str, resolved: ResolvedScenario, log: RunLog,
                        obstacle_msgs: List) -> None:
    # The static obstacles exactly; the moving ones (recorded wherever they were when last
    # published) by id and size.
    expected = [(r.id, r.min_x, r.min_y, r.max_x, r.max_y) for r in resolved.obstacles]
    sizes = [(m.id, m.rect.max_x - m.rect.min_x, m.rect.max_y - m.rect.min_y)
             for m in resolved.moving]
    if obstacle_msgs:
        recorded, moving = [], []
        for obstacle in obstacle_msgs[-1].obstacles:
            xs = [float(c.x) for c in obstacle.corners]
            ys = [float(c.y) for c in obstacle.corners]
            velocity = getattr(obstacle, 'velocity', None)
            if velocity is not None and (float(velocity.x), float(velocity.y)) != (0.0, 0.0):
                moving.append((int(obstacle.id), max(xs) - min(xs), max(ys) - min(ys)))
            else:
                recorded.append((int(obstacle.id), min(xs), min(ys), max(xs), max(ys)))
        if recorded != expected:
            raise BagError(f'{path}: the obstacles on {OBSTACLES_TOPIC} {recorded} are not the '
                           f"scenario's {expected}")
        if [m[0] for m in moving] != [m[0] for m in sizes] or not all(
                math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9)
                for got, want in zip(moving, sizes) for a, b in zip(got[1:], want[1:])):
            raise BagError(f'{path}: the moving obstacles on {OBSTACLES_TOPIC} (id, width, '
                           f"height) {moving} are not the scenario's {sizes}")
    for robot, start in enumerate(resolved.starts):
        recorded = log.positions[robot].get(0)
        if recorded is not None and recorded != tuple(start):
            raise BagError(f'{path}: robot {robot} starts at {recorded} in the bag, not at '
                           f"the scenario's {tuple(start)}")
