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

"""``--foxglove``: a Foxglove WebSocket client watches a served swarm and a run, real DDS."""

import json
import socket
import subprocess
import time

from foxglove_client import FoxgloveClient, SUBPROTOCOL
import pytest
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.simulator import simulate_goals
from test_serve_command import CLI, goto, serving

pytestmark = pytest.mark.ros

SCENE, STATIC, STATUS = '/swarm/scene', '/swarm/scene/static', '/swarm/status_json'
SERVE_TIMEOUT = 90.0   # [s] from serve's start to an IDLE swarm on a loaded machine


def free_port():
    with socket.socket() as probe:
        probe.bind(('127.0.0.1', 0))
        return probe.getsockname()[1]


def rectangle(cube):
    """Return a drawn cube's footprint ``(min_x, min_y, max_x, max_y)``."""
    p, size = cube['pose']['position'], cube['size']
    return (round(p.get('x', 0.0) - size['x'] / 2, 9), round(p.get('y', 0.0) - size['y'] / 2, 9),
            round(p.get('x', 0.0) + size['x'] / 2, 9), round(p.get('y', 0.0) + size['y'] / 2, 9))


def entities(client, topic):
    """Return every entity the client got on ``topic``, in order."""
    return [e for update in client.messages.get(topic, []) for e in update.get('entities', [])]


def positions_seen(client):
    """Return ``{(robot, iteration): (x, y)}`` of every robot disc the client got."""
    seen = {}
    for entity in entities(client, SCENE):
        if entity['id'].startswith('robot_'):
            iteration = int({kv['key']: kv['value'] for kv in entity['metadata']}['iteration'])
            p = entity['cylinders'][0]['pose']['position']
            seen[int(entity['id'][6:]), iteration] = (p.get('x', 0.0), p.get('y', 0.0))
    return seen


def last_routes(client):
    """Return each robot's route as its last pieces draw it: ``{robot: [(x, y), ...]}``."""
    pieces = {}
    for entity in entities(client, SCENE):
        if entity['id'].startswith('route_'):
            robot, k = map(int, entity['id'][6:].split('_'))
            pieces[robot, k] = [(p.get('x', 0.0), p.get('y', 0.0))
                                for p in entity['lines'][0]['points']]
    routes = {}
    for (robot, k), points in sorted(pieces.items()):
        # A piece begins where the one before it ended.
        routes.setdefault(robot, []).extend(points if k == 0 else points[1:])
    return routes


def close(a, b):
    return all(abs(u - v) < 1e-9 for p, q in zip(a, b) for u, v in zip(p, q)) and \
        len(a) == len(b)


def test_a_client_sees_the_static_layer_late_and_the_goal_as_it_runs(ros_domain_id, tmp_path):
    # serve runs the safe profile unless told otherwise (issue 33).
    resolved = resolve(Scenario(robots=4, seed=2).with_profile('safe'))
    record, (outcome,) = simulate_goals(resolved, [((18.0, 18.0), 500)])
    port = free_port()
    with serving('--robots', '4', '--seed', '2', '--foxglove', str(port),
                 cwd=tmp_path) as (_, lines):
        lines.wait_for('IDLE at iteration 0', SERVE_TIMEOUT)
        # Late: the static layer was logged long before this client came.
        late = FoxgloveClient(port)
        assert late.subprotocol == SUBPROTOCOL
        assert late.read(lambda c: {SCENE, STATIC, STATUS} <= c.channels.keys(), 10.0)
        assert late.channels[SCENE]['schemaName'] == 'foxglove.SceneUpdate'
        assert late.channels[STATUS]['encoding'] == 'json'
        late.subscribe(SCENE, STATIC, STATUS)
        assert late.read(lambda c: any(e['id'] == 'obstacles_unseen' and e.get('cubes')
                                       for e in entities(c, STATIC)), 10.0), late.messages
        static = {e['id']: e for e in entities(late, STATIC)}
        drawn = sorted(rectangle(c) for c in static['obstacles_unseen']['cubes'])
        assert drawn == sorted((round(r.min_x, 9), round(r.min_y, 9), round(r.max_x, 9),
                                round(r.max_y, 9)) for r in resolved.obstacles)
        assert 'target' in static
        done = goto('18', '18')
        assert done.returncode == 0, done.stdout + done.stderr
        assert done.stdout.startswith(f'COMPLETE after {outcome.iterations} iterations')
        last = outcome.iterations
        assert late.read(lambda c: all((r, last) in positions_seen(c) for r in range(4))
                         and any(s['phase'] == 'IDLE' and s['goal'] == 1
                                 for s in c.messages.get(STATUS, [])), 30.0)
        late.close()
    seen = positions_seen(late)
    for (robot, iteration), position in seen.items():
        assert close([position], [record.routes[robot][iteration]]), (robot, iteration)
    # Every step of the goal was seen live, and each route line is the whole route.
    assert {i for r, i in seen if i > 0} == set(range(1, last + 1))
    routes = last_routes(late)
    for robot in range(4):
        assert close(routes[robot], record.routes[robot]), robot
    # The discovered obstacles are drawn apart from those not yet found.
    static = {e['id']: e for e in entities(late, STATIC)}
    found = {rectangle(c) for c in static['obstacles_discovered'].get('cubes', [])}
    unseen = {rectangle(c) for c in static['obstacles_unseen'].get('cubes', [])}
    assert found and not found & unseen and len(found | unseen) == len(resolved.obstacles)


