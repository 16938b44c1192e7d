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
The planners: the paper's method and the baseline it is compared with.

PSO (eqs. 1-4), circular drift, one particle's lock-step move (the paper's rule, with the
safe profile's options from safe/), the swarm's global best, the readings of the paper's
open choices, and the potential-field baseline.
"""
