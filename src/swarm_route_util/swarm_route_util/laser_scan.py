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
Adapters between the core's :class:`raycast.Scan` and ``sensor_msgs/LaserScan``.

The ranges travel as the message's ``float32`` array, unchanged: ``+inf`` for nothing
within ``range_max`` and ``NaN`` for a reading the sensor could not make (REP 117). A scan
whose header fields are not finite, whose angles and beam count disagree, or whose ranges
hold ``-inf`` is malformed, and :func:`msg_to_scan` refuses it naming the topic.
"""

import array
import math

from builtin_interfaces.msg import Time
import numpy as np
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Header
from swarm_route_core.world.raycast import Scan

# How far [rad] angle_max may sit from angle_min + (beams - 1) * angle_increment (float32).
ANGLE_TOLERANCE = 1e-4


def scan_to_msg(scan: Scan, frame_id: str, stamp: Time) -> LaserScan:
    """Return ``scan`` as a LaserScan in ``frame_id`` stamped ``stamp``."""
    beams = len(scan.ranges)
    msg = LaserScan(header=Header(frame_id=frame_id, stamp=stamp))
    msg.angle_min = scan.angle_min
    msg.angle_increment = scan.angle_increment
    msg.angle_max = float(np.float32(scan.angle_min + (beams - 1) * scan.angle_increment))
    msg.range_min = scan.range_min
    msg.range_max = scan.range_max
    msg.ranges = array.array('f', np.asarray(scan.ranges, dtype=np.float32).tobytes())
    return msg


def msg_to_scan(msg: LaserScan, topic: str) -> Scan:
    """Return the core's scan of ``msg``; raise ValueError naming ``topic`` if malformed."""
    fields = (msg.angle_min, msg.angle_max, msg.angle_increment, msg.range_min, msg.range_max)
    if not all(math.isfinite(v) for v in fields):
        raise ValueError(f'{topic}: a scan field is not finite (angle_min, angle_max, '
                         f'angle_increment, range_min, range_max = {fields})')
    ranges = np.frombuffer(msg.ranges, dtype=np.float32) if len(msg.ranges) else np.zeros(0)
    beams = len(ranges)
    if beams == 0 or msg.angle_increment <= 0.0:
        raise ValueError(f'{topic}: a scan needs beams and a positive angle_increment '
                         f'(got {beams} beams, increment {msg.angle_increment!r})')
    span = msg.angle_min + (beams - 1) * msg.angle_increment
    if abs(span - msg.angle_max) > ANGLE_TOLERANCE:
        raise ValueError(f'{topic}: {beams} beams from angle_min {msg.angle_min:.6g} by '
                         f'{msg.angle_increment:.6g} end at {span:.6g}, not at angle_max '
                         f'{msg.angle_max:.6g}')
    if not (0.0 <= msg.range_min < msg.range_max):
        raise ValueError(f'{topic}: range_min {msg.range_min!r} and range_max '
                         f'{msg.range_max!r} must satisfy 0 <= range_min < range_max')
    if np.isneginf(ranges).any():
        raise ValueError(f'{topic}: a range is -inf (nothing this node can use)')
    return Scan(msg.angle_min, msg.angle_increment, msg.range_max, ranges.copy(),
                msg.range_min)
