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

"""``watch [HOST:]PORT``: a node beside a running swarm serves it; a client sees the run."""

import json
import signal
import subprocess

from foxglove_client import FoxgloveClient
import pytest
from test_live_view import close, entities, free_port, last_routes, positions_seen, SCENE
from test_serve_command import CLI, Lines

pytestmark = pytest.mark.ros

RUN_TIMEOUT = 240.0   # [s] a 3-robot run from launch to outcome on a loaded machine


def complete_seen(client):
    """Return the iteration of the COMPLETE status the client got, None before it."""
    return next((s['iteration'] for s in client.messages.get('/swarm/status_json', [])
                 if s['phase'] == 'COMPLETE'), None)


def last_seen(client):
    """Return each robot's last iteration whose position the client got."""
    last = {}
    for robot, iteration in positions_seen(client):
        last[robot] = max(iteration, last.get(robot, -1))
    return last


def test_watch_beside_a_run_serves_its_routes_drifts_and_waypoints(ros_domain_id, tmp_path):
    port = free_port()
    watch = subprocess.Popen(CLI + ['watch', str(port)], cwd=tmp_path, stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True)
    lines = Lines(watch)
    try:
        client = FoxgloveClient(port, timeout=60.0)
        assert client.read(lambda c: SCENE in c.channels, 10.0)
        client.subscribe(SCENE, '/swarm/status_json')
        lines.wait_for('serving the live scene to Foxglove', 30.0)
        # Seed 5: three robots COMPLETE after 40 iterations, with drifts. The client reads
        # while the run goes on, as the app does. The run waits for the watch (--observers
        # 1): over in 0.13 s once gathered, at load 8 it had ended before the watch had
        # discovered its nodes, and the watch served nothing of it.
        run = subprocess.Popen(CLI + ['run', '--robots', '3', '--seed', '5', '--observers', '1',
                                      '--json', 'result.json'], cwd=tmp_path,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            assert client.read(lambda c: complete_seen(c) is not None and all(
                (r, complete_seen(c)) in positions_seen(c) for r in range(3)), RUN_TIMEOUT), (
                    complete_seen(client), last_seen(client), run.poll(), lines.seen)
            out, err = run.communicate(timeout=60.0)
        finally:
            if run.poll() is None:
                run.kill()
        assert run.returncode == 0, out + err
        result = json.loads((tmp_path / 'result.json').read_text())
        assert complete_seen(client) == result['iterations']
        client.close()
        watch.send_signal(signal.SIGINT)
        assert watch.wait(timeout=30.0) == 0, lines.seen
    finally:
        if watch.poll() is None:
            watch.kill()
    routes = {robot['id']: robot['route'] for robot in result['robots']}
    seen = positions_seen(client)
    assert seen.keys() == {(r, k) for r, route in routes.items() for k in range(len(route))}
    for (robot, iteration), position in seen.items():
        assert close([position], [routes[robot][iteration]]), (robot, iteration)
    for robot, route in last_routes(client).items():
        assert close(route, routes[robot]), robot
    # A drift event where each drift began: the position before the drift step.
    drifts = {(e['id'], tuple(e['lines'][0]['points'][0].get(c, 0.0) for c in 'xy'))
              for e in entities(client, SCENE) if e['id'].startswith('drift_')}
    expected = set()
    for robot in result['robots']:
        for n, k in enumerate(robot['drift_steps']):
            x, y = robot['route'][k - 1]
            expected.add((f"drift_{robot['id']}_{n}", (x - 0.2, y - 0.2)))
    assert expected and len(drifts) == len(expected)
    for (name, corner), (want, want_corner) in zip(sorted(drifts), sorted(expected)):
        assert name == want and close([corner], [want_corner]), name
    # On an ideal base each step's waypoint is where the step ended.
    waypoints = [e for e in entities(client, SCENE) if e['id'].startswith('waypoint_')]
    assert waypoints
    for entity in waypoints:
        k = int({kv['key']: kv['value'] for kv in entity['metadata']}['iteration'])
        p = entity['cubes'][0]['pose']['position']
        assert close([(p.get('x', 0.0), p.get('y', 0.0))], [routes[int(entity['id'][9:])][k]])
    # The global best drawn last is the last status's.
    status = client.messages['/swarm/status_json'][-1]
    best = [e for e in entities(client, SCENE) if e['id'] == 'global_best'][-1]
    p = best['spheres'][0]['pose']['position']
    assert close([(p.get('x', 0.0), p.get('y', 0.0))],
                 [(status['global_best']['x'], status['global_best']['y'])])


def test_watch_refuses_a_port_in_use_in_one_line(ros_domain_id, tmp_path):
    import socket
    with socket.socket() as taken:
        taken.bind(('127.0.0.1', 0))
        taken.listen()
        port = taken.getsockname()[1]
        done = subprocess.run(CLI + ['watch', str(port)], cwd=tmp_path, capture_output=True,
                              text=True, timeout=60.0)
    assert done.returncode == 2, done.stdout + done.stderr
    last = done.stderr.strip().splitlines()[-1]
    assert f'127.0.0.1:{port}: cannot listen there' in last, last
