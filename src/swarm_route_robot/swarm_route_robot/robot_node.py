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
The robot node: one PSO particle of the swarm, in namespace ``robot_<id>``.

It starts knowing no obstacle. It senses through its own ``/robot_<id>/sense``, served by
the world (asynchronously, never blocking a callback), broadcasts its state on
``/swarm/broadcast`` and computes step ``k`` when ``/swarm/status`` says ``k``. That status
is all it hears of the swarm: the coordinator publishes it once it holds (and has checked)
every active robot's iteration ``k - 1`` broadcast, and relays in it the obstacles they
discovered then. The inputs of the step are exactly the headless simulator's, so the route
is too. When it cannot go on it says why on ``/swarm/faults`` and stops. With scans
(``sensing:=scan``, docs/sensing.md) it reads its ``scan`` topic instead of ``sense``.

On a driven base (``base`` unicycle or external, docs/driving.md) a step's result is a
waypoint: the robot drives its base there, by velocity commands on ``cmd_vel`` from the path
follower (``drive_mode`` velocity) or by a ``goal_pose`` (``drive_mode`` goal), reads where the
base got to from ``odom``, and senses and broadcasts from there. Under the stand-in
(unicycle) it answers each tick's odometry in lock-step; an external base is commanded by a
control timer at ``drive.rate_hz``. A serving swarm (the status says ``serving``) runs goal
after goal: the robot holds still while the swarm is IDLE, keeps its map and its random
stream, and when the status names a new goal it aims at that goal's target with
:func:`retarget` (personal best where it stands; from its second goal on, a fresh initial
velocity from its stream).
"""

from dataclasses import replace
from typing import Dict, NoReturn, Optional

import numpy as np
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from std_msgs.msg import Header
from swarm_route_core.drive.follower import Pose
from swarm_route_core.drive.lockstep import settle
from swarm_route_core.method.particle import (initial_state, load_solvers, ParticleState, retarget,
                                              robot_generator, step)
from swarm_route_core.scenario import ResolvedScenario, SCAN, UNICYCLE_BASE
from swarm_route_core.sense.obstacle_map import ObstacleMap
from swarm_route_core.sense.scan_belief import ScanBelief
from swarm_route_core.simulator import method_parameters
from swarm_route_core.world.sensors import IdealHeadings, START_HEADING
from swarm_route_msgs.msg import Fault, RobotState, SwarmStatus
from swarm_route_msgs.srv import Sense
from swarm_route_util.conversions import msg_to_point, point_to_msg, split_obstacles, state_to_msg
from swarm_route_util.drive_messages import time_msg
from swarm_route_util.driven_base import DRIVE_MODES, DrivenBase
from swarm_route_util.episode_service import serve_episode_reset
from swarm_route_util.interfaces import (BROADCAST_QOS, BROADCAST_TOPIC, FAULT_QOS, FAULT_TOPIC,
                                         FRAME_ID, LATCHED_QOS, PRESENCE_TOPIC,
                                         robot_namespace, ROBOT_NODE,
                                         robot_reset_service, robot_sense_service, robot_topic,
                                         SCAN_TOPIC, SENSE_QOS, STALL_S, STATUS_TOPIC)
from swarm_route_util.node_main import run_node
from swarm_route_util.node_parameters import (declare_base, declare_method, declare_robot_count,
                                              declare_scenario_digest)
from swarm_route_util.parameters import declare, require
from swarm_route_util.presence import announce_presence
from swarm_route_util.process_end import end_process

from .scan_reader import declare_scan_settings, relayed, ScanReader

EXIT_FAILED = 1
SENSE_RETRIES = 2           # a lost answer is asked for again this many times
LOSS_STREAM = 2_000_000     # the fault injection's own random stream, apart from the PSO's
PHASE_NAMES = {SwarmStatus.PHASE_WAITING: 'WAITING', SwarmStatus.PHASE_RUNNING: 'RUNNING',
               SwarmStatus.PHASE_COMPLETE: 'COMPLETE', SwarmStatus.PHASE_FAILED: 'FAILED',
               SwarmStatus.PHASE_IDLE: 'IDLE'}


class RobotNode(Node):
    """One robot: senses, listens, steps in lock-step with the swarm, broadcasts."""

    def __init__(self, **kwargs):
        """Declare parameters, set up the initial state, then sense at the start."""
        super().__init__(ROBOT_NODE, **kwargs)
        start, seed, loss = self._declare_parameters()

        self.finished = False
        self.exit_code = 0
        self.failure: Optional[str] = None
        self._rng = robot_generator(seed, self.robot_id)
        self._loss = loss
        self._loss_rng = np.random.default_rng([seed, self.robot_id, LOSS_STREAM])
        self.state: ParticleState = initial_state(self.robot_id, tuple(start), self.params,
                                                  self._rng)
        load_solvers(self.params)
        self.known = ObstacleMap()
        self._goal = 0                                 # the goal the robot last stepped for
        self._aimed = False                            # aimed at that goal's target
        self._goals_run = 0                            # goals it has stepped for
        self._joined = False                           # it has seen its swarm gathered
        self._sent: Dict[int, RobotState] = {}         # iteration -> our own broadcast
        self._status: Optional[SwarmStatus] = None
        self._sense_future = None
        self._sense_started = None
        self._sense_attempts = 0
        # Deadlines are kept on a steady clock: the stand-in's /clock (use_sim_time) stands
        # still between steps.
        self.steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._began = self._status_since = self._watched = self.steady.now()
        # A driven base, the step it drives (the state before and the one stepped to), and
        # the stamp of the odometry the robot's position came from.
        self._base: Optional[DrivenBase] = None
        self._drive = None
        self._position_stamp = 0
        self._scans = self._scan_sensing() if self.sensing == SCAN else None

        self._broadcast_pub = self.create_publisher(RobotState, BROADCAST_TOPIC, BROADCAST_QOS)
        self._fault_pub = self.create_publisher(Fault, FAULT_TOPIC, FAULT_QOS)
        announce_presence(self, self._own(PRESENCE_TOPIC))   # its liveliness: see presence
        self.create_subscription(SwarmStatus, STATUS_TOPIC, self.status_callback, LATCHED_QOS)
        self._sense_service = robot_sense_service(self.robot_id)
        self._sense_client = self.create_client(Sense, self._sense_service,
                                                qos_profile=SENSE_QOS)
        self._timer = self.create_timer(0.1, self.watchdog_callback, clock=self.steady)
        if self.limits is not None:
            self._base = DrivenBase(self, self._own, self.base, self.limits, self.drive_mode,
                                    self.cmd_vel_stamped, self.odom_timeout,
                                    self._finish_drive, self._sensor_failed,
                                    settle=self.settle_at_rest)
        serve_episode_reset(self, robot_reset_service(self.robot_id), self.robot_count,
                            self.begin_episode, self.base, sensing=self.sensing)
        drift = f'{self.params.drift_angle_deg:g} deg' if self.params.drift_enabled else 'off'
        base = '' if self.limits is None else f', base {self.base} ({self.drive_mode})'
        self.get_logger().info(
            f'robot {self.robot_id} ready at ({start[0]:.3f}, {start[1]:.3f}), drift {drift}, '
            f'v_max {self.params.v_max:g}{base}')

    def _declare_parameters(self):
        """Declare and check the parameters; return the start, the seed and the loss share."""
        self.robot_id = declare(self, 'robot_id', 0, "this robot's id [-]", 0)
        start = declare(self, 'start', [1.0, 1.0], 'start position [units]')
        seed = declare(self, 'seed', 1, 'scenario seed; the robot draws from [seed, id] [-]',
                       0)
        self.startup_timeout = declare(
            self, 'startup_timeout_s', 60.0,
            'give up if /robot_<id>/sense is not there, or no run started, by then [s]', 0.1)
        self.sense_timeout = declare(self, 'sense_timeout_s', 1.0, 'ask /robot_<id>/sense again '
                                     'after this, twice; before the start, on [s]', 0.01)
        self.coordinator_timeout = declare(
            self, 'coordinator_timeout_s', 15.0,
            'give up when a running swarm hears no new status for this long [s]', 0.1)
        loss = declare(self, 'fault_broadcast_loss', 0.0,
                       'fault injection for tests: share of own broadcasts not sent [-]',
                       0.0, 1.0)
        self.params = declare_method(self)
        self.predict_motion = declare(
            self, 'predict_motion', False,
            'safe: take moving obstacles where their last sighting says they will be at the '
            "step's end, not where they were seen [-]")
        self.robot_count = declare_robot_count(self)
        self.scenario_digest = declare_scenario_digest(self)
        self.base, self.limits = declare_base(self, self.params.v_max)
        self.drive_mode = declare(self, 'drive_mode', 'velocity',
                                  'driven base: velocity (cmd_vel from the path follower) or '
                                  'goal (goal_pose; the base drives itself) [-]')
        self.cmd_vel_stamped = declare(self, 'cmd_vel_stamped', True,
                                       'cmd_vel as geometry_msgs/TwistStamped (false: plain '
                                       'Twist) [-]')
        self.odom_timeout = declare(
            self, 'odom_timeout_s', 5.0,
            'give up when a driven step hears no odometry for this long [s]', 0.01)
        self.settle_at_rest = declare(
            self, 'settle_at_rest', self.base != UNICYCLE_BASE,
            'a velocity-driven step ends where odometry says the base stands still after the '
            'stop (default: on but for the lock-step stand-in, whose bases stop at once) [-]')
        self.scan = declare_scan_settings(self, self.robot_id)
        self.sensing = self.scan.sensing
        require(self.drive_mode in DRIVE_MODES, 'drive_mode',
                f'must be one of {", ".join(DRIVE_MODES)}', self.drive_mode)
        require(len(start) == 2 and self.params.world.contains(tuple(start)), 'start',
                'must be [x, y] inside the world', list(start))
        require(self.robot_id < self.robot_count, 'robot_id',
                f'must be below robot_count {self.robot_count}', self.robot_id)
        namespace = self.get_namespace()
        require(namespace in ('/', '/' + robot_namespace(self.robot_id)), 'robot_id',
                f'does not match the namespace {namespace}; start robot {self.robot_id} '
                f'with -r __ns:=/{robot_namespace(self.robot_id)}', self.robot_id)
        return start, seed, loss

    def _scan_sensing(self) -> ScanReader:
        """Read the scan topic; perceive against a belief of the robot's own (scan_belief)."""
        self._forget_scans()
        return ScanReader(self, SCAN_TOPIC, self.scan, self._sensor_failed, self._try_step)

    def _forget_scans(self):
        """Believe nothing yet; the ideal base faces its start heading."""
        radius = self.scan.peer_radius
        self.belief = ScanBelief(self.robot_id, self.scan.noise_sigma, radius if radius >= 0
                                 else self.get_parameter('robot_radius').value,
                                 self.scan.tracking(self.params))
        self._headings = IdealHeadings()
        self._pose = (*self.state.position, START_HEADING)
        self._made = []              # estimates of the last scan, for the next broadcast
        self._perceived = -1         # the iteration whose scan was perceived last
        self._scan_wait = None       # since when a step waits for its scan

    def _own(self, name: str) -> str:
        # Relative to the node's namespace (remappable); robot_<id>'s when started bare.
        return name if self.get_namespace() != '/' else robot_topic(self.robot_id, name)

    # ------------------------------------------------------------ sensing

    def _seconds_since(self, time) -> float:
        return (self.steady.now() - time).nanoseconds * 1e-9

    def watchdog_callback(self):
        """Sense at the start once the world is there; enforce every deadline."""
        if self.finished:
            return
        now = self.steady.now()
        stalled, self._watched = now - self._watched, now
        if stalled.nanoseconds * 1e-9 > STALL_S:
            # This process did not run (so neither did a coordinator in it): the time it
            # could not watch is held against nobody, and what queued meanwhile comes first.
            self._status_since += stalled
            return
        status = self._status
        if (status is not None and status.phase == SwarmStatus.PHASE_RUNNING
                and self._seconds_since(self._status_since) > self.coordinator_timeout):
            self._fail(f'no new status from the coordinator for {self.coordinator_timeout:g} s '
                       f'(last: iteration {status.iteration})')
            return
        if (not self._joined and (status is None or status.phase == SwarmStatus.PHASE_WAITING)
                and self._seconds_since(self._began) > self.startup_timeout):
            self._fail(f'refused: no swarm to join, the coordinator did not start a run within '
                       f'{self.startup_timeout:g} s '
                       f'({"no status" if status is None else "still WAITING"})')
            return
        if self._sense_future is not None:
            if self._seconds_since(self._sense_started) > self.sense_timeout:
                self._sense_client.remove_pending_request(self._sense_future)
                self._sense_future = None
                if self._sense_attempts > SENSE_RETRIES and (
                        self._joined or self._seconds_since(self._began) > self.startup_timeout):
                    self._fail(f'sensing failed: {self._sense_service} did not answer '
                               f'{self._sense_attempts} requests within {self.sense_timeout:g} '
                               f's each at iteration {self.state.iteration}')
                    return
                self.get_logger().warning(
                    f'{self._sense_service} did not answer within {self.sense_timeout:g} s at '
                    f'iteration {self.state.iteration}; asking again')
                self._sense(retry=True)
            return
        if (self._scans is not None and self._scan_wait is not None
                and self._seconds_since(self._scan_wait) > self.scan.timeout):
            self._fail(self._scans.stale(self._position_stamp, self.scan.timeout,
                                         self.state.iteration))
            return
        stale = self._base and self._base.stale(self.state.iteration)
        if stale:
            self._fail(stale)
            return
        if self.state.iteration == 0 and 0 not in self._sent:
            if self._base is not None:
                stamp = self._base.at_start(self.state.position, self._seconds_since(
                    self._began), self.startup_timeout)
                if stamp is None:
                    return
                self._position_stamp = stamp
                if self._scans is not None:
                    pose = self._base.odom[0]
                    self._pose = (pose.x, pose.y, pose.heading)
            if self._scans is not None or self._sense_client.service_is_ready():
                self._sense()
            elif self._seconds_since(self._began) > self.startup_timeout:
                self._fail(f'{self._sense_service} not available after '
                           f'{self.startup_timeout:g} s')

    def _sensor_failed(self, reason: str):
        if not self.finished:   # odometry and scans keep coming after the end
            self._fail(reason)

    def _finish_drive(self, pose: Pose, stamp: int):
        """End the driven step where the base got to: the robot is there; sense."""
        before, stepped = self._drive
        self.state = settle(before, stepped, (pose.x, pose.y), self.params.target,
                            self.params.world)
        self._drive = None
        self._position_stamp = stamp
        if self._scans is not None:
            self._pose = (pose.x, pose.y, pose.heading)
        self._sense()

    def _sense(self, retry: bool = False):
        if self._scans is not None:
            self._rest()
            return
        # The world's answer depends only on the position, so asking again is harmless.
        self._sense_attempts = self._sense_attempts + 1 if retry else 1
        position = self.state.position
        request = Sense.Request(robot_id=self.robot_id, iteration=self.state.iteration,
                                position=point_to_msg(position))
        self._sense_started = self.steady.now()
        self._sense_future = self._sense_client.call_async(request)
        self._sense_future.add_done_callback(self.sensed_callback)

    def sensed_callback(self, future):
        """Learn what the world reported here and broadcast this iteration's state."""
        if future is not self._sense_future or self.finished:
            return
        self._sense_future = None
        response = future.result()
        if response is None or response.error_code != Sense.Response.ERROR_NONE:
            reason = 'no response' if response is None else response.error_msg
            self._fail(f'sensing failed at iteration {self.state.iteration}: {reason}')
            return
        self._broadcast(*self.known.learn(
            *split_obstacles(response.obstacles, self.state.iteration)))

    def _rest(self):
        """Come to rest where the step took the robot and broadcast; its scan comes later."""
        if self.limits is None:
            robot = self.robot_id
            self._pose = self._headings.poses({robot: self.state.position})[robot]
            self._position_stamp = self.get_clock().now().nanoseconds
        made, self._made = self._made, []
        self._broadcast(made, self.belief.made_sightings)   # those of the same scan

    def _broadcast(self, discovered, seen):
        """Broadcast this iteration's state with what it ``discovered``, then step if it may."""
        # A driven base's state is stamped with the odometry its position came from.
        stamp = (self.get_clock().now().to_msg() if self.limits is None and self._scans is None
                 else time_msg(self._position_stamp))
        header = Header(stamp=stamp, frame_id=FRAME_ID)
        msg = state_to_msg(self.state, header, discovered,
                           self.state.fitness <= self.params.arrival_radius, seen)
        self._sent[self.state.iteration] = msg
        if self._loss and self._loss_rng.random() < self._loss:
            self.get_logger().warning(f'fault injection: broadcast of iteration '
                                      f'{self.state.iteration} not sent')
        else:
            self._broadcast_pub.publish(msg)
        self._try_step()

    def begin_episode(self, resolved: ResolvedScenario):
        """Start ``resolved`` afresh: at its start, no map, fresh streams, then sense."""
        s = resolved.scenario
        self.params, self.predict_motion = method_parameters(s), s.predict_motion
        self.scenario_digest = resolved.digest()
        self._rng = robot_generator(s.seed, self.robot_id)
        self._loss_rng = np.random.default_rng([s.seed, self.robot_id, LOSS_STREAM])
        self.state = initial_state(self.robot_id, resolved.starts[self.robot_id], self.params,
                                   self._rng)
        load_solvers(self.params)
        self.known = ObstacleMap()
        self._goal, self._aimed, self._goals_run = 0, False, 0
        if self._scans is not None:
            self._forget_scans()
        self._sent, self._status = {}, None
        if self._sense_future is not None:
            self._sense_client.remove_pending_request(self._sense_future)
            self._sense_future = None
        self.get_logger().info(f'robot {self.robot_id}: new episode {self.scenario_digest} at '
                               f'({self.state.position[0]:.3f}, {self.state.position[1]:.3f})')
        if self._base is None:
            self._sense()
            return
        # A driven robot senses once odometry puts its base at the new start (the watchdog
        # waits for it): its position is stamped with that odometry's tick.
        self._drive = None
        self._began = self.steady.now()
        self._base.begin_episode(self.state.position, self._position_stamp)
        self.watchdog_callback()

    # ------------------------------------------------------------ the swarm

    def status_callback(self, msg: SwarmStatus):
        """Follow the coordinator: step when it says so, stop when the run is over."""
        if self.finished:
            return
        if (self._status is None or msg.iteration != self._status.iteration
                or msg.phase != self._status.phase):
            self._status_since = self.steady.now()
        self._status = msg
        if (self.scenario_digest and msg.scenario_digest
                and msg.scenario_digest != self.scenario_digest):
            self._fail(f'refused: scenario digest {self.scenario_digest} differs from the '
                       f"coordinator's {msg.scenario_digest} (another scenario file, seed, "
                       'robot count, method option or --profile)')
            return
        # In lock-step a member is never more than one step behind the status (a latched
        # status seen late may skip WAITING, but not a step): one that is came too late.
        behind = msg.iteration > self.state.iteration + (
            1 if msg.phase == SwarmStatus.PHASE_RUNNING else 0)
        if behind:
            what = ('refused: the swarm was already past its start' if self.state.iteration == 0
                    else 'fell behind the swarm')
            self._fail(f'{what} ({PHASE_NAMES[msg.phase]} at iteration {msg.iteration}, '
                       f'robot {self.robot_id} at {self.state.iteration})')
            return
        if msg.phase != SwarmStatus.PHASE_RUNNING or msg.goal != self._goal:
            # Between goals (or under a coordinator that took the swarm over): the next
            # step aims at its goal's target afresh.
            self._aimed = False
        if msg.phase in (SwarmStatus.PHASE_IDLE, SwarmStatus.PHASE_RUNNING):
            self._joined = True
        if msg.phase in (SwarmStatus.PHASE_COMPLETE, SwarmStatus.PHASE_FAILED):
            what = 'goal' if msg.serving else 'run'
            self.get_logger().info(
                f'{what} {PHASE_NAMES[msg.phase]} at iteration {msg.iteration}: {msg.reason}')
            self.finished = not msg.serving
            return
        if msg.phase == SwarmStatus.PHASE_RUNNING and self.robot_id not in msg.active_robots:
            self._fail(f'dropped from the swarm at iteration {msg.iteration}: {msg.reason}')
            return
        # What the swarm discovered at iteration - 1; known ids (our own finds) are skipped.
        if msg.discovered_obstacles:
            found = split_obstacles(msg.discovered_obstacles, msg.iteration - 1)
            if self._scans is None:
                self.known.learn(*found)
            else:
                self.belief.hear(found[0], relayed(found[1]))   # the peers' estimates
        self._try_step()

    def _try_step(self):
        status = self._status
        if (self.finished or status is None or status.phase != SwarmStatus.PHASE_RUNNING
                or status.iteration != self.state.iteration + 1
                or self.state.iteration not in self._sent or self._sense_future is not None
                or self._drive is not None):
            return
        # The others' positions at iteration - 1, in id order, as the simulator has them.
        others = [(x, y) for robot, x, y in zip(status.active_robots, status.positions_x,
                                                status.positions_y) if robot != self.robot_id]
        if self._scans is not None and not self._perceive(others):
            return   # its scan comes
        peers = others if self.params.robot_radius > 0 else ()
        if not self._aimed:
            # A new goal: aim at its target; from the second on, with a fresh velocity.
            self.params = replace(self.params, target=msg_to_point(status.target))
            self.state = retarget(self.state, self.params.target, self.params,
                                  self._rng if self._goals_run else None)
            self._goal, self._aimed = status.goal, True
            self._goals_run += 1
        world = self.params.world
        shared, sightings = None, self.known.motions(self.predict_motion)   # none with scans
        if self._scans is None:
            obstacles = self.known.believed(status.iteration, world, self.predict_motion)
            ahead = self.known.ahead(status.iteration, world, self.predict_motion)
        else:
            obstacles, ahead, shared, sightings = self.belief.planning(status.iteration)
        before = self.state
        self.state, _ = step(self.state, msg_to_point(status.global_best), obstacles,
                             self.params, self._rng, peers=peers, ahead=ahead, shared=shared,
                             sightings=sightings)
        if self._base is None:
            self._sense()
        else:
            self._drive = (before, self.state)
            self._base.drive(self.state.position)

    def _perceive(self, peers) -> bool:
        """Perceive the scan taken where the robot rests, once; False while it has not come."""
        if self._perceived == self.state.iteration:
            return True
        scan = self._scans.take(self._position_stamp)
        if scan is None:
            if self._scan_wait is None:
                self._scan_wait = self.steady.now()
            return False
        self._scan_wait = None
        self._made = self.belief.perceive(scan, self._scans.laser_pose(self._pose), peers,
                                          self.state.iteration)
        self._perceived = self.state.iteration
        return True

    def _fail(self, reason: str):
        self.get_logger().error(f'robot {self.robot_id}: {reason}')
        self._fault_pub.publish(Fault(
            header=Header(stamp=self.get_clock().now().to_msg(), frame_id=FRAME_ID),
            robot_id=self.robot_id, iteration=self.state.iteration, reason=reason))
        self.failure = reason
        self.finished = True
        self.exit_code = EXIT_FAILED
        self.must_reach = [self._fault_pub]   # the coordinator's reader: see node_main.flush
        if self._base is not None:
            self._base.stop()


def main(args=None) -> NoReturn:
    """Run one robot until the swarm's run is over."""
    end_process(run_node(RobotNode, ROBOT_NODE, args))


if __name__ == '__main__':
    main()
