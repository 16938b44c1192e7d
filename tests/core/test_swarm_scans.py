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

"""A swarm's scans in lock-step: what each robot sees and when the others hear of it."""

import math

from swarm_route_core.sense.perception import ESTIMATE_ID_BLOCK, Perception, uncovered
from swarm_route_core.sense.swarm_scans import heading_after, SwarmScans
from swarm_route_core.world.geometry import Rectangle
from swarm_route_core.world.raycast import cast, Sensor

SQUARE = Rectangle(0, 5.0, 5.0, 7.0, 7.0)


def test_an_ideal_base_faces_the_way_it_moved_and_keeps_its_heading_standing_still():
    assert heading_after((0.0, 0.0), (0.0, 1.0), 0.3) == math.pi / 2
    assert heading_after((1.0, 1.0), (1.0, 1.0), 0.3) == 0.3


def test_estimates_of_a_step_join_the_belief_only_after_every_robot_perceived():
    scans = SwarmScans(Sensor(), 2, 1, 0.15)
    poses = [(4.0, 6.0, 0.0), (4.0, 5.8, 0.0)]   # both see the face x = 5
    positions = [(4.0, 6.0), (4.0, 5.8)]
    made = scans.sense(poses, positions, [SQUARE])
    # Robot 1 perceived against the belief before the step (empty), not robot 0's estimate:
    # its own, as a robot that has not heard of robot 0's yet makes it.
    alone = Perception(1).perceive(cast(Sensor(), poses[1], [SQUARE], [positions[0]], 0.15),
                                   poses[1], [positions[0]], 0.15)
    assert made[1] == alone
    assert [e.id // ESTIMATE_ID_BLOCK for e in made[0]] == [0]
    assert scans.belief == uncovered(made[0] + made[1])
    assert scans.believed_by(0) + scans.believed_by(1) == sorted(
        scans.belief, key=lambda rect: rect.id)


def test_the_same_seed_gives_the_same_estimates_with_noise():
    sensor = Sensor(noise_sigma=0.02, dropout=0.05)

    def run():
        scans = SwarmScans(sensor, 3, 7, 0.15)
        poses = [(4.0, 6.0, 0.0), (4.5, 4.0, 1.0), (3.0, 3.0, 2.0)]
        for step in range(3):
            moved = [(x + 0.1 * step, y, h) for x, y, h in poses]
            scans.sense(moved, [(x, y) for x, y, _ in poses], [SQUARE])
        return scans.belief

    assert run() == run() and run()
