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

"""The swarm's sensors and a robot's belief in lock-step: what each sees, and when it hears."""

from dataclasses import replace
import math

from swarm_route_core.headless_sensing import Scans
from swarm_route_core.method.particle import ParticleState
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.sense.perception import ESTIMATE_ID_BLOCK, Perception, uncovered
from swarm_route_core.sense.scan_belief import ScanBelief
from swarm_route_core.world.geometry import Rectangle
from swarm_route_core.world.raycast import cast, Sensor
from swarm_route_core.world.sensors import (heading_after, IdealHeadings, START_HEADING,
                                            SwarmSensors)

SQUARE = Rectangle(0, 5.0, 5.0, 7.0, 7.0)


def test_an_ideal_base_faces_the_way_it_moved_and_keeps_its_heading_standing_still():
    assert heading_after((0.0, 0.0), (0.0, 1.0), 0.3) == math.pi / 2
    assert heading_after((1.0, 1.0), (1.0, 1.0), 0.3) == 0.3
    headings = IdealHeadings()
    assert headings.poses({0: (1.0, 1.0)}) == {0: (1.0, 1.0, START_HEADING)}
    assert headings.poses({0: (1.0, 2.0)}) == {0: (1.0, 2.0, math.pi / 2)}
    assert headings.poses({0: (1.0, 2.0)}) == {0: (1.0, 2.0, math.pi / 2)}


def test_a_scan_is_cast_once_an_iteration_and_sees_the_peers_where_they_are():
    sensors = SwarmSensors(Sensor(noise_sigma=0.02, dropout=0.05), 2, 3, 0.15)
    poses = {0: (4.0, 6.0, 0.0), 1: (4.0, 5.0, 0.0)}
    first = sensors.scans(1, poses, [SQUARE])
    again = sensors.scans(1, {0: (1.0, 1.0, 0.0), 1: (2.0, 2.0, 0.0)}, [])
    assert again is first                      # the same iteration: nothing cast or drawn
    fresh = SwarmSensors(Sensor(noise_sigma=0.02, dropout=0.05), 2, 3, 0.15)
    assert all((fresh.scans(1, poses, [SQUARE])[r].ranges == first[r].ranges)
               [~(first[r].ranges != first[r].ranges)].all() for r in poses)
    # Noise-free, robot 1 sees robot 0's disc straight ahead... of nothing: it faces +x, and
    # the peer is at +y; beam towards +y (pi / 2) meets the disc 1 - 0.15 away.
    plain = SwarmSensors(Sensor(beams=4), 2, 3, 0.15).scans(0, poses, [])
    assert plain[1].ranges[3] == plain[1].ranges.dtype.type(0.85)


def _at(robot, position):
    return ParticleState(robot, 0, position, (0.0, 0.0), position, math.inf, math.inf)


def test_own_estimates_count_at_once_a_peers_a_step_later():
    scenario = Scenario(robots=2, seed=1, sensing='scan', robot_radius=0.15)
    starts = ((4.0, 6.0), (4.0, 5.8))             # both see the face x = 5
    scans = Scans(replace(resolve(scenario), obstacles=(SQUARE,), starts=starts))
    states = [_at(i, p) for i, p in enumerate(starts)]
    scans.look(states, None, 0)
    beliefs, _, common = scans.planning(1)
    assert common == []                        # nobody knew anything before the scans of 0
    assert [[rect.id // ESTIMATE_ID_BLOCK for rect in belief] for belief in beliefs] == [[0], [1]]
    # Robot 1 perceived without robot 0's estimate: nobody had heard of it yet.
    pose = (4.0, 5.8, START_HEADING)
    alone = Perception(1).perceive(cast(Sensor(), pose, [SQUARE], [starts[0]], 0.15), pose,
                                   [starts[0]], 0.15)
    assert scans.made[1] == alone
    first = scans.made
    moved = [_at(0, (4.2, 6.0)), _at(1, (4.0, 5.6))]
    scans.look(moved, starts, 1)
    beliefs, _, common = scans.planning(2)
    assert common == uncovered(first[0] + first[1])   # what all perceived the scans of 1 with
    # Step 2: every estimate of the scans of 0 (the peer's heard through the status of 2)
    # and its own of the scan of 1; the peer's of the scan of 1 comes with the status of 3.
    for robot, belief in enumerate(beliefs):
        assert belief == uncovered(first[0] + first[1] + scans.made[robot])
    assert scans.believed == uncovered(scans.swarm.known)
    assert scans.planning(2) == (beliefs, [], common)     # perceived once


def test_a_belief_depends_on_the_estimates_not_their_order():
    made = Perception(0).perceive(cast(Sensor(), (4.0, 6.0, 0.0), [SQUARE]), (4.0, 6.0, 0.0))
    later = Perception(1).perceive(cast(Sensor(), (6.0, 4.0, 0.0), [SQUARE]), (6.0, 4.0, 0.0))
    one, two = ScanBelief(2, 0.0, 0.15), ScanBelief(2, 0.0, 0.15)
    one.hear(made)
    one.hear(later)
    two.hear(later + made)
    assert one.belief == two.belief and one.belief
    assert one.hear(made) == []                # known ids are nothing new


def test_a_scan_believed_already_is_nothing_new():
    belief = ScanBelief(0, 0.0, 0.0)
    pose = (4.0, 6.0, 0.0)
    # The belief it perceives against holds its own estimates: a second look adds none.
    scan = cast(Sensor(beams=360, range_max=2.0), pose, [SQUARE])
    assert len(belief.perceive(scan, pose, [])) == 1
    assert belief.perceive(scan, pose, []) == []
