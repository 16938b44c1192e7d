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

"""Adapters between a robot's ``ParticleState`` and the ``RobotState`` broadcast."""

from typing import Iterable

from geometry_msgs.msg import Vector3
from std_msgs.msg import Header
from swarm_route_msgs.msg import RobotState
from swarm_route_world.conversions import obstacles_to_msgs, point_to_msg
from swarm_route_world.geometry import Rectangle
from swarm_route_world.moving import Sighting

from .particle import ParticleState


def state_to_msg(state: ParticleState, header: Header, discovered: Iterable[Rectangle],
                 reached: bool, sightings: Iterable[Sighting] = ()) -> RobotState:
    """
    Return the broadcast of ``state``.

    It carries the static obstacles it newly discovered, then the moving ones it has just
    seen where they are now.
    """
    return RobotState(
        header=header, robot_id=state.robot_id, iteration=state.iteration,
        position=point_to_msg(state.position),
        velocity=Vector3(x=float(state.velocity[0]), y=float(state.velocity[1]), z=0.0),
        personal_best=point_to_msg(state.personal_best),
        personal_best_fitness=float(state.personal_best_fitness),
        fitness=float(state.fitness), avoidance=int(state.avoidance),
        discovered_obstacles=obstacles_to_msgs(discovered, sightings), reached=bool(reached))
