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
Tracking what moves: a robot's boxes of successive scans associated, their motion estimated.

Pure module: numpy. With moving obstacles a scan's boxes (:meth:`perception.Perception.observe`)
are not all static: each robot keeps a *track* per box of its previous scan and, at each
scan, associates every new box with the track it most likely continues, deterministically:

1. :func:`observations`: each box with its hits' own bounding box (``bare``) and, per side,
   whether that side is the obstacle's own face or corner (*reliable*): a side the robot
   faces (it is beyond it) where the hits make a face across that axis, or one whose extreme
   hit ends its segment, is seen at no grazing angle and is neither near the range's end (a
   face running out of range) nor beside a beam that stopped nearer or read nothing (a face
   hidden by something in front, or a dropout);
2. :meth:`Tracker.update`: a box goes on a track of the previous scan whose box lies within
   the speed bound of it (obstacles move no faster than the robots, as ``sweeps.unseen_reach``
   assumes), the nearest pairs first; along each axis the track's displacement is the mean
   shift of the sides reliable in both boxes (unknown if none is: then the axis's last known
   velocity, if any);
3. the box's verdict: *static* if both axes are known and neither moved more than
   :func:`static_tolerance`; *moving* if an axis moved more; otherwise *unsure* (a new box,
   or an axis unknown). A moving box keeps its track's id from scan to scan.

What the belief does with the verdicts is :mod:`scan_belief`'s.
"""

from dataclasses import dataclass
import math
from typing import Callable, List, Optional, Sequence, Tuple

import numpy as np

from .perception import Seen
from ..world.raycast import NOISE_BOUND_SIGMAS, Pose, Scan

Box = Tuple[float, float, float, float]
# Per axis, a velocity [units/iteration], or None: not known.
Motion = Tuple[Optional[float], Optional[float]]

# A hit this near [units] the range's end may be where a face runs out of range.
CUT_MARGIN = 0.1
# A neighbouring beam that stopped this much [units] nearer hides what lies beyond the hit.
OCCLUSION = 0.05
# A face's end is seen at no grazing angle if its last two hits lie within this many beam
# spacings (the arc between their beams at that range) of each other.
GRAZING = 3.0
# What a static box seen twice may seem to move [units] without noise: the beam spacing at
# the range's end, on either scan.
STATIC_SLACK = 0.08


def static_tolerance(sigma: float) -> float:
    """Return how far [units] a static box's reliable sides may seem to shift in one scan."""
    return STATIC_SLACK + 2.0 * NOISE_BOUND_SIGMAS * sigma


@dataclass(frozen=True)
class Observation:
    """One box of a scan: as perceived (``box``), its hits' bounds, its reliable sides."""

    box: Box
    bare: Box
    reliable: Tuple[bool, bool, bool, bool]   # min_x, min_y, max_x, max_y


@dataclass(frozen=True)
class Verdict:
    """What tracking says of one observation: its track, kind and motion."""

    track: int
    kind: str           # 'static', 'moving' or 'unsure'
    motion: Motion


STATIC, MOVING, UNSURE = 'static', 'moving', 'unsure'


def observations(seen: Seen, scan: Scan, pose: Pose, sigma: float) -> List[Observation]:
    """Return the observations of the boxes of ``seen`` (a scan taken at ``pose``)."""
    hits = seen.hits
    raw = scan.ranges.astype(float)
    count = len(raw)
    full = scan.angle_increment * count >= 2.0 * math.pi - 1e-6
    hidden = OCCLUSION + 2.0 * NOISE_BOUND_SIGMAS * sigma
    cut = scan.range_max - CUT_MARGIN
    flat = 1e-6 + 2.0 * NOISE_BOUND_SIGMAS * sigma
    out = []
    for box, held in seen.boxes:
        points = hits.points[held]
        low, high = points.min(axis=0), points.max(axis=0)
        bare = (float(low[0]), float(low[1]), float(high[0]), float(high[1]))
        reliable = []
        for side in range(4):
            axis, lower = side % 2, side < 2
            if (pose[axis] < bare[side]) if lower else (pose[axis] > bare[side]):
                # The face towards the robot, if the hits there are one across this axis.
                reliable.append(_face(points, axis, bare[side], flat))
                continue
            at = int(np.argmin(points[:, axis]) if lower else np.argmax(points[:, axis]))
            reliable.append(_corner(hits, held, at, raw, full, cut, hidden,
                                    scan.angle_increment))
        out.append(Observation(box, bare, tuple(reliable)))
    return out


def _face(points: np.ndarray, axis: int, side: float, flat: float) -> bool:
    # True if the hits within ``flat`` of ``side`` (on ``axis``) are a face across it: two
    # or more, spread wider along the face than across it (not a face seen edge-on).
    near = points[np.abs(points[:, axis] - side) <= flat]
    if len(near) < 2:
        return False
    return bool(np.ptp(near[:, 1 - axis]) > np.ptp(near[:, axis]))


