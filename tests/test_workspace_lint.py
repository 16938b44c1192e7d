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

"""Workspace-level linters: licence headers everywhere, ament_flake8/pep257 over tests/."""

from pathlib import Path

from ament_flake8.main import main_with_errors
from ament_pep257.main import main as pep257_main
import pytest

ROOT = Path(__file__).resolve().parents[1]
HEADER = (ROOT / 'tools' / 'licence_header.txt').read_text(encoding='utf-8')
# Shell scripts carry the header right after their shebang line.
SCRIPTS = ['swarm-route', '.ci/run', 'tools/bootstrap.sh']
SKIPPED_PARTS = {'__pycache__', 'build', 'install', 'log', '.venv'}

# The folders outside src/ that the linters check (src/ has each package's own tests).
LINTED = ('tests', 'tools', 'examples')


def python_files():
    """Return every Python file of tests/, tools/, examples/ and src/, generated ones skipped."""
    files = []
    for folder in ('tests', 'tools', 'examples', 'src'):
        for path in sorted((ROOT / folder).rglob('*.py')):
            parts = path.relative_to(ROOT).parts
            if SKIPPED_PARTS.isdisjoint(parts) and not any(p.endswith('.egg-info') for p in parts):
                files.append(path)
    return files


def has_header(path):
    """Tell whether path starts with the licence header (after a shebang line, if any)."""
    text = path.read_text(encoding='utf-8')
    if text.startswith('#!'):
        text = text.split('\n', 1)[1] if '\n' in text else ''
    return text.startswith(HEADER)


@pytest.mark.copyright
@pytest.mark.linter
def test_copyright():
    files = python_files() + [ROOT / script for script in SCRIPTS]
    assert len(files) > len(SCRIPTS), 'found no Python files'
    offending = [str(path.relative_to(ROOT)) for path in files if not has_header(path)]
    assert not offending, 'Files without the licence header:\n' + '\n'.join(offending)


@pytest.mark.copyright
@pytest.mark.linter
def test_copyright_check_rejects_a_missing_header(tmp_path):
    bare = tmp_path / 'bare.py'
    bare.write_text('"""No header."""\n', encoding='utf-8')
    shebang = tmp_path / 'script'
    shebang.write_text('#!/bin/bash\n' + HEADER + 'true\n', encoding='utf-8')
    assert not has_header(bare)
    assert has_header(shebang)


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8():
    rc, errors = main_with_errors(argv=[str(ROOT / folder) for folder in LINTED])
    assert rc == 0, \
        'Found %d code style errors / warnings:\n' % len(errors) + '\n'.join(errors)


@pytest.mark.linter
@pytest.mark.pep257
def test_pep257():
    rc = pep257_main(argv=[str(ROOT / folder) for folder in LINTED])
    assert rc == 0, 'Found code style errors / warnings'
