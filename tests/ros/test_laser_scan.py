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

"""A core scan through sensor_msgs/LaserScan and back, and malformed scans refused."""

import math

from builtin_interfaces.msg import Time
import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import LaserScan
from swarm_route_core.sense.perception import Perception
from swarm_route_core.world.geometry import Rectangle
from swarm_route_core.world.raycast import cast, Sensor, sensor_generator
from swarm_route_util.laser_scan import msg_to_scan, scan_to_msg

pytestmark = pytest.mark.ros

TOPIC = '/robot_2/scan'
SQUARE = Rectangle(0, 5.0, 5.0, 7.0, 7.0)


def _wire(scan):
    # Serialised as DDS would carry it, then read back.
    msg = scan_to_msg(scan, 'robot_2/base_link', Time(sec=3, nanosec=5))
    return deserialize_message(serialize_message(msg), LaserScan)


def test_a_scan_survives_the_wire_to_the_bit_and_perceives_the_same():
    sensor = Sensor(noise_sigma=0.02, dropout=0.05)
    pose = (4.2, 4.3, 0.4)
    scan = cast(sensor, pose, [SQUARE], rng=sensor_generator(1, 2))
    msg = _wire(scan)
    assert msg.header.frame_id == 'robot_2/base_link'
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (3, 5)
    back = msg_to_scan(msg, TOPIC)
    assert (back.angle_min, back.angle_increment, back.range_max) == (
        scan.angle_min, scan.angle_increment, scan.range_max)
    np.testing.assert_array_equal(back.ranges, scan.ranges)   # NaN and inf in place too
    assert np.isnan(back.ranges).any() and np.isposinf(back.ranges).any()
    assert (Perception(2, 0.02).perceive(back, pose)
            == Perception(2, 0.02).perceive(scan, pose))


def _message(**changes):
    msg = scan_to_msg(cast(Sensor(beams=8), (0.0, 0.0, 0.0), [SQUARE]), 'f', Time())
    for key, value in changes.items():
        setattr(msg, key, value)
    return msg


@pytest.mark.parametrize('changes, problem', [
    ({'angle_max': 1.0}, 'not at angle_max'),
    ({'ranges': [1.0] * 9}, 'not at angle_max'),
    ({'ranges': []}, 'needs beams'),
    ({'angle_increment': math.nan}, 'not finite'),
    ({'range_max': math.inf}, 'not finite'),
    ({'range_min': 3.0, 'range_max': 2.0}, 'range_min'),
    ({'ranges': [1.0, -math.inf] + [1.0] * 6}, '-inf'),
])
def test_a_malformed_scan_is_refused_naming_the_topic(changes, problem):
    with pytest.raises(ValueError, match=problem) as refused:
        msg_to_scan(_message(**changes), TOPIC)
    assert str(refused.value).startswith(TOPIC)
