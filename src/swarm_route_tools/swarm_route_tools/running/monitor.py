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
The run monitor node: listens to the swarm and rebuilds the run from its messages.

It reads only ``/swarm/broadcast`` and ``/swarm/status`` (and, for driven bases, every
robot's ``odom``), exactly what ``ros2 topic echo`` or a bag would show, and turns them into
the same :class:`RunRecord` as the headless simulator; the bookkeeping is :class:`RunLog`'s,
which ``inspect`` uses on a bag.

What it missed (a gap in a robot's sequence, or the last states not in at the outcome) it
asks the coordinator for, on ``/swarm/history``: the coordinator accepted every broadcast of
the run and keeps them. What neither came nor could be recovered leaves the record not
complete, with the robots and iterations it lacks in the reason (:meth:`RunLog.record`).
"""

import time
from typing import Callable, Optional, Sequence, Tuple

from nav_msgs.msg import Odometry
from rclpy.node import Node
from swarm_route_core.judge.broadcast_check import BroadcastCheck
from swarm_route_msgs.msg import RobotState, SimulatorContacts, SwarmStatus
from swarm_route_msgs.srv import History
from swarm_route_util.drive_messages import odometry_pose, stamp_ns
from swarm_route_util.interfaces import (BROADCAST_QOS, BROADCAST_TOPIC, every_message,
                                         HISTORY_SERVICE, keep_all, LATCHED_QOS, ODOM_TOPIC,
                                         robot_topic, SIM_CONTACTS_TOPIC, STAND_IN_ODOM_QOS,
                                         STATUS_TOPIC)

from .run_log import RunLog

MATCH_POLL_S = 0.02   # how often an observer checks its broadcast matches [s]


def when_matched(node: Node, subscription, publishers: int, then: Callable[[], None],
                 also: Sequence[Tuple[object, int]] = ()) -> None:
    """
    Call ``then()`` once ``subscription`` has matched ``publishers`` publishers.

    ``also`` lists further ``(subscription, publishers)`` pairs that must have matched too.

    An observer that the coordinator waits for (it counts ``/swarm/status`` subscribers)
    subscribes to the status only after its broadcast subscription has matched every robot:
    so the coordinator's wait also covers that matching. Otherwise a short run can end, and
    its robots exit, before a slowly discovered robot's broadcasts ever reach the observer.
    """
    wanted = [(subscription, publishers), *also]

    def check_callback():
        if all(sub.get_publisher_count() >= count for sub, count in wanted):
            node.destroy_timer(timer)
            then()
    timer = node.create_timer(MATCH_POLL_S, check_callback)


def ask_history(client, pairs: Sequence[Tuple[int, int]],
                take: Callable[[RobotState], None]) -> None:
    """
    Ask the coordinator's history (``client``) for ``(robot, iteration)`` ``pairs``.

    Each state it answers with goes to ``take``, in robot then iteration order; an answer
    with an error (or none) is dropped.
    """
    def answered(future) -> None:
        response = future.result()
        if response is None or response.error_code != History.Response.ERROR_NONE:
            return
        for msg in sorted(response.states, key=lambda m: (m.robot_id, m.iteration)):
            take(msg)
    client.call_async(History.Request(robot_ids=[robot for robot, _ in pairs],
                                      iterations=[k for _, k in pairs])
                      ).add_done_callback(answered)


class RunMonitor(RunLog, Node):
    """Gathers every robot's route and the coordinator's statuses as they arrive."""

    def __init__(self, robot_count: int, gate: bool = False,
                 check: Optional[BroadcastCheck] = None, period_ns: int = 0,
                 simulator: bool = False, **kwargs):
        """
        Subscribe to the swarm's broadcast and status.

        With ``gate``, the status subscription waits until every robot's broadcast writer
        has matched (see :func:`when_matched`); with ``check``, only credible broadcasts
        enter the record. With a tick ``period_ns`` [ns] (driven bases), every robot's
        odometry is sampled too, and the gate waits for its writer as well. With
        ``simulator`` (the IR-SIM bridge), its own contact counts are kept, and the gate
        waits for their writer too.
        """
        Node.__init__(self, 'run_monitor', **kwargs)
        RunLog.__init__(self, robot_count, check, period_ns, simulator and bool(period_ns))
        # Every robot's broadcasts share one reader: a depth of BROADCAST_DEPTH held fewer
        # than 100 iterations of 12 robots, and a monitor starved of CPU on a loaded host lost
        # the oldest (a route cut short mid-run). KEEP_ALL keeps them until taken; history is
        # not matched between writer and reader, so the robots' profile stays as it is.
        broadcasts = self.create_subscription(RobotState, BROADCAST_TOPIC,
                                              self.broadcast_callback, keep_all(BROADCAST_QOS))
        self._history = self.create_client(History, HISTORY_SERVICE)
        self._asked = set()            # (robot, iteration) pairs asked for
        self._asked_at_end = False

        odometry = [] if not period_ns else [
            (self.create_subscription(
                Odometry, robot_topic(robot, ODOM_TOPIC),
                lambda msg, robot=robot: self.odom_callback(robot, msg, period_ns),
                keep_all(STAND_IN_ODOM_QOS)), 1) for robot in range(robot_count)]

        if simulator:
            odometry.append((self.create_subscription(
                SimulatorContacts, SIM_CONTACTS_TOPIC, self.contacts_callback,
                every_message(LATCHED_QOS)), 1))

        def subscribe_status():
            self.create_subscription(SwarmStatus, STATUS_TOPIC, self.status_callback,
                                     every_message(LATCHED_QOS))
        if gate:
            when_matched(self, broadcasts, robot_count, subscribe_status, odometry)
        else:
            subscribe_status()

    def restart(self, check: Optional[BroadcastCheck] = None) -> None:
        """Forget everything gathered and asked for: a new episode (see RunLog.restart)."""
        RunLog.restart(self, check)
        self._asked = set()
        self._asked_at_end = False

    def broadcast_callback(self, msg: RobotState):
        """Record a robot's position at an iteration; ask for what it came after."""
        self.add_broadcast(msg)
        robot = int(msg.robot_id)
        if robot < self.robot_count and self.held[robot]:
            self.recover()

    def status_callback(self, msg: SwarmStatus):
        """Record the lock-step's progress, the robots it dropped and the outcome."""
        self.add_status(msg, time.monotonic())
        if self.final is not None and not self._asked_at_end:
            # Asked even for nothing: the coordinator serves its history until a reader
            # has asked after the outcome (or for a while), then exits.
            self._asked_at_end = True
            self.recover(also_asked=True)

    def recover(self, also_asked: bool = False) -> None:
        """Ask the coordinator's history for every (robot, iteration) the record lacks."""
        pairs = [(robot, k) for robot, lacking in self.missing().items() for k in lacking
                 if also_asked or (robot, k) not in self._asked]
        if not pairs and not also_asked:
            return
        self._asked.update(pairs)
        ask_history(self._history, pairs, self.take_recovered)

    def take_recovered(self, msg: RobotState) -> None:
        """Take a recovered state the record still lacks."""
        robot = int(msg.robot_id)
        if robot < self.robot_count and int(msg.iteration) not in self.positions[robot]:
            self.add_broadcast(msg, recovered=True)

    def contacts_callback(self, msg: SimulatorContacts):
        """Keep the simulator's latest count of its own contacts (it only grows)."""
        self.simulator_tick = stamp_ns(msg.header.stamp) // self.period_ns
        self.simulator_contacts = {
            'simulator': msg.simulator, 'ticks': int(msg.ticks),
            'robot_obstacle': int(msg.robot_obstacle), 'robot_robot': int(msg.robot_robot),
            'robots_in_contact': [int(r) for r in msg.robots_in_contact]}

    def odom_callback(self, robot: int, msg: Odometry, period_ns: int):
        """Record where a driven base is at a tick of the stand-in's clock."""
        pose, stamp, _ = odometry_pose(msg)
        self.add_sample(robot, stamp // period_ns, pose)


PHASE_NAMES = {SwarmStatus.PHASE_WAITING: 'WAITING', SwarmStatus.PHASE_RUNNING: 'RUNNING',
               SwarmStatus.PHASE_COMPLETE: 'COMPLETE', SwarmStatus.PHASE_FAILED: 'FAILED',
               SwarmStatus.PHASE_IDLE: 'IDLE'}


class StatusWatcher(Node):
    """Tells ``say`` one line whenever the swarm's phase or goal changes (``serve``)."""

    def __init__(self, say: Callable[[str], None], **kwargs):
        """Subscribe to the status; ``failed`` is set if the swarm never gathers."""
        super().__init__('status_watcher', **kwargs)
        self._say = say
        self._last: Optional[Tuple[int, int]] = None
        self.phase: Optional[int] = None
        self.failed: Optional[str] = None
        self.create_subscription(SwarmStatus, STATUS_TOPIC, self.status_callback,
                                 every_message(LATCHED_QOS))

    def status_callback(self, msg: SwarmStatus):
        """Say what changed: IDLE, a goal running, a goal's outcome."""
        phase, goal = int(msg.phase), int(msg.goal)
        self.phase = phase
        if (phase, goal) == self._last:
            return
        self._last = (phase, goal)
        name = PHASE_NAMES.get(phase, f'phase {phase}')
        if phase == SwarmStatus.PHASE_RUNNING:
            self._say(f'goal {goal} to ({msg.target.x:g}, {msg.target.y:g}): RUNNING from '
                      f'iteration {msg.iteration}')
        else:
            self._say(f'{name} at iteration {msg.iteration}'
                      + (f': {msg.reason}' if msg.reason else ''))
        if phase == SwarmStatus.PHASE_FAILED and goal == 0:
            self.failed = msg.reason
