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
The fork server: imports the nodes' code once, then forks one process per node.

``python3 -m swarm_route_tools.running.fork_server PACKAGE/EXECUTABLE ...`` loads the
``console_scripts`` entry point of every named executable (the very ``main`` that ``ros2
run`` calls), and with it rclpy, numpy and our packages: some 1.2 s of CPU that every node
process paid again before. It never calls ``rclpy.init``: no context, no DDS participant and
no thread of the middleware exists in it when it forks (a fork copies only the calling
thread, so a fork after ``rclpy.init`` would leave the child with locks held by threads it
does not have).

It reads one request a line on stdin (JSON: ``entry`` [package, executable], ``argv``,
``env``, ``log``) and forks: the child starts a session of its own, gets SIGTERM
when this server dies, writes its output to ``log``, takes ``env`` as its environment and
``argv`` as ``sys.argv``, and runs the entry point, ending as a process started from its
script would (its exit status; an uncaught exception's traceback and status 1), under the
name, command line and environment ``ps`` would show of it (:func:`retitle`). The server
answers on stdout with one JSON line per event: ``{"pid": N}`` for each request, in order,
or ``{"error": text}``; ``{"exited": N, "code": C}`` once child N has ended, ``C`` as
``subprocess.Popen.returncode`` gives it (minus the signal that ended it). When stdin
closes, the server ends once its last child has. :mod:`node_forks` is its client.
"""

import ctypes
import importlib.metadata
import json
import os
import select
import signal
import sys
import traceback
from typing import Callable, Dict, List

PR_SET_NAME = 15          # prctl(2): the thread's name, as /proc/<pid>/comm shows it
PR_SET_PDEATHSIG = 1      # prctl(2): the signal this process gets when its parent dies
# An argument that only makes room in the command line for a node's (see retitle).
ROOM_OPTION = '--room='


def entry_point(package: str, executable: str) -> Callable[[], object]:
    """Return (importing it) the ``console_scripts`` entry point ``executable`` of ``package``."""
    found = [point for point in importlib.metadata.distribution(package).entry_points
             if point.group == 'console_scripts' and point.name == executable]
    if not found:
        raise LookupError(f'{package} has no console_scripts entry point {executable!r}')
    return found[0].load()


def warm_type_support() -> None:
    """
    Load the C type support of every message, service and action module imported so far.

    Each node would otherwise load it on its first publisher or client of the type.
    """
    for name, module in list(sys.modules.items()):
        if module is None or name.rsplit('.', 1)[-1] not in ('msg', 'srv', 'action'):
            continue
        for value in list(vars(module).values()):
            load = getattr(type(value), '__import_type_support__', None)
            if isinstance(value, type) and load is not None:
                load()


def _prctl(option: int, value) -> None:
    ctypes.CDLL(None, use_errno=True).prctl(option, value, 0, 0, 0)


def _report(event: Dict) -> None:
    os.write(1, (json.dumps(event) + '\n').encode())


def run_child(main: Callable[[], object], request: Dict, server: int,
              others: List[int]) -> None:
    """
    Become the node process of ``request`` and run ``main``; never return.

    ``others`` are the server's descriptors of its other children: closed here.
    """
    status = 1
    try:
        os.setsid()
        _prctl(PR_SET_PDEATHSIG, signal.SIGTERM)
        if os.getppid() != server:   # the server died before prctl: so must this
            os._exit(1)
        for fd in others:
            os.close(fd)
        # The requests and answers (0 and 1) give way to /dev/null and the log.
        null = os.open(os.devnull, os.O_RDONLY)
        log = os.open(request['log'], os.O_WRONLY | os.O_CREAT, 0o644)
        os.dup2(null, 0)
        os.dup2(log, 1)
        os.dup2(log, 2)
        os.close(null)
        os.close(log)
        os.environ.clear()
        ctypes.CDLL(None).clearenv()   # no variable points into the area retitle rewrites
        os.environ.update(request['env'])
        sys.argv = list(request['argv'])
        # Its name, as the kernel names a process run from a script: the script's.
        _prctl(PR_SET_NAME, os.path.basename(request['argv'][0]).encode()[:15])
        retitle(request['argv'], request['env'])
        try:
            status = main()
        except SystemExit as done:
            status = done.code
        except KeyboardInterrupt:
            # As the interpreter ends on an uncaught one: its traceback, then by SIGINT.
            traceback.print_exc()
            sys.stderr.flush()
            signal.signal(signal.SIGINT, signal.SIG_DFL)
            os.kill(os.getpid(), signal.SIGINT)
    except BaseException:
        traceback.print_exc()
        status = 1
    from swarm_route_util.process_end import end_process
    end_process(status if isinstance(status, (int, str)) or status is None else 1)


def retitle(argv: List[str], environment: Dict[str, str]) -> bool:
    """
    Show ``argv`` and ``environment`` as this process's (``/proc/self/cmdline``, ``environ``).

    What ``ps``, ``pgrep -f`` and ``/proc`` show of a process is the memory its command line
    and environment were given at exec: the server's. Rewritten in place (through
    ``/proc/self/mem``, as setproctitle(3) does), a forked node shows the command line and
    environment it would have run from its script. The server is started with room to spare
    in both (:mod:`node_forks`); what does not fit is left as it was (returns False).
    """
    try:
        with open('/proc/self/stat') as stat:
            arg_start, arg_end, env_start, env_end = (
                int(field) for field in stat.read().rsplit(')', 1)[1].split()[45:49])
    except (OSError, ValueError):
        return False
    args = b''.join(arg.encode() + b'\0' for arg in argv)
    env = b''.join(f'{k}={v}'.encode() + b'\0' for k, v in environment.items())
    if len(args) > arg_end - arg_start or len(env) > env_end - env_start:
        return False
    with open('/proc/self/mem', 'r+b', buffering=0) as memory:
        memory.seek(arg_start)
        memory.write(args.ljust(arg_end - arg_start, b'\0'))
        memory.seek(env_start)
        memory.write(env.ljust(env_end - env_start, b'\0'))
    return True


def _exit_code(status: int) -> int:
    """Return a wait status as ``subprocess.Popen.returncode`` gives it."""
    return os.waitstatus_to_exitcode(status)


def serve(mains: Dict[str, Callable[[], object]]) -> None:
    """Fork a node for each request on stdin; report each child's pid and exit code."""
    children: Dict[int, int] = {}     # pidfd -> pid
    pending = b''
    requests_open = True
    while requests_open or children:
        ready, _, _ = select.select(([0] if requests_open else []) + list(children), [], [])
        for fd in ready:
            if fd in children:
                pid = children.pop(fd)
                os.close(fd)
                _, status = os.waitpid(pid, 0)
                _report({'exited': pid, 'code': _exit_code(status)})
                continue
            chunk = os.read(0, 65536)
            if not chunk:
                requests_open = False
                continue
            pending += chunk
            *lines, pending = pending.split(b'\n')
            for line in lines:
                request = json.loads(line)
                main = mains.get('/'.join(request['entry']))
                if main is None:
                    _report({'error': f'the fork server has no {"/".join(request["entry"])}'})
                    continue
                sys.stdout.flush()
                sys.stderr.flush()
                pid = os.fork()
                if pid == 0:
                    run_child(main, request, os.getppid(), list(children))
                children[os.pidfd_open(pid)] = pid
                _report({'pid': pid})


def main(argv: List[str]) -> int:
    """Load the named entry points (``PACKAGE/EXECUTABLE``), then serve until stdin closes."""
    mains = {}
    for name in [arg for arg in argv if not arg.startswith(ROOM_OPTION)]:
        package, executable = name.split('/')
        mains[name] = entry_point(package, executable)
    # The executor every node spins on is imported when it is made: import it here.
    import rclpy.experimental  # noqa: F401
    warm_type_support()
    _report({'ready': len(mains), 'threads': len(os.listdir('/proc/self/task'))})
    serve(mains)
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