def _corner(hits, held: np.ndarray, at: int, raw: np.ndarray, full: bool, cut: float,
            hidden: float, increment: float) -> bool:
    # True if the box's extreme hit ``held[at]`` is where its face ends: the segment's first
    # or last hit, not seen at a grazing angle (its neighbour within GRAZING beam spacings),
    # with nothing hiding what lies beyond it (the next beam stopped no nearer, read).
    if len(held) < 2 or at not in (0, len(held) - 1):
        return False
    hit, inner = held[at], held[1 if at == 0 else -2]
    reach = hits.ranges[hit]
    if reach >= cut:
        return False
    step = float(np.hypot(*(hits.points[hit] - hits.points[inner])))
    if step > GRAZING * reach * increment * abs(int(hits.beams[hit]) - int(hits.beams[inner])):
        return False
    count = len(raw)
    beyond = int(hits.beams[hit]) + (int(hits.beams[hit]) - int(hits.beams[inner]) > 0
                                     and 1 or -1)
    if not full and not 0 <= beyond < count:
        return False
    value = raw[beyond % count]
    return not (math.isnan(value) or value < reach - hidden)


@dataclass(frozen=True)
class Track:
    """A box of the previous scan: its track id, bounds, reliable sides and motion."""

    id: int  # noqa: A003, as obstacles' ids
    bare: Box
    reliable: Tuple[bool, bool, bool, bool]
    motion: Motion


class Tracker:
    """One robot's tracks: the boxes of its previous scan, and what each did."""

    def __init__(self, speed_bound: float, sigma: float):
        """Track nothing; obstacles move at most ``speed_bound`` [units/iteration]."""
        if not (math.isfinite(speed_bound) and speed_bound > 0.0):
            raise ValueError(f'tracking: speed_bound must be positive (got {speed_bound!r})')
        self.speed_bound = speed_bound
        self.tolerance = static_tolerance(sigma)
        self.tracks: List[Track] = []
        self.iteration: Optional[int] = None

    def update(self, seen: Sequence[Observation], iteration: int,
               new_id: Callable[[], int]) -> List[Verdict]:
        """
        Associate the observations of the scan of ``iteration``; return their verdicts.

        Only the tracks of the scan of ``iteration - 1`` go on (one a robot lost sight of
        starts afresh); ``new_id()`` gives a new track its id.
        """
        previous = self.tracks if self.iteration == iteration - 1 else []
        pairs = _pairs(seen, previous, self.speed_bound)
        taken_obs, taken_track = {}, set()
        for _, i, j in pairs:
            if i not in taken_obs and j not in taken_track:
                taken_obs[i] = j
                taken_track.add(j)
        verdicts, tracks = [], []
        for i, obs in enumerate(seen):
            if i in taken_obs:
                track = previous[taken_obs[i]]
                motion = _motion(track, obs)
                ident = track.id
            else:
                motion, ident = (None, None), new_id()
            verdicts.append(Verdict(ident, self._kind(motion), motion))
            tracks.append(Track(ident, obs.bare, obs.reliable, motion))
        self.tracks, self.iteration = tracks, iteration
        return verdicts

    def _kind(self, motion: Motion) -> str:
        known = [v for v in motion if v is not None]
        if any(abs(v) > self.tolerance for v in known):
            return MOVING
        return STATIC if len(known) == 2 else UNSURE


def _pairs(seen: Sequence[Observation], tracks: Sequence[Track],
           reach: float) -> List[Tuple[float, int, int]]:
    # Every (distance of centres, observation, track) within reach of each other, nearest
    # first (ties by index: deterministic).
    pairs = []
    for i, obs in enumerate(seen):
        for j, track in enumerate(tracks):
            gap_x = max(track.bare[0] - obs.bare[2], obs.bare[0] - track.bare[2], 0.0)
            gap_y = max(track.bare[1] - obs.bare[3], obs.bare[1] - track.bare[3], 0.0)
            if math.hypot(gap_x, gap_y) > reach:
                continue
            shift = [0.0 if v is None else v for v in track.motion]
            dx = 0.5 * (obs.bare[0] + obs.bare[2] - track.bare[0] - track.bare[2]) - shift[0]
            dy = 0.5 * (obs.bare[1] + obs.bare[3] - track.bare[1] - track.bare[3]) - shift[1]
            pairs.append((math.hypot(dx, dy), i, j))
    return sorted(pairs)


def _motion(track: Track, obs: Observation) -> Motion:
    # Per axis, the mean shift of the sides reliable in both boxes; else the track's last.
    motion = []
    for axis in range(2):
        shifts = [obs.bare[side] - track.bare[side] for side in (axis, axis + 2)
                  if track.reliable[side] and obs.reliable[side]]
        motion.append(sum(shifts) / len(shifts) if shifts else track.motion[axis])
    return motion[0], motion[1]
