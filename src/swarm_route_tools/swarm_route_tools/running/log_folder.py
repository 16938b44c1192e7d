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

"""A new folder for one command's node logs: ``log/<kind>/<time>``, never shared."""

import itertools
import os
import time


def new_log_folder(kind: str, root: str = 'log') -> str:
    """
    Create and return ``root/kind/<YYYYmmdd-HHMMSS>``, or ``...-2``, ``-3`` if taken.

    Two commands started in the same second (two terminals, a script, a test suite) get two
    folders: each is created with ``exist_ok=False``, so the claim is atomic across processes.
    """
    stamp = os.path.join(root, kind, time.strftime('%Y%m%d-%H%M%S'))
    os.makedirs(os.path.dirname(stamp), exist_ok=True)
    for number in itertools.count(1):
        folder = stamp if number == 1 else f'{stamp}-{number}'
        try:
            os.mkdir(folder)
        except FileExistsError:
            continue
        return folder
