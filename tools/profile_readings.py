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
Where a run of the readings study spends its time, and what the whole study should take.

``eval "$(./swarm-route env)"; python3 tools/profile_readings.py [--sample N]`` runs every
N-th run of the full study (128 readings x 200 runs) in this process, one at a time, and
prints: the mean CPU time of a run split into the simulation (the fast loop) and the row's
other work, for complete runs and for runs that ran out of iterations; the iterations
simulated; the study's projected time on 2 processes (the mean CPU time of a run x runs / 2, no
pool overhead); and the load average it was measured at.
"""

import argparse
import os
import statistics
import time

from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.simulator import simulate
from swarm_route_tools.studies.readings import (all_readings, choice_fields, reading_label,
                                                reading_row)


def main() -> None:
    """Time the sample and print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--sample', type=int, default=64, metavar='N',
                        help='time every N-th run of the study (default 64: 400 runs)')
    args = parser.parse_args()
    tasks = [(reading_label(r), 'paper', Scenario(robots=n, drift_angle_deg=a, seed=s, **r))
             for r in all_readings(choice_fields('all')) for a in (90.0, 60.0)
             for n in (6, 8, 9, 10, 12) for s in range(1, 21)]
    sample = tasks[::args.sample]
    loads = os.getloadavg()
    times = {True: [], False: []}
    for task in sample:
        start = time.process_time()
        record = simulate(resolve(task[2]))
        simulated = time.process_time() - start
        start = time.process_time()
        reading_row(task)
        whole = time.process_time() - start
        times[record.complete].append((simulated, whole - simulated, record.iterations))
    rows = times[True] + times[False]
    print(f'{len(sample)} of {len(tasks)} runs, load average {loads[0]:.2f} {loads[1]:.2f} '
          f'{loads[2]:.2f} at the start, {os.getloadavg()[0]:.2f} at the end')
    for complete, group in times.items():
        if group:
            sim, rest, its = (statistics.fmean(c) for c in zip(*group))
            print(f"{'complete' if complete else 'incomplete'}: {len(group)} runs, "
                  f'{its:.0f} iterations, simulate {sim * 1e3:.1f} ms + row {rest * 1e3:.1f} ms '
                  f'[CPU], {sim / its * 1e6:.0f} us an iteration')
    per_run = statistics.fmean(sim + rest for sim, rest, _ in rows)   # one reading_row
    print(f'mean {per_run * 1e3:.1f} ms CPU a run; the study on 2 processes: '
          f'{per_run * len(tasks) / 2 / 60:.1f} min of CPU each (plus the pool, the '
          'outputs, and whatever else the machine runs)')


if __name__ == '__main__':
    main()
