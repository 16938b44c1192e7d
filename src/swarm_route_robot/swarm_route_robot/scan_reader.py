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
A robot's range sensor as the robot reads it: ``sensor_msgs/LaserScan`` on its ``scan``.

The reader keeps the latest scans as they come and hands the robot, once it has come to rest,
the first one taken there: the first to come after the scan it perceived last that is
stamped at or after the pose's stamp (an ideal base: when it moved; a driven base: the
odometry it settled on). Our simulation's sensors publish one scan a robot an iteration
(:mod:`swarm_route_world.scan_source`), in order, a real LiDAR many: either way the scan
paired with a pose was taken there, and none is perceived twice.
A scan in another frame, or a malformed one (:func:`laser_scan.msg_to_scan`), is a fault
naming the topic; so is a wait longer than ``timeout`` [s] (the topic is silent, or its
scans are older than the pose: stale).
"""

from collections import deque
from dataclasses import dataclass
import math
from typing import Callable, Deque, List, Optional, Sequence, Tuple

from rclpy.node import Node
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import LaserScan
from swarm_route_core.scenario import SENSING_MODES
from swarm_route_core.sense.scan_belief import Tracking
from swarm_route_core.world.moving import Sighting
from swarm_route_core.world.raycast import Pose, Scan
from swarm_route_util.drive_messages import stamp_ns
from swarm_route_util.interfaces import BASE_FRAME, robot_namespace, SCAN_QOS
from swarm_route_util.laser_scan import msg_to_scan
from swarm_route_util.parameters import declare, require

# The subscription's QoS: a real driver's (best effort) or our simulated sensors' (reliable).
SCAN_QOS_NAMES = ('sensor_data', 'reliable')
KEPT = 10     # the latest scans kept until the robot comes to rest


@dataclass(frozen=True)
class ScanSettings:
    """How a robot senses (corners or scan) and, with scans, its laser (docs/sensing.md)."""

    sensing: str
    noise_sigma: float          # [units], the laser's; perception allows for it
    frame: str
    offset: Tuple[float, float]   # the laser in the base frame [units]
    qos: str                    # one of SCAN_QOS_NAMES
    timeout: float              # [s]
    peer_radius: float          # a peer's body as the laser sees it [units]; < 0: robot_radius
    track_moving: bool = False  # track moving obstacles (scan_belief.Tracking)

    def tracking(self, params) -> Optional[Tracking]:
        """Return how the robot of method ``params`` tracks moving obstacles (None: not)."""
        return Tracking(params.world, params.v_max) if self.track_moving else None


def relayed(sightings: Sequence[Sighting]) -> List[Sighting]:
    """
    Return the peers' sightings of a status as their scans saw them.

    A status of iteration ``k`` relays the broadcasts of ``k - 1``, which carry the sightings
    of the scans of ``k - 2`` (``split_obstacles`` dates them ``k - 1``).
    """
    return [Sighting(s.rect, s.velocity, s.iteration - 1) for s in sightings]


def declare_scan_settings(node: Node, robot_id: int) -> ScanSettings:
    """Declare the robot's sensing parameters; ParameterError names a bad one."""
    sensing = declare(node, 'sensing', 'corners',
                      'corners (ask /robot_<id>/sense) or scan (read the scan topic, a '
                      'sensor_msgs/LaserScan) [-]')
    require(sensing in SENSING_MODES, 'sensing', f'must be one of {", ".join(SENSING_MODES)}',
            sensing)
    noise = declare(node, 'scan_noise_sigma', 0.0,
                    "scan: the laser's range noise, which perception allows for [units]", 0.0)
    frame = declare(node, 'scan_frame', f'{robot_namespace(robot_id)}/{BASE_FRAME}',
                    "scan: the frame the robot's scans must be in [-]")
    offset = declare(node, 'laser_offset', [0.0, 0.0],
                     "scan: the laser's [x, y] in the base frame [units]")
    qos = declare(node, 'scan_qos', 'sensor_data',
                  'scan: sensor_data (best effort, as LiDAR drivers publish) or reliable (our '
                  'simulated sensors) [-]')
    timeout = declare(node, 'scan_timeout_s', 5.0,
                      'scan: give up when no scan taken at the pose comes within this long '
                      '[s]', 0.01)
    peer_radius = declare(node, 'scan_peer_radius', -1.0,
                          "scan: a peer's body radius as the laser sees it (a simulator's discs "
                          'may be wider); -1: robot_radius [units]', -1.0)
    track = declare(node, 'scan_track_moving', False,
                    'scan: track moving obstacles (the world has some) [-]')
    require(len(offset) == 2 and all(math.isfinite(v) for v in offset), 'laser_offset',
            'must be [x, y], finite', list(offset))
    require(qos in SCAN_QOS_NAMES, 'scan_qos', f'must be one of {", ".join(SCAN_QOS_NAMES)}',
            qos)
    return ScanSettings(sensing, noise, frame, (float(offset[0]), float(offset[1])), qos,
                        timeout, peer_radius, bool(track))


