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
:class:`Scans` is ``sensing: scan`` (every robot's range scan and perception,
:class:`swarm_scans.SwarmScans`). Both answer the same two questions of the lock-step loop:
what the robots plan step ``k`` with, and what they learn at the positions step ``k``
reached, so :func:`simulator.simulate_goals` runs either.
"""

from typing import List, Optional, Sequence, Tuple

from .drive.follower import Pose
from .drive.lockstep import START_HEADING
from .method.particle import ParticleState
from .scenario import ResolvedScenario, SCAN
from .sense.obstacle_map import ObstacleMap
from .sense.swarm_scans import heading_after, SwarmScans
from .world.geometry import Point, Rectangle

Planning = Tuple[Sequence[Rectangle], Sequence[Sequence[Rectangle]]]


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
        """Return the obstacles step ``iteration`` avoids, and where moving ones will be."""
        scenario = self.resolved.scenario
        return (self.known.believed(iteration, scenario.world, scenario.predict_motion),
                self.known.ahead(iteration, scenario.world, scenario.predict_motion))


class Scans:
    """Range scans: every robot scans where it got to and perceives; estimates are shared."""

    def __init__(self, resolved: ResolvedScenario):
        """Give every robot its sensor, at its start heading; the belief is empty."""
        scenario = resolved.scenario
        self.resolved = resolved
        self.scans = SwarmScans(scenario.sensor, scenario.robots, scenario.seed,
                                scenario.robot_radius)
        self.headings = [START_HEADING] * scenario.robots

    def look(self, states: Sequence[ParticleState], before: Optional[Sequence[Point]],
             iteration: int, poses: Optional[Sequence[Pose]] = None) -> None:
        """
        Scan and perceive at the positions ``states`` reached at ``iteration``.

        ``before`` are the positions at ``iteration - 1`` (None at the start), which give
        an ideal base's heading (it faces the way it moved); ``poses`` a driven base's,
        whose heading is its own. Every robot sees its peers where they are now.
        """
        here = [state.position for state in states]
        before = here if before is None else before
        if poses is None:
            self.headings = [heading_after(old, new, heading) for old, new, heading
                             in zip(before, here, self.headings)]
            at = [(x, y, heading) for (x, y), heading in zip(here, self.headings)]
        else:
            at = [(pose.x, pose.y, pose.heading) for pose in poses]
        self.scans.sense(at, here, self.resolved.obstacles_at(iteration))

    def planning(self, iteration: int) -> Planning:
        """Return the belief (static estimates; nothing is predicted to move)."""
        return self.scans.belief, []

    @property
    def believed(self) -> List[Rectangle]:
        """Return the swarm's belief."""
        return self.scans.belief


def knowledge(resolved: ResolvedScenario):
    """Return what the swarm of ``resolved`` knows: :class:`Corners` or :class:`Scans`."""
    return Scans(resolved) if resolved.scenario.sensing == SCAN else Corners(resolved)
