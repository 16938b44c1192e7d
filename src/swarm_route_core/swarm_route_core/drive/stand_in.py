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
The kinematic stand-in's bases: unicycles driven by velocity commands or goal poses.

Pure module: standard library only; the ``bases`` node (swarm_route_world) is its ROS glue.

:class:`LockStepBases` advances its clock one tick only once every robot still driving the
current step has said what to do in that tick, so a run gives the same ticks however loaded
the machine is, and exactly the headless simulator's (:func:`driving.drive_swarm`). Each
robot's inputs are queued in the order they came: velocity commands (``cmd_vel``), one per
tick, the stop ``(0, 0)`` ending its step; or a goal pose (``goal_pose``), which the
stand-in drives with the robot's follower (:class:`driving.LegDriver`) until it is done. A
robot's inputs after its stop belong to its next step, so no input needs a step number: a
step begins when the coordinator's status names it (:meth:`LockStepBases.begin`) and the
step before is over, with the robots active in it. :meth:`LockStepBases.restart` begins a
new episode: every base back at its start, nothing named or queued, and the clock one tick
on (it never goes back).

:class:`FreeBases` is the same unicycles at a fixed rate in wall time, for watching
(``--real-time-factor``): each tick applies each robot's latest command (held for
``COMMAND_HOLD_TICKS``, as diff_drive_controller holds its last ``cmd_vel`` for half a second)
or drives its goal.

