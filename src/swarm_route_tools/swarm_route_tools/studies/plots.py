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

import os
from typing import Any, Callable, Dict, Mapping, Optional, Sequence, Tuple

import matplotlib
from matplotlib.patches import Circle, Rectangle
from swarm_route_core.scenario import PROFILE_OPTIONS
from swarm_route_util.palette import robot_rgb

Limits = Tuple[Tuple[float, float], Tuple[float, float]]
Decorate = Callable[[Any], None]


def plot_routes(result: Dict[str, Any], path: str, title: Optional[str] = None,
                limits: Optional[Limits] = None, decorate: Optional[Decorate] = None,
                name: str = "the paper's setup") -> None:
    """
    Write a PNG of the obstacles, start region, target and every robot's route.

    ``title`` comes before the standard title (:func:`outcome_title` of the scenario
    ``name``); ``limits`` is ``((x0, x1), (y0, y1))`` to zoom [units]; ``decorate(axes)``
    draws more before the legend is made.
    """
    matplotlib.use('Agg')   # files only: no display needed
    import matplotlib.pyplot as plt
    figure, axes = plt.subplots(figsize=(7, 7), dpi=110)
    draw_routes(axes, result, title, limits, decorate, name)
    figure.tight_layout()
    figure.savefig(path)
    plt.close(figure)


def plot_side_by_side(panels: Sequence[Tuple[Dict[str, Any], str, Optional[Decorate]]],
                      path: str, name: str = "the paper's setup") -> None:
    """Write a PNG of route pictures in a row, one per ``(result, title, decorate)``."""
    matplotlib.use('Agg')   # files only: no display needed
    import matplotlib.pyplot as plt
    figure, axes_row = plt.subplots(1, len(panels), figsize=(7 * len(panels), 7), dpi=90,
                                    squeeze=False)
    for axes, (result, title, decorate) in zip(axes_row[0], panels):
        draw_routes(axes, result, title, None, decorate, name)
    figure.tight_layout()
    figure.savefig(path)
    plt.close(figure)


def scenario_label(source: str) -> str:
    """Return how a picture names a scenario of ``source`` (its file name, or the paper's)."""
    if not source or source.startswith('<'):
        return "the paper's setup"
    return os.path.splitext(os.path.basename(source))[0]


def profile_label(scenario: Mapping[str, Any]) -> str:
    """Return the profile of a result's scenario: paper, safe, or its own safety options."""
    safety = scenario.get('safety')
    if safety is None:
        return 'paper'
    return 'safe' if safety == PROFILE_OPTIONS['safe'] else 'own safety options'


def outcome_title(result: Mapping[str, Any], name: str) -> str:
    """Return the standard title: scenario, profile, base, outcome; then the set-up."""
    scenario = result['scenario']
    drift = scenario['drift']
    method = f"circular drift {drift['angle_deg']:g}°" if drift['enabled'] else 'no drift'
    outcome = 'COMPLETE' if result['complete'] else (
        'INTERRUPTED' if result.get('interrupted') else 'NOT COMPLETE')
    v = result['violations']
    return (f"{name}, {profile_label(scenario)} profile, {scenario.get('base', 'ideal')} base: "
            f"{outcome} after {result['iterations']} iterations\n"
            f"{len(result['robots'])} robots, {method}, seed {result['seed']}; "
            f"{v['segment_crossings']} segments through obstacles, "
            f"{v['inside_obstacle']} positions inside")


def draw_routes(axes, result: Dict[str, Any], title: Optional[str] = None,
                limits: Optional[Limits] = None, decorate: Optional[Decorate] = None,
                name: str = "the paper's setup") -> None:
    """
    Draw the obstacles, start region, target and routes of ``result`` into ``axes``.

    Every picture marks the starts and ends, each segment through an obstacle and each
    position inside one (the JSON's ``violations`` lists), and its title says the scenario
    (``name``), profile, base and outcome (after ``title``, if given). With ``limits`` the
    legend names only what is in view.
    """
    _draw_world(axes, result)
    _draw_robots(axes, result)
    _draw_violations(axes, result['violations'])
    axes.set_title((f'{title}\n' if title else '') + outcome_title(result, name), fontsize=9)
    scenario = result['scenario']
    width, height = scenario['world']['width'], scenario['world']['height']
    (x0, x1), (y0, y1) = limits or ((0, width), (0, height))
    axes.set_xlim(x0, x1)
    axes.set_ylim(y0, y1)
    axes.set_aspect('equal')
    axes.set_xlabel('x [units]')
    axes.set_ylabel('y [units]')
    axes.grid(alpha=0.3)
    if decorate is not None:
        decorate(axes)
    handles, labels = axes.get_legend_handles_labels()
    shown = [(h, label) for h, label in zip(handles, labels)
             if limits is None or _in_view(h, limits)]
    if shown:
        axes.legend(*zip(*shown), loc='lower right', fontsize=8)


