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
The experiments' progress bar: cells and runs done, and the time left, on one line.

On a terminal it redraws in place; elsewhere (a log file, CI) it prints a line every 5 s and
at the end.
"""

import math
import time
from typing import Any, Dict, TextIO


class Progress:
    """A one-line progress bar on a stream: cells and runs done, and the time left."""

    WIDTH = 24

    def __init__(self, cells: Dict[Any, int], done: Dict[Any, int], stream: TextIO):
        """Track ``cells`` (cell -> runs it needs) of which ``done`` are finished already."""
        self.needed = dict(cells)
        self.done = {cell: min(done.get(cell, 0), need) for cell, need in cells.items()}
        self.total = sum(cells.values())
        self.start_done = sum(self.done.values())
        self.stream = stream
        self.began = time.monotonic()
        self.tty = hasattr(stream, 'isatty') and stream.isatty()
        self._last_line = 0.0

    def cells_done(self) -> int:
        """Return how many cells have all their runs."""
        return sum(1 for cell, need in self.needed.items() if self.done[cell] >= need)

    def runs_done(self) -> int:
        """Return how many runs of the grid are finished."""
        return sum(self.done.values())

    def advance(self, cell: Any) -> None:
        """Count one finished run of ``cell`` and redraw."""
        self.done[cell] = self.done.get(cell, 0) + 1
        self.show()

    def text(self) -> str:
        """Return the bar's text."""
        done = self.runs_done()
        fraction = done / self.total if self.total else 1.0
        filled = int(round(self.WIDTH * fraction))
        elapsed = time.monotonic() - self.began
        now = done - self.start_done
        if done >= self.total:
            eta = 'done'
        elif now:
            eta = f'ETA {_clock(elapsed / now * (self.total - done))}'
        else:
            eta = 'ETA --:--'
        return (f"[{'#' * filled}{'.' * (self.WIDTH - filled)}] cells "
                f'{self.cells_done()}/{len(self.needed)}, runs {done}/{self.total}, '
                f'{_clock(elapsed)} elapsed, {eta}')

    def show(self, final: bool = False) -> None:
        """Redraw in place on a terminal; elsewhere print a line every 5 s and at the end."""
        now = time.monotonic()
        if self.tty:
            self.stream.write('\r' + self.text() + ('\n' if final else ''))
        elif final or now - self._last_line >= 5.0:
            self.stream.write(self.text() + '\n')
            self._last_line = now
        self.stream.flush()


def _clock(seconds: float) -> str:
    seconds = max(0, int(math.ceil(seconds)))
    return f'{seconds // 60:d}:{seconds % 60:02d}'
