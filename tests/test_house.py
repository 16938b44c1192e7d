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
The house rules: which package may import which, no import circles, honest package.xml files.

Dependencies point one way: tools -> node packages -> util -> core, msgs. The core imports no
ROS and no matplotlib (proved twice: by its import graph, and by importing every core module
with the ROS packages made unimportable); no node package imports another.
"""

import ast
from pathlib import Path
import subprocess
import sys
from typing import Dict, Iterator, Set, Tuple
import xml.etree.ElementTree as ElementTree

import networkx
import pytest

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / 'src'
CORE = 'swarm_route_core'
UTIL = 'swarm_route_util'
TOOLS = 'swarm_route_tools'
NODE_PACKAGES = {'swarm_route_world', 'swarm_route_robot', 'swarm_route_coordinator'}
PYTHON_PACKAGES = {CORE, UTIL, TOOLS} | NODE_PACKAGES
# Which of our packages each may import (besides the message package and itself).
ALLOWED = {
    CORE: set(),
    UTIL: {CORE},
    'swarm_route_world': {CORE, UTIL},
    'swarm_route_robot': {CORE, UTIL},
    'swarm_route_coordinator': {CORE, UTIL},
    TOOLS: {CORE, UTIL} | NODE_PACKAGES,
}
# What the core must never import: ROS client libraries, messages, plotting.
# The rooms inside the core and the tools, and which rooms each may import (docs/architecture.md);
# the package root composes them and may import any. Lower never imports higher.
ROOMS = {
    CORE: {'world': set(), 'sense': {'world'}, 'safe': {'world', 'sense'},
           'method': {'world', 'sense', 'safe'},
           'drive': {'world', 'sense', 'safe', 'method'},
           'judge': {'world', 'sense', 'safe', 'method'}},
    TOOLS: {'running': set(), 'studies': {'running'}, 'benchmarks': {'running'}},
}
ROS_ROOTS = ('rclpy', 'rcl_interfaces', 'builtin_interfaces', 'ament_index_python',
             'rosidl_runtime_py', 'rosbags', 'matplotlib', 'swarm_route_msgs')
# The rosdep key of each third-party import (keys for PyPI-only packages end in -pip).
ROSDEP_KEYS = {'numpy': 'python3-numpy', 'yaml': 'python3-yaml',
               'matplotlib': 'python3-matplotlib', 'rosbags': 'python3-rosbags-pip',
               'scipy': 'python3-scipy', 'networkx': 'python3-networkx',
               'tqdm': 'python3-tqdm', 'distributed': 'python3-distributed',
               'irsim': 'python3-ir-sim-pip', 'loguru': 'python3-loguru',
               'imageio': 'python3-imageio', 'foxglove': 'python3-foxglove-sdk-pip'}


def is_ros_import(name: str) -> bool:
    """Tell whether the module ``name`` belongs to ROS, a message package or matplotlib."""
    root = name.split('.')[0]
    return root in ROS_ROOTS or root.endswith('_msgs')


def modules(package: str) -> Iterator[Tuple[str, Path]]:
    """Yield (dotted module name, path) of every module of ``package`` (tests left out)."""
    for path in sorted((SRC / package / package).rglob('*.py')):
        parts = path.relative_to(SRC / package).with_suffix('').parts
        yield '.'.join(parts[:-1] if parts[-1] == '__init__' else parts), path


def imports_of(module: str, path: Path) -> Set[str]:
    """Return every module ``path`` imports, at its top or inside a function, made absolute."""
    found = set()
    package = module if path.name == '__init__.py' else module.rsplit('.', 1)[0]
    for node in ast.walk(ast.parse(path.read_text(encoding='utf-8'))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ''
            if node.level:
                anchor = package.split('.')[:len(package.split('.')) - node.level + 1]
                base = '.'.join(anchor + ([base] if base else []))
            found.add(base)
            # ``from . import x`` and ``from pkg import module`` import modules too.
            found.update(f'{base}.{alias.name}' for alias in node.names)
    return found


def import_graph(packages=PYTHON_PACKAGES) -> Dict[str, Set[str]]:
    """Return each of our modules' imports: {module: {imported names}}."""
    return {module: imports_of(module, path)
            for package in sorted(packages) for module, path in modules(package)}


def own_package(name: str) -> str:
    """Return the top-level package of a dotted name."""
    return name.split('.')[0]


