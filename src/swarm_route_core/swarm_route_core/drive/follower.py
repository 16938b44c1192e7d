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
The path follower: how a differential-drive base drives one PSO step's chord.

Pure module: standard library only. Each control tick (period ``1 / rate`` [s]) the follower
looks at the base's pose and the waypoint and commands a linear speed [units/s] and an
angular speed [rad/s]:

- at a step's start (unless the heading is on the bearing already), and whenever the heading
  error ``delta`` (the bearing to the waypoint less the heading) grows beyond the heading
  tolerance: turn on the spot,
  ``angular = delta / period`` clamped to the angular limit, ``linear = 0``, until a tick
  that turns the heading onto the bearing (one that is not clamped);
- else drive, ``linear = min(max_linear_speed, distance / period)`` (never past the
  waypoint in a tick), ``angular = delta / period`` clamped, which turns the heading onto the
  bearing during the tick (heading correction);
- within the goal tolerance of the waypoint: stop (the step is done). Only a stop is
  ``(0, 0)``: every other tick turns or drives.

The bound on the distance from the chord (:func:`chord_deviation_bound`). A driving tick
moves the base along an arc whose chord (at most ``distance`` long) points within
``a = tolerance - min(tolerance, max_angular_speed * period) / 2`` of the bearing at the
tick's start (``tolerance / 2`` when the correction is not clamped), so the distance ``d`` to
the waypoint never grows. Seen from the waypoint, let ``phi`` be the base's angle off the
chord, so its distance from the chord's line is ``y = d sin(phi)``: a tick can raise ``y``
only while ``phi < a``, and then to at most ``d (sin(phi) + sin(a - phi)) <= 2 d sin(a / 2)``.
So every sample of a chord of length ``L`` lies within ``2 L sin(a / 2)`` of it. The safe
profile grows the robot radius it plans with by that much for the longest step (``v_max``),
and keeps its cells among peers fixed within a step, so its swept checks and its separation
hold for what is driven (:func:`planning_margin`). tests/core/test_follower.py holds the bound
against random chords.
"""

from dataclasses import asdict, dataclass, fields
import math
from typing import Any, Mapping, NamedTuple, Optional, Tuple

from ..world.geometry import Point

NANOSECONDS = 1_000_000_000


class Pose(NamedTuple):
    """A base's pose in the world frame: position [units] and heading [rad] from +x."""

    x: float
    y: float
    heading: float


@dataclass(frozen=True)
class FollowerLimits:
    """
    The follower's and the base's limits.

    ``rate`` [Hz] is the control and integration rate; ``max_linear_speed`` [units/s] and
    ``max_angular_speed`` [rad/s] bound the commands; ``heading_tolerance`` [rad] is how far
    the heading may be off the bearing while driving; ``goal_tolerance`` [units] is how near
    the waypoint a step is done; ``step_timeout`` [s, simulated] ends a step where the base
    is. ``max_step`` [units] is the longest step the PSO makes (``v_max``): the goal
    tolerance must be smaller.
    """

    rate: float = 10.0
    max_linear_speed: float = 0.3
    max_angular_speed: float = 1.0
    heading_tolerance: float = math.radians(5.0)
    goal_tolerance: float = 0.05
    step_timeout: float = 30.0
    max_step: float = 1.0

    def __post_init__(self):
        """Refuse limits the follower cannot drive with (a ValueError naming the value)."""
        problem = limits_problem(asdict(self))
        if problem:
            name, text = problem
            raise ValueError(f'{name} {text} (got {getattr(self, name)!r})')

    @property
    def period_ns(self) -> int:
        """Return one tick [ns], the integer every clock and timeout counts in."""
        return round(NANOSECONDS / self.rate)

    @property
    def period(self) -> float:
        """Return one tick [s] (exactly ``period_ns`` nanoseconds)."""
        return self.period_ns / NANOSECONDS

    @property
    def timeout_ticks(self) -> int:
        """Return the step timeout in ticks (at least one)."""
        return max(1, math.ceil(self.step_timeout * NANOSECONDS / self.period_ns - 1e-9))


LIMIT_FIELDS = tuple(f.name for f in fields(FollowerLimits))


