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


"""The bench's command line, its growth estimate and its tables; the scans and scale runs."""

import argparse
import math

import pytest
from swarm_route_tools.benchmarks.bench import add_bench_parser, growth_exponent
from swarm_route_tools.benchmarks.bench_table import table
from swarm_route_tools.benchmarks.process_usage import cpu_per_iteration_ms, cpu_since
from swarm_route_tools.benchmarks.scale import (cost_growth, SCALE_ROBOTS, scale_run,
                                                SCALE_SCENARIO, scale_table)
from swarm_route_tools.benchmarks.scans import run_scans, scans_table


def test_bench_parser_defaults_and_quick():
    parser = argparse.ArgumentParser()
    add_bench_parser(parser.add_subparsers(dest='command'))
    args = parser.parse_args(['bench'])
    assert (args.quick, args.out) == (False, 'bench.json')
    args = parser.parse_args(['bench', '--quick', '--out', 'b.json'])
    assert (args.quick, args.out) == (True, 'b.json')
    assert callable(args.handler)


def test_growth_exponent_of_n_squared_plus_5n():
    rows = [{'robots': n, 'per_iteration': n * n + 5 * n} for n in (6, 12, 24, 48)]
    assert math.isclose(growth_exponent(rows, 'per_iteration'),
                        math.log(2544 / 696) / math.log(2))
    assert growth_exponent(rows[:1], 'per_iteration') is None


def test_table_shows_every_mode_and_the_floor():
    row = {'robots': 12, 'per_iteration_s': 0.004, 'floor_s': 0.0002, 'ratio_to_floor': 20.0,
           'startup_s': 1.5, 'memory_per_robot_kib': 51200, 'memory_total_kib': 716800,
           'routes_equal_headless': True,
           'cpu_per_iteration_ms': {'coordinator': 2.5, 'world': 1.25, 'robot': None}}
    result = {
        'executor': 'events',
        'headless': {'seeds': '1..20', 'median_run_s': 0.004, 'median_iterations': 500,
                     'pso_steps_per_s': 900000.0},
        'floor': {'one_process': {'rtt_s': 1e-4}, 'processes': {'rtt_s': 5e-4}},
        'critical_path': {'hops': 4, 'path': ['a', 'b', 'c', 'd']},
        'one_process': [row], 'processes': [dict(row, routes_equal_headless=None)],
        'deliveries': {'rows': [{'robots': 12, 'per_iteration': 204.0}],
                       'growth_exponent': None, 'time_growth_exponent_one_process': None},
        'failures': ['run --robots 48: exit 1: boom']}
    text = table(result)
    assert 'median 4.00 ms (500 iterations), 900,000 PSO steps/s' in text
    assert 'one process 100 us, across processes 500 us' in text
    assert ('| one process | 12 | 4.00 | 0.200 | 20.0 | 1.50 | 50.0 | 700 | 2.50, 1.25, - | yes |'
            in text)
    assert ('| processes | 12 | 4.00 | 0.200 | 20.0 | 1.50 | 50.0 | 700 | 2.50, 1.25, - | - |'
            in text)
    assert '| 12 | 204 | 1.42 | 4.00 | 20 |' in text
    assert 'failed: run --robots 48: exit 1: boom' in text


def test_cpu_per_iteration_counts_from_the_first_step():
    # Samples at 0.1 s steps; the run's first step at t = 1.05: counted from the sample at 1.0.
    coordinator = [(1.0, 2.0), (1.1, 2.1), (2.0, 3.0)]
    assert cpu_since(coordinator, 1.05) == 1.0
    assert cpu_since([(1.2, 2.5), (2.0, 3.0)], 1.05) == 0.5   # sampled only after the start
    assert cpu_since([], 1.0) is None
    peaks = {1: {'label': 'coordinator', 'cpu': coordinator},
             2: {'label': 'robot', 'cpu': [(1.0, 1.0), (2.0, 1.1)]},
             3: {'label': 'robot', 'cpu': [(1.0, 1.0), (2.0, 1.3)]},
             4: {'label': 'robot', 'cpu': [(1.0, 1.0), (2.0, 1.2)]},
             5: {'label': 'other', 'cpu': [(1.0, 0.0), (2.0, 9.0)]}}
    per = cpu_per_iteration_ms(peaks, 1.05, 100)
    assert per['coordinator'] == 10.0 and per['world'] is None
    assert math.isclose(per['robot'], 2.0)


def test_scale_growth_and_table():
    rows = [{'profile': p, 'robots': n, 'runs': 1, 'max_iterations': None, 'complete': 1,
             'crossings': 0, 'min_robot_distance': None if p == 'paper' else 0.3,
             'longest_step': 1.0, 'whole_s': 2.0, 'simulation_s': 0.5,
             'per_robot_step_s': 1e-5 * n ** (0.25 if p == 'paper' else 0.5),
             'iterations': 100, 'whole_over_simulation': 4.0}
            for p in ('paper', 'safe') for n in SCALE_ROBOTS]
    assert math.isclose(cost_growth(rows, 'paper'), 0.25)
    assert math.isclose(cost_growth(rows, 'safe'), 0.5)
    assert cost_growth(rows[:1], 'paper') is None
    section = {'scenario': SCALE_SCENARIO, 'repeats': 1, 'safe_iterations': 10, 'rows': rows,
               'growth_exponent': {'paper': 0.25, 'safe': 0.5}}
    text = scale_table(section)
    assert '| paper | 200 | 100 | 1/1 | 0.500 | 38 | 2.00 | 4.0 | 0 | - | 1.000 |' in text
    assert '| safe | 200 | 100 | 1/1 | 0.500 | 141 | 2.00 | 4.0 | 0 | 0.300 | 1.000 |' in text
    assert text.endswith('robots^0.25 (paper), robots^0.50 (safe)')


def test_scale_run_times_a_real_simulation():
    run = scale_run(SCALE_SCENARIO, 25, 'paper', 1, 5)
    assert run['iterations'] == 5 and not run['complete']
    assert run['whole_s'] > run['simulation_s'] > 0.0
    assert math.isclose(run['per_robot_step_s'], run['simulation_s'] / (25 * 5))
    assert run['crossings'] >= 0 and run['longest_step'] > 0.0


def test_the_scans_section_times_a_real_replay_and_prints_one_line():
    section = run_scans(1, beams=36, seeds=range(4, 5))
    assert section['robot_steps'] > 9 and section['per_robot_step_ms'] > 0.0
    assert section['per_robot_step_ms'] == pytest.approx(
        section['cast_ms'] + section['perceive_ms'], rel=0.5)
    text = scans_table(section)
    assert text.startswith('scans (36 beams, paper scenario, safe profile, 9 robots, seeds 4..4')
    assert f"scan + perception {section['per_robot_step_ms']:.3f} ms per robot-step" in text
