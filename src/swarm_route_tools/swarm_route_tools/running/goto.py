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
``./swarm-route goto``: send the serving swarm to a target, show the progress, print the result.

Built on :class:`navigator.SwarmNavigator`. The progress bar is tqdm's (pinned in
requirements.txt; a bar on stderr that degrades to plain lines when not a terminal).
"""

import sys
from typing import Optional, Sequence

from swarm_route_util.interfaces import NAVIGATE_ACTION
from swarm_route_util.signals import DeferredInterrupt
from tqdm import tqdm

from .goal_client import outcome_name, Result
from .navigator import GoalRefused, NoSwarm, SwarmNavigator

EXIT_COMPLETE, EXIT_NOT_COMPLETE, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130


def result_line(result) -> str:
    """Return the one line ``goto`` prints for a goal's result."""
    return (f'{outcome_name(result)} after {result.iterations} iterations, '
            f'{result.robots_arrived} robots arrived: {result.reason}')


class Progress:
    """
    What ``goto`` shows on stderr: the wait for a swarm, then the goal's progress bar.

    "waiting for a serving swarm" with the time waited, until one is discovered; then
    the bar of robots arrived, created at the goal's first feedback (so it never shows
    ``0/0``) and brought to the result's numbers when it ends.
    """

    WAITING = f'waiting for a serving swarm on {NAVIGATE_ACTION}'

    def __init__(self, stream=None):
        """Show the wait on ``stream`` (default: stderr)."""
        self._stream = stream if stream is not None else sys.stderr
        self._wait = tqdm(desc=self.WAITING, bar_format='{desc} ({elapsed})',
                          file=self._stream, leave=False)
        self.bar = None

    def waiting(self) -> None:
        """Update the time waited (tqdm redraws at most every 0.1 s)."""
        if self._wait is not None:
            self._wait.update(0)

    def found(self) -> None:
        """End the wait: a swarm serves the action."""
        if self._wait is not None:
            self._wait.close()
            self._wait = None

    def feedback(self, message) -> None:
        """Show one feedback message of the goal."""
        self.found()
        self._show(message.robots_arrived, message.robots_active, message.iteration,
                   f', best fitness {message.global_best_fitness:.2f}')

    def _show(self, arrived: int, active: int, iteration: int, extra: str = '') -> None:
        text = f'iteration {iteration}{extra}'
        if self.bar is None:
            # Its first frame is the first feedback's, whole.
            self.bar = tqdm(total=active, initial=arrived, postfix=text, desc='robots arrived',
                            file=self._stream, leave=True,
                            bar_format='{desc}: {n}/{total} |{bar}| {elapsed}{postfix}')
            return
        self.bar.total = active
        self.bar.n = arrived
        self.bar.set_postfix_str(text)

    def close(self, result=None) -> None:
        """End the display; a result brings the bar to its numbers first."""
        self.found()
        if self.bar is not None:
            if result is not None:
                self._show(result.robots_arrived, self.bar.total, result.iterations)
            self.bar.close()


def goto(target: Sequence[float], max_iterations: int = 0, server_timeout_s: float = 30.0,
         cancel_timeout_s: float = 30.0, domain_id: Optional[int] = None) -> int:
    """
    Send the serving swarm to ``target``; show the progress; print the result.

    Return 0 if the goal is COMPLETE, 1 if it ended otherwise or no swarm serves
    ``/swarm/navigate`` within ``server_timeout_s``, 2 if the swarm refused the goal, 130 if
    interrupted (the goal is canceled first, waiting at most ``cancel_timeout_s``).
    """
    interrupt = DeferredInterrupt().arm()
    progress = Progress()

    def check() -> None:   # after every turn of the navigator's executor
        progress.waiting()
        interrupt.check()

    swarm = SwarmNavigator(domain_id, 'swarm_goto', progress.feedback, signal_handlers=False,
                           check=check)
    try:
        try:
            swarm.wait_until_ready(server_timeout_s)
            progress.found()
            swarm.go_to(float(target[0]), float(target[1]), max_iterations)
            while not swarm.is_task_complete():
                pass
        except NoSwarm as error:
            progress.close()
            print(f'FAILED: {error}')
            return EXIT_NOT_COMPLETE
        except GoalRefused as refused:
            progress.close(refused.result)
            print(result_line(refused.result))
            return EXIT_BAD_INPUT
        except KeyboardInterrupt:
            swarm.check = None   # the signal came; from here the wait is the cancel's
            result = swarm.cancel(cancel_timeout_s)
            progress.close(result)
            if swarm.goal_sent:
                print(result_line(result) if result is not None
                      else 'interrupted; the cancel was not answered')
            return EXIT_INTERRUPTED
        result = swarm.get_result()
        progress.close(result)
        print(result_line(result))
        return EXIT_COMPLETE if result.outcome == Result.OUTCOME_COMPLETE \
            else EXIT_NOT_COMPLETE
    finally:
        swarm.close()
        interrupt.disarm()
