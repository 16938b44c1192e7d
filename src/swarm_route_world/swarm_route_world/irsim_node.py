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
The IR-SIM bridge (``irsim``): every robot's base, its LiDAR and the world, in IR-SIM.

It is the stand-in bases node (:mod:`.bases_node`: the same topics, QoS, parameters,
lock-step and free-running protocol, episodes on ``/bases/reset``) with IR-SIM moving the
bases (:class:`.irsim_world.IrsimWorld`): for robot ``i`` it subscribes
``/robot_<i>/cmd_vel`` (``TwistStamped``, or ``Twist`` with ``cmd_vel_stamped:=false``) and
``/robot_<i>/goal_pose``, publishes ``/robot_<i>/odom`` (frame ``world``) and ``/clock``, and
besides:

- ``/robot_<i>/scan`` (``sensor_msgs/LaserScan``, frame ``robot_<i>/base_link``): IR-SIM's
  ``lidar2d`` cast where the base came to rest (the end of each of its steps, and at the
  start), and with ``scan_rate_hz`` > 0 also at that rate while it drives;
- ``/irsim/contacts`` (``swarm_route_msgs/SimulatorContacts``, latched): IR-SIM's own
  collision flags counted per sample (robot-obstacle, robot-robot), at every tick (stamped
  with it) and again every half second;
- with ``render_file`` (a ``.gif``), IR-SIM's own drawing of the run, a frame every
  ``render_period_s`` of simulated time, written when a goal ends (``/swarm/status``
  COMPLETE, FAILED or IDLE) and at shutdown.

