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
Watch one run from its topics and write it as JSON: the monitor of a test host.

``python3 watch_run.py --out FILE [--robots N] [--seed S] [--max-iterations K]``: a
RunMonitor (gated like ``./swarm-route run``'s, so the coordinator must be started with
``--observers 1``) on ``$ROS_DOMAIN_ID`` until the run ends, then FILE gets the ``run`` JSON
result plus ``final_phase``, ``lost``, ``timing`` and ``discovery_s`` (start of this watcher
to the first RUNNING status). Exit 0 when the run ended, 1 on timeout.
"""

import argparse
import json
import sys
import time

import rclpy
from swarm_route_core.result import result_dict
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_tools.running.monitor import RunMonitor
from swarm_route_tools.running.processes import use_discovery_profile
from swarm_route_tools.running.run_end import FINAL_GRACE_S
from swarm_route_tools.running.run_log import broadcast_check_for
from swarm_route_util.node_main import create_executor


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--out', required=True)
    parser.add_argument('--robots', type=int, default=6)
    parser.add_argument('--seed', type=int, default=1)
    parser.add_argument('--max-iterations', type=int, default=500)
    parser.add_argument('--timeout', type=float, default=60.0)
    args = parser.parse_args(argv)
    resolved = resolve(Scenario(robots=args.robots, seed=args.seed,
                                max_iterations=args.max_iterations))
    use_discovery_profile()
    began = time.monotonic()
    context = rclpy.Context()
    rclpy.init(context=context)
    executor = create_executor(context)
    monitor = RunMonitor(args.robots, gate=True, check=broadcast_check_for(resolved),
                         context=context)
    executor.add_node(monitor)
    ended = False
    try:
        deadline = began + args.timeout
        while time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
            if monitor.finished or (monitor.final_since is not None and
                                    time.monotonic() - monitor.final_since > FINAL_GRACE_S):
                ended = True
                break
        record = monitor.record(resolved, time.monotonic() - began)
        result = result_dict(record)
        result['final_phase'] = None if monitor.final is None else int(monitor.final.phase)
        result['lost'] = {str(r): list(v) for r, v in monitor.lost.items()}
        result['timing'] = monitor.timing(began)
        result['discovery_s'] = (None if monitor.running_since is None
                                 else monitor.running_since - began)
        with open(args.out, 'w', encoding='utf-8') as stream:
            json.dump(result, stream, default=str)
    finally:
        executor.shutdown()
        monitor.destroy_node()
        rclpy.try_shutdown(context=context)
    return 0 if ended else 1


if __name__ == '__main__':
    sys.exit(main())
