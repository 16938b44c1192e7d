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
``--animate FILE.gif`` of ``simulate`` and ``inspect``: a run as an animated GIF.

Drawn from the JSON result (:func:`swarm_route_core.result.result_dict`), like the route
pictures of :mod:`plots`: the robots move along their routes (their colours those of the
pictures, the markers and the live scene, :mod:`swarm_route_util.palette`), each with a trail
of the steps so far; an obstacle is a faint outline until a robot first comes within its
sensor range of it (the corners rule of :func:`swarm_route_core.world.geometry.sense`), then
drawn solid, as the swarm discovers it; the title counts the iteration and the robots in
the completion disk.
matplotlib's ``FuncAnimation`` writes it with its Pillow writer (Pillow is a dependency of
matplotlib). A long run is shown every few iterations, so a GIF has at most
:data:`MAX_FRAMES` frames.
"""

import math
from typing import Any, Dict, List, Mapping

import matplotlib
from matplotlib.patches import Circle, Rectangle as Patch
from swarm_route_core.world.geometry import distance, Rectangle, sense
from swarm_route_util.palette import robot_rgb

MAX_FRAMES = 150
FPS = 10           # [frames/s]
HOLD_FRAMES = 10   # the last frame is shown this many times longer


def discovered_at(result: Mapping[str, Any]) -> Dict[int, int]:
    """Return ``{obstacle id: the first iteration a robot sensed it}`` (never sensed: none)."""
    obstacles = [Rectangle(o['id'], *o['min'], *o['max']) for o in result['obstacles']]
    sensor_range = result['scenario']['sensor_range']
    found: Dict[int, int] = {}
    longest = max((len(r['route']) for r in result['robots']), default=0)
    for k in range(longest):
        for robot in result['robots']:
            if k < len(robot['route']):
                for rect in sense(tuple(robot['route'][k]), obstacles, sensor_range):
                    found.setdefault(rect.id, k)
    return found


def frame_iterations(iterations: int) -> List[int]:
    """Return the iterations shown, 0 and the last among them, at most MAX_FRAMES."""
    every = max(1, math.ceil((iterations + 1) / MAX_FRAMES))
    shown = list(range(0, iterations + 1, every))
    if shown[-1] != iterations:
        shown.append(iterations)
    return shown


def animate_routes(result: Dict[str, Any], path: str) -> int:
    """Write the run of ``result`` as an animated GIF to ``path``; return its frame count."""
    matplotlib.use('Agg')   # files only: no display needed
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter
    scenario = result['scenario']
    figure, axes = plt.subplots(figsize=(6, 6), dpi=80)
    axes.set_xlim(0, scenario['world']['width'])
    axes.set_ylim(0, scenario['world']['height'])
    axes.set_aspect('equal')
    axes.grid(alpha=0.3)
    target = result['target']
    radius = result.get('arrival', {}).get('radius', 0.5 * scenario['sensor_range'])
    axes.add_patch(Circle(target, radius, fill=False, edgecolor='tab:red', linestyle=':'))
    axes.plot(*target, marker='*', markersize=14, color='tab:red', linestyle='none')
    found = discovered_at(result)
    patches = {}
    for o in result['obstacles']:
        (x0, y0), (x1, y1) = o['min'], o['max']
        patches[o['id']] = axes.add_patch(Patch((x0, y0), x1 - x0, y1 - y0, facecolor='none',
                                                edgecolor='gray', linestyle='--'))
    robots = [r for r in result['robots'] if r['route']]
    trails = [axes.plot([], [], '-', color=robot_rgb(r['id']), linewidth=1.0)[0] for r in robots]
    dots = [axes.plot([], [], 'o', color=robot_rgb(r['id']), markeredgecolor='black',
                      markersize=6)[0] for r in robots]
    shown = frame_iterations(result['iterations'])

    def draw(k: int):
        for rid, patch in patches.items():
            if found.get(rid, math.inf) <= k:
                patch.set(facecolor='dimgray', edgecolor='black', linestyle='-', alpha=0.8)
        arrived = 0
        for robot, trail, dot in zip(robots, trails, dots):
            route = robot['route'][:k + 1]
            trail.set_data([p[0] for p in route], [p[1] for p in route])
            dot.set_data([route[-1][0]], [route[-1][1]])
            arrived += distance(tuple(route[-1]), tuple(target)) <= radius
        axes.set_title(f'iteration {k} of {result["iterations"]}: {arrived} of {len(robots)} '
                       'robots in the completion disk', fontsize=10)
        return [*trails, *dots, *patches.values()]

    frames = shown + [shown[-1]] * HOLD_FRAMES
    animation = FuncAnimation(figure, draw, frames=frames, blit=False)
    animation.save(path, writer=PillowWriter(fps=FPS))
    plt.close(figure)
    return len(frames)
