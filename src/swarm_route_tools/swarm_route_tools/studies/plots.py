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

"""Route pictures drawn like the paper's Figs. 3-4, from a JSON result; one or side by side."""

from typing import Any, Callable, Dict, Optional, Sequence, Tuple

import matplotlib
from matplotlib.patches import Circle, Rectangle

Limits = Tuple[Tuple[float, float], Tuple[float, float]]
Decorate = Callable[[Any], None]


def plot_routes(result: Dict[str, Any], path: str, title: Optional[str] = None,
                limits: Optional[Limits] = None, decorate: Optional[Decorate] = None) -> None:
    """
    Write a PNG of the obstacles, start region, target and every robot's route.

    ``title`` replaces the default title; ``limits`` is ``((x0, x1), (y0, y1))`` to zoom
    [units]; ``decorate(axes)`` draws more before the legend is made.
    """
    matplotlib.use('Agg')   # files only: no display needed
    import matplotlib.pyplot as plt
    figure, axes = plt.subplots(figsize=(7, 7), dpi=110)
    draw_routes(axes, result, title, limits, decorate)
    figure.tight_layout()
    figure.savefig(path)
    plt.close(figure)


def plot_side_by_side(panels: Sequence[Tuple[Dict[str, Any], str, Optional[Decorate]]],
                      path: str) -> None:
    """Write a PNG of several route pictures in a row, one per ``(result, title, decorate)``."""
    matplotlib.use('Agg')   # files only: no display needed
    import matplotlib.pyplot as plt
    figure, axes_row = plt.subplots(1, len(panels), figsize=(7 * len(panels), 7), dpi=90,
                                    squeeze=False)
    for axes, (result, title, decorate) in zip(axes_row[0], panels):
        draw_routes(axes, result, title, None, decorate)
    figure.tight_layout()
    figure.savefig(path)
    plt.close(figure)


def draw_routes(axes, result: Dict[str, Any], title: Optional[str] = None,
                limits: Optional[Limits] = None, decorate: Optional[Decorate] = None) -> None:
    """Draw the obstacles, start region, target and routes of ``result`` into ``axes``."""
    import matplotlib.pyplot as plt
    scenario = result['scenario']
    width, height = scenario['world']['width'], scenario['world']['height']
    region = scenario['start_region']
    axes.add_patch(Rectangle(region['min'], region['max'][0] - region['min'][0],
                             region['max'][1] - region['min'][1], fill=False,
                             linestyle='--', edgecolor='tab:green', label='start region'))
    for obstacle in result['obstacles']:
        (x0, y0), (x1, y1) = obstacle['min'], obstacle['max']
        axes.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, facecolor='dimgray',
                                 edgecolor='black', alpha=0.8))
        axes.annotate(str(obstacle['id']), ((x0 + x1) / 2, (y0 + y1) / 2), color='white',
                      ha='center', va='center', fontsize=8)
    believed_label = 'believed (scans)'
    for estimate in result.get('believed', ()):
        (x0, y0), (x1, y1) = estimate['min'], estimate['max']
        axes.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, hatch='////',
                                 edgecolor='tab:blue', linewidth=0.8, label=believed_label))
        believed_label = None
    target = result['target']
    radius = result.get('arrival', {}).get('radius', 0.5 * scenario['sensor_range'])
    axes.add_patch(Circle(target, radius, fill=False,
                          edgecolor='tab:red', linestyle=':', label='completion disk'))
    axes.plot(*target, marker='*', markersize=16, color='tab:red', linestyle='none',
              label='target')
    colours = plt.get_cmap('tab10')
    drift_label = 'drift'
    for robot in result['robots']:
        route = robot['route']
        if not route:
            continue
        xs, ys = zip(*route)
        colour = colours(robot['id'] % 10)
        if 'trajectory' in robot:
            # A driven base: the samples driven, and the iterations' positions as dots.
            _, tx, ty, _ = zip(*robot['trajectory'])
            axes.plot(tx, ty, '-', color=colour, linewidth=1.0)
            axes.plot(xs, ys, '.', color=colour, markersize=3)
        else:
            axes.plot(xs, ys, '-', color=colour, linewidth=1.0, marker='.', markersize=3)
        axes.plot(xs[0], ys[0], 'o', color=colour, markersize=5)
        for k in robot['drift_steps']:
            axes.plot(*route[k], 'x', color='black', markersize=6, label=drift_label)
            drift_label = None
    drift = scenario['drift']
    method = f"circular drift {drift['angle_deg']:g}°" if drift['enabled'] else 'no drift'
    outcome = 'complete' if result['complete'] else 'not complete'
    axes.set_title(title or f"{len(result['robots'])} robots, {method}, seed {result['seed']}: "
                   f"{outcome} after {result['iterations']} iterations")
    (x0, x1), (y0, y1) = limits or ((0, width), (0, height))
    axes.set_xlim(x0, x1)
    axes.set_ylim(y0, y1)
    axes.set_aspect('equal')
    axes.set_xlabel('x [units]')
    axes.set_ylabel('y [units]')
    axes.grid(alpha=0.3)
    if decorate is not None:
        decorate(axes)
    axes.legend(loc='lower right', fontsize=8)
