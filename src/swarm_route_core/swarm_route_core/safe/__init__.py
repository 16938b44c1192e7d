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
The safe profile's parts, beyond the paper.

Buffered Voronoi cells between peers (their half-planes, the swarm's commitments that move
their lines, the cores of crowded cells, where a move ends in its cell), the checks of one
move, the stagnation detour, the flight from moving obstacles, the arrival slots, and the
memo of the answers the whole swarm shares within a step. Imports world/ and sense/.
"""
