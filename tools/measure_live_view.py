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
received (counted, not decoded: the app's work is not the server's); then the medians and
the relative cost. Exits 1 if a run failed or the two runs of a seed differ in iterations.
"""

import argparse
import json
from pathlib import Path
import socket
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'tests' / 'ros'))
from foxglove_client import FoxgloveClient  # noqa: E402, I100

CLI = [sys.executable, '-m', 'swarm_route_tools.cli']


def free_port() -> int:
    """Return a TCP port free on 127.0.0.1 now."""
    with socket.socket() as probe:
        probe.bind(('127.0.0.1', 0))
        return probe.getsockname()[1]


def one_run(folder: Path, robots: int, seed: int, live: bool, mode: list):
    """Run once; return (wall time [s], iterations' time [s], iterations, frames or 0)."""
    result = Path(tempfile.mkdtemp(dir=folder)) / 'result.json'
    port = free_port()
    extra = ['--foxglove', str(port)] if live else []
    run = subprocess.Popen(CLI + ['run', '--robots', str(robots), '--seed', str(seed),
                                  '--json', str(result), *mode, *extra],
                           cwd=folder, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True)
    frames = 0
    try:
        if live:
            client = FoxgloveClient(port, timeout=120.0, decode=False)
            client.read(lambda c: len(c.channels) >= 3, 30.0)
            client.subscribe(*client.channels)
            client.read(lambda c: False, 600.0)   # until the run ends
            frames = client.frames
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
    return data['wall_time_s'], data['timing']['iterations_s'], data['iterations'], frames


def main() -> int:
    """Measure; print the table and the medians."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--robots', type=int, default=12)
    parser.add_argument('--seeds', type=int, nargs='+', default=[1, 2, 3])
    parser.add_argument('--single-process', action='store_true')
    args = parser.parse_args()
    mode = ['--single-process'] if args.single_process else []
    walls = {False: [], True: []}
    loops = {False: [], True: []}
    status = 0
    with tempfile.TemporaryDirectory() as folder:
        for n, seed in enumerate(args.seeds):
            iterations = {}
            for live in ((False, True) if n % 2 == 0 else (True, False)):
                wall, loop, iterations[live], frames = one_run(Path(folder), args.robots,
                                                               seed, live, mode)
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
    return status


if __name__ == '__main__':
    sys.exit(main())
