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

from swarm_route_util.signals import DeferredInterrupt
from tqdm import tqdm

from .goal_client import outcome_name, Result
from .navigator import GoalRefused, NoSwarm, SwarmNavigator

EXIT_COMPLETE, EXIT_NOT_COMPLETE, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130


def result_line(result) -> str:
    """Return the one line ``goto`` prints for a goal's result."""
    return (f'{outcome_name(result)} after {result.iterations} iterations, '
            f'{result.robots_arrived} robots arrived: {result.reason}')


def goto(target: Sequence[float], max_iterations: int = 0, server_timeout_s: float = 30.0,
         cancel_timeout_s: float = 30.0, domain_id: Optional[int] = None) -> int:
    """
    Send the serving swarm to ``target``; show the progress; print the result.

    Return 0 if the goal is COMPLETE, 1 if it ended otherwise or no swarm serves
    ``/swarm/navigate`` within ``server_timeout_s``, 2 if the swarm refused the goal, 130 if
    interrupted (the goal is canceled first, waiting at most ``cancel_timeout_s``).
    """
    interrupt = DeferredInterrupt().arm()
    # Robots arrived of those active; the goal's iteration and best fitness beside.
    bar = tqdm(total=0, desc='robots arrived', file=sys.stderr, leave=True,
               bar_format='{desc}: {n}/{total} |{bar}| {elapsed} {postfix}')

    def feedback(message):
        bar.total = message.robots_active
        bar.n = message.robots_arrived
        bar.set_postfix_str(f'iteration {message.iteration}, best fitness '
                            f'{message.global_best_fitness:.2f}')

    def close(result=None):
        if result is not None:
            bar.n = result.robots_arrived
        bar.close()

    swarm = SwarmNavigator(domain_id, 'swarm_goto', feedback, signal_handlers=False,
                           check=interrupt.check)
    try:
        try:
            swarm.wait_until_ready(server_timeout_s)
            swarm.go_to(float(target[0]), float(target[1]), max_iterations)
            while not swarm.is_task_complete():
                pass
        except NoSwarm as error:
            close()
            print(f'FAILED: {error}')
            return EXIT_NOT_COMPLETE
        except GoalRefused as refused:
            close(refused.result)
            print(result_line(refused.result))
            return EXIT_BAD_INPUT
        except KeyboardInterrupt:
            swarm.check = None   # the signal came; from here the wait is the cancel's
            result = swarm.cancel(cancel_timeout_s)
            close(result)
            if swarm.goal_sent:
                print(result_line(result) if result is not None
                      else 'interrupted; the cancel was not answered')
            return EXIT_INTERRUPTED
        result = swarm.get_result()
        close(result)
        print(result_line(result))
        return EXIT_COMPLETE if result.outcome == Result.OUTCOME_COMPLETE \
            else EXIT_NOT_COMPLETE
    finally:
        swarm.close()
        interrupt.disarm()