def layering_violations(graph: Dict[str, Set[str]]) -> Set[str]:
    """Return one line per import that breaks the dependency rules."""
    bad = set()
    for module, imported in graph.items():
        mine = own_package(module)
        for name in imported:
            theirs = own_package(name)
            if mine == CORE and is_ros_import(name):
                bad.add(f'{module} (core) imports {name}')
            elif theirs in PYTHON_PACKAGES and theirs != mine and theirs not in ALLOWED[mine]:
                bad.add(f'{module} imports {name}')
    return bad


def room_of(name: str) -> Tuple[str, str]:
    """Return (package, room) of a dotted name; the room is '' for the package's root."""
    parts = name.split('.')
    package = parts[0]
    rooms = ROOMS.get(package, {})
    return package, parts[1] if len(parts) > 2 and parts[1] in rooms else ''


def room_violations(graph: Dict[str, Set[str]]) -> Set[str]:
    """Return one line per import of a room from one it must not import (the root or higher)."""
    bad = set()
    for module, imported in graph.items():
        package, room = room_of(module)
        if package not in ROOMS or not room:
            continue
        for name in imported:
            their_package, their_room = room_of(name)
            if their_package != package or their_room == room:
                continue
            if their_room not in ROOMS[package][room]:
                bad.add(f'{module} ({room}/) imports {name} '
                        f'({their_room + "/" if their_room else "the root"})')
    return bad


def room_cycles(graph: Dict[str, Set[str]]):
    """Return the circles between rooms (each room one node; networkx's simple cycles)."""
    edges = networkx.DiGraph()
    for module, imported in graph.items():
        package, room = room_of(module)
        for name in imported:
            their_package, their_room = room_of(name)
            if package in ROOMS and their_package == package and their_room != room:
                edges.add_edge(f'{package}.{room or "(root)"}',
                               f'{package}.{their_room or "(root)"}')
    return list(networkx.simple_cycles(edges))


def import_cycles(graph: Dict[str, Set[str]]):
    """Return the import circles among our modules (networkx's simple cycles)."""
    edges = networkx.DiGraph()
    edges.add_nodes_from(graph)
    edges.add_edges_from((module, name) for module, imported in graph.items()
                         for name in imported if name in graph and name != module)
    return list(networkx.simple_cycles(edges))


def test_every_package_exists_and_holds_modules():
    graph = import_graph()
    for package in PYTHON_PACKAGES:
        assert any(own_package(m) == package for m in graph), f'{package} has no modules'


def test_dependencies_point_one_way():
    assert layering_violations(import_graph()) == set()


def test_no_import_circles():
    assert import_cycles(import_graph()) == []


def test_no_room_imports_one_above_it():
    assert room_violations(import_graph()) == set()


def test_no_circles_between_rooms():
    assert room_cycles(import_graph()) == []


def test_every_room_says_what_it_holds():
    for package, rooms in ROOMS.items():
        for room in rooms:
            init = SRC / package / package / room / '__init__.py'
            docstring = ast.get_docstring(ast.parse(init.read_text(encoding='utf-8')))
            assert docstring and 2 <= len(docstring.splitlines()) <= 6, init


def test_the_room_checks_catch_what_they_are_for():
    graph = {
        # world/ is the lowest room: it may import neither sense/ nor the root.
        'swarm_route_core.world.geometry': {'swarm_route_core.sense.obstacle_map',
                                            'swarm_route_core.scenario', 'numpy'},
        # drive/ and judge/ are peers: neither imports the other.
        'swarm_route_core.judge.metrics': {'swarm_route_core.drive.follower',
                                           'swarm_route_core.world.geometry'},
        'swarm_route_core.drive.follower': {'swarm_route_core.judge.metrics'},
        # The root composes the rooms and may import any of them.
        'swarm_route_core.simulator': {'swarm_route_core.drive.follower'},
        'swarm_route_tools.running.launcher': {'swarm_route_tools.studies.plots'},
        'swarm_route_tools.studies.plots': {'swarm_route_tools.running.launcher'},
    }
    assert room_violations(graph) == {
        'swarm_route_core.world.geometry (world/) imports swarm_route_core.sense.obstacle_map '
        '(sense/)',
        'swarm_route_core.world.geometry (world/) imports swarm_route_core.scenario (the root)',
        'swarm_route_core.judge.metrics (judge/) imports swarm_route_core.drive.follower '
        '(drive/)',
        'swarm_route_core.drive.follower (drive/) imports swarm_route_core.judge.metrics '
        '(judge/)',
        'swarm_route_tools.running.launcher (running/) imports '
        'swarm_route_tools.studies.plots (studies/)',
    }
    # world -> root -> drive -> judge -> world closes a circle too.
    assert sorted(map(sorted, room_cycles(graph))) == [
        ['swarm_route_core.(root)', 'swarm_route_core.drive', 'swarm_route_core.judge',
         'swarm_route_core.world'],
        ['swarm_route_core.drive', 'swarm_route_core.judge'],
        ['swarm_route_tools.running', 'swarm_route_tools.studies']]


