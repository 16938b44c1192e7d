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
Declaring node parameters the same way in every node: described, ranged, read-only.

The swarm's parameters fix a run (its scenario, a robot's start, the method's knobs), so
they are read-only: a change at runtime is refused with a reason instead of silently
desynchronising the swarm. Bad values at start raise :class:`ParameterError`, which a node's
``main`` reports in one line.
"""

from typing import Any, Optional

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
from rclpy.node import Node


class ParameterError(ValueError):
    """A node parameter whose value cannot be used."""


def declare(node: Node, name: str, default: Any, description: str,
            low: Optional[float] = None, high: Optional[float] = None) -> Any:
    """
    Declare a read-only parameter with ``description`` (unit in brackets) and a range.

    ``low``/``high`` become the descriptor's inclusive range (integer or floating point
    after the type of ``default``). Return the value; raise ParameterError if it is out of
    range or of the wrong type.
    """
    descriptor = ParameterDescriptor(description=description, read_only=True)
    if low is not None or high is not None:
        if isinstance(default, bool) or not isinstance(default, (int, float)):
            raise TypeError(f'parameter {name}: a range needs a numeric default')
        if isinstance(default, int):
            descriptor.integer_range = [IntegerRange(
                from_value=int(low if low is not None else -2**31),
                to_value=int(high if high is not None else 2**31 - 1), step=0)]
        else:
            descriptor.floating_point_range = [FloatingPointRange(
                from_value=float(low if low is not None else -1e300),
                to_value=float(high if high is not None else 1e300), step=0.0)]
        range_text = f' in [{low if low is not None else "-inf"}, ' \
                     f'{high if high is not None else "inf"}]'
        descriptor.additional_constraints = f'must lie{range_text}'
    try:
        return node.declare_parameter(name, default, descriptor).value
    except InvalidParameterValueException as error:
        raise ParameterError(f'parameter {name}: {error}') from None
    except InvalidParameterTypeException as error:
        raise ParameterError(
            f'parameter {name}: wrong type, expected {type(default).__name__} '
            f'like {default!r} ({error})') from None


def require(condition: bool, name: str, problem: str, value: Any) -> None:
    """Raise ParameterError naming ``name`` and ``value`` unless ``condition`` holds."""
    if not condition:
        raise ParameterError(f'parameter {name}: {problem} (got {value!r})')
