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

"""The world draws the run: latched markers on /world/markers, a path per robot."""

from nav_msgs.msg import Path
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from ros_support import point, spin_until
from swarm_route_core.world.geometry import sense
from swarm_route_msgs.srv import Sense
from swarm_route_util.interfaces import LATCHED_QOS, robot_path_topic, SENSE_SERVICE
from swarm_route_world.markers import DISCOVERED_COLOUR, UNKNOWN_COLOUR
from swarm_route_world.world_node import WorldNode
from visualization_msgs.msg import MarkerArray

pytestmark = pytest.mark.ros

ROUTES = {0: [(1.0, 1.0), (1.5, 1.75), (2.25, 2.5), (3.0, 3.125)],
          1: [(0.5, 1.5), (1.25, 2.0), (2.0, 2.75)]}


def rgba(colour):
    return (colour.r, colour.g, colour.b, colour.a)


class Viewer:
    """A subscriber to the markers and every robot's path, as RViz would subscribe."""

    def __init__(self, name, context):
        self.node = rclpy.create_node(name, context=context)
        self.markers = None
        self.paths = {}
        self.node.create_subscription(MarkerArray, '/world/markers', self._markers,
                                      LATCHED_QOS)
        for robot in ROUTES:
            self.node.create_subscription(
                Path, robot_path_topic(robot),
                lambda msg, robot=robot: self.paths.__setitem__(robot, msg), LATCHED_QOS)

    def _markers(self, msg):
        self.markers = msg

    def shows(self, routes):
        """Return True once the latest paths and robot markers are exactly ``routes``."""
        if self.markers is None or set(self.paths) != set(routes):
            return False
        robots = {m.id: (m.pose.position.x, m.pose.position.y)
                  for m in self.markers.markers if m.ns == 'robots'}
        return all(
            [(p.pose.position.x, p.pose.position.y) for p in self.paths[r].poses] == route
            and robots.get(r) == route[-1] for r, route in routes.items())


def sense_along(executor, client, routes):
    """Sense at every position of ``routes``, robot by robot, as the robots would."""
    for robot, route in routes.items():
        for iteration, position in enumerate(route):
            future = client.call_async(Sense.Request(robot_id=robot, iteration=iteration,
                                                     position=point(*position)))
            spin_until(executor, future.done, what='a Sense answer')
            assert future.result().error_code == Sense.Response.ERROR_NONE


def test_markers_and_paths_show_the_sensed_routes(ros_context):
    world = WorldNode(context=ros_context, parameter_overrides=[
        Parameter('robots', value=2), Parameter('seed', value=1)])
    discovered = world.resolved.obstacles[2]
    # Robot 1 ends beside obstacle 2, within sensor range of it.
    routes = {**ROUTES, 1: ROUTES[1] + [(discovered.min_x - 0.5, discovered.min_y - 0.5)]}
    sensed = {rect.id for route in routes.values() for p in route
              for rect in sense(p, world.resolved.obstacles, world.scenario.sensor_range)}
    assert discovered.id in sensed
    robots = rclpy.create_node('fake_robots', context=ros_context)
    client = robots.create_client(Sense, SENSE_SERVICE)
    early = Viewer('early_viewer', ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    nodes = [world, robots, early.node]
    late = None
    try:
        for node in nodes:
            executor.add_node(node)
        spin_until(executor, client.service_is_ready, what='the Sense service')
        sense_along(executor, client, routes)
        spin_until(executor, lambda: early.shows(routes), what='the routes drawn')

        # A viewer that comes later still gets the last drawing (latched).
        late = Viewer('late_viewer', ros_context)
        executor.add_node(late.node)
        nodes.append(late.node)
        spin_until(executor, lambda: late.shows(routes), what='the latched drawing')
    finally:
        executor.shutdown()
        for node in nodes:
            node.destroy_node()

    markers = late.markers.markers
    assert all(m.header.frame_id == 'world' for m in markers)
    for robot, path in late.paths.items():
        assert path.header.frame_id == 'world'
        assert all(p.header.frame_id == 'world' for p in path.poses)
    by_ns = {}
    for marker in markers[1:]:
        by_ns.setdefault(marker.ns, {})[marker.id] = marker
    assert markers[0].action == markers[0].DELETEALL
    obstacles = by_ns['obstacles']
    assert sorted(obstacles) == [r.id for r in world.resolved.obstacles]
    for rect in world.resolved.obstacles:
        box = obstacles[rect.id]
        assert (box.scale.x, box.scale.y) == (rect.max_x - rect.min_x, rect.max_y - rect.min_y)
        colour = DISCOVERED_COLOUR if rect.id in sensed else UNKNOWN_COLOUR
        assert rgba(box.color) == pytest.approx(rgba(colour))   # float32 on the wire
    assert {i: m.text for i, m in by_ns['robot_ids'].items()} == {0: '0', 1: '1'}
    scenario = world.scenario
    target = by_ns['target'][0].pose.position
    assert (target.x, target.y) == scenario.target
    disk = by_ns['completion_disk'][0]
    assert disk.scale.x == disk.scale.y == 2 * scenario.completion_radius
    region = by_ns['start_region'][0]
    assert (region.scale.x, region.scale.y) == (scenario.start_max[0] - scenario.start_min[0],
                                                scenario.start_max[1] - scenario.start_min[1])


def test_the_drawing_follows_the_current_goal(ros_context):
    # A serving swarm's second goal, to (5, 15), begins at iteration 2: from its first step on
    # the target marker is there and each path starts where the goal began.
    from swarm_route_msgs.msg import SwarmStatus
    from swarm_route_util.interfaces import STATUS_TOPIC
    world = WorldNode(context=ros_context, parameter_overrides=[
        Parameter('robots', value=2), Parameter('seed', value=1)])
    robots = rclpy.create_node('fake_swarm', context=ros_context)
    client = robots.create_client(Sense, SENSE_SERVICE)
    status = robots.create_publisher(SwarmStatus, STATUS_TOPIC, LATCHED_QOS)
    viewer = Viewer('goal_viewer', ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    nodes = [world, robots, viewer.node]
    try:
        for node in nodes:
            executor.add_node(node)
        spin_until(executor, client.service_is_ready, what='the Sense service')
        spin_until(executor, lambda: status.get_subscription_count() >= 1, what='the world')
        sense_along(executor, client, {r: route[:3] for r, route in ROUTES.items()})
        status.publish(SwarmStatus(iteration=3, phase=SwarmStatus.PHASE_RUNNING, goal=2,
                                   serving=True, target=point(5.0, 15.0)))
        spin_until(executor, lambda: world._running, what='the status at the world')
        future = client.call_async(Sense.Request(robot_id=0, iteration=3,
                                                 position=point(*ROUTES[0][3])))
        spin_until(executor, future.done, what='a Sense answer')
        status.publish(SwarmStatus(iteration=3, phase=SwarmStatus.PHASE_IDLE, goal=2,
                                   serving=True, target=point(5.0, 15.0)))
        goal_routes = {0: ROUTES[0][2:], 1: ROUTES[1][2:]}

        def drawn():
            if not viewer.shows(goal_routes):
                return False
            target = [m for m in viewer.markers.markers if m.ns == 'target'][0]
            return (target.pose.position.x, target.pose.position.y) == (5.0, 15.0)
        spin_until(executor, drawn, what='the goal drawn')
    finally:
        executor.shutdown()
        for node in nodes:
            node.destroy_node()
