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
The documentation holds together: a short README, links and images that resolve, every command.

A newcomer reads README.md in five minutes and follows its links into docs/; a link to a page
or a heading that is not there, or an image that is not in the repository, is a defect.
"""

from pathlib import Path
import re
import subprocess

import pytest
from swarm_route_tools.cli import build_parser

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / 'README.md'] + sorted((ROOT / 'docs').glob('*.md'))
# [text](target) and ![alt](target), outside code blocks; the target up to a space or ')'.
LINK = re.compile(r'!?\[[^\]]*\]\(([^)\s]+)[^)]*\)')
FENCE = re.compile(r'^```.*?^```', re.S | re.M)


def slug(heading: str) -> str:
    """Return GitHub's anchor of a Markdown heading."""
    text = re.sub(r'[^\w\- ]', '', heading.strip().lower().replace('`', ''))
    return text.replace(' ', '-')


def anchors(page: Path):
    """Return the anchors of every heading of ``page``."""
    text = FENCE.sub('', page.read_text(encoding='utf-8'))
    return {slug(m.group(1)) for m in re.finditer(r'^#+\s+(.+)$', text, re.M)}


def links(page: Path):
    """Yield every relative link target of ``page`` (web addresses left out)."""
    text = FENCE.sub('', page.read_text(encoding='utf-8'))
    for match in LINK.finditer(text):
        target = match.group(1)
        if not re.match(r'^[a-z]+:', target):
            yield target


def test_readme_is_short():
    assert len((ROOT / 'README.md').read_text(encoding='utf-8').splitlines()) <= 300


def test_the_docs_pages_exist():
    names = {page.name for page in PAGES}
    assert {'method.md', 'nodes-and-topics.md', 'recording-and-inspection.md',
            'faults-and-bad-input.md', 'deploying.md', 'reproducing-the-paper.md',
            'beyond-the-paper.md', 'performance.md'} <= names


@pytest.mark.parametrize('page', PAGES, ids=lambda page: page.name)
def test_every_link_and_image_resolves(page):
    broken = []
    for target in links(page):
        path, _, anchor = target.partition('#')
        where = (page.parent / path).resolve() if path else page
        if not where.exists():
            broken.append(target)
        elif anchor and where.suffix == '.md' and anchor not in anchors(where):
            broken.append(target)
    assert broken == []


def test_the_link_check_finds_a_broken_link(tmp_path):
    page = tmp_path / 'page.md'
    page.write_text('# Top\n\n[ok](#top) [gone](missing.md) ![img](no.png) [bad](#nowhere)\n'
                    '```\n[in code](ignored.md)\n```\n', encoding='utf-8')
    assert list(links(page)) == ['#top', 'missing.md', 'no.png', '#nowhere']
    assert anchors(page) == {'top'}


def test_help_lists_every_command():
    shown = subprocess.run([str(ROOT / 'swarm-route'), 'help'], capture_output=True,
                           text=True, timeout=60, check=True).stdout
    listed = set(re.findall(r'^  ([a-z][a-z-]*)', shown, re.M))
    commands = set(build_parser()._subparsers._group_actions[0].choices)
    assert commands | {'test', 'bootstrap', 'env', 'help'} <= listed
