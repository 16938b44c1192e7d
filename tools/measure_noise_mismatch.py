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
Measure what a robot's perception does when told another range noise than its LiDAR has.

Run in the project's environment: ``eval "$(./swarm-route env)"; python3
tools/measure_noise_mismatch.py [--noise 0.02] [--dropout 0.05] [--assumed 0,0.02,0.05]
[--robots 3] [--seed 5] [--max-iterations 12]``. Each row is a headless run with scans
(safe profile) whose LiDARs read with ``--noise``, while every robot perceives as if the
noise were the ``--assumed`` value (``scan_noise_sigma`` of a robot node on a real LiDAR):
iterations, whether it completed, the estimates believed at the end and the wall time.
"""

import argparse
import time

from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.sense import scan_belief
from swarm_route_core.simulator import simulate


def run(noise: float, dropout: float, assumed: float, robots: int, seed: int,
        max_iterations: int) -> str:
    """Return one row: the run perceived with ``assumed`` instead of ``noise``."""
    made = scan_belief.ScanBelief.__init__

    def perceive_with_assumed(self, robot_id, noise_sigma, *rest, **named):
        made(self, robot_id, assumed, *rest, **named)
    scan_belief.ScanBelief.__init__ = perceive_with_assumed
    try:
        scenario = Scenario(robots=robots, seed=seed, sensing='scan', sensor_noise_sigma=noise,
                            sensor_dropout=dropout, max_iterations=max_iterations)
        began = time.perf_counter()
        result = simulate(resolve(scenario.with_profile('safe')))
        wall = time.perf_counter() - began
    finally:
        scan_belief.ScanBelief.__init__ = made
    return (f'| {noise:g} | {assumed:g} | {result.iterations} | {result.complete} | '
            f'{len(result.believed)} | {wall:.1f} |')


def main() -> None:
    """Print one Markdown row per assumed noise."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--noise', type=float, default=0.02)
    parser.add_argument('--dropout', type=float, default=0.05)
    parser.add_argument('--assumed', default='0,0.02,0.05,0.1')
    parser.add_argument('--robots', type=int, default=3)
    parser.add_argument('--seed', type=int, default=5)
    parser.add_argument('--max-iterations', type=int, default=12)
    args = parser.parse_args()
    print('| LiDAR noise | assumed | iterations | complete | estimates believed | wall [s] |')
    print('| --- | --- | --- | --- | --- | --- |')
    for assumed in (float(a) for a in args.assumed.split(',')):
        print(run(args.noise, args.dropout, assumed, args.robots, args.seed,
                  args.max_iterations), flush=True)


if __name__ == '__main__':
    main()