def limits_problem(values: Mapping[str, Any]) -> Optional[Tuple[str, str]]:
    """
    Return ``(field, problem)`` for the first bad value of a limits mapping, else None.

    ``values`` maps :class:`FollowerLimits`' field names to their values.
    """
    for name in LIMIT_FIELDS:
        value = values[name]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
                math.isfinite(value) and value > 0):
            return name, 'must be a positive number'
    if values['rate'] > NANOSECONDS:
        return 'rate', f'must be at most {NANOSECONDS} Hz'
    if values['heading_tolerance'] >= 0.5 * math.pi:
        return 'heading_tolerance', 'must be less than 90 degrees'
    if values['goal_tolerance'] >= values['max_step']:
        return 'goal_tolerance', (f'must be smaller than a step, v_max = '
                                  f"{values['max_step']:g} units")
    if values['step_timeout'] * NANOSECONDS < round(NANOSECONDS / values['rate']):
        return 'step_timeout', f"must be at least one tick, {1.0 / values['rate']:g} s"
    return None


def wrap_angle(angle: float) -> float:
    """Return ``angle`` [rad] wrapped into ``[-pi, pi)``."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def arrived(pose: Pose, waypoint: Point, limits: FollowerLimits) -> bool:
    """Return True if the base is within the goal tolerance of the waypoint."""
    return math.hypot(waypoint[0] - pose.x, waypoint[1] - pose.y) <= limits.goal_tolerance


def command(pose: Pose, waypoint: Point, limits: FollowerLimits,
            turning: bool = True) -> Tuple[float, float, bool]:
    """
    Return the command ``(linear [units/s], angular [rad/s])`` for one tick, and ``turning``.

    ``turning`` says whether the base is turning on the spot (a step starts so); pass back
    what the previous tick returned. ``(0.0, 0.0)`` within the goal tolerance; see the
    module docstring for the rest.
    """
    dx, dy = waypoint[0] - pose.x, waypoint[1] - pose.y
    distance = math.hypot(dx, dy)
    if distance <= limits.goal_tolerance:
        return 0.0, 0.0, turning
    period = limits.period
    delta = wrap_angle(math.atan2(dy, dx) - pose.heading)
    top = limits.max_angular_speed
    angular = min(max(delta / period, -top), top)
    if (turning and delta != 0.0) or abs(delta) > limits.heading_tolerance:
        # The tick that turns the heading onto the bearing ends the turn. A base already on
        # the bearing drives at once: no command but a stop is (0, 0), which the lock-step
        # stand-in reads as the end of the robot's step (stand_in.LockStepBases).
        return 0.0, angular, abs(delta) > top * period
    return min(limits.max_linear_speed, distance / period), angular, False


def chord_deviation_bound(chord_length: float, limits: FollowerLimits) -> float:
    """Return how far [units] the base may get from a chord of ``chord_length`` it drives."""
    tolerance = limits.heading_tolerance
    off = tolerance - 0.5 * min(tolerance, limits.max_angular_speed * limits.period)
    return 2.0 * chord_length * math.sin(0.5 * off)


def planning_margin(limits: FollowerLimits) -> float:
    """Return the margin [units] the safe profile adds to the robot radius for driving."""
    return chord_deviation_bound(limits.max_step, limits)


def driven_step_deadline(deadline: float, limits: Optional[FollowerLimits]) -> float:
    """
    Return how long [s, wall clock] a robot's step may take before it is dropped.

    ``deadline`` is the ideal base's allowance (to compute, sense and broadcast a step). A
    driven base (``limits`` given) drives up to the step timeout on top, so it gets that
    too: the ideal's 5 s dropped robots in the middle of a normal driven step (issue 29).
    The timeout is simulated time; it is taken as wall time, which holds where the bases
    run at least as fast as real time (an external base, or the lock-step stand-in and the
    IR-SIM bridge on the machines measured, 3 to 6 times real time).
    """
    if limits is None:
        return deadline
    return deadline + limits.step_timeout


def planning_radius(robot_radius: float, swept_check: bool,
                    limits: Optional[FollowerLimits]) -> float:
    """
    Return the robot radius [units] the safe profile plans with.

    The robot radius, grown for a driven base (``limits`` given) by the follower's bound on
    the distance from a step's chord, so the swept checks and the separation hold for what
    is driven. The ideal base (``limits`` None) plans with the radius itself.
    """
    if limits is None or not (robot_radius > 0 or swept_check):
        return robot_radius
    return robot_radius + planning_margin(limits)
