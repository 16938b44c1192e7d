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
The docs' command examples hold: each ``./swarm-route`` line parses, the ros2 run one completes.

Every ``./swarm-route ...`` line in a fenced block of README.md and docs/*.md is parsed by
the command's own parser (a line with ``...`` is a placeholder and is left out); nothing is
run. The two-robot ``ros2 run`` example of docs/nodes-and-topics.md is run headless with its
parameters and must complete (issue 33: it once ended FAILED at iteration 500).
"""

from dataclasses import replace
from pathlib import Path
import re
import shlex

import pytest
from swarm_route_core.scenario import resolve, Scenario
from swarm_route_core.simulator import simulate
from swarm_route_tools.cli import build_parser, SHELL_COMMANDS

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / 'README.md'] + sorted((ROOT / 'docs').glob('*.md'))
FENCE = re.compile(r'^```[a-z]*\n(.*?)^```', re.S | re.M)


def command_lines(page: Path):
    """Yield every ``./swarm-route`` command line of ``page``'s code blocks, joined."""
    for block in FENCE.findall(page.read_text(encoding='utf-8')):
        for line in block.replace('\\\n', ' ').splitlines():
            # A prompt before it, a shell's ``&`` (run in the background) after it.
            line = re.sub(r'\s+&$', '', re.sub(r'^\$ ', '', line.strip()))
            if line.startswith('./swarm-route ') and '...' not in line:
                yield line


EXAMPLES = [(page.name, line) for page in PAGES for line in command_lines(page)]


def test_the_docs_have_command_examples():
    assert len(EXAMPLES) >= 30


@pytest.mark.parametrize('page, line', EXAMPLES)
def test_every_documented_command_line_parses(page, line):
    words = shlex.split(line, comments=True)[1:]
    if words[0] in SHELL_COMMANDS:
        return
    try:
        build_parser().parse_args(words)
    except SystemExit as stop:
        raise AssertionError(f'{page}: {line!r} does not parse (exit {stop.code})') from None


def ros2_run_lines(page: Path):
    """Return the ``ros2 run`` lines of ``page`` as (executable, {parameter: value})."""
    found = []
    for line in page.read_text(encoding='utf-8').splitlines():
        if line.startswith('ros2 run swarm_route_'):
            words = line.split()
            found.append((words[3], dict(words[i + 1].split(':=', 1)
                                         for i, word in enumerate(words) if word == '-p')))
    return found


def test_the_ros2_run_example_completes():
    nodes = ros2_run_lines(ROOT / 'docs' / 'nodes-and-topics.md')
    world = next(params for executable, params in nodes if executable == 'world')
    robots = [params for executable, params in nodes if executable == 'robot']
    count, seed = int(world['robots']), int(world.get('seed', 1))
    assert len(robots) == count
    for robot_id, params in enumerate(robots):
        assert int(params['robot_id']) == robot_id and int(params['robot_count']) == count
        assert int(params.get('seed', 1)) == seed   # the robots' streams are the world's seed's
    starts = tuple(tuple(float(v) for v in p['start'].strip('[]').split(',')) for p in robots)
    # The world places the scenario's obstacles; the robots start where the example says.
    resolved = replace(resolve(Scenario(robots=count, seed=seed)), starts=starts)
    record = simulate(resolved)
    assert record.complete, f'the example ends {record.reason}'
