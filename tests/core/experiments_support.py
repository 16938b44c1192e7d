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

"""Driving ``swarm-route experiments`` from tests: parse and run its command line."""

import argparse
import csv

from swarm_route_tools.studies import experiments_cli


class _Exit(Exception):
    """A command-line error, raised instead of exiting."""


class _Parser(argparse.ArgumentParser):

    def error(self, message):
        raise _Exit(message)


def parse(argv):
    """Parse ``experiments argv`` as the CLI would, errors raised as :class:`_Exit`."""
    parser = _Parser(prog='swarm-route')
    commands = parser.add_subparsers(dest='command', parser_class=_Parser)
    experiments_cli.add_experiments_parser(commands)
    return parser.parse_args(['experiments', *argv])


def run(argv):
    """Run ``experiments argv``; return its exit status."""
    return experiments_cli.experiments_command(parse(argv))


def csv_rows(path):
    """Return the rows of a CSV file as dicts of strings."""
    with open(path, newline='', encoding='utf-8') as stream:
        return list(csv.DictReader(stream))