The world comes from the scenario (``scenario_file``, ``seed``, ``robots``, as the world
node's): its rectangles, and robots as discs of ``robot_radius`` (0: the scenario's planning
radius) at ``robot_starts`` (default: the scenario's starts), heading +x. A scenario that
cannot be loaded, or a world IR-SIM builds otherwise, ends the node with one line and exit
status 2.
"""

import dataclasses
import math
from typing import List, NoReturn, Optional, Tuple

from rclpy.logging import LoggingSeverity
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Header
from swarm_route_core.drive.follower import FollowerLimits
from swarm_route_core.drive.lockstep import STOP
from swarm_route_core.drive.stand_in import Tick
from swarm_route_core.scenario import ResolvedScenario, UNICYCLE_BASE
from swarm_route_core.world.geometry import Point
from swarm_route_msgs.msg import SimulatorContacts, SwarmStatus
from swarm_route_util.drive_messages import time_msg
from swarm_route_util.interfaces import (BASE_FRAME, every_message, IRSIM_NODE, LATCHED_QOS,
                                         robot_namespace, robot_topic, SCAN_QOS, SCAN_TOPIC,
                                         SIM_CONTACTS_TOPIC, STATUS_TOPIC)
from swarm_route_util.node_main import run_node
from swarm_route_util.node_parameters import declare_base, DRIVE_DESCRIPTIONS
from swarm_route_util.parameters import declare, ParameterError, require
from swarm_route_util.process_end import end_process

from .bases_node import BasesNode
from .irsim_world import IrsimError, IrsimWorld, lidar_settings, SIMULATOR
from .scan_source import rested_iteration
from .world_node import declare_scenario

LEVELS = {'debug': LoggingSeverity.DEBUG, 'info': LoggingSeverity.INFO,
          'warning': LoggingSeverity.WARN, 'error': LoggingSeverity.ERROR}


class IrsimNode(BasesNode):
    """The robots' bases, LiDARs and world in IR-SIM: commands in; odometry, scans out."""

    BODIES = 'IR-SIM diff-drive robots'

    def __init__(self, **kwargs):
        """Build the scenario's world in IR-SIM and drive it as the stand-in's bases."""
        self.world: Optional[IrsimWorld] = None
        super().__init__(IRSIM_NODE, **kwargs)

    def declare_bases(self) -> Tuple[List[Point], str, FollowerLimits]:
        """Declare the scenario, the starts (the scenario's) and the drive (its section)."""
        self.resolved = declare_scenario(self)
        s = self.resolved.scenario
        flat = declare(self, 'robot_starts', [float(v) for p in self.resolved.starts for v in p],
                       "every robot's start as [x0, y0, x1, y1, ...]; default: the "
                       "scenario's [units]")
        require(len(flat) == 2 * s.robots, 'robot_starts',
                f'must hold 2 x robots = {2 * s.robots} numbers', list(flat))
        starts = [(flat[2 * i], flat[2 * i + 1]) for i in range(s.robots)]
        declare(self, 'base', UNICYCLE_BASE,
                'the protocol the robots drive by: unicycle (lock-step with /clock) [-]')
        for key, value in s.drive_options.items():
            declare(self, f'drive.{key}', float(value), DRIVE_DESCRIPTIONS[key])
        base, limits = declare_base(self, s.v_max)
        require(base == UNICYCLE_BASE, 'base', 'the IR-SIM bridge drives unicycle bases', base)
        radius = declare(self, 'robot_radius', 0.0,
                         "the robots' disc radius; 0: the scenario's planning radius [units]",
                         0.0)
        self.resolved = dataclasses.replace(self.resolved, starts=tuple(starts))
        self.radius = radius or None
        return starts, base, limits

    def build_motion(self, starts: List[Point], limits: FollowerLimits) -> IrsimWorld:
        """Build the world in IR-SIM, the scan and contact publishers, the recorder."""
        self.scan_every = 0
        scanning = declare(self, 'publish_scans', True,
                           "cast and publish every robot's LiDAR (false: robots sensing "
                           "obstacles' corners read none, and a scan costs more than a tick) [-]")
        rate = declare(self, 'scan_rate_hz', 0.0,
                       'scans while driving at most this often; 0: only where a base comes '
                       'to rest [Hz]', 0.0, limits.rate)
        if rate > 0 and scanning:
            self.scan_every = max(1, round(limits.rate / rate))
        when = declare(self, 'scan_when', 'rest',
                       'rest: scan each base where it comes to rest; swarm: every robot once '
                       'the swarm has come to rest (the RUNNING status of the next step, '
                       'lock-step only), as the stand-in does for robots that see [-]')
        require(when in ('rest', 'swarm'), 'scan_when', 'must be rest or swarm', when)
        require(when == 'rest' or self.real_time_factor == 0, 'scan_when',
                'swarm scans in lock-step only (real_time_factor 0)', when)
        self.swarm_scans = scanning and when == 'swarm'
        self._swarm_scanned = -1     # the iteration whose scans were cast last
        render = declare(self, 'render_file', '',
                         "IR-SIM's drawing of the run as a GIF; empty: none [path]")
        render_period = declare(self, 'render_period_s', 1.0,
                                'simulated time between two frames of the drawing [s]', 0.0)
        self.render_every = max(1, round(render_period * limits.rate))
        try:
            self.world = IrsimWorld(self.resolved, limits, lidar_settings(self.resolved),
                                    self._irsim_log, radius=self.radius, render_file=render,
                                    scanning=scanning and not self.swarm_scans)
        except IrsimError as error:
            raise ParameterError(f'irsim: {error}') from None
        if render:
            # The drawing is written when a goal ends (and again at shutdown, if drawn since).
            self.create_subscription(SwarmStatus, STATUS_TOPIC, self.drawing_status_callback,
                                     every_message(LATCHED_QOS))
        self._scan_pubs = [self.create_publisher(LaserScan, robot_topic(i, SCAN_TOPIC), SCAN_QOS)
                           for i in range(len(starts))]
        self._scan_msgs: List[Optional[LaserScan]] = [None] * len(starts)
        self._contacts_pub = self.create_publisher(SimulatorContacts, SIM_CONTACTS_TOPIC,
                                                   LATCHED_QOS)
        self._contacts_said = (-1, -1, -1, -1)
        return self.world

    def drawing_status_callback(self, msg: SwarmStatus) -> None:
        """Write IR-SIM's drawing once a goal has ended."""
        if msg.phase in (SwarmStatus.PHASE_COMPLETE, SwarmStatus.PHASE_FAILED,
                         SwarmStatus.PHASE_IDLE) and self.world is not None:
            self.world.write_drawing()

    def _irsim_log(self, level: str, text: str) -> None:
        self.get_logger().log(text, LEVELS[level])

    def begin_episode(self, resolved: ResolvedScenario) -> None:
        """Build the episode's world in IR-SIM, then put the bases at its starts."""
        try:
            self.world.load(resolved)
        except IrsimError as error:
            # The episode was checked already; a world IR-SIM builds otherwise ends the node.
            self.get_logger().error(f'irsim: {error}')
            raise
        self._contacts_said = (-1, -1, -1, -1)
        self._swarm_scanned = -1
        super().begin_episode(resolved)

    def status_callback(self, msg: SwarmStatus) -> None:
        """With ``scan_when`` swarm, scan every active robot once the swarm rests; then drive."""
        iteration = rested_iteration(msg, self._swarm_scanned) if self.swarm_scans else None
        if iteration is not None:
            self._swarm_scanned = iteration
            number = self.bases.snapshot().number
            for robot in msg.active_robots:
                self._publish_scan(int(robot), number, self.world.scan(int(robot)))
        super().status_callback(msg)

    def _publish(self, tick: Tick, again: bool = False, every: bool = False) -> None:
        """Publish a tick as the stand-in does, then the scans of bases at rest, the contacts."""
        super()._publish(tick, again, every)
        if not again:
            if self.scan_every and tick.number % self.scan_every == 0:
                for robot, twist in enumerate(tick.twists):
                    if twist != STOP:
                        self._publish_scan(robot, tick.number, self.world.scan(robot))
            if tick.number % self.render_every == 0:
                self.world.draw()
        self._publish_rested()
        self._say_contacts(tick, force=again)

    def _advance(self) -> None:
        super()._advance()
        self._publish_rested()

    def _publish_rested(self) -> None:
        for robot, number, scan in self.world.take_scans():
            self._publish_scan(robot, number, scan)

    def _publish_scan(self, robot: int, number: int, scan: dict) -> None:
        self._scan_msgs[robot] = scan_msg(robot, number * self.limits.period_ns, scan,
                                          self._scan_msgs[robot])
        self._scan_pubs[robot].publish(self._scan_msgs[robot])

    def _say_contacts(self, tick: Tick, force: bool = False) -> None:
        # Every tick counted (a run's result waits for the count of its last tick), and
        # again with the half-second republish.
        tally = self.world.tally
        said = (tick.number, tally.ticks, tally.robot_obstacle, tally.robot_robot)
        if said == self._contacts_said and not force:
            return
        self._contacts_said = said
        self._contacts_pub.publish(SimulatorContacts(
            header=Header(stamp=time_msg(tick.number * self.limits.period_ns)),
            simulator=SIMULATOR, ticks=tally.ticks, robot_obstacle=tally.robot_obstacle,
            robot_robot=tally.robot_robot, robots_in_contact=sorted(tally.robots_in_contact)))

    def destroy_node(self):
        """End IR-SIM (which writes the drawing, if any), then the node."""
        if self.world is not None:
            self.world.shutdown()
            self.world = None
        return super().destroy_node()


def scan_msg(robot: int, nanoseconds: int, scan: dict,
             msg: Optional[LaserScan] = None) -> LaserScan:
    """Return IR-SIM's scan (``Lidar2D.get_scan``) as robot ``robot``'s LaserScan."""
    if msg is None:
        msg = LaserScan(header=Header(frame_id=f'{robot_namespace(robot)}/{BASE_FRAME}'))
    msg.header.stamp = time_msg(nanoseconds)
    msg.angle_min, msg.angle_max = float(scan['angle_min']), float(scan['angle_max'])
    msg.angle_increment = float(scan['angle_increment'])
    msg.time_increment, msg.scan_time = float(scan['time_increment']), float(scan['scan_time'])
    msg.range_min, msg.range_max = float(scan['range_min']), float(scan['range_max'])
    # REP 117: a beam that hit nothing reads +inf (IR-SIM: range_max), one that hit inside
    # range_min reads -inf (IR-SIM: range_min).
    top = msg.range_max
    msg.ranges = [float(r) if hit else (math.inf if r >= top else -math.inf)
                  for r, hit in zip(scan['ranges'], scan['valid'])]
    return msg


def main(args=None) -> NoReturn:
    """Run the IR-SIM bridge until shutdown."""
    end_process(run_node(IrsimNode, IRSIM_NODE, args))


if __name__ == '__main__':
    main()
