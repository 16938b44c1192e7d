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
What one robot believes of the world from its scans and the estimates its peers share.

Pure module: numpy. A robot on ``sensing: scan``, node or headless, does exactly this at
each step ``k + 1``: it hears the estimates its peers made from their scans of ``k - 1``
(the coordinator's status of ``k + 1`` relays their broadcasts of ``k``), perceives its own
scan of ``k`` against that belief (so every robot of the swarm perceives against the same
one: every estimate made from the scans up to ``k - 1``), and plans step ``k + 1`` with the
belief that now holds its own new estimates too; those reach its peers with its broadcast of
``k + 1``. The belief is :func:`perception.uncovered` of every estimate made or heard of: it
depends on the set of estimates only, never on the order they came in.

With moving obstacles (a :class:`Tracking`) the robot also tracks what moves
(:mod:`tracking`), and each scan's boxes go three ways by their verdict:

- *static* and *unsure* boxes become estimates as above (an unsure one, a box seen for the
  first time or moving along an axis nobody can tell, is also planned with, by this robot
  and for one step, grown by the speed bound along each unknown axis: whatever it is, it
  cannot come nearer in one step);
- a *moving* box becomes a sighting (:class:`world.moving.Sighting`: the box grown by the
  tracking's margin, and by the speed bound along an axis of unknown motion, with its
  estimated velocity and the scan's iteration) under its track's id, which the robot
  broadcasts; the newest sighting of an id replaces the older, and one not renewed for
  :data:`TRACK_MEMORY` iterations is forgotten;
- free-space carving: a static estimate a beam of the robot's scan ran through (a moving
  obstacle's first sight, it has left) is no longer planned with by this robot, nor is a
  sighting whose prediction for the scan's iteration a beam ran through.

What the robots all know alike (every estimate and sighting made from the scans up to
``k - 1``, nothing carved) is what a pair's judgements take, as without tracking.
"""

from dataclasses import dataclass
from typing import Iterable, List, Optional, Sequence, Set, Tuple

import numpy as np

from .obstacle_map import LOOKAHEAD, ObstacleMap
from .perception import Perception, Seen, uncovered
from .tracking import MOVING, observations, Tracker, UNSURE, Verdict
from ..world.geometry import Point, Rectangle, World
from ..world.moving import Sighting
from ..world.raycast import Pose, Scan

# How many iterations [-] a sighting is believed after the scan it came from.
TRACK_MEMORY = 2
# How many times one scan's carving is tried again on what it uncovered.
_CARVE_ROUNDS = 4

Box = Tuple[float, float, float, float]
# What a robot plans a step with: the obstacles, where the moving ones will be after it,
# what all robots know alike, and the moving obstacles' sightings (method.particle.step's).
StepKnowledge = Tuple[List[Rectangle], List[List[Rectangle]], List[Rectangle],
                      Tuple[Sighting, ...]]


@dataclass(frozen=True)
class Tracking:
    """Tracking moving obstacles: the ``world`` they bounce in, how fast they may move."""

    world: World
    speed_bound: float   # [units/iteration]: the robots' v_max


class ScanBelief:
    """One robot's perception and the estimates it knows of, its own and its peers'."""

    def __init__(self, robot_id: int, noise_sigma: float, robot_radius: float,
                 tracking: Optional[Tracking] = None):
        """Know no estimate; peers are discs of ``robot_radius`` [units]."""
        self.perception = Perception(robot_id, noise_sigma)
        self.robot_radius = robot_radius
        self.estimates = ObstacleMap()
        self._belief: List[Rectangle] = []
        self._common: List[Rectangle] = []
        self.tracking = tracking
        self.tracker = (None if tracking is None
                        else Tracker(tracking.speed_bound, noise_sigma))
        self.moving = ObstacleMap()        # the sightings made and heard of
        self.made_sightings: List[Sighting] = []   # of the last scan, for the broadcast
        self._carved: Set[int] = set()     # estimates this robot's scans ran through
        self._own: List[Rectangle] = []    # the belief without them
        self._local: List[Rectangle] = []  # the unsure boxes of the last scan, grown
        self._live: List[Sighting] = []    # the sightings believed, but those seen through
        self._common_live: List[Sighting] = []

    def hear(self, estimates: Iterable[Rectangle],
             sightings: Iterable[Sighting] = ()) -> List[Rectangle]:
        """Learn the peers' ``estimates`` (and sightings); return the estimates new to it."""
        new = self.estimates.add(estimates)
        if new:
            self._belief = uncovered(self.estimates.known)
        self.moving.see(sightings)
        return new

    def perceive(self, scan: Scan, pose: Pose, peers: Sequence[Point],
                 iteration: int = 0) -> List[Rectangle]:
        """
        Perceive ``scan``, taken at ``pose`` at ``iteration`` with ``peers`` where it saw them.

        Return the new estimates (ids of this robot's making), which the robot broadcasts;
        with tracking, its new sightings are :attr:`made_sightings`, broadcast beside them.
        """
        self._common = self._belief   # every robot perceives against the same
        if self.tracking is None:
            made = self.perception.perceive(scan, pose, peers, self.robot_radius, self._belief)
            self.hear(made)
            return made
        live = [s for s in self.moving.sightings if s.iteration >= iteration - TRACK_MEMORY]
        self._common_live = live
        seen = self.perception.observe(scan, pose, peers, self.robot_radius)
        verdicts = self.tracker.update(
            observations(seen, scan, pose, self.perception.noise_sigma), iteration,
            self._new_id)
        self._carve(seen)
        static = [box for (box, _), verdict in zip(seen.boxes, verdicts)
                  if verdict.kind != MOVING]
        made = self.perception.estimates(static, self._own, seen.view)
        self.hear(made)
        self.made_sightings = [self._sighting(box, verdict, iteration, seen)
                               for (box, _), verdict in zip(seen.boxes, verdicts)
                               if verdict.kind == MOVING]
        self.moving.see(self.made_sightings)
        self._local = [self._grown(box, verdict, 0.0, seen)
                       for (box, _), verdict in zip(seen.boxes, verdicts)
                       if verdict.kind == UNSURE]
        if self._carved:
            self._own = uncovered(r for r in self.estimates.known if r.id not in self._carved)
        else:
            self._own = self._belief
        world = self.tracking.world
        gone = self._seen_through([s.predicted(iteration, world) for s in live], seen)
        self._live = ([s for s, out in zip(live, gone) if not out]
                      + self.made_sightings)
        return made

    def _new_id(self) -> int:
        return self.perception.new_id()

    def _carve(self, seen: Seen) -> None:
        # Free-space carving: drop the estimates this scan saw through, then try those
        # they covered.
        own = (uncovered(r for r in self.estimates.known if r.id not in self._carved)
               if self._carved else self._belief)
        for _ in range(_CARVE_ROUNDS):
            through = self._seen_through(own, seen)
            if not through.any():
                break
            self._carved.update(r.id for r, out in zip(own, through) if out)
            own = uncovered(r for r in self.estimates.known if r.id not in self._carved)
        self._own = own

    @staticmethod
    def _seen_through(rects: Sequence[Rectangle], seen: Seen) -> np.ndarray:
        # Only a box within the beams' reach can be seen through: the others are not tried.
        origin, reach = seen.view.origin, seen.view.frame.scan.range_max
        through = np.zeros(len(rects), dtype=bool)
        near = [i for i, r in enumerate(rects) if r.distance_to(origin) < reach]
        if near:
            bounds = np.array([(rects[i].min_x, rects[i].min_y, rects[i].max_x, rects[i].max_y)
                               for i in near])
            through[near] = seen.view.contradicted(bounds)
        return through

    def _grown(self, box: Box, verdict: Verdict, margin: float, seen: Seen) -> Rectangle:
        # The box grown by ``margin``, and by the speed bound along an axis of unknown
        # motion, kept inside the world and backed off the robots (never past the box).
        bound = self.tracking.speed_bound
        gx, gy = (bound if v is None else margin for v in verdict.motion)
        world = self.tracking.world
        grown = (max(box[0] - gx, 0.0), max(box[1] - gy, 0.0),
                 min(box[2] + gx, world.width), min(box[3] + gy, world.height))
        if not (grown[2] > grown[0] and grown[3] > grown[1]):
            grown = box
        return Rectangle(verdict.track, *seen.view.backed_off(grown, box))

    def _sighting(self, box: Box, verdict: Verdict, iteration: int, seen: Seen) -> Sighting:
        rect = self._grown(box, verdict, self.tracker.tolerance, seen)
        velocity = tuple(0.0 if v is None else float(v) for v in verdict.motion)
        return Sighting(rect, velocity, iteration)

    @property
    def belief(self) -> List[Rectangle]:
        """Return what the robot plans with: every estimate known but those another covers."""
        return self._belief if self.tracking is None else self._own + self._local

    def planning(self, iteration: int) -> StepKnowledge:
        """
        Return what the robot plans step ``iteration`` with (after perceiving its scan).

        Without tracking: its belief, nothing ahead, the belief all perceived against, no
        sightings. With tracking, the moving obstacles' sightings are predicted to the step's
        end (and :data:`obstacle_map.LOOKAHEAD` iterations after) as in the corners mode.
        """
        if self.tracking is None:
            return self._belief, [], self._common, ()
        world = self.tracking.world
        live = self._live
        moving = [s.predicted(iteration, world) for s in live]
        ahead = [[s.predicted(iteration + j, world) for s in live]
                 for j in range(1, LOOKAHEAD + 1)] if live else []
        shared = self._common + [s.predicted(iteration, world) for s in self._common_live]
        return self.belief + moving, ahead, shared, tuple(live)
