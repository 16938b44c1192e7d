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
What the swarm of a headless run knows, and how it learns: by corners or by scans.

Pure module: numpy. :class:`Corners` is the paper's model (the world tells every robot the
corners of each obstacle within its sensor range; moving ones by their sightings);
:class:`Scans` is ``sensing: scan`` (every robot's range scan, :class:`sensors.SwarmSensors`,
and its own belief, :class:`scan_belief.ScanBelief`, as the nodes have them). Both answer the
same two questions of the lock-step loop: what each robot plans step ``k`` with, and what
they learn at the positions step ``k`` reached, so :func:`simulator.simulate_goals` runs
either.
"""

from typing import Dict, List, Optional, Sequence, Tuple

from .drive.follower import Pose
from .method.particle import ParticleState
from .scenario import ResolvedScenario, SCAN
from .sense.obstacle_map import ObstacleMap
from .sense.perception import uncovered
from .sense.scan_belief import ScanBelief, StepKnowledge, Tracking
from .world.geometry import Point, Rectangle
from .world.moving import Sighting
from .world.raycast import Pose as ScanPose
from .world.sensors import IdealHeadings, SwarmSensors

# What each robot plans a step with (by robot id), where moving obstacles will be, and what
# the swarm knows alike (None: what each robot plans with; method.particle.step's shared).
Planning = Tuple[Sequence[Sequence[Rectangle]], Sequence[Sequence[Rectangle]],
                 Optional[Sequence[Rectangle]]]


class Corners:
    """The paper's sensing: the obstacles within range, by id and corners."""

    believed: Optional[List[Rectangle]] = None   # the truth is what they know

    def __init__(self, resolved: ResolvedScenario):
        """Start knowing nothing."""
        self.resolved = resolved
        self.known = ObstacleMap()

    def look(self, states: Sequence[ParticleState], before: Optional[Sequence[Point]],
             iteration: int, poses: Optional[Sequence[Pose]] = None) -> None:
        """Learn what every robot senses where ``states`` put them at ``iteration``."""
        for state in states:
            self.known.learn(*self.resolved.sense(state.position, iteration))

    def planning(self, iteration: int) -> Planning:
        """Return the obstacles step ``iteration`` avoids (all robots know the same)."""
        scenario = self.resolved.scenario
        known = self.known.believed(iteration, scenario.world, scenario.predict_motion)
        return ([known] * scenario.robots,
                self.known.ahead(iteration, scenario.world, scenario.predict_motion), None)

    def motions(self) -> Tuple[Sighting, ...]:
        """Return the moving obstacles' sightings the steps keep clear of (all know them)."""
        return self.known.motions(self.resolved.scenario.predict_motion)

    def robots_planning(self, iteration: int) -> List[StepKnowledge]:
        """Return what each robot plans step ``iteration`` with (all know the same)."""
        obstacles, ahead, shared = self.planning(iteration)
        sightings = self.motions()
        return [(known, ahead, shared, sightings) for known in obstacles]


class Scans:
    """
    Range scans: the scans of step ``k`` are perceived as step ``k + 1`` begins.

    As in the nodes (:mod:`scan_belief`): the swarm's sensors cast every robot's scan at
    the pose it came to rest at, once the swarm goes on; each robot hears its peers'
    estimates of the step before, perceives, and plans with its own belief.
    """

    def __init__(self, resolved: ResolvedScenario):
        """Give every robot its sensor and its belief, at its start heading; nothing known."""
        scenario = resolved.scenario
        self.resolved = resolved
        self.sensors = SwarmSensors(scenario.sensor, scenario.robots, scenario.seed,
                                    scenario.robot_radius)
        self.headings = IdealHeadings()
        # With moving obstacles every robot tracks what moves (scan_belief.Tracking).
        tracking = (Tracking(scenario.world, scenario.v_max) if scenario.moving_obstacles
                    else None)
        self.beliefs = [ScanBelief(i, scenario.sensor.noise_sigma, scenario.robot_radius,
                                   tracking) for i in range(scenario.robots)]
        self.made: List[List[Rectangle]] = [[] for _ in self.beliefs]   # of the last scans
        self.made_sightings: List[List[Sighting]] = [[] for _ in self.beliefs]
        self.swarm = ObstacleMap()    # every estimate any robot made
        self.common: List[Rectangle] = []   # what every robot knows alike: the scans up to k - 1
        self._rest: Optional[Tuple[int, Dict[int, ScanPose]]] = None

    def look(self, states: Sequence[ParticleState], before: Optional[Sequence[Point]],
             iteration: int, poses: Optional[Sequence[Pose]] = None) -> None:
        """
        Note where ``states`` came to rest at ``iteration``: the scans are taken there.

        An ideal base faces the way it moved (:class:`sensors.IdealHeadings`); a driven
        base's heading is its own, in ``poses``.
        """
        if poses is None:
            at = self.headings.poses({state.robot_id: state.position for state in states})
        else:
            at = {robot: (pose.x, pose.y, pose.heading) for robot, pose in enumerate(poses)}
        self._rest = (iteration, at)

    def planning(self, iteration: int) -> Planning:
        """
        Return each robot's belief for step ``iteration``, and what they all know alike.

        Nothing is predicted to move.
        """
        if self._rest is not None and self._rest[0] == iteration - 1:
            self._perceive(*self._rest)
            self._rest = None
        return [belief.belief for belief in self.beliefs], [], self.common

    def motions(self) -> Tuple[Sighting, ...]:
        """Return no sightings: what each robot tracks is its own (:meth:`robots_planning`)."""
        return ()

    def robots_planning(self, iteration: int) -> List[StepKnowledge]:
        """Return what each robot plans step ``iteration`` with: its own belief's."""
        self.planning(iteration)
        return [belief.planning(iteration) for belief in self.beliefs]

    def _perceive(self, iteration: int, at: Dict[int, ScanPose]) -> None:
        self.perceive(self.sensors.scans(iteration, at, self.resolved.obstacles_at(iteration)),
                      at, iteration)

    def perceive(self, scans: Sequence, at: Dict[int, ScanPose], iteration: int = 0) -> None:
        """Perceive every robot's scan taken at ``at``, each hearing its peers' last first."""
        self.common = uncovered(self.swarm.known)   # what every robot perceives against
        heard, self.made = self.made, []
        sighted, self.made_sightings = self.made_sightings, []
        for robot, belief in enumerate(self.beliefs):
            belief.hear([rect for other, made in enumerate(heard) if other != robot
                         for rect in made],
                        [s for other, made in enumerate(sighted) if other != robot
                         for s in made])
            peers = [(x, y) for other, (x, y, _) in sorted(at.items()) if other != robot]
            self.made.append(belief.perceive(scans[robot], at[robot], peers, iteration))
            self.made_sightings.append(belief.made_sightings)
        self.swarm.add(rect for made in self.made for rect in made)

    @property
    def believed(self) -> List[Rectangle]:
        """Return what the swarm believed: every estimate made but those another covers."""
        return uncovered(self.swarm.known)


def knowledge(resolved: ResolvedScenario):
    """Return what the swarm of ``resolved`` knows: :class:`Corners` or :class:`Scans`."""
    return Scans(resolved) if resolved.scenario.sensing == SCAN else Corners(resolved)
