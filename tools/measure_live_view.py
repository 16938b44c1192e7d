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
Measure what ``--foxglove`` costs a run: the same runs with and without the live server.

Run in the project's environment, in a network namespace of its own: ``eval "$(./swarm-route
env)"; python3 tools/measure_live_view.py [--robots 12] [--seeds 1 2 3] [--single-process]``.
Each seed runs ``./swarm-route run`` twice, alternating which goes first: once plain, once
with ``--foxglove`` and a WebSocket client (tests/ros/foxglove_client.py) subscribed to every
channel for the whole run, as the Foxglove app would be. Printed per run: the wall time of
the run (``wall_time_s`` of its result JSON, from the launch to the outcome), the time of
its iterations (``timing.iterations_s``, RUNNING to the outcome) and the frames the client
received (counted while they come, decoded after the run: the app's work is not the
server's); then the medians and the relative cost. Exits 1 if a run failed or the two runs
of a seed differ in iterations.

The live run's client also times what it receives (the issue's goal: a client sees each
iteration within 100 ms of the status that started it): for every RUNNING status of
iteration ``k``, from the status's stamp (the coordinator's clock, this machine's) to the
client holding it on ``/swarm/status_json``, and to the client holding every robot's
iteration-``k`` disc on ``/swarm/scene`` (which includes the robots' own step: they compute
it after that status). Printed: the median, the 95th percentile and the largest of each.

