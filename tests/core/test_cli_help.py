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

"""What a newcomer reads first: --help, an unknown command, inspect of a demo folder (issue 33)."""

import pytest
from swarm_route_core.cli import UsageError
from swarm_route_tools.cli import _bag_folder, build_parser, main, SHELL_COMMANDS


def help_text(command, capsys):
    with pytest.raises(SystemExit):
        build_parser().parse_args([command, '--help'])
    return ' '.join(capsys.readouterr().out.split())


@pytest.mark.parametrize('command', ['simulate', 'run', 'serve', 'demo', 'robot'])
def test_help_shows_the_defaults_that_come_from_the_scenario(command, capsys):
    text = help_text(command, capsys)
    for shown in ("number of robots (default: the scenario's; the paper's setup: 9)",
                  "(default: the scenario's; the paper's setup: 1)",
                  "the paper's setup: 60)", "the paper's setup: 500)"):
        assert shown in text, (command, shown)


@pytest.mark.parametrize('command, line', [
    ('simulate', 'Run a scenario headless, without ROS'),
    ('run', 'Start the world, the coordinator and every robot as ROS 2 nodes'),
    ('serve', 'Start the swarm and keep it up until Ctrl-C'),
    ('demo', "Run the paper's setup (9 robots, 60 deg drift, seed 1)"),
    ('experiments', "The paper's grid of runs"),
])
def test_every_main_command_has_a_description_without_markup(command, line, capsys):
    text = help_text(command, capsys)
    assert line in text and '``' not in text


def test_an_unknown_command_lists_every_command(capsys):
    assert main(['frobnicate']) == 2
    error = capsys.readouterr().err
    assert error.startswith("swarm-route: error: unknown command 'frobnicate'; the commands: ")
    for command in ('demo', 'run', 'serve', 'goto', 'inspect', 'experiments') + SHELL_COMMANDS:
        assert f' {command},' in error or f' {command} (' in error, command
    assert len(error.splitlines()) == 1


def test_inspect_finds_the_bag_of_a_demo_folder(tmp_path, capsys):
    (tmp_path / 'demo' / 'bag').mkdir(parents=True)
    (tmp_path / 'demo' / 'bag' / 'metadata.yaml').write_text('')
    demo = str(tmp_path / 'demo')
    assert _bag_folder(demo) == f'{demo}/bag'
    assert f'{demo} is a demo folder: inspecting its bag {demo}/bag' in capsys.readouterr().out
    assert _bag_folder(f'{demo}/bag') == f'{demo}/bag'
    with pytest.raises(UsageError, match=r'is not a bag folder \(no metadata.yaml\): pass the '
                                         r'bag itself, e.g. demo/bag'):
        _bag_folder(str(tmp_path))
    with pytest.raises(UsageError, match='no such bag folder'):
        _bag_folder(str(tmp_path / 'nowhere'))


@pytest.mark.parametrize('value', ['-1', 'two', '1.5'])
def test_run_refuses_a_bad_observer_count_naming_the_option(value, capsys):
    with pytest.raises(SystemExit) as stop:
        build_parser().parse_args(['run', '--observers', value])
    assert stop.value.code == 2
    error = capsys.readouterr().err.strip().splitlines()[-1]
    assert error.startswith('swarm-route run: error: argument --observers: must be an integer')


def test_run_waits_for_the_observers_it_is_told_of():
    assert build_parser().parse_args(['run']).observers == 0
    assert build_parser().parse_args(['run', '--observers', '2']).observers == 2
