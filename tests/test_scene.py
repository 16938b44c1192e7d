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

"""The live scene's pure part (swarm_route_tools.running.scene): values in, SceneUpdates out."""

import math

from foxglove.messages import SceneUpdate
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
import pytest
from swarm_route_tools.running.scene import LiveScene, robot_rgb, ROUTE_CHUNK


def _message_class():
    """Return the protobuf class of foxglove.SceneUpdate, from the SDK's own schema."""
    schema = SceneUpdate.get_schema()
    pool = descriptor_pool.DescriptorPool()
    for file in descriptor_pb2.FileDescriptorSet.FromString(bytes(schema.data)).file:
        pool.Add(file)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(schema.name))


DECODED = _message_class()


def entities(update):
    """Return ``{id: entity}`` of a SceneUpdate, as the wire carries it."""
    assert isinstance(update, SceneUpdate)
    return {entity.id: entity for entity in DECODED.FromString(update.encode()).entities}


def footprints(entity):
    return sorted((c.pose.position.x - c.size.x / 2, c.pose.position.y - c.size.y / 2,
                   c.pose.position.x + c.size.x / 2, c.pose.position.y + c.size.y / 2)
                  for c in entity.cubes)


def rgb(color):
    return (color.r, color.g, color.b)


def test_discovered_obstacles_leave_the_unseen_layer_and_repeats_send_nothing():
    scene = LiveScene(robot_radius=0.25, completion_radius=1.5)
    first = entities(scene.set_true_obstacles([(1, 1, 3, 2), (5, 5, 6, 8)]))
    assert footprints(first['obstacles_unseen']) == [(1, 1, 3, 2), (5, 5, 6, 8)]
    assert footprints(first['obstacles_discovered']) == []
    assert 'target' not in first
    assert scene.set_true_obstacles([(5, 5, 6, 8), (1, 1, 3, 2)]) is None
    found = entities(scene.discover([(5, 5, 6, 8)]))
    assert footprints(found['obstacles_unseen']) == [(1, 1, 3, 2)]
    assert footprints(found['obstacles_discovered']) == [(5, 5, 6, 8)]
    assert scene.discover([(5, 5, 6, 8)]) is None
    target = entities(scene.set_target((18, 18)))['target']
    disk, mark = target.cylinders
    assert (disk.pose.position.x, disk.pose.position.y, disk.size.x) == (18, 18, 3.0)
    assert mark.size.x == 0.25
    assert scene.set_target((18.0, 18.0)) is None


def test_a_robot_is_a_disc_heading_along_its_velocity_with_its_route_so_far():
    scene = LiveScene(robot_radius=0.5, completion_radius=1.0)
    scene.robot_moved(3, 0, (1.0, 2.0))
    update = entities(scene.robot_moved(3, 1, (2.0, 3.0), (0.0, 2.0)))
    body, route = update['robot_3'], update['route_3_0']
    assert (body.cylinders[0].pose.position.x, body.cylinders[0].pose.position.y) == (2, 3)
    assert body.cylinders[0].size.x == 1.0
    assert [(kv.key, kv.value) for kv in body.metadata] == [('iteration', '1')]
    q = body.arrows[0].pose.orientation
    assert math.isclose(2 * math.atan2(q.z, q.w), math.pi / 2)
    assert [(p.x, p.y) for p in route.lines[0].points] == [(1, 2), (2, 3)]
    assert rgb(route.lines[0].color) == rgb(body.cylinders[0].color) == robot_rgb(3)
    # A robot at rest has no arrow; an iteration going back begins a new route.
    again = entities(scene.robot_moved(3, 0, (1.0, 2.0)))
    assert len(again['robot_3'].arrows) == 0
    assert [(p.x, p.y) for p in again['route_3_0'].lines[0].points] == [(1, 2)]


def test_a_long_route_is_sent_in_pieces_and_whole_to_a_late_client():
    scene = LiveScene(0.25, 1.5)
    route = [(float(i), 0.5 * i) for i in range(2 * ROUTE_CHUNK + 7)]
    sent = []
    for i, p in enumerate(route):
        update = scene.robot_moved(1, i, p, draw=i % 3 != 0)
        if i % 3 == 0:
            assert update is None   # not drawn, yet kept
        else:
            sent.append(sorted(k for k in entities(update) if k.startswith('route_')))
    # The piece that grew, and both pieces at a boundary; never the whole route again.
    assert sent[ROUTE_CHUNK * 2 // 3 - 1:ROUTE_CHUNK * 2 // 3 + 1] == [
        ['route_1_0'], ['route_1_0', 'route_1_1']]
    assert max(len(ids) for ids in sent) == 2
    pieces = {k: e for k, e in entities(scene.moving_layer()).items() if k.startswith('route_')}
    assert sorted(pieces) == ['route_1_0', 'route_1_1', 'route_1_2']
    drawn = [(p.x, p.y) for p in pieces['route_1_0'].lines[0].points]
    for k in (1, 2):
        drawn += [(p.x, p.y) for p in pieces[f'route_1_{k}'].lines[0].points][1:]
    assert drawn == route
    # A new episode's first state deletes the old pieces but the first.
    again = DECODED.FromString(scene.robot_moved(1, 0, (0.0, 0.0)).encode())
    assert sorted(d.id for d in again.deletions) == ['route_1_1', 'route_1_2']