def watched_run(folder, options, read_s, host=''):
    """
    Run ``run OPTIONS --foxglove`` with a client on the scene until it ends.

    Return the client, which read the scene for the whole run, and the result's robots.
    """
    port = free_port()
    result = folder / 'result.json'
    run = subprocess.Popen(CLI + ['run', *options, '--foxglove', f'{host}{port}', '--json',
                                  str(result)], cwd=folder, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True)
    try:
        client = FoxgloveClient(port, timeout=60.0)
        assert client.read(lambda c: SCENE in c.channels, 10.0)
        client.subscribe(SCENE)
        client.read(lambda c: False, read_s)   # until the run ends and its server with it
        out, err = run.communicate(timeout=60.0)
    finally:
        if run.poll() is None:
            run.kill()
    assert run.returncode == 0, out + err
    return client, json.loads(result.read_text())['robots']


def test_a_client_during_a_run_sees_every_route(ros_domain_id, tmp_path):
    # Seed 5: three robots COMPLETE after 40 iterations.
    client, robots = watched_run(tmp_path, ['--robots', '3', '--seed', '5'], 240.0,
                                 host='127.0.0.1:')
    routes = [robot['route'] for robot in robots]
    lines = last_routes(client)
    assert sorted(lines) == [0, 1, 2]
    for robot, route in lines.items():
        assert close(route, routes[robot]), robot


@pytest.mark.parametrize('address, message', [
    ('99999', 'PORT must be 0 to 65535, not 99999'),
    ('localhost:http', "PORT must be a number 0 to 65535, not 'http'")])
def test_a_bad_port_is_refused_in_one_line(address, message):
    done = subprocess.run(CLI + ['run', '--foxglove', address], capture_output=True,
                          text=True, timeout=60.0)
    assert done.returncode == 2 and message in done.stderr.splitlines()[-1], done.stderr


def test_a_port_in_use_is_refused_in_one_line(ros_domain_id, tmp_path):
    with socket.socket() as taken:
        taken.bind(('127.0.0.1', 0))
        taken.listen()
        port = taken.getsockname()[1]
        done = subprocess.run(CLI + ['run', '--robots', '2', '--foxglove', str(port)],
                              cwd=tmp_path, capture_output=True, text=True, timeout=60.0)
    assert done.returncode == 2, done.stdout + done.stderr
    last = done.stderr.strip().splitlines()[-1]
    assert f'127.0.0.1:{port}: cannot listen there' in last and 'in use' in last, last


def dedup(points):
    """Return ``points`` without a point equal to the one before it (a base at rest)."""
    return [p for i, p in enumerate(points) if i == 0 or p != points[i - 1]]


def test_a_client_sees_the_driven_trajectories_and_waypoints(ros_domain_id, tmp_path):
    client, robots = watched_run(tmp_path, ['--base', 'unicycle', '--robots', '2', '--seed',
                                            '2'], 300.0)
    pieces = {}
    for entity in entities(client, SCENE):
        if entity['id'].startswith('trajectory_'):
            robot, k = map(int, entity['id'][11:].split('_'))
            pieces[robot, k] = [(p.get('x', 0.0), p.get('y', 0.0))
                                for p in entity['lines'][0]['points']]
    for robot in robots:
        drawn = []
        for (r, k), points in sorted(pieces.items()):
            if r == robot['id']:
                drawn.extend(points if k == 0 else points[1:])
        driven = dedup([(x, y) for _, x, y, _ in robot['trajectory']])
        # The odometry before the robot's first broadcast (at rest at its start) may come
        # before the view follows it; every sample from the first move on is drawn.
        assert len(drawn) >= len(driven) - 1, (len(drawn), len(driven))
        assert close(drawn, driven[len(driven) - len(drawn):]), robot['id']
        # Each step's waypoint came from robot_<i>/waypoint: steps 1 to the last.
        steps = {int(e['metadata'][0]['value']) for e in entities(client, SCENE)
                 if e['id'] == f"waypoint_{robot['id']}"}
        assert set(range(1, len(robot['route']))) <= steps, sorted(steps)


