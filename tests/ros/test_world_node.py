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

"""The world knows where the robots are from their sense requests: violations and id clashes."""

import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from ros_support import point, spin_until
from swarm_route_msgs.srv import Sense
from swarm_route_util.interfaces import robot_sense_service, SENSE_SERVICE
from swarm_route_world.world_node import WorldNode

pytestmark = pytest.mark.ros

SCENARIO = """
robots: 2
obstacles:
  - {min: [5.0, 5.0], max: [7.0, 7.0]}
moving_obstacles:
  - {min: [10.0, 12.0], max: [12.0, 13.0], velocity: [2.0, 0.0]}
"""


@pytest.fixture
def world_scene(ros_context, tmp_path):
    """Yield the world node on SCENARIO, another node to ask it from, and their executor."""
    path = tmp_path / 'one.yaml'
    path.write_text(SCENARIO)
    world = WorldNode(context=ros_context,
                      parameter_overrides=[Parameter('scenario_file', value=str(path))])
    asker = Node('asker', context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(world)
    executor.add_node(asker)
    try:
        yield world, asker, executor
    finally:
        executor.shutdown()
        world.destroy_node()
        asker.destroy_node()


@pytest.fixture
def world_and_ask(world_scene):
    """Yield the world node and a function that sends one Sense request and waits."""
    world, asker, executor = world_scene
    client = asker.create_client(Sense, SENSE_SERVICE)

    def ask(robot, iteration, x, y):
        future = client.call_async(Sense.Request(robot_id=robot, iteration=iteration,
                                                 position=point(x, y)))
        spin_until(executor, future.done, what='a Sense answer')
        return future.result()

    spin_until(executor, client.service_is_ready, what='the Sense service')
    yield world, ask


def test_violations_are_counted_from_the_sensed_positions(world_and_ask):
    world, ask = world_and_ask
    for iteration, (x, y) in enumerate([(4.0, 6.0), (8.0, 6.0), (6.0, 6.0)]):
        assert ask(0, iteration, x, y).error_code == Sense.Response.ERROR_NONE
    # Step 1 jumped across the obstacle; step 2 ended inside it (its segment is inside too).
    assert world.violations == {'inside_obstacle': 1, 'segment_crossings': 2,
                                'moving_contacts': 0}
    # A repeated request (a lost answer asked for again) is answered but not counted twice.
    again = ask(0, 2, 6.0, 6.0)
    assert again.error_code == Sense.Response.ERROR_NONE and len(again.obstacles) == 1
    assert world.violations == {'inside_obstacle': 1, 'segment_crossings': 2,
                                'moving_contacts': 0}


def test_a_step_meeting_a_moving_obstacle_on_the_way_is_counted(world_and_ask):
    world, ask = world_and_ask
    # The moving box covers x in [10 + 2 t, 12 + 2 t] at time t. Going up x = 11 in step 1
    # the robot is in its rows (y in (12, 13)) for t in (1/3, 2/3) and the box holds x = 11
    # until t = 1/2: they meet, though at the step's end the box has gone past.
    assert ask(1, 0, 11.0, 11.0).error_code == Sense.Response.ERROR_NONE
    assert ask(1, 1, 11.0, 14.0).error_code == Sense.Response.ERROR_NONE
    assert world.violations == {'inside_obstacle': 0, 'segment_crossings': 0,
                                'moving_contacts': 1}
    # Up x = 9 it stays behind the box all the way: nothing more is counted.
    assert ask(0, 0, 9.0, 11.0).error_code == Sense.Response.ERROR_NONE
    assert ask(0, 1, 9.0, 14.0).error_code == Sense.Response.ERROR_NONE
    assert world.violations['moving_contacts'] == 1


def test_a_second_robot_under_one_id_is_refused(world_and_ask):
    world, ask = world_and_ask
    assert ask(1, 0, 1.0, 1.0).error_code == Sense.Response.ERROR_NONE
    twin = ask(1, 0, 1.5, 0.5)
    assert twin.error_code == Sense.Response.ERROR_ID_CLASH
    assert twin.error_msg == ('another robot uses id 1: it sensed iteration 0 at (1.000, '
                              '1.000), this request is from (1.500, 0.500); robot ids must '
                              'be unique')
    assert len(twin.obstacles) == 0
    # The first robot goes on undisturbed, and so does robot 0.
    assert ask(1, 1, 2.0, 1.5).error_code == Sense.Response.ERROR_NONE
    assert ask(0, 0, 1.5, 0.5).error_code == Sense.Response.ERROR_NONE


def test_each_robot_has_its_own_sense_service(world_scene):
    world, asker, executor = world_scene
    spin_until(executor, lambda: all(
        robot_sense_service(r) in dict(asker.get_service_names_and_types())
        for r in (0, 1)), what="the robots' sense services")
    services = dict(asker.get_service_names_and_types())
    assert robot_sense_service(2) not in services          # the scenario has 2 robots
    assert services['/robot_1/sense'] == ['swarm_route_msgs/srv/Sense']
    client = asker.create_client(Sense, robot_sense_service(1))
    spin_until(executor, client.service_is_ready, what='/robot_1/sense')
    answers = {}
    for robot in (1, 0):
        future = client.call_async(Sense.Request(robot_id=robot, position=point(6, 4.5)))
        spin_until(executor, future.done, what='a Sense answer')
        answers[robot] = future.result()
    assert answers[1].error_code == Sense.Response.ERROR_NONE
    assert [o.id for o in answers[1].obstacles] == [0]
    # Another robot's service refuses: it would be asking for robot 0 under robot 1.
    assert answers[0].error_code == Sense.Response.ERROR_MALFORMED
    assert answers[0].error_msg == 'robot 0 asked on /robot_1/sense, the service of robot 1'