class ScanReader:
    """The scans of one robot's ``scan`` topic, paired with the poses it comes to rest at."""

    def __init__(self, node: Node, topic: str, settings: ScanSettings,
                 fault: Callable[[str], None], ready: Callable[[], None]):
        """
        Subscribe ``topic``; expect the settings' frame, the laser at their offset in it.

        ``fault(reason)`` is called for a scan the robot cannot use, ``ready()`` whenever a
        scan came in (the robot may be waiting for it).
        """
        self.topic = node.resolve_topic_name(topic)
        self.frame = settings.frame
        self.offset = settings.offset
        self._fault, self._ready = fault, ready
        self._scans: Deque[Tuple[int, LaserScan]] = deque(maxlen=KEPT)   # not perceived yet
        self._newest: Optional[int] = None     # the stamp [ns] of the newest scan come
        node.create_subscription(
            LaserScan, topic, self.scan_callback,
            SCAN_QOS if settings.qos == 'reliable' else qos_profile_sensor_data)

    def scan_callback(self, msg: LaserScan) -> None:
        """Keep a scan in the robot's frame; a fault for one in another frame."""
        if msg.header.frame_id != self.frame:
            self._fault(f'{self.topic}: a scan in frame {msg.header.frame_id!r}, not '
                        f'{self.frame!r} (the laser must be on this robot: scan_frame)')
            return
        self._newest = stamp_ns(msg.header.stamp)
        self._scans.append((self._newest, msg))
        self._ready()

    def take(self, at: int) -> Optional[Scan]:
        """
        Return the first scan stamped at or after ``at`` [ns]; forget it and those before.

        None while there is none yet; a malformed scan is a fault (ValueError's reason).
        """
        while self._scans:
            stamp, msg = self._scans.popleft()
            if stamp >= at:
                try:
                    return msg_to_scan(msg, self.topic)
                except ValueError as error:
                    self._fault(str(error))
                    return None
        return None

    def laser_pose(self, pose: Pose) -> Pose:
        """Return the laser's pose when the base stands at ``pose``."""
        x, y, heading = pose
        dx, dy = self.offset
        cos, sin = math.cos(heading), math.sin(heading)
        return (x + cos * dx - sin * dy, y + sin * dx + cos * dy, heading)

    def stale(self, at: int, waited: float, iteration: int) -> str:
        """Return why no scan came for the pose stamped ``at`` [ns] within ``waited`` [s]."""
        newest = self._newest
        if newest is None or newest >= at:
            return (f'no scan on {self.topic} within {waited:g} s at iteration {iteration} '
                    f'(is the laser driver running, and scan remapped to it?)')
        return (f'stale scans on {self.topic}: the newest is stamped '
                f'{(at - newest) * 1e-9:.3f} s before the pose of iteration {iteration} '
                f'(none newer within {waited:g} s)')
