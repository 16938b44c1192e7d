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
SIGTERM handled like Ctrl-C, so that ``finally`` blocks run on both.

Pure module: standard library only.
"""

import signal
from typing import Optional


def _raise_keyboard_interrupt(signum, frame):
    raise KeyboardInterrupt


def interrupt_on_sigterm() -> None:
    """Make SIGTERM raise KeyboardInterrupt in the main thread."""
    signal.signal(signal.SIGTERM, _raise_keyboard_interrupt)


class DeferredInterrupt:
    """
    Within ``with``: Ctrl-C and SIGTERM only set a flag; :meth:`check` raises at safe points.

    A KeyboardInterrupt raised by the signal handler lands wherever Python happens to be,
    also inside rclpy's C++ calls, where it surfaces as an unrelated RuntimeError. Deferred,
    it is raised between two ``spin_once`` calls instead, and a second signal during the
    clean-up after it cannot cut that short.
    """

    # The last stop signal any armed instance caught in this process (see stop_requested).
    caught: Optional[int] = None

    def __init__(self):
        """Not yet armed; nothing requested."""
        self.signal: Optional[int] = None
        self._previous = {}

    def _handler(self, signum, frame):
        self.signal = DeferredInterrupt.caught = signum

    def arm(self) -> 'DeferredInterrupt':
        """Route SIGINT and SIGTERM to the flag; return self."""
        for sig in (signal.SIGINT, signal.SIGTERM):
            self._previous[sig] = signal.signal(sig, self._handler)
        return self

    def disarm(self) -> None:
        """Restore the handlers there were before."""
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
        self._previous = {}

    def __enter__(self) -> 'DeferredInterrupt':
        """Arm."""
        return self.arm()

    def __exit__(self, *exc_info) -> None:
        """Disarm."""
        self.disarm()

    def check(self) -> None:
        """Raise KeyboardInterrupt if a signal came."""
        if self.signal is not None:
            raise KeyboardInterrupt


def stop_requested() -> bool:
    """Tell whether this process caught Ctrl-C or SIGTERM (an armed DeferredInterrupt)."""
    return DeferredInterrupt.caught is not None
