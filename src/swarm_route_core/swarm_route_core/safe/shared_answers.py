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
A memo of a function's latest calls, found by equal arguments rather than by their hash.

Pure module: standard library only. Within one step every robot of the swarm asks the same
shared questions (the grown known obstacles, the swarm's judgement, the route graph) with
arguments that are equal and mostly the very same objects: tuples of many rectangles or
points. Comparing such a tuple with the one remembered is a pass of identity tests in C,
while ``functools.lru_cache`` hashes the whole tuple again on every call (a Python-level
``__hash__`` per rectangle). The answers are the same as the cache's: a call is answered
from memory only when its arguments compare equal to a remembered call's.
"""

import functools
from typing import Any, Callable, List, Tuple, TypeVar

Result = TypeVar('Result')


def latest(size: int) -> Callable[[Callable[..., Result]], Callable[..., Result]]:
    """Return a decorator remembering the ``size`` latest calls (positional arguments)."""
    if size < 1:
        raise ValueError(f'a memo holds at least one call (got {size!r})')

    def decorate(function: Callable[..., Result]) -> Callable[..., Result]:
        calls: List[Tuple[Tuple[Any, ...], Result]] = []

        @functools.wraps(function)
        def remembered(*args: Any) -> Result:
            for index, (known, result) in enumerate(calls):
                if known == args:
                    if index:
                        calls.insert(0, calls.pop(index))
                    return result
            result = function(*args)
            calls.insert(0, (args, result))
            del calls[size:]
            return result

        return remembered

    return decorate