def test_restart_forgets_routes_and_discoveries_but_not_the_world():
    scene = LiveScene(0.25, 1.5)
    scene.set_true_obstacles([(1, 1, 2, 2)])
    scene.discover([(1, 1, 2, 2)])
    scene.robot_moved(0, 4, (3.0, 3.0))
    scene.restart()
    layer = entities(scene.static_layer())
    assert footprints(layer['obstacles_unseen']) == [(1, 1, 2, 2)]
    assert scene.routes == {} and len(layer['obstacles_discovered'].cubes) == 0


@pytest.mark.parametrize('radii', [(0.0, 1.0), (0.25, -1.0)])
def test_radii_must_be_positive(radii):
    with pytest.raises(ValueError, match='radii must be > 0'):
        LiveScene(*radii)


def test_robots_get_distinct_colours():
    colours = set(map(robot_rgb, range(12)))
    assert len(colours) == 12 and all(0 <= v <= 1 for c in colours for v in c)


def test_robot_colours_are_the_palette_of_the_markers_and_plots():
    from swarm_route_util.palette import ROBOT_RGB
    scene = LiveScene(0.25, 1.0)
    for robot in (0, 9, 10, 19, 20):
        body = entities(scene.robot_moved(robot, 0, (1.0, 1.0)))[f'robot_{robot}']
        assert rgb(body.cylinders[0].color) == pytest.approx(ROBOT_RGB[robot % 20])
    # tab10 first: robot 0 is matplotlib's 'tab:blue', as the route plots always drew it.
    assert ROBOT_RGB[0] == (31 / 255, 119 / 255, 180 / 255)
    assert len(set(ROBOT_RGB)) == 20


def test_a_drift_event_marks_where_the_drift_began():
    scene = LiveScene(0.25, 1.0)
    scene.robot_moved(2, 0, (1.0, 1.0))
    scene.robot_moved(2, 1, (1.5, 1.0))
    update = entities(scene.robot_moved(2, 2, (2.0, 2.0), drifted=True))
    cross = update['drift_2_0']
    points = [(p.x, p.y) for p in cross.lines[0].points]
    # The cross's two strokes meet where the robot was before the drift: (1.5, 1.0).
    assert [((a[0] + b[0]) / 2, (a[1] + b[1]) / 2) for a, b in (points[:2], points[2:])] == \
        [(1.5, 1.0), (1.5, 1.0)]
    assert {(kv.key, kv.value) for kv in cross.metadata} == {('robot', '2'), ('iteration', '2')}
    assert 'drift_2_1' in entities(scene.robot_moved(2, 3, (2.5, 2.0), drifted=True))
    assert not any(k.startswith('drift_') for k in entities(scene.robot_moved(2, 4, (3, 2))))
    # A late client gets both; a new episode deletes them.
    assert {'drift_2_0', 'drift_2_1'} <= entities(scene.moving_layer()).keys()
    again = DECODED.FromString(scene.robot_moved(2, 0, (1.0, 1.0)).encode())
    assert {'drift_2_0', 'drift_2_1'} <= {d.id for d in again.deletions}
    assert not any(k.startswith('drift_') for k in entities(scene.moving_layer()))


def test_the_waypoint_and_the_global_best_are_kept_for_a_late_client():
    scene = LiveScene(0.25, 1.0)
    waypoint = entities(scene.set_waypoint(4, 7, (3.0, 5.0)))['waypoint_4']
    assert (waypoint.cubes[0].pose.position.x, waypoint.cubes[0].pose.position.y) == (3, 5)
    assert [(kv.key, kv.value) for kv in waypoint.metadata] == [('iteration', '7')]
    best = entities(scene.set_global_best((6.0, 7.0), 2.5, 4, 7))['global_best']
    assert (best.spheres[0].pose.position.x, best.spheres[0].pose.position.y) == (6, 7)
    assert {kv.key: kv.value for kv in best.metadata} == {
        'fitness': '2.5', 'robot': '4', 'iteration': '7'}
    assert scene.set_global_best((6.0, 7.0), 2.5, 4, 8) is None   # unchanged: nothing sent
    assert scene.set_waypoint(4, 8, (3.5, 5.0), draw=False) is None
    late = entities(scene.moving_layer())
    assert late['waypoint_4'].cubes[0].pose.position.x == 3.5
    # On an ideal base the waypoint is where the step ended, in the robot's own update.
    moved = entities(scene.robot_moved(4, 8, (4.0, 5.5), waypoint=True))
    assert (moved['waypoint_4'].cubes[0].pose.position.x, [
        (kv.key, kv.value) for kv in moved['waypoint_4'].metadata]) == (4.0, [('iteration', '8')])
    assert 'waypoint_4' not in entities(scene.robot_moved(4, 9, (4.5, 5.5)))
    assert late['global_best'].spheres[0].pose.position.x == 6.0


def test_a_driven_trajectory_grows_in_pieces_and_a_base_at_rest_sends_nothing():
    scene = LiveScene(0.25, 1.0)
    samples = [(0.1 * i, 0.0) for i in range(ROUTE_CHUNK + 3)]
    for point in samples:
        update = entities(scene.base_moved(5, point))
        assert all(k.startswith('trajectory_5_') for k in update)
    assert scene.base_moved(5, samples[-1]) is None
    pieces = {k: e for k, e in entities(scene.moving_layer()).items()
              if k.startswith('trajectory_')}
    assert sorted(pieces) == ['trajectory_5_0', 'trajectory_5_1']
    drawn = [(p.x, p.y) for p in pieces['trajectory_5_0'].lines[0].points]
    drawn += [(p.x, p.y) for p in pieces['trajectory_5_1'].lines[0].points][1:]
    assert drawn == samples
    assert rgb(pieces['trajectory_5_0'].lines[0].color) == pytest.approx(robot_rgb(5))
