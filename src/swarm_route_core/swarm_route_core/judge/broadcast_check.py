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
Checking a broadcast before trusting it: anyone on the DDS domain can publish one.

Pure module: standard library only. A :class:`BroadcastCheck` keeps what each robot has
credibly said so far (its positions, its last iteration, the obstacles it reported) and
judges every new claim against it and against the method's rules: a claim that breaks one is
refused with a reason, and nothing of it is used.
"""

from dataclasses import dataclass, field
import math
from typing import Dict, List, Optional, Sequence, Set, Tuple

from ..method.particle import Avoidance, MethodParameters, ParticleState
from ..method.pso import CLAMP_COMPONENT
from ..world.geometry import distance, Point, Rectangle, World
from ..world.rectangles import rectangle_from_corners

# Reasons a broadcast is refused; stable strings, used as counter keys and in logs.
NOT_FINITE = 'a number is NaN or infinite'
BAD_AVOIDANCE = 'an avoidance value that is none of AVOIDANCE_*'
UNKNOWN_ROBOT = 'unknown robot id'
OUTSIDE_WORLD = 'position outside the world'
NOT_RECTANGLE = 'an obstacle is not a rectangle'
OBSTACLE_CONFLICT = 'an obstacle contradicts the one known under its id'
FITNESS_MISMATCH = "fitness is not the position's distance to the target"
DUPLICATE = 'a different state for an iteration already heard'
OUT_OF_SEQUENCE = 'iteration out of sequence'
BAD_START = 'initial state not at its start position'
TOO_FAST = 'a move longer than v_max'
BAD_DRIFT = 'a drift move that is no circular drift about a known corner'
BAD_BLOCKED = 'a blocked step that moved'
PERSONAL_BEST_NOT_VISITED = 'a personal best that was never visited (or is not the best)'
REASONS = (NOT_FINITE, BAD_AVOIDANCE, UNKNOWN_ROBOT, OUTSIDE_WORLD, NOT_RECTANGLE,
           OBSTACLE_CONFLICT, FITNESS_MISMATCH, DUPLICATE, OUT_OF_SEQUENCE, BAD_START,
           TOO_FAST, BAD_DRIFT, BAD_BLOCKED, PERSONAL_BEST_NOT_VISITED)
# Not a refusal: the very same state again (harmless, e.g. a replayed history).
REPEAT = 'repeat'

_AVOIDANCES = frozenset(int(a) for a in Avoidance)

# Relative tolerance of the geometric checks: far above rounding, far below any real cheat.
TOLERANCE = 1e-9

# What a drift may be, by the method's profile (see BroadcastCheck).
PAPER_MOVES = 'paper'          # a chord of the drift angle about a known corner
BOUNDED_MOVES = 'bounded'      # any move of at most v_max, drifts included
FREE_DRIFTS = 'free drifts'    # drifts not checked beyond the general rules


def profile_moves_of(params: MethodParameters) -> str:
    """Return what a drift of a robot running ``params`` may be."""
    if params.is_paper:
        return PAPER_MOVES
    return BOUNDED_MOVES if params.drift_fallback else FREE_DRIFTS


@dataclass(frozen=True)
class Claim:
    """A broadcast as plain numbers, before anything in it is believed."""

    state: ParticleState
    obstacles: Tuple[Tuple[int, Tuple[Point, ...]], ...] = ()
    velocities: Tuple[Point, ...] = ()   # per obstacle; empty: all static


def claim_of(msg) -> Claim:
    """
    Return a ``RobotState`` as a claim, numbers as they came, nothing believed.

    Duck-typed: reads the fields by name, so rclpy messages and messages that rosbags
    decoded from a bag (without our generated classes) give the same claim.
    """
    def xy(point) -> Point:
        return (float(point.x), float(point.y))
    state = ParticleState(
        robot_id=int(msg.robot_id), iteration=int(msg.iteration), position=xy(msg.position),
        velocity=xy(msg.velocity), personal_best=xy(msg.personal_best),
        personal_best_fitness=float(msg.personal_best_fitness), fitness=float(msg.fitness),
        avoidance=int(msg.avoidance))
    obstacles = tuple((int(o.id), tuple(xy(c) for c in o.corners))
                      for o in msg.discovered_obstacles)
    velocities = tuple(xy(o.velocity) for o in msg.discovered_obstacles)
    if not any(v != (0.0, 0.0) for v in velocities):
        velocities = ()
    return Claim(state, obstacles, velocities)


@dataclass
class _History:
    last: ParticleState
    last_obstacles: Tuple = ()
    visited: Set[Point] = field(default_factory=set)
    best_fitness: float = math.inf


class BroadcastCheck:
    """Judges broadcasts of robots ``0 .. robot_count - 1`` against the method's rules."""

    def __init__(self, robot_count: int, world: World, target: Point, v_max: float,
                 velocity_clamp: str, drift_angle_deg: float,
                 starts: Optional[Sequence[Point]] = None, profile_moves: str = PAPER_MOVES,
                 drive_slack: float = 0.0, resized_sightings: bool = False):
        """
        Set the rules: the swarm's size, the world, the method and (optionally) starts.

        ``profile_moves`` says what a drift may be (:func:`profile_moves_of` derives it from
        the method's parameters): the paper's chord about a known corner, any move of at
        most ``v_max`` (the safe profile's drift fallback bounds every move), or, for other
        mixes of the safe options, a drift that is not checked beyond the general rules.
        A driven base (``drive_slack``, its goal tolerance, > 0) ends its step near its
        waypoint, not on it: a move, blocked step included, may then be up to ``v_max`` plus
        that slack long, and a paper drift (which may be longer) must end within the slack
        of a chord about a known corner; nothing more is asked of its shape.
        ``resized_sightings``: the moving obstacles are robots' estimates (scans, tracked), so
        a sighting under an id may be of another size than the last (seen from elsewhere).
        """
        self.robot_count = robot_count
        self.world = world
        self.target = target
        self.max_move = v_max * (math.sqrt(2.0) if velocity_clamp == CLAMP_COMPONENT else 1.0)
        self.chord_factor = 2.0 * math.sin(math.radians(drift_angle_deg) / 2.0)
        if profile_moves not in (PAPER_MOVES, BOUNDED_MOVES, FREE_DRIFTS):
            raise ValueError(f'profile_moves: {profile_moves!r} is none of '
                             f'{PAPER_MOVES}, {BOUNDED_MOVES}, {FREE_DRIFTS}')
        self.profile_moves = profile_moves
        self.drive_slack = drive_slack
        self.resized_sightings = resized_sightings
        self.starts = list(starts) if starts else None
        self.obstacles: Dict[int, Rectangle] = {}       # moving ones: the latest sighting
        self._moving: Dict[int, List[Rectangle]] = {}  # every sighting of a moving one
        self._history: Dict[int, _History] = {}

    def learn(self, obstacles: Sequence[Rectangle]) -> None:
        """Know ``obstacles`` (a robot's own discoveries): peers may drift around them."""
        for rect in obstacles:
            self.obstacles.setdefault(rect.id, rect)

    def retarget(self, target: Point) -> None:
        """
        Judge from now on against a new goal's ``target`` (see :func:`particle.retarget`).

        Each robot's personal best restarts where it stands: only positions from its last
        state on count as visited, and the best fitness is that position's towards ``target``.
        """
        self.target = target
        for history in self._history.values():
            history.visited = {history.last.position}
            history.best_fitness = distance(history.last.position, target)

    def last_state(self, robot_id: int) -> ParticleState:
        """Return the last credible state of ``robot_id`` (KeyError if none)."""
        return self._history[robot_id].last

    def _close(self, a: float, b: float, slack: float = 0.0) -> bool:
        return abs(a - b) <= slack + TOLERANCE * max(1.0, abs(a), abs(b))

    def check(self, claim: Claim) -> Tuple[Optional[str], List[Rectangle]]:
        """
        Judge ``claim``; return ``(reason, obstacles)``.

        ``reason`` is None for a new, credible state (now recorded, with its obstacles
        returned as rectangles), :data:`REPEAT` for the same state heard again, or one of
        :data:`REASONS` for a refused claim (nothing of it is recorded or returned).
        """
        s = claim.state
        numbers = (*s.position, *s.velocity, *s.personal_best, s.personal_best_fitness,
                   s.fitness)
        if not all(math.isfinite(v) for v in numbers):
            return NOT_FINITE, []
        if s.avoidance not in _AVOIDANCES:
            return BAD_AVOIDANCE, []
        if not 0 <= s.robot_id < self.robot_count:
            return UNKNOWN_ROBOT, []
        if not (self.world.contains(s.position) and self.world.contains(s.personal_best)):
            return OUTSIDE_WORLD, []
        try:
            rects = [rectangle_from_corners(i, corners) for i, corners in claim.obstacles]
        except ValueError:
            return NOT_RECTANGLE, []
        moving = [v != (0.0, 0.0) for v in claim.velocities] or [False] * len(rects)
        if any(self._conflicts(r, m) for r, m in zip(rects, moving)):
            return OBSTACLE_CONFLICT, []
        if not self._close(s.fitness, distance(s.position, self.target)):
            return FITNESS_MISMATCH, []
        if s.iteration == 0 and self._check_start(s) is not None:
            # Judged before the sequence: a false start is a false start whether it is heard
            # before the genuine one or after it (discovery decides which comes first).
            return BAD_START, []
        history = self._history.get(s.robot_id)
        expected = 0 if history is None else history.last.iteration + 1
        if history is not None and s.iteration == history.last.iteration:
            same = s == history.last and claim.obstacles == history.last_obstacles
            return (REPEAT if same else DUPLICATE), []
        if s.iteration != expected:
            return (DUPLICATE if s.iteration < expected else OUT_OF_SEQUENCE), []
        reason = None if history is None else self._check_move(history.last, s)
        if reason is None:
            reason = self._check_personal_best(history, s)
        if reason is not None:
            return reason, []
        self._record(history, claim, rects)
        for rect, is_moving in zip(rects, moving):
            if is_moving:
                self.obstacles[rect.id] = rect
                self._moving.setdefault(rect.id, []).append(rect)
        return None, rects

    def _conflicts(self, rect: Rectangle, moving: bool) -> bool:
        """Tell whether ``rect`` contradicts what is known under its id."""
        known = self.obstacles.get(rect.id)
        if known is None:
            return False
        if (rect.id in self._moving) != moving:
            return True   # a static obstacle that moves, or a moving one that stopped
        if moving:        # it may be elsewhere now, but not of another size
            if self.resized_sightings:
                return False   # an estimate: seen from elsewhere, it may differ in size
            return not (self._close(rect.max_x - rect.min_x, known.max_x - known.min_x)
                        and self._close(rect.max_y - rect.min_y, known.max_y - known.min_y))
        return known != rect

    def _check_start(self, s: ParticleState) -> Optional[str]:
        if self.starts is not None and s.position != tuple(self.starts[s.robot_id]):
            return BAD_START
        return None

    def _check_move(self, before: ParticleState, after: ParticleState) -> Optional[str]:
        move = distance(before.position, after.position)
        slack = self.drive_slack
        if after.avoidance == Avoidance.BLOCKED and not slack:
            return None if move == 0.0 else BAD_BLOCKED
        if after.avoidance == Avoidance.DRIFT and self.profile_moves == FREE_DRIFTS:
            return None
        if after.avoidance == Avoidance.DRIFT and self.profile_moves == PAPER_MOVES:
            # A chord about a known corner; a driven base ends within its slack of the
            # chord's end, so its distances to the corner and from the start are that near.
            sighted = [rect for rects in self._moving.values() for rect in rects]
            for rect in list(self.obstacles.values()) + sighted:
                for corner in rect.corners:
                    radius = distance(before.position, corner)
                    if (self._close(distance(after.position, corner), radius, slack)
                            and self._close(move, self.chord_factor * radius, slack)):
                        return None
            if not slack:
                return BAD_DRIFT
        return None if move <= (self.max_move + slack) * (1.0 + TOLERANCE) else TOO_FAST

    def _check_personal_best(self, history: Optional[_History],
                             s: ParticleState) -> Optional[str]:
        visited = {s.position} | (history.visited if history else set())
        best = min(s.fitness, history.best_fitness if history else math.inf)
        if (s.personal_best not in visited
                or not self._close(s.personal_best_fitness,
                                   distance(s.personal_best, self.target))
                or not self._close(s.personal_best_fitness, best)):
            return PERSONAL_BEST_NOT_VISITED
        return None

    def _record(self, history: Optional[_History], claim: Claim,
                rects: List[Rectangle]) -> None:
        s = claim.state
        if history is None:
            history = self._history[s.robot_id] = _History(s)
        history.last = s
        history.last_obstacles = claim.obstacles
        history.visited.add(s.position)
        history.best_fitness = min(history.best_fitness, s.fitness)
        self.learn(rects)


class RefusalTally:
    """Counts refused broadcasts per reason; tells when a (sender, reason) pair is new."""

    def __init__(self):
        """Start with nothing refused."""
        self.counts: Dict[str, int] = {}
        self._seen: Set[Tuple[int, str]] = set()

    def count(self, sender: int, reason: str) -> bool:
        """Count one refusal; return True the first time ``sender`` is refused for it."""
        self.counts[reason] = self.counts.get(reason, 0) + 1
        first = (sender, reason) not in self._seen
        self._seen.add((sender, reason))
        return first
