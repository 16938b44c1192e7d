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
"""The core's public API: the example of docs/architecture.md runs and prints what it says."""

import contextlib
import io
import os
from pathlib import Path
import re

import pytest
import swarm_route_core

ROOT = Path(__file__).resolve().parents[2]


def architecture_example() -> str:
    """Return the Python block under 'The core's public API' in docs/architecture.md."""
    page = (ROOT / 'docs' / 'architecture.md').read_text(encoding='utf-8')
    section = page.split("### The core's public API", 1)[1]
    return re.search(r'```python\n(.*?)```', section, re.S).group(1)


def test_the_documented_example_runs_and_prints_its_comment(monkeypatch):
    code = architecture_example()
    assert len(code.strip().splitlines()) <= 5
    monkeypatch.chdir(ROOT)
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        exec(compile(code, 'docs/architecture.md', 'exec'), {})
    expected = re.search(r'print\(.*\)\s+# (.*)', code).group(1)
    assert printed.getvalue().strip() == expected


def test_every_public_name_resolves_to_its_module():
    for name in swarm_route_core.__all__:
        value = getattr(swarm_route_core, name)
        assert value.__name__ == name
        assert value.__module__.startswith('swarm_route_core.')


def test_an_unknown_name_is_an_attribute_error_naming_it():
    with pytest.raises(AttributeError, match="no attribute 'simulat'"):
        swarm_route_core.simulat  # noqa: B018


def test_the_root_imports_nothing_until_asked():
    done = os.popen(f'cd {ROOT} && python -c "import sys, swarm_route_core; '
                    'print(sorted(m for m in sys.modules if m.startswith(\'swarm_route_core\')))"'
                    ).read().strip()
    assert done == "['swarm_route_core']"