def test_node_packages_hold_only_their_node_and_its_drawings():
    nodes = {package: sorted(path.name for _, path in modules(package))
             for package in NODE_PACKAGES}
    assert nodes == {
        # The world simulator: the world node and the stand-in bases it drives the robots'
        # bodies with (DESIGN: the world package holds the stand-in and the sim clock), and
        # the IR-SIM bridge (the stand-in's protocol on IR-SIM's world) with its IR-SIM glue.
        # With scans, the world and the stand-in play the robots' LiDARs (scan_source).
        'swarm_route_world': ['__init__.py', 'bases_node.py', 'irsim_node.py',
                              'irsim_world.py', 'markers.py', 'scan_source.py', 'world_node.py'],
        # The robot node, and its LiDAR's scans as it reads them (scan_reader).
        'swarm_route_robot': ['__init__.py', 'robot_node.py', 'scan_reader.py'],
        # The coordinator node and the parts mixed into it or kept by it: its goals (the
        # NavigateSwarm action), its episodes, the history of accepted broadcasts it serves,
        # its watch of the swarm's liveliness.
        'swarm_route_coordinator': ['__init__.py', 'coordinator_node.py', 'episodes.py',
                                    'goals.py', 'history.py', 'presence_serving.py'],
    }


def test_the_checks_catch_what_they_are_for():
    # A core module importing rclpy, a robot module importing the world, a circle.
    graph = {
        'swarm_route_core.method.pso': {'rclpy.node', 'numpy'},
        'swarm_route_core.world.geometry': {'geometry_msgs.msg'},
        'swarm_route_robot.robot_node': {'swarm_route_world.markers',
                                         'swarm_route_core.method.pso'},
        'swarm_route_util.parameters': {'swarm_route_tools.cli'},
        'swarm_route_tools.cli': {'swarm_route_tools.running.hosts'},
        'swarm_route_tools.running.hosts': {'swarm_route_tools.cli'},
    }
    assert layering_violations(graph) == {
        'swarm_route_core.method.pso (core) imports rclpy.node',
        'swarm_route_core.world.geometry (core) imports geometry_msgs.msg',
        'swarm_route_robot.robot_node imports swarm_route_world.markers',
        'swarm_route_util.parameters imports swarm_route_tools.cli',
    }
    assert sorted(map(sorted, import_cycles(graph))) == [
        ['swarm_route_tools.cli', 'swarm_route_tools.running.hosts']]
    assert imports_of('swarm_route_tools.cli', ROOT / 'tests' / 'test_house.py') >= {
        'ast', 'networkx', 'xml.etree.ElementTree'}


def exec_depends(package: str) -> Set[str]:
    """Return the names a package's package.xml lists as exec_depend."""
    tree = ElementTree.parse(SRC / package / 'package.xml')
    return {element.text.strip() for element in tree.getroot().iter('exec_depend')}


def needed_depends(package: str) -> Set[str]:
    """Return the package.xml keys of what ``package``'s modules import (stdlib left out)."""
    keys = set()
    for module, imported in import_graph({package}).items():
        for name in imported:
            root = own_package(name)
            if root in sys.stdlib_module_names or root == package or not root:
                continue
            keys.add(ROSDEP_KEYS.get(root, root))
    return keys


@pytest.mark.parametrize('package', sorted(PYTHON_PACKAGES))
def test_package_xml_names_exactly_what_the_package_imports(package):
    assert exec_depends(package) == needed_depends(package)


