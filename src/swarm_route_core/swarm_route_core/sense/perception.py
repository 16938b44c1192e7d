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
Perception: a robot's scan and pose turned into obstacle estimates in the planner's model.

Pure module: numpy. The steps, each a function:

1. :func:`hit_points`: the finite ranges of a scan as points in the world frame (``+inf``,
   ``NaN`` and readings outside ``[range_min, range_max]`` are no hits).
2. :func:`off_peers`: hits within a robot radius (plus the noise bound) of a peer's
   position, known from the swarm's status, are dropped: a peer is never an obstacle.
3. :func:`segments`: the hits in beam order, cut wherever two successive hits lie farther
   apart than the link distance (the classic breakpoint segmentation of a LiDAR scan; a
   plain cumulative sum, no search needed).
4. Each segment's estimate: the bounding box of its hits, each hit grown by the beam
   spacing at its range (so a face seen between two beams is covered between them, and no
   estimate is flat). A rectangle holding every hit of one true rectangle lies inside it,
   grown by the noise bound and that spacing. A segment whose box covers space the scan saw
   free (a beam runs through it: two abutting walls seen from their inner corner) is split
   at its deepest hit (a convex obstacle's ranges have no such peak) and the pieces tried
   again.
5. :meth:`Perception.perceive`: a new estimate that overlaps what the swarm believes is
   merged with it into their bounding box, if the scan does not contradict the box; an
   estimate the belief already covers is nothing new.

Estimates are never changed: a grown or merged estimate is a new one with a new id of the
robot's own making (``robot_id * ESTIMATE_ID_BLOCK + n``, so robots never collide), which
covers the ones it grew from. :func:`uncovered` is the belief the planner takes: every
estimate heard of but those another covers. A merge is therefore reported like any new
estimate, and the broadcast and the relay carry estimates exactly as they carry sensed
obstacles, each once by id, in any order: the belief is a function of the set alone.
"""

from dataclasses import dataclass
import functools
import math
from typing import Iterable, List, Sequence, Tuple

import numpy as np

from ..world.geometry import Point, Rectangle
from ..world.raycast import beam_angles, NOISE_BOUND_SIGMAS, Pose, rectangle_entries, Scan

# Estimate ids: robot ``i`` makes ``i * ESTIMATE_ID_BLOCK + n`` for ``n = 0, 1, ...``.
ESTIMATE_ID_BLOCK = 1_000_000
# Successive hits farther apart than this [units] are of different obstacles: a gap a
# robot of the safe profile's radius (0.15) could not pass anyway.
LINK_DISTANCE = 0.3
# A hit is grown by the beam spacing at its range, never by more than this share of the
# range (a sensor of very few beams): the square then never reaches the sensor.
MAX_GROWTH = 0.5
# Slack [units] for rounding (ranges travel as float32).
_SLACK = 1e-6


@dataclass(frozen=True)
class Hits:
    """A scan's hits in beam order: ``points`` ``(n, 2)`` [units], ``ranges`` and ``beams``."""

    points: np.ndarray
    ranges: np.ndarray
    beams: np.ndarray

    def __len__(self) -> int:
        """Return the number of hits."""
        return len(self.ranges)

    def subset(self, keep: np.ndarray) -> 'Hits':
        """Return the hits selected by ``keep`` (a mask or indices), in order."""
        return Hits(self.points[keep], self.ranges[keep], self.beams[keep])


def check_scan(scan: Scan) -> None:
    """Raise ValueError unless ``scan`` is one perception can read (angles, ranges)."""
    if not (math.isfinite(scan.angle_min) and math.isfinite(scan.angle_increment)
            and scan.angle_increment > 0.0):
        raise ValueError(f'scan: angle_min {scan.angle_min!r} and angle_increment '
                         f'{scan.angle_increment!r} must be finite, the increment positive')
    if not (math.isfinite(scan.range_max) and scan.range_max > scan.range_min >= 0.0):
        raise ValueError(f'scan: range_min {scan.range_min!r} and range_max '
                         f'{scan.range_max!r} must satisfy 0 <= range_min < range_max')
    if scan.ranges.ndim != 1 or not len(scan.ranges):
        raise ValueError(f'scan: ranges must be a non-empty list (got shape '
                         f'{scan.ranges.shape})')
    if scan.angle_increment * (len(scan.ranges) - 1) > 2.0 * math.pi + 1e-6:
        raise ValueError(f'scan: {len(scan.ranges)} beams {scan.angle_increment!r} rad apart '
                         'span more than a full turn')


def hit_points(scan: Scan, pose: Pose) -> Hits:
    """Return the hits of ``scan`` taken at ``pose``, in the world frame."""
    return _Frame(scan, pose).hits


@functools.lru_cache(maxsize=16)
def _unit(angle_min: float, angle_increment: float, beams: int) -> Tuple[np.ndarray, np.ndarray]:
    # The beams' directions at heading 0, computed once per scan geometry.
    angles = beam_angles(angle_min, angle_increment, beams)
    return np.cos(angles), np.sin(angles)


class _Frame:
    """One scan in the world frame: its hits, and (on demand) every beam's free stretch."""

    def __init__(self, scan: Scan, pose: Pose):
        self.scan, self.pose = scan, pose
        self.ranges = ranges = scan.ranges.astype(float)
        with np.errstate(invalid='ignore'):
            # A range of 0 (noise clipped at the laser itself) says nothing of where: no hit.
            valid = (ranges >= scan.range_min) & (ranges > 0.0) & (ranges <= scan.range_max)
        beams = np.flatnonzero(valid)
        r = ranges[beams]
        cos, sin = self._directions(beams)
        points = np.empty((len(beams), 2))
        points[:, 0] = pose[0] + r * cos
        points[:, 1] = pose[1] + r * sin
        self.hits = Hits(points, r, beams)

    def _directions(self, beams=None) -> Tuple[np.ndarray, np.ndarray]:
        scan = self.scan
        cos, sin = _unit(scan.angle_min, scan.angle_increment, len(scan.ranges))
        if beams is not None:
            cos, sin = cos[beams], sin[beams]
        heading = self.pose[2]
        if heading == 0.0:
            return cos, sin
        ch, sh = math.cos(heading), math.sin(heading)
        return cos * ch - sin * sh, sin * ch + cos * sh

    @functools.cached_property
    def rays(self) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return every beam's direction and free stretch (up to its hit; 0 for NaN)."""
        cos, sin = self._directions()
        free = np.where(np.isnan(self.ranges), 0.0,
                        np.minimum(self.ranges, self.scan.range_max))
        return cos, sin, free


def off_peers(hits: Hits, peers: Sequence[Point], radius: float, sigma: float) -> Hits:
    """Return ``hits`` without those within ``radius`` plus the noise bound of a peer."""
    if not len(peers) or not len(hits):
        return hits
    centres = np.asarray(peers, dtype=float).reshape(-1, 2)
    reach = radius + NOISE_BOUND_SIGMAS * sigma + _SLACK
    gaps = hits.points[:, None, :] - centres[None, :, :]
    near = (gaps[..., 0] ** 2 + gaps[..., 1] ** 2 <= reach * reach).any(axis=1)
    return hits.subset(~near) if near.any() else hits


def segments(hits: Hits, link: float, full_circle: bool) -> List[np.ndarray]:
    """
    Return the hits' segments as index arrays into ``hits``, in beam order.

    Successive hits (dropouts and misses between them skipped) join when at most ``link``
    [units] apart. With a full circle the last hit joins the first across the seam.
    """
    count = len(hits)
    if count == 0:
        return []
    steps = np.diff(hits.points, axis=0)
    cuts = np.flatnonzero(steps[:, 0] ** 2 + steps[:, 1] ** 2 > link * link) + 1
    edges = [0] + cuts.tolist() + [count]
    pieces = [np.arange(first, last) for first, last in zip(edges[:-1], edges[1:])]
    if full_circle and len(pieces) > 1 and math.dist(hits.points[-1], hits.points[0]) <= link:
        pieces = [np.concatenate([pieces[-1], pieces[0]])] + pieces[1:-1]
    return pieces


def _growth(ranges: np.ndarray, increment: float) -> np.ndarray:
    # At least the slack: a hit at range 0 (an obstacle touching the robot) still makes a box.
    return np.maximum(ranges * min(increment, MAX_GROWTH), _SLACK)


def _box(points: np.ndarray, grow: np.ndarray) -> Tuple[float, float, float, float]:
    low = (points - grow[:, None]).min(axis=0)
    high = (points + grow[:, None]).max(axis=0)
    return float(low[0]), float(low[1]), float(high[0]), float(high[1])


@dataclass(frozen=True)
class Seen:
    """What one scan saw: its hits, its boxes with their hits' indices, and what it saw free."""

    hits: Hits
    boxes: List[Tuple[Tuple[float, float, float, float], np.ndarray]]
    view: '_View'


class Perception:
    """
    One robot's perception: its scans made into estimates with ids of its own.

    ``noise_sigma`` [units] is its sensor's; ``link`` the segmentation's link distance.
    The only state is the count of estimates made, so a robot that starts afresh makes the
    same ids again.
    """

    def __init__(self, robot_id: int, noise_sigma: float = 0.0, link: float = LINK_DISTANCE):
        """Start having made no estimate."""
        if not (isinstance(robot_id, int) and 0 <= robot_id < 2 ** 32 // ESTIMATE_ID_BLOCK):
            raise ValueError(f'perception: robot id must be an integer in [0, '
                             f'{2 ** 32 // ESTIMATE_ID_BLOCK}) (got {robot_id!r})')
        if not (math.isfinite(noise_sigma) and noise_sigma >= 0.0):
            raise ValueError(f'perception: noise_sigma must be >= 0 (got {noise_sigma!r})')
        if not (math.isfinite(link) and link > 0.0):
            raise ValueError(f'perception: link distance must be positive (got {link!r})')
        self.robot_id = robot_id
        self.noise_sigma = noise_sigma
        self.link = link
        self.made = 0

    def new_id(self) -> int:
        """Return a new id of this robot's making (an estimate's or a track's)."""
        if self.made >= ESTIMATE_ID_BLOCK:
            raise ValueError(f'perception: robot {self.robot_id} made {self.made} estimates, '
                             f'the most its id block holds')
        self.made += 1
        return self.robot_id * ESTIMATE_ID_BLOCK + self.made - 1

    def _new(self, bounds: Tuple[float, float, float, float]) -> Rectangle:
        return Rectangle(self.new_id(), *bounds)

    def perceive(self, scan: Scan, pose: Pose, peers: Sequence[Point] = (),
                 peer_radius: float = 0.0,
                 belief: Sequence[Rectangle] = ()) -> List[Rectangle]:
        """
        Return the new estimates ``scan`` at ``pose`` gives, merged with ``belief``.

        ``peers`` are the other robots' positions as the scan saw them, discs of
        ``peer_radius``; ``belief`` is what the robot believes before this scan
        (:func:`uncovered` of every estimate heard of). The estimates come in the order
        made (their ids ascending).
        """
        seen = self.observe(scan, pose, peers, peer_radius)
        return self.estimates([box for box, _ in seen.boxes], belief, seen.view)

    def observe(self, scan: Scan, pose: Pose, peers: Sequence[Point] = (),
                peer_radius: float = 0.0) -> 'Seen':
        """
        Return what ``scan`` at ``pose`` saw: its boxes (steps 1 to 4), each with its hits.

        The boxes come in beam order, each with the indices of its hits in ``Seen.hits``;
        nothing is merged and no estimate is made (:meth:`estimates` does that).
        """
        check_scan(scan)
        frame = _Frame(scan, pose)
        hits = off_peers(frame.hits, peers, peer_radius, self.noise_sigma)
        view = _View(scan, frame, pose, [(pose[0], pose[1])] + list(peers), self.noise_sigma,
                     peer_radius)
        if not len(hits):
            return Seen(hits, [], view)
        full = scan.angle_increment * len(scan.ranges) >= 2.0 * math.pi - 1e-6
        grow = _growth(hits.ranges, scan.angle_increment)
        boxes: List[Tuple[Tuple[float, float, float, float], np.ndarray]] = []
        for piece in segments(hits, self.link, full):
            boxes.extend((box, piece[part]) for box, part in _boxes(
                hits.points[piece], hits.ranges[piece], grow[piece], view))
        return Seen(hits, boxes, view)

    def estimates(self, boxes: Sequence[Tuple[float, float, float, float]],
                  belief: Sequence[Rectangle], view: '_View') -> List[Rectangle]:
        """Return the new estimates of ``boxes`` (step 5): merged with ``belief``, or news."""
        made: List[Tuple[float, float, float, float]] = []
        for box in boxes:
            made = self._merged(box, belief, made, view)
        return [self._new(box) for box in made]

    @staticmethod
    def _merged(box: Tuple[float, float, float, float], belief: Sequence[Rectangle],
                made: List[Tuple[float, float, float, float]],
                view: '_View') -> List[Tuple[float, float, float, float]]:
        # Return the boxes made so far with ``box`` merged in (if it is news). A box made
        # earlier from this scan and merged into this one is dropped: nobody heard of it.
        low_x, low_y, high_x, high_y = box
        known = [(r.min_x, r.min_y, r.max_x, r.max_y) for r in belief] + made
        if any(x0 <= low_x and y0 <= low_y and high_x <= x1 and high_y <= y1
               for x0, y0, x1, y1 in known):
            return made   # nothing new
        touching = [k for k in known if k[0] < high_x and low_x < k[2]
                    and k[1] < high_y and low_y < k[3]]
        if touching:
            merged = (min([low_x] + [k[0] for k in touching]),
                      min([low_y] + [k[1] for k in touching]),
                      max([high_x] + [k[2] for k in touching]),
                      max([high_y] + [k[3] for k in touching]))
            if view.allows(merged) and view.clear_of_robots(merged):
                return [k for k in made if k not in touching] + [merged]
        return made + [box]


class _View:
    """What one scan saw free: each beam's free stretch, and the robots' positions."""

    def __init__(self, scan: Scan, frame: _Frame, pose: Pose, robots: List[Point],
                 sigma: float, clearance: float):
        self.frame = frame
        self.origin = (pose[0], pose[1])
        self.robots = robots
        self.clearance = clearance
        # A box shrunk by this holds no hit of the obstacle it was built from.
        self.shrink = (float(_growth(np.array([scan.range_max]), scan.angle_increment)[0])
                       + 2.0 * NOISE_BOUND_SIGMAS * sigma + _SLACK)

    def allows(self, box: Tuple[float, float, float, float]) -> bool:
        """Return True if no robot is inside ``box`` and no beam ran free through it."""
        low_x, low_y, high_x, high_y = box
        if any(low_x < x < high_x and low_y < y < high_y for x, y in self.robots):
            return False
        s = self.shrink
        if high_x - low_x <= 2.0 * s or high_y - low_y <= 2.0 * s:
            return True
        core = np.array([[low_x + s, low_y + s, high_x - s, high_y - s]])
        cos, sin, free = self.frame.rays
        enter = rectangle_entries(self.origin, cos, sin, core)[0][:, 0]
        return not bool((enter < free).any())

    def contradicted(self, bounds: np.ndarray) -> np.ndarray:
        """
        Return which boxes a beam of this scan ran free through (free-space carving).

        ``bounds`` is ``(R, 4)``: ``min_x, min_y, max_x, max_y``. A beam contradicts a box
        if it runs free into the box shrunk as in :meth:`allows` (so the beams that hit an
        obstacle never contradict a box built from its hits), or right through the box and
        on by that much (a box too thin to shrink: one face seen).
        """
        if not len(bounds):
            return np.zeros(0, dtype=bool)
        s = self.shrink
        cos, sin, free = self.frame.rays
        enter, leave = rectangle_entries(self.origin, cos, sin, bounds)
        through = ((enter < leave) & (leave + s < free[:, None])).any(axis=0)
        core = bounds + np.array([s, s, -s, -s])
        solid = (core[:, 2] > core[:, 0]) & (core[:, 3] > core[:, 1])
        if not solid.any():
            return through
        inner = rectangle_entries(self.origin, cos, sin, core[solid])[0]
        through[solid] |= (inner < free[:, None]).any(axis=0)
        return through

    def clear_of_robots(self, box: Tuple[float, float, float, float]) -> bool:
        """Return True if every robot keeps the clearance (the robot radius) off ``box``."""
        return all(math.hypot(*_gaps(box, x, y)) >= self.clearance for x, y in self.robots)

    def backed_off(self, box: Tuple[float, float, float, float],
                   bare: Tuple[float, float, float, float]) -> Tuple[float, float, float, float]:
        """
        Return ``box`` with its growth taken back where it would come near a robot.

        A robot keeps the robot radius off what it knows; a box grown towards it (the beam
        spacing of a farther scan) would put it inside the known obstacle as the safe profile
        inflates it. Each side goes back as far as the robot's clearance needs, never past
        the hits (``bare``, their own bounding box).
        """
        low_x, low_y, high_x, high_y = box
        reach = self.clearance
        for x, y in self.robots:
            gap_x, gap_y = _gaps((low_x, low_y, high_x, high_y), x, y)
            if math.hypot(gap_x, gap_y) >= reach:
                continue
            low_y, high_y = _backed_along(low_y, high_y, y, gap_x, reach, bare[1], bare[3])
            low_x, high_x = _backed_along(low_x, high_x, x, gap_y, reach, bare[0], bare[2])
        if not (high_x > low_x and high_y > low_y):
            return box
        return low_x, low_y, high_x, high_y


def _boxes(points: np.ndarray, ranges: np.ndarray, grow: np.ndarray,
           view: _View) -> List[Tuple[Tuple[float, float, float, float], np.ndarray]]:
    """
    Return one segment's boxes: its own, or its pieces' if the scan contradicts it.

    Each box comes with the indices (into the segment's hits) of the hits it holds.
    """
    box = view.backed_off(_box(points, grow), _box(points, np.zeros(len(points))))
    if view.allows(box):
        return [(box, np.arange(len(points)))]
    if len(points) == 1:
        return []   # a lone hit's box holds a robot: nothing to learn from it
    # Split at the deepest hit (the concave corner of abutting walls), kept on both sides.
    deepest = int(np.argmax(ranges))
    if 0 < deepest < len(points) - 1:
        parts = ((0, deepest + 1), (deepest, len(points)))
    else:
        middle = len(points) // 2
        parts = ((0, middle), (middle, len(points)))
    return [(piece, first + held) for first, last in parts
            for piece, held in _boxes(points[first:last], ranges[first:last], grow[first:last],
                                      view)]


def uncovered(estimates: Iterable[Rectangle]) -> List[Rectangle]:
    """
    Return the estimates no other one covers, by id: the belief the planner takes.

    Of two equal estimates the lower id stays. The result depends only on the set given.
    """
    rects = sorted(estimates, key=lambda rect: rect.id)
    if len(rects) < 2:
        return rects
    b = np.array([(r.min_x, r.min_y, r.max_x, r.max_y) for r in rects])
    covers = ((b[:, None, 0] <= b[None, :, 0]) & (b[:, None, 1] <= b[None, :, 1])
              & (b[:, None, 2] >= b[None, :, 2]) & (b[:, None, 3] >= b[None, :, 3]))
    equal = (b[:, None, :] == b[None, :, :]).all(axis=2)
    order = np.arange(len(rects))
    # j covers i: a bigger one, or an equal one with a lower id.
    drops = covers & (~equal | (order[:, None] < order[None, :]))
    np.fill_diagonal(drops, False)
    covered = drops.any(axis=0)
    return [rect for rect, gone in zip(rects, covered) if not gone]


def _gaps(box: Tuple[float, float, float, float], x: float, y: float) -> Tuple[float, float]:
    """Return the point ``(x, y)``'s gaps to ``box`` along x and y (0 within its span)."""
    low_x, low_y, high_x, high_y = box
    return max(low_x - x, 0.0, x - high_x), max(low_y - y, 0.0, y - high_y)


def _backed_along(low: float, high: float, at: float, across: float, reach: float,
                  bare_low: float, bare_high: float) -> Tuple[float, float]:
    """
    Return one axis's sides ``(low, high)`` of a box moved off a robot at ``at`` on it.

    ``across`` is the robot's gap to the box along the other axis; the side facing the robot
    goes back until the robot is ``reach`` off it, never past the hits' sides ``bare_*``.
    A robot within the span, or ``reach`` or more away across, moves neither.
    """
    if across >= reach or low < at < high:
        return low, high
    need = math.sqrt(reach * reach - across * across)
    if at <= low:
        return min(bare_low, max(low, at + need)), high
    return low, max(bare_high, min(high, at - need))
