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
The bench's results as text: the Markdown tables ``swarm-route bench`` prints.

One line each for the headless run, the scans, the middleware floor and the critical path; a
table of the ROS runs (one process and processes); one of the deliveries per iteration; then
the scale section's tables (:mod:`scale`) and every failure.
"""

from typing import Any, Dict, List, Optional

from .process_usage import NODE_LABELS
from .scale import scale_load_table, scale_table
from .scans import scans_table
from .startup_split import PARTS


def _ms(value: Optional[float], digits: int = 2) -> str:
    return '-' if value is None else f'{value * 1e3:.{digits}f}'


def _num(value: Optional[float], fmt: str) -> str:
    return '-' if value is None else format(value, fmt)


def _mib(kib: Optional[float], fmt: str) -> str:
    return '-' if kib is None else format(kib / 1024, fmt)


def _cpu(per: Optional[Dict[str, Optional[float]]]) -> str:
    if not per:
        return '-'
    return ', '.join(_num(per.get(label), '.2f') for label in NODE_LABELS)


def table(result: Dict[str, Any]) -> str:
    """Return the bench's results as Markdown tables."""
    h = result['headless']
    floor = result['floor']
    lines = [
        f'headless paper run, 9 robots, seeds {h["seeds"]}: median {_ms(h["median_run_s"])} ms '
        f'({h["median_iterations"]:g} iterations), {h["pso_steps_per_s"]:,.0f} PSO steps/s',
        *([scans_table(result['scans'])] if 'scans' in result else []),
        f'middleware floor (ping-pong round trip, RobotState, broadcast QoS, '
        f'{result["executor"]} executor): one process '
        f'{_num(floor["one_process"]["rtt_s"] and floor["one_process"]["rtt_s"] * 1e6, ".0f")}'
        f' us, across processes '
        f'{_num(floor["processes"]["rtt_s"] and floor["processes"]["rtt_s"] * 1e6, ".0f")} us',
        f'critical path: {result["critical_path"]["hops"]} hops '
        f'({"; ".join(result["critical_path"]["path"])}); floor = hops x round trip / 2',
        '',
        '| mode | robots | per iteration [ms] | floor [ms] | ratio | start-up [s] '
        '| memory per robot [MiB] | memory total [MiB] | CPU per iteration [ms]: '
        'coordinator, world, robot | routes = headless |',
        '|---|---|---|---|---|---|---|---|---|---|']
    for label, name in (('one_process', 'one process'), ('processes', 'processes'),
                        ('processes_exec', 'processes (exec)')):
        for row in result.get(label, []):
            lines.append(
                f'| {name} | {row["robots"]} | {_ms(row["per_iteration_s"])} | '
                f'{_ms(row.get("floor_s"), 3)} | {_num(row.get("ratio_to_floor"), ".1f")} | '
                f'{_num(row["startup_s"], ".2f")} | '
                f'{_mib(row["memory_per_robot_kib"], ".1f")} | '
                f'{_mib(row["memory_total_kib"], ".0f")} | '
                f'{_cpu(row.get("cpu_per_iteration_ms"))} | '
                f'{ {True: "yes", False: "NO", None: "-"}[row["routes_equal_headless"]]} |')
    lines += ['', split_table([row for label in ('processes', 'processes_exec')
                               for row in result.get(label, [])])]
    d = result['deliveries']
    lines += ['', '| robots | deliveries per iteration | per robot^2 | one process: '
              'per iteration [ms] | per delivery [us] |', '|---|---|---|---|---|']
    times = {row['robots']: row['per_iteration_s'] for row in result['one_process']}
    for row in d['rows']:
        n, per = row['robots'], row['per_iteration']
        t = times.get(n)
        lines.append(f'| {n} | {per:.0f} | {per / n ** 2:.2f} | {_ms(t)} | '
                     f'{_num(t and t / per * 1e6, ".0f")} |')
    lines.append(f'growth between the two largest swarms: deliveries ~ robots^'
                 f'{_num(d["growth_exponent"], ".2f")}, one-process time ~ robots^'
                 f'{_num(d["time_growth_exponent_one_process"], ".2f")}')
    if 'scale' in result:
        lines += ['', scale_table(result['scale']), '', scale_load_table(result['scale'])]
    for failure in result['failures']:
        lines.append(f'failed: {failure}')
    return '\n'.join(lines)


def split_table(rows: List[Dict[str, Any]]) -> str:
    """Return the start-up split of swarms as processes: one row per robot count and spawn."""
    lines = ['| robots | spawn | start-up [s] | ' + ' | '.join(f'{name} [s]' for _, name in PARTS)
             + ' |', '|---|---|---|' + '---|' * len(PARTS)]
    for row in rows:
        split = row.get('startup_split') or {}
        lines.append(f'| {row["robots"]} | {row.get("spawn") or "fork"} | '
                     f'{_num(row["startup_s"], ".2f")} | '
                     + ' | '.join(_num(split.get(key), '.2f') for key, _ in PARTS) + ' |')
    return '\n'.join(lines)


def startup_table(section: Dict[str, Any]) -> str:
    """Return ``bench --startup-only``'s results: per iteration and the start-up split."""
    rtt = section['floor_rtt_s']
    lines = [f'middleware floor across processes: {_num(rtt and rtt * 1e6, ".0f")} us round '
             'trip', '', '| robots | spawn | per iteration [ms] | floor [ms] | ratio | '
             'start-up [s] | load average | CPU per iteration [ms]: coordinator, world, robot '
             '| CPU per iteration, all processes [ms] | routes = headless |',
             '|---' * 10 + '|']
    for row in section['rows']:
        cpu = row.get('cpu_per_iteration_ms') or {}
        lines.append(f'| {row["robots"]} | {row["spawn"]} | {_ms(row["per_iteration_s"])} | '
                     f'{_ms(row.get("floor_s"), 3)} | {_num(row.get("ratio_to_floor"), ".1f")} | '
                     f'{_num(row["startup_s"], ".2f")} | {row["load_average"]:.1f} | '
                     f'{_cpu(cpu)} | {_num(cpu.get("all_processes"), ".1f")} | '
                     f'{ {True: "yes", False: "NO", None: "-"}[row["routes_equal_headless"]]} |')
    lines += ['', split_table(section['rows'])]
    lines += [f'failed: {failure}' for failure in section['failures']]
    return '\n'.join(lines)
