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

"""Commands started in the same second get log folders of their own."""

from concurrent.futures import ProcessPoolExecutor
import os
import re

from swarm_route_tools.running.log_folder import new_log_folder


def test_folders_claimed_in_one_second_are_all_different(tmp_path):
    folders = [new_log_folder('run', str(tmp_path)) for _ in range(5)]
    assert len(set(folders)) == 5
    assert all(os.path.isdir(f) and not os.listdir(f) for f in folders)
    stamp = os.path.basename(folders[0])
    assert re.fullmatch(r'\d{8}-\d{6}', stamp)
    # Within one second the later ones are numbered; a second boundary starts a new stamp.
    assert all(re.fullmatch(r'\d{8}-\d{6}(-\d+)?', os.path.basename(f)) for f in folders)


def test_processes_racing_for_a_folder_never_share_one(tmp_path):
    with ProcessPoolExecutor(4) as pool:
        folders = list(pool.map(new_log_folder, ['serve'] * 16, [str(tmp_path)] * 16))
    assert len(set(folders)) == 16
    assert sorted(os.listdir(tmp_path / 'serve')) == sorted(os.path.basename(f) for f in folders)
