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

from pathlib import Path

import pytest

PACKAGE_DIR = Path(__file__).resolve().parents[1]
LICENCE_HEADER = """\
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


def _python_files(root):
    """Yield every Python source file below root, skipping generated folders."""
    for path in sorted(root.rglob('*.py')):
        parts = set(path.relative_to(root).parts)
        if '__pycache__' in parts or any(p.endswith('.egg-info') for p in parts):
            continue
        yield path


@pytest.mark.copyright
@pytest.mark.linter
def test_copyright():
    files = list(_python_files(PACKAGE_DIR))
    assert files, f'no Python files found below {PACKAGE_DIR}'
    offending = [
        str(path.relative_to(PACKAGE_DIR)) for path in files
        if not path.read_text(encoding='utf-8').startswith(LICENCE_HEADER)
    ]
    assert not offending, \
        'Files without the licence header:\n' + '\n'.join(offending)