def _draw_world(axes, result: Mapping[str, Any]) -> None:
    """Draw the start region, the obstacles (numbered), the beliefs and the target."""
    scenario = result['scenario']
    region = scenario['start_region']
    axes.add_patch(Rectangle(region['min'], region['max'][0] - region['min'][0],
                             region['max'][1] - region['min'][1], fill=False,
                             linestyle='--', edgecolor='tab:green', label='start region'))
    for obstacle in result['obstacles']:
        (x0, y0), (x1, y1) = obstacle['min'], obstacle['max']
        axes.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, facecolor='dimgray',
                                 edgecolor='black', alpha=0.8))
        # Above the routes, on its own background: no route crosses the number out.
        axes.annotate(str(obstacle['id']), ((x0 + x1) / 2, (y0 + y1) / 2), color='white',
                      ha='center', va='center', fontsize=8, zorder=6,
                      bbox={'boxstyle': 'round,pad=0.15', 'fc': 'dimgray', 'ec': 'none'})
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
              label='target', zorder=5)


def _draw_robots(axes, result: Mapping[str, Any]) -> None:
    """Draw every route (a driven base's samples too), its start, its end and its drifts."""
    labels = {'start': 'start', 'end': 'end', 'drift': 'drift'}
    for robot in result['robots']:
        route = robot['route']
        if not route:
            continue
        xs, ys = zip(*route)
        colour = robot_rgb(robot['id'])
        if 'trajectory' in robot:
            # A driven base: the samples driven, and the iterations' positions as dots.
            _, tx, ty, _ = zip(*robot['trajectory'])
            axes.plot(tx, ty, '-', color=colour, linewidth=1.0)
            axes.plot(xs, ys, '.', color=colour, markersize=3)
        else:
            axes.plot(xs, ys, '-', color=colour, linewidth=1.0, marker='.', markersize=3)
        axes.plot(xs[0], ys[0], 'o', color=colour, markersize=5, label=labels.pop('start', None))
        axes.plot(xs[-1], ys[-1], 's', color=colour, markeredgecolor='black', markersize=6,
                  zorder=4, label=labels.pop('end', None))
        for k in robot['drift_steps']:
            axes.plot(*route[k], 'x', color='black', markersize=6,
                      label=labels.pop('drift', None))


def _draw_violations(axes, violations: Mapping[str, Any]) -> None:
    """Mark each segment through an obstacle (red, a ring at its middle) and each inside."""
    crossings = violations.get('crossings', ())
    label = f'segment through an obstacle ({len(crossings)})'
    for crossing in crossings:
        (ax, ay), (bx, by) = crossing['from'], crossing['to']
        axes.plot([ax, bx], [ay, by], '-', color='red', linewidth=2.5, zorder=3, label=label)
        # A driven base's sample segments are short: the ring keeps each one visible.
        axes.plot((ax + bx) / 2, (ay + by) / 2, 'o', markerfacecolor='none',
                  markeredgecolor='red', markersize=8, zorder=3)
        label = None
    inside = violations.get('inside_positions', ())
    label = f'position inside an obstacle ({len(inside)})'
    for place in inside:
        axes.plot(*place['position'], 'X', color='red', markeredgecolor='white', markersize=9,
                  zorder=4, label=label)
        label = None


def _in_view(handle, limits: Limits) -> bool:
    """Return True if a legend ``handle`` (a line or a patch) has a point in ``limits``."""
    (x0, x1), (y0, y1) = limits
    if hasattr(handle, 'get_xydata'):
        points = handle.get_xydata()
    else:
        points = handle.get_patch_transform().transform(handle.get_path().vertices)
        if len(points):   # a patch larger than the view: any overlap of its extent counts
            (left, bottom), (right, top) = points.min(axis=0), points.max(axis=0)
            return left <= x1 and right >= x0 and bottom <= y1 and top >= y0
    return any(x0 <= x <= x1 and y0 <= y <= y1 for x, y in points)