Both move their bases by a :class:`Motion`: by default :class:`UnicycleMotion`, the exact
unicycle (:func:`unicycle.integrate`); a simulator bridge passes its own (the IR-SIM bridge's
steps IR-SIM's world), so the protocol above drives any simulator's bases unchanged. The
motion hears when a base comes to rest (``rest``): in lock-step when its robot's step ends
(its stop taken, or its goal reached), at the very tick the protocol fixes, so what a
simulator senses there (a LiDAR scan) is the same on every run.
"""

from collections import deque
from dataclasses import dataclass
from typing import (Deque, Dict, FrozenSet, Iterable, List, Optional, Protocol, Sequence,
                    Tuple, Union)

from .follower import FollowerLimits, Pose
from .lockstep import LegDriver, STOP
from .unicycle import integrate, observed
from ..world.geometry import Point
from ..world.sensors import START_HEADING

# A free-running base stops this many ticks after its last velocity command.
COMMAND_HOLD_TICKS = 5

Twist = Tuple[float, float]   # (linear [units/s], angular [rad/s])


@dataclass(frozen=True)
class Goal:
    """A goal pose's position: the stand-in drives the robot there itself."""

    waypoint: Point


Input = Union[Twist, Goal]


class Motion(Protocol):
    """What moves the bases: one tick of commands, and a new episode's placing."""

    def move(self, poses: Sequence[Pose], twists: Sequence[Twist]) -> Sequence[Pose]:
        """Return every base's pose one tick after ``poses`` under ``twists`` (STOP: still)."""

    def place(self, poses: Sequence[Pose], tick: int) -> None:
        """Put every base at ``poses`` (an episode's start, tick ``tick``), still."""

    def rest(self, robot: int, tick: int) -> None:
        """Hear that robot ``robot``'s base came to rest at ``tick`` (the end of its step)."""


class UnicycleMotion:
    """The stand-in's own motion: the exact unicycle at the limits' period."""

    def __init__(self, period: float):
        """Move by ticks of ``period`` [s]."""
        self.period = period

    def move(self, poses: Sequence[Pose], twists: Sequence[Twist]) -> List[Pose]:
        """Integrate each base's twist over one tick; a base told STOP stays where it is."""
        return [pose if twist == STOP else integrate(pose, twist[0], twist[1], self.period)
                for pose, twist in zip(poses, twists)]

    def place(self, poses: Sequence[Pose], tick: int) -> None:
        """Nothing to do: the unicycle keeps no state of its own."""

    def rest(self, robot: int, tick: int) -> None:
        """Nothing to do: the stand-in senses nothing."""


@dataclass(frozen=True)
class Tick:
    """The bases after one tick: its number, every pose and the twist that got it there."""

    number: int
    poses: Tuple[Pose, ...]
    twists: Tuple[Twist, ...]


class _Bases:
    """Unicycles at their starts, heading :data:`sensors.START_HEADING`, and their clock."""

    def __init__(self, starts: Sequence[Point], limits: FollowerLimits,
                 motion: Optional[Motion] = None):
        self.limits = limits
        self.motion = motion or UnicycleMotion(limits.period)
        self.poses: List[Pose] = [Pose(float(x), float(y), START_HEADING) for x, y in starts]
        self.twists: List[Twist] = [STOP] * len(self.poses)
        self.tick = 0
        self.motion.place(self.poses, self.tick)

    @property
    def count(self) -> int:
        """Return the number of bases."""
        return len(self.poses)

    def snapshot(self) -> Tick:
        """Return the current tick's poses and twists."""
        return Tick(self.tick, tuple(self.poses), tuple(self.twists))

    def restart(self, starts: Sequence[Point]) -> Tick:
        """
        Put every base back at ``starts`` for a new episode, still; return its tick.

        The clock does not go back: the restart is a tick of its own, one after the last, so
        the odometry that says where the bases now stand is newer than any before it (the
        robots follow the clock, and answer only odometry newer than what they hold).
        """
        if len(starts) != self.count:
            raise ValueError(f'{len(starts)} starts for {self.count} bases')
        self.poses = [Pose(float(x), float(y), START_HEADING) for x, y in starts]
        self.twists = [STOP] * self.count
        self.tick += 1
        self.motion.place(self.poses, self.tick)
        return self.snapshot()

    def _move(self, moves: Dict[int, Twist]) -> Tick:
        self.twists = [moves.get(robot, STOP) for robot in range(self.count)]
        self.poses = [Pose(*pose) for pose in self.motion.move(self.poses, self.twists)]
        self.tick += 1
        return self.snapshot()


class LockStepBases(_Bases):
    """The bases in lock-step with the robots' steps (see the module docstring)."""

    def __init__(self, starts: Sequence[Point], limits: FollowerLimits,
                 motion: Optional[Motion] = None):
        """Place the bases (moved by ``motion``, the unicycle if None); no step driven yet."""
        super().__init__(starts, limits, motion)
        self.step = 0
        # The robots still driving the current step: None for a velocity-commanded robot,
        # else the driver of its goal.
        self.driving: Dict[int, Optional[LegDriver]] = {}
        # The steps named and not begun yet, in order: robots whose steps had no move end
        # them at once, so the coordinator may name several before the current one is over.
        self._next: Deque[Tuple[int, FrozenSet[int]]] = deque()
        self._inputs: List[Deque[Input]] = [deque() for _ in self.poses]

    def restart(self, starts: Sequence[Point]) -> Tick:
        """Put the bases back at ``starts`` with no step named, driven or queued (see above)."""
        tick = super().restart(starts)
        self.step, self.driving = 0, {}
        self._next.clear()
        for inputs in self._inputs:
            inputs.clear()
        return tick

    def add(self, robot: int, given: Input) -> None:
        """Queue robot ``robot``'s velocity command ``(linear, angular)`` or :class:`Goal`."""
        self._inputs[robot].append(given)

    def begin(self, step: int, robots: Iterable[int]) -> None:
        """
        Drive step ``step`` with ``robots`` once the current step is over.

        A step not after the last one named is ignored (a status heard again); a robot of the
        current step that is not in ``robots`` was dropped from the swarm and stops driving.
        """
        named = self._next[-1][0] if self._next else self.step
        if step <= named:
            return
        members = frozenset(r for r in robots if 0 <= r < self.count)
        self._next.append((step, members))
        for robot in [r for r in self.driving if r not in members]:
            del self.driving[robot]

    def advance(self) -> List[Tick]:
        """Make every tick the queued inputs complete; return them in order."""
        ticks: List[Tick] = []
        while True:
            if not self.driving:
                if not self._next:
                    return ticks
                self.step, members = self._next.popleft()
                self.driving = {robot: None for robot in sorted(members)}
                continue
            if any(driver is None and not self._inputs[robot]
                   for robot, driver in self.driving.items()):
                return ticks
            moves: Dict[int, Twist] = {}
            for robot in list(self.driving):
                driver = self.driving[robot]
                if driver is None:
                    given = self._inputs[robot].popleft()
                    if isinstance(given, Goal):
                        driver = self.driving[robot] = LegDriver(given.waypoint, self.limits)
                    else:
                        twist = given
                if driver is not None:
                    twist = driver.answer(observed(self.poses[robot])) or STOP
                if twist == STOP:
                    del self.driving[robot]
                    self.motion.rest(robot, self.tick)
                else:
                    moves[robot] = twist
            if moves:
                ticks.append(self._move(moves))
            elif any(t != STOP for t in self.twists):
                # Every robot stopped: the bases are still, and say so at the same tick.
                self.twists = [STOP] * self.count


class FreeBases(_Bases):
    """The bases at a fixed rate: each tick applies the latest commands (watching only)."""

    def __init__(self, starts: Sequence[Point], limits: FollowerLimits,
                 motion: Optional[Motion] = None):
        """Place the bases (moved by ``motion``, the unicycle if None), holding still."""
        super().__init__(starts, limits, motion)
        self._commands: Dict[int, Tuple[Twist, int]] = {}   # robot -> (twist, tick given)
        self._goals: Dict[int, LegDriver] = {}

    def restart(self, starts: Sequence[Point]) -> Tick:
        """Put the bases back at ``starts``, forgetting every command and goal."""
        self._commands.clear()
        self._goals.clear()
        return super().restart(starts)

    def add(self, robot: int, given: Input) -> None:
        """Take robot ``robot``'s velocity command or :class:`Goal` (it replaces the last)."""
        self._goals.pop(robot, None)
        self._commands.pop(robot, None)
        if isinstance(given, Goal):
            self._goals[robot] = LegDriver(given.waypoint, self.limits)
        else:
            self._commands[robot] = (given, self.tick)

    def advance(self) -> Tick:
        """Make one tick."""
        moves: Dict[int, Twist] = {}
        for robot, (twist, given) in list(self._commands.items()):
            if self.tick - given < COMMAND_HOLD_TICKS:
                moves[robot] = twist
            else:
                del self._commands[robot]
        for robot, driver in list(self._goals.items()):
            twist = driver.answer(observed(self.poses[robot]))
            if twist is None:
                del self._goals[robot]
            else:
                moves[robot] = twist
        moving = [twist != STOP for twist in self.twists]
        tick = self._move(moves)
        for robot, was_moving in enumerate(moving):
            if was_moving and tick.twists[robot] == STOP:
                self.motion.rest(robot, tick.number)
        return tick