# Run in a fresh interpreter whose import system refuses every ROS name, so that a core
# module importing ROS (directly, or through another module) fails there.
BLOCKER = """
import importlib, pkgutil, sys
ROOTS = {roots!r}

class Refuse:
    def find_spec(self, name, path=None, target=None):
        root = name.split('.')[0]
        if root in ROOTS or root.endswith('_msgs'):
            raise ImportError(f'{{name}} is not importable in this test')
        return None

sys.meta_path.insert(0, Refuse())
""".format(roots=ROS_ROOTS)
IMPORT_CORE = """
import swarm_route_core
names = [m.name for m in pkgutil.walk_packages(swarm_route_core.__path__, 'swarm_route_core.')
         if m.name != 'swarm_route_core.__main__']
for name in names:
    importlib.import_module(name)
print(len(names))
"""


def python(code: str) -> subprocess.CompletedProcess:
    """Run ``code`` in a new interpreter of this environment."""
    return subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                          timeout=120)


def test_every_core_module_imports_without_ros():
    done = python(BLOCKER + IMPORT_CORE)
    assert done.returncode == 0, done.stderr
    expected = sum(1 for module, _ in modules(CORE) if module not in (CORE, CORE + '.__main__'))
    assert int(done.stdout) == expected


def test_the_blocker_refuses_ros_that_is_there():
    for module in ('rclpy', 'geometry_msgs.msg', 'swarm_route_msgs.msg', 'matplotlib'):
        assert python(f'import {module}').returncode == 0, module
        refused = python(BLOCKER + f'import {module}\n')
        assert refused.returncode != 0
        assert 'is not importable in this test' in refused.stderr, module


# The node executables: what each process of a swarm imports before it can start.
NODE_MODULES = ('swarm_route_robot.robot_node', 'swarm_route_world.world_node',
                'swarm_route_world.bases_node', 'swarm_route_coordinator.coordinator_node',
                'swarm_route_tools.cli')


@pytest.mark.parametrize('module', NODE_MODULES)
def test_a_node_starts_without_importing_scipy(module):
    # scipy (about 0.9 s of CPU to import) serves the safe profile's spatial index and the
    # metrics' graphs only; a run of the paper's profile starts a dozen of these processes.
    done = python(f'import sys, {module}\n'
                  "print(sorted({m.split('.')[0] for m in sys.modules} & {'scipy', 'networkx', "
                  "'matplotlib'}))")
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == '[]'


def test_a_safe_robot_loads_its_solvers_before_its_first_step():
    # The other side of the lazy import: a robot whose steps use scipy imports it while it
    # starts (or begins an episode), not inside its first step's deadline.
    done = python('import sys\n'
                  'from swarm_route_core.method.particle import load_solvers\n'
                  'from swarm_route_core.scenario import Scenario\n'
                  'from swarm_route_core.simulator import method_parameters\n'
                  'load_solvers(method_parameters(Scenario()))\n'
                  "print('scipy' in sys.modules)\n"
                  "load_solvers(method_parameters(Scenario().with_profile('safe')))\n"
                  "print('scipy.spatial' in sys.modules\n"
                  "      and 'scipy.sparse.csgraph' in sys.modules)")
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ['False', 'True']


# Small modules with one job (issue 27): no module of src/ over 500 lines, no function over
# 80 lines (docstring included).
MODULE_LINES, FUNCTION_LINES = 500, 80


def oversized(folder: Path) -> Set[str]:
    """Return one line per module over MODULE_LINES, or function over FUNCTION_LINES, lines."""
    found = set()
    for path in sorted(folder.rglob('*.py')):
        text = path.read_text(encoding='utf-8')
        name = path.relative_to(folder).as_posix()
        if text.count('\n') > MODULE_LINES:
            found.add(f'{name}: {text.count(chr(10))} lines')
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                length = node.end_lineno - node.lineno + 1
                if length > FUNCTION_LINES:
                    found.add(f'{name}:{node.lineno} {node.name}: {length} lines')
    return found


def test_no_module_or_function_in_src_is_too_long():
    assert oversized(SRC) == set()


def test_the_size_check_catches_what_it_is_for(tmp_path):
    (tmp_path / 'big.py').write_text('"""Doc."""\n' * 501, encoding='utf-8')
    (tmp_path / 'long.py').write_text('def f():\n' + '    x = 1\n' * 80, encoding='utf-8')
    (tmp_path / 'fine.py').write_text('"""Doc."""\n' * 420 + 'def f():\n' + '    x = 1\n' * 79,
                                      encoding='utf-8')
    assert oversized(tmp_path) == {'big.py: 501 lines', 'long.py:1 f: 81 lines'}
