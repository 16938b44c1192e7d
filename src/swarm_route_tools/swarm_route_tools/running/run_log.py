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
A run rebuilt from its messages: every robot's route and the coordinator's statuses.

Standard library only, and duck-typed: it reads the fields of ``RobotState`` and
``SwarmStatus`` by name, so the live monitor (rclpy messages) and ``inspect`` (messages
decoded from a bag by rosbags, without our generated classes) share this one bookkeeping and
therefore produce the same :class:`RunRecord`.
"""

from typing import Any, Dict, List, Optional, Tuple

# The launcher, replay and tests import broadcast_check_for from here (it moved to the core).
from swarm_route_core.drive.follower import NANOSECONDS, Pose
from swarm_route_core.episode import broadcast_check_for  # noqa: F401
from swarm_route_core.judge.broadcast_check import (BroadcastCheck, claim_of, OUT_OF_SEQUENCE,
                                                    RefusalTally, REPEAT)
from swarm_route_core.result import DriveTrace, RunRecord
from swarm_route_core.scenario import ResolvedScenario, SCAN, UNICYCLE_BASE
from swarm_route_core.sense.perception import uncovered
from swarm_route_core.world.geometry import Point, Rectangle
from swarm_route_core.world.sensors import START_HEADING
from swarm_route_util.conversions import split_obstacles


# SwarmStatus.PHASE_* (swarm_route_msgs/msg/SwarmStatus.msg); a test checks they agree.
PHASE_WAITING, PHASE_RUNNING, PHASE_COMPLETE, PHASE_FAILED = 0, 1, 2, 3
PHASE_IDLE = 4
FINAL_PHASES = (PHASE_COMPLETE, PHASE_FAILED)


def spans(iterations: List[int]) -> str:
    """Return sorted ``iterations`` as spans: ``[3, 4, 5, 9]`` -> ``3-5, 9``."""
    parts, values = [], sorted(iterations)
    start = previous = None
    for value in values + [None]:
        if previous is not None and value == previous + 1:
            previous = value
            continue
        if start is not None:
            parts.append(str(start) if start == previous else f'{start}-{previous}')
        start = previous = value
    return ', '.join(parts)


class RunLog:
    """Gathers routes from broadcasts and the lock-step's progress from statuses."""

    def __init__(self, robot_count: int, check: Optional[BroadcastCheck] = None,
                 period_ns: int = 0, expect_simulator: bool = False):
        """
        Expect robots ``0 .. robot_count - 1``; broadcasts of other ids are ignored.

        With ``check``, only credible broadcasts count (see :func:`broadcast_check_for`):
        anyone on the domain can publish one, and a forgery must not enter the record.
        """
        self.robot_count = robot_count
        self.check = check
        self.period_ns = period_ns   # the stand-in's tick [ns]; 0: no driven bases sampled
        self.refused = RefusalTally()
        self.positions: Dict[int, Dict[int, Point]] = {r: {} for r in range(robot_count)}
        self.avoidance: Dict[int, Dict[int, int]] = {r: {} for r in range(robot_count)}
        self.broadcasts: Dict[Tuple[int, int], int] = {}   # (robot, iteration) -> count
        self.statuses: List[Tuple[int, int]] = []          # (iteration, phase) as received
        self.lost: Dict[int, Tuple[int, str]] = {}
        self.final = None                                  # the COMPLETE or FAILED status
        self.running_since: Optional[float] = None         # [s], the caller's clock
        self.gathered_since: Optional[float] = None        # [s], the first RUNNING or IDLE
        self.final_since: Optional[float] = None           # [s], the caller's clock
        self._active: Optional[List[int]] = None
        self._iteration = 0
        self.gathered = False                              # a RUNNING or IDLE status came
        # Broadcasts that came after a gap in their robot's sequence (the check refuses them
        # until the gap is filled): robot -> iteration -> message.
        self.held: Dict[int, Dict[int, object]] = {r: {} for r in range(robot_count)}
        self.recovered = 0                                 # states filled in from history
        # Driven bases: every robot's pose by tick, from its odometry, and the tick each
        # iteration's positions were taken at (the newest of its broadcasts' stamps).
        self.samples: Dict[int, Dict[int, Pose]] = {r: {} for r in range(robot_count)}
        self._stamps: Dict[Tuple[int, int], int] = {}     # (robot, iteration) -> stamp [ns]
        # A simulator bridge's own contacts: its latest count (RunRecord.simulator_contacts)
        # and the tick it counted to; with expect_simulator, a run is finished only once the
        # count has reached the last position's tick.
        self.expect_simulator = expect_simulator
        self.simulator_contacts: Optional[Dict[str, Any]] = None
        self.simulator_tick = -1
        # Every static obstacle a broadcast reported (with scans: the robots' estimates).
        self.discovered: Dict[int, Rectangle] = {}

    def restart(self, check: Optional[BroadcastCheck] = None) -> None:
        """Forget everything gathered: a new episode of the same swarm, judged by ``check``."""
        RunLog.__init__(self, self.robot_count, check, self.period_ns, self.expect_simulator)

    def add_broadcast(self, msg, recovered: bool = False) -> None:
        """
        Record a robot's position (and how its step avoided obstacles) at an iteration.

        A broadcast that comes after a gap in its robot's sequence is held until the gap is
        filled (by broadcasts heard late, or ``recovered`` ones from the coordinator's
        history, :meth:`missing` says which), then taken in order; one beyond the newest
        status's iteration plus one is refused as out of sequence.
        """
        while msg is not None:
            robot, iteration = int(msg.robot_id), int(msg.iteration)
            if self.check is not None:
                reason, _ = self.check.check(claim_of(msg))
                # Held only within the swarm's reach: a robot broadcasts iteration k once it
                # has seen status k, so a claim beyond the newest status heard plus one is
                # no late broadcast but a forged one (held, it would make the record owe
                # iterations no robot ever ran; what it hides is in the history anyway).
                if (reason == OUT_OF_SEQUENCE and 0 <= robot < self.robot_count
                        and iteration <= self._iteration + 1):
                    self.held[robot][iteration] = msg
                    return
                if reason is not None:
                    if reason != REPEAT:
                        self.refused.count(robot, reason)
                    return
            if not 0 <= robot < self.robot_count:
                return
            self.recovered += recovered
            self._take(robot, iteration, msg)
            msg, recovered = self.held[robot].pop(iteration + 1, None), False

    def _take(self, robot: int, iteration: int, msg) -> None:
        key = (robot, iteration)
        self.broadcasts[key] = self.broadcasts.get(key, 0) + 1
        self.positions[robot][iteration] = (float(msg.position.x), float(msg.position.y))
        stamp = msg.header.stamp
        self._stamps[(robot, iteration)] = int(stamp.sec) * NANOSECONDS + int(stamp.nanosec)
        if iteration > 0:
            self.avoidance[robot][iteration] = int(msg.avoidance)
        if msg.discovered_obstacles:
            for rect in split_obstacles(msg.discovered_obstacles, iteration)[0]:
                self.discovered.setdefault(rect.id, rect)

    def add_sample(self, robot: int, tick: int, pose: Pose) -> None:
        """Record robot ``robot``'s base at ``tick`` of the stand-in's clock (its odometry)."""
        if 0 <= robot < self.robot_count:
            self.samples[robot][tick] = pose

    def drive_trace(self, resolved: ResolvedScenario, routes: List[List[Point]]) -> DriveTrace:
        """
        Return the driven bases' samples as the headless simulator traces them.

        Tick 0 is every base at its start: the tick of the iteration-0 broadcasts (0 for a
        swarm's first run; an episode's begins where the stand-in's reset put the clock).
        Iteration ``k``'s step holds the ticks after iteration ``k - 1``'s positions were
        taken, up to its own (the stamps of its broadcasts: a driven robot stamps its state
        with the odometry it was taken from).
        """
        period = resolved.scenario.drive_limits.period_ns
        last = max((len(route) for route in routes), default=1) - 1
        newest: Dict[int, int] = {}   # iteration -> the newest tick of its broadcasts
        for (_, k), stamp in self._stamps.items():
            newest[k] = max(newest.get(k, 0), stamp // period)
        first = newest.get(0, 0)
        ends = [0]
        for iteration in range(1, last + 1):
            ends.append(max(ends[-1], newest.get(iteration, first) - first))
        iterations = [0]
        for iteration in range(1, last + 1):
            iterations += [iteration] * (ends[iteration] - ends[iteration - 1])
        poses = []
        for robot, start in enumerate(resolved.starts):
            samples = self.samples[robot]
            pose = samples.get(first, Pose(start[0], start[1], START_HEADING))
            track = [pose]
            end = ends[len(routes[robot]) - 1] if routes[robot] else 0
            for tick in range(1, end + 1):
                pose = samples.get(first + tick, pose)
                track.append(pose)
            poses.append(track)
        return DriveTrace(period, iterations, poses)

    def add_status(self, msg, now: float) -> None:
        """Record the lock-step's progress at time ``now`` [s], dropped robots, the outcome."""
        iteration, phase = int(msg.iteration), int(msg.phase)
        active = [int(r) for r in msg.active_robots]
        self.statuses.append((iteration, phase))
        self.gathered = self.gathered or phase in (PHASE_RUNNING, PHASE_IDLE)
        if self.gathered and self.gathered_since is None:
            self.gathered_since = now
        if phase == PHASE_RUNNING and self.running_since is None:
            self.running_since = now
        if self._active is not None:
            for robot in self._active:
                if robot not in active and robot not in self.lost:
                    self.lost[robot] = (self._iteration, str(msg.reason))
        self._active = active
        self._iteration = iteration
        if phase in FINAL_PHASES and self.final is None:
            self.final = msg
            self.final_since = now

    @property
    def final_active_robots(self) -> List[int]:
        """Return the robots still active in the outcome (empty before it)."""
        return [] if self.final is None else [int(r) for r in self.final.active_robots]

    @property
    def finished(self) -> bool:
        """Return True once the outcome and every active robot's last state are in."""
        if self.final is None:
            return False
        last = int(self.final.iteration)
        robots = [r for r in self.final_active_robots if r < self.robot_count]
        if not all(last in self.positions[r] for r in robots) or self.missing():
            return False
        # Driven: the odometry a robot's last position came from is in too (it comes from
        # the stand-in, the broadcast from the robot: either may arrive first).
        if not self.period_ns:
            return True
        ticks = [self._stamps[(r, last)] // self.period_ns for r in robots]
        if not all(tick in self.samples[r] for r, tick in zip(robots, ticks)):
            return False
        return not self.expect_simulator or self.simulator_tick >= max(ticks, default=0)

    def _owed(self, robot: int) -> int:
        """Return the last iteration robot ``robot``'s route must reach (-1: none yet)."""
        heard = list(self.positions[robot]) + list(self.held[robot])
        # Anything heard of a robot means it held every iteration before it.
        owed = max(heard, default=0) - 1
        if self.final is not None and self.gathered:
            if robot in self.final_active_robots:
                owed = max(owed, int(self.final.iteration))
            elif robot in self.lost:
                # Dropped while iteration k ran: it had broadcast up to k - 1.
                owed = max(owed, self.lost[robot][0] - 1)
        return owed

    def missing(self) -> Dict[int, List[int]]:
        """
        Return every robot's iterations the record lacks: robot -> sorted iterations.

        Before the outcome, the gaps below what was heard of each robot; from the outcome
        on, also what its route must reach: the final iteration for a robot active at the
        end, the iteration before its drop for one dropped.
        """
        gaps = {}
        for robot in range(self.robot_count):
            lacking = [k for k in range(self._owed(robot) + 1) if k not in self.positions[robot]]
            if lacking:
                gaps[robot] = lacking
        return gaps

    def gap_reason(self) -> Optional[str]:
        """Return why the record is not whole, naming robots and iterations (None: whole)."""
        parts = [f'robot {robot} lacks iterations {spans(lacking)}'
                 for robot, lacking in self.missing().items()]
        return '; '.join(parts) or None

    def record(self, resolved: ResolvedScenario, wall_time_s: float) -> RunRecord:
        """Return the run as the headless simulator would have recorded it."""
        routes, avoidance = [], []
        for robot in range(self.robot_count):
            positions = self.positions[robot]
            last = 0
            while last + 1 in positions:
                last += 1
            routes.append([positions[k] for k in range(last + 1)] if 0 in positions else [])
            avoidance.append([self.avoidance[robot][k] for k in range(1, last + 1)])
        final = self.final
        complete = final is not None and int(final.phase) == PHASE_COMPLETE
        reason = str(final.reason) if final else 'the run was interrupted before it ended'
        gap = self.gap_reason()
        if gap is not None:
            # A result with a gap is not a result: no route is cut short in silence.
            complete = False
            reason = (f'not complete: the result has a gap ({gap}; neither heard nor '
                      f"recovered from the coordinator's history); the swarm said: {reason}")
        record = RunRecord(
            resolved, complete, int(final.iteration) if final else self._iteration,
            reason, routes, avoidance, dict(self.lost), wall_time_s,
            simulator_contacts=self.simulator_contacts)
        if resolved.scenario.sensing == SCAN:
            # What the swarm believed: every estimate broadcast, as the headless run's.
            record.believed = uncovered(self.discovered.values())
        if resolved.scenario.base == UNICYCLE_BASE and self.period_ns:
            # The stand-in's ticks, when its odometry was sampled (not from a bag, which has
            # none yet); an external base's odometry runs on its own clock.
            record.drive = self.drive_trace(resolved, routes)
        return record

    def timing(self, began: float) -> Dict[str, float]:
        """Return start-up and iteration times [s] measured from ``began`` (the same clock)."""
        if self.running_since is None or self.final_since is None:
            return {}
        iterations = max(int(self.final.iteration), 1)
        loop = self.final_since - self.running_since
        return {'startup_s': self.running_since - began, 'iterations_s': loop,
                'per_iteration_s': loop / iterations,
                'gathered_s': (self.gathered_since or self.running_since) - began}