``--in-process`` measures the server alone, steadier than the runs: a headless run's states
and statuses (real ``swarm_route_msgs`` messages) fed through the live view's
:class:`SceneFeed` with a Foxglove server of its own and a client subscribed to every channel
in another process; printed is the CPU time of this process (the feed and the SDK server's
threads) per broadcast and per iteration of the run.
"""

import argparse
import json
from pathlib import Path
import socket
import statistics
import struct
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'tests' / 'ros'))
from foxglove_client import FoxgloveClient  # noqa: E402, I100

CLI = [sys.executable, '-m', 'swarm_route_tools.cli']


def free_port() -> int:
    """Return a TCP port free on 127.0.0.1 now."""
    with socket.socket() as probe:
        probe.bind(('127.0.0.1', 0))
        return probe.getsockname()[1]


class TimedClient(FoxgloveClient):
    """A client that notes when each message came and decodes them only after the run."""

    def __init__(self, *args, **kwargs):
        """Connect as FoxgloveClient does, counting frames (no decoding while they come)."""
        self._raw = []   # (time [s], log time [s], subscription id, payload)
        super().__init__(*args, decode=False, **kwargs)

    def _take(self, frame):
        frames = self.frames
        super()._take(frame)
        if self.frames > frames:
            subscription, logged = struct.unpack_from('<IQ', frame, 1)
            self._raw.append((time.time(), logged * 1e-9, subscription, frame[13:]))

    def received(self):
        """Return ``(time [s], log time [s], topic, message)`` of every message, in order."""
        return [(at, logged, self._decoders[s][0], self._decoders[s][1](payload))
                for at, logged, s, payload in self._raw]


def latencies(received, robots: int):
    """
    Return [s] from each RUNNING status's stamp to the client seeing it, and its robots.

    The first is a list of ``(to the server's log call, to the client)`` pairs.
    """
    stamps, status_seen, robots_seen = {}, [], {}
    for at, logged, topic, message in received:
        if topic == '/swarm/status_json' and message['phase'] == 'RUNNING':
            stamps.setdefault(message['iteration'], message['stamp'])
            status_seen.append((logged - message['stamp'], at - message['stamp']))
        elif topic == '/swarm/scene':
            for entity in message.get('entities', []):
                if entity['id'].startswith('robot_') and entity.get('metadata'):
                    k = int(entity['metadata'][0]['value'])
                    robots_seen.setdefault(k, []).append(at)
    whole = [max(times) - stamps[k] for k, times in robots_seen.items()
             if k in stamps and len(times) >= robots]
    return status_seen, whole


def one_run(folder: Path, robots: int, seed: int, live: bool, mode: list):
    """Run once; return (wall time [s], iterations' time [s], iterations, client or None)."""
    result = Path(tempfile.mkdtemp(dir=folder)) / 'result.json'
    port = free_port()
    extra = ['--foxglove', str(port)] if live else []
    run = subprocess.Popen(CLI + ['run', '--robots', str(robots), '--seed', str(seed),
                                  '--json', str(result), *mode, *extra],
                           cwd=folder, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True)
    client = None
    try:
        if live:
            client = TimedClient(port, timeout=120.0)
            client.read(lambda c: len(c.channels) >= 3, 30.0)
            client.subscribe(*client.channels)
            client.read(lambda c: False, 600.0)   # until the run ends
        out, err = run.communicate(timeout=600.0)
    finally:
        if run.poll() is None:
            run.kill()
    if run.returncode not in (0, 1):   # complete or not, but no failure
        raise SystemExit(f'seed {seed} {"live" if live else "plain"}: exit {run.returncode}'
                         f'\n{out}{err}')
    data = json.loads(result.read_text())
    if 'iterations_s' not in data.get('timing', {}):
        raise SystemExit(f'seed {seed}: the run has no timing\n{out}{err}')
    return data['wall_time_s'], data['timing']['iterations_s'], data['iterations'], client


CLIENT = """
import sys
sys.path.insert(0, sys.argv[2])
from foxglove_client import FoxgloveClient
client = FoxgloveClient(int(sys.argv[1]), timeout=30.0, decode=False)
client.read(lambda c: len(c.channels) >= 3, 30.0)
client.subscribe(*client.channels)
client.read(lambda c: False, 600.0)
print(client.frames, flush=True)
"""


def feed_cost(robots: int, seed: int) -> str:
    """Return a line: the CPU time [ms] the live server spends per broadcast and iteration."""
    import foxglove
    from geometry_msgs.msg import Point, Vector3
    from swarm_route_core.scenario import resolve, Scenario
    from swarm_route_core.simulator import simulate
    from swarm_route_msgs.msg import RobotState, SwarmStatus
    from swarm_route_tools.running.scene_feed import SceneFeed
    resolved = resolve(Scenario(robots=robots, seed=seed))
    record = simulate(resolved)
    s = resolved.scenario
    context = foxglove.Context()
    server = foxglove.start_server(name='measure', host='127.0.0.1', port=0, context=context)
    feed = SceneFeed(context, s.robot_radius, s.arrival_radius)
    client = subprocess.Popen([sys.executable, '-c', CLIENT, str(server.port),
                               str(Path(__file__).resolve().parents[1] / 'tests' / 'ros')],
                              stdout=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60.0
    while not (feed.scene_channel.has_sinks() and feed.status_channel.has_sinks()):
        if time.monotonic() > deadline:
            raise SystemExit('the client did not subscribe within 60 s')
        time.sleep(0.05)
    target = Point(x=s.target[0], y=s.target[1])
    start = time.process_time()
    for k in range(record.iterations + 1):
        feed.status(SwarmStatus(iteration=k, phase=SwarmStatus.PHASE_RUNNING, target=target,
                                active_robots=list(range(robots)),
                                global_best=Point(x=record.routes[0][k][0],
                                                  y=record.routes[0][k][1])))
        for robot, route in enumerate(record.routes):
            step = record.avoidance[robot][k - 1] if k > 0 else 0
            feed.broadcast(RobotState(robot_id=robot, iteration=k, avoidance=int(step),
                                      position=Point(x=route[k][0], y=route[k][1]),
                                      velocity=Vector3(x=0.1, y=0.1)))
    fed = time.process_time() - start
    server.stop()
    spent = time.process_time() - start
    frames = int(client.communicate(timeout=60.0)[0].split()[-1])
    broadcasts = robots * (record.iterations + 1)
    return (f'in-process: {robots} robots, seed {seed}, {record.iterations} iterations, '
            f'{broadcasts} broadcasts, {frames} frames received: CPU {1e3 * fed:.0f} ms feeding, '
            f'{1e3 * spent:.0f} ms with the server stopped; {1e3 * spent / broadcasts:.3f} ms '
            f'a broadcast, {1e3 * spent / (record.iterations + 1):.2f} ms an iteration')


def spread(values) -> str:
    """Return the median, the 95th percentile and the largest of ``values`` [s] in ms."""
    ordered = sorted(values)
    p95 = ordered[min(len(ordered) - 1, int(0.95 * len(ordered)))]
    return (f'median {1e3 * statistics.median(ordered):.1f} ms, 95th percentile '
            f'{1e3 * p95:.1f} ms, largest {1e3 * ordered[-1]:.1f} ms ({len(ordered)})')


def main() -> int:
    """Measure; print the table and the medians."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--robots', type=int, default=12)
    parser.add_argument('--seeds', type=int, nargs='+', default=[1, 2, 3])
    parser.add_argument('--single-process', action='store_true')
    parser.add_argument('--in-process', action='store_true',
                        help='measure the server alone, fed a headless run (no nodes)')
    args = parser.parse_args()
    if args.in_process:
        for seed in args.seeds:
            print(feed_cost(args.robots, seed), flush=True)
        return 0
    mode = ['--single-process'] if args.single_process else []
    walls = {False: [], True: []}
    loops = {False: [], True: []}
    status = 0
    seen = {'status': [], 'robots': []}
    with tempfile.TemporaryDirectory() as folder:
        for n, seed in enumerate(args.seeds):
            iterations = {}
            for live in ((False, True) if n % 2 == 0 else (True, False)):
                wall, loop, iterations[live], client = one_run(Path(folder), args.robots,
                                                               seed, live, mode)
                frames = 0 if client is None else client.frames
                if client is not None:
                    on_status, whole = latencies(client.received(), args.robots)
                    seen['status'] += on_status
                    seen['robots'] += whole
                walls[live].append(wall)
                loops[live].append(loop)
                print(f'seed {seed} {"--foxglove" if live else "plain     "}: wall {wall:7.2f} s, '
                      f'iterations {loop:7.2f} s, {iterations[live]} iterations, '
                      f'{frames} frames', flush=True)
            if iterations[False] != iterations[True]:
                status = 1
    for name, times in (('wall time', walls), ("iterations' time", loops)):
        plain, live = statistics.median(times[False]), statistics.median(times[True])
        print(f'median {name}: plain {plain:.2f} s, --foxglove with a client {live:.2f} s '
              f'({100.0 * (live - plain) / plain:+.1f} %) over {len(args.seeds)} seeds, '
              f'{args.robots} robots')
    if seen['status']:
        print('status stamp -> the live view logs it on /swarm/status_json: '
              f"{spread([logged for logged, _ in seen['status']])}")
        print('status stamp -> the client has it on /swarm/status_json: '
              f"{spread([at for _, at in seen['status']])}")
    if seen['robots']:
        print('status stamp -> the client has every robot of that iteration on /swarm/scene: '
              f"{spread(seen['robots'])}")
    return status


if __name__ == '__main__':
    sys.exit(main())