def test_a_view_that_heard_no_broadcast_of_a_robot_draws_it_from_the_history(ros_context):
    # At load 8 a watch beside a 1.3 s run never matched robot 0's broadcast writer before
    # it exited; at the run's end the view asks the coordinator's history for every state
    # after the last it drew (here none were heard at all) and draws them in order.
    from geometry_msgs.msg import Point
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from swarm_route_msgs.msg import RobotState, SwarmStatus
    from swarm_route_msgs.srv import History
    from swarm_route_tools.running.live_view import LiveView
    from swarm_route_util.interfaces import HISTORY_SERVICE, LATCHED_QOS, STATUS_TOPIC

    port = free_port()
    view = LiveView(('127.0.0.1', port), 0.15, 1.0, context=ros_context)
    coordinator = Node('coordinator', context=ros_context)
    kept = {(r, k): RobotState(robot_id=r, iteration=k, position=Point(x=1.0 + k, y=2.0 * r))
            for r in (0, 1) for k in range(4)}

    def answer(request, response):
        response.states = [kept[pair] for pair in zip(request.robot_ids, request.iterations)
                           if pair in kept]
        return response
    coordinator.create_service(History, HISTORY_SERVICE, answer)
    status = coordinator.create_publisher(SwarmStatus, STATUS_TOPIC, LATCHED_QOS)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(view)
    executor.add_node(coordinator)
    try:
        client = FoxgloveClient(port, timeout=60.0)
        assert client.read(lambda c: SCENE in c.channels, 10.0)
        client.subscribe(SCENE)
        deadline = time.monotonic() + 30.0
        while not view._history.service_is_ready() and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        status.publish(SwarmStatus(iteration=3, phase=SwarmStatus.PHASE_COMPLETE,
                                   active_robots=[0, 1]))
        while len(positions_seen(client)) < len(kept) and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
            client.read(lambda c: False, 0.05)
        assert positions_seen(client) == {(r, k): (1.0 + k, 2.0 * r) for r, k in kept}
        client.close()
    finally:
        executor.shutdown()
        view.destroy_node()
        coordinator.destroy_node()


def test_a_waypoint_taken_after_the_next_broadcast_keeps_its_step():
    # Under load the view took robot 1's broadcast of step k + 1 before its waypoint of step
    # k + 1 (both waiting), and drew the waypoint as step k + 2 (steps 16 and 21 of a run
    # had none). A driven base's waypoint carries the stamp of the pose it set out from,
    # the stamp of the broadcast before it: that says its step.
    import foxglove
    from builtin_interfaces.msg import Time
    from geometry_msgs.msg import PoseStamped
    from swarm_route_msgs.msg import RobotState
    from swarm_route_tools.running.scene_feed import SceneFeed
    from std_msgs.msg import Header

    feed = SceneFeed(foxglove.Context(), 0.15, 1.0)
    steps = []
    place = feed.scene.set_waypoint

    def set_waypoint(robot, iteration, *rest):
        steps.append(iteration)
        return place(robot, iteration, *rest)
    feed.scene.set_waypoint = set_waypoint

    def step_of_waypoint():
        return str(steps[-1])
    for k in range(3):
        feed.broadcast(RobotState(robot_id=1, iteration=k, header=Header(stamp=Time(sec=10 + k))))
    feed.waypoint(1, PoseStamped(header=Header(stamp=Time(sec=12))))   # in order: step 3
    assert step_of_waypoint() == '3'
    feed.broadcast(RobotState(robot_id=1, iteration=3, header=Header(stamp=Time(sec=13))))
    feed.broadcast(RobotState(robot_id=1, iteration=4, header=Header(stamp=Time(sec=14))))
    feed.waypoint(1, PoseStamped(header=Header(stamp=Time(sec=13))))   # late: still step 4
    assert step_of_waypoint() == '4'
    # A new episode starts the robot's stamps afresh.
    feed.broadcast(RobotState(robot_id=1, iteration=0, header=Header(stamp=Time(sec=30))))
    feed.waypoint(1, PoseStamped(header=Header(stamp=Time(sec=30))))
    assert step_of_waypoint() == '1'
