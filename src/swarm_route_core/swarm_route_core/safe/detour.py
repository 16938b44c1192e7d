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
The safe profile's stagnation escape: leave a trap along the known obstacles' boundary.

Pure module: standard library and numpy; the route is :mod:`visibility`'s (one graph per
known map, and per robot only the legs from where it stands).

A robot that has not come closer to the target for :data:`STALL_STEPS` steps (say at the
bottom of a U facing it) follows the boundary of the obstacles it knows, tangent-bug style:
its heading is the first leg of the shortest route to the target that keeps out of every
known (inflated) obstacle and treats unknown space as free. That route runs from corner to
corner of the known obstacles, so the robot moves along their outline, and each step replans
with what the swarm has learnt meanwhile. The escape ends once the robot is closer to the
target than where it got stuck and sees the target past every known obstacle.
"""

import functools
import math
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from .shared_answers import latest
from ..world.geometry import Point, Rectangle, World
from ..world.visibility import crossings, rectangle_bounds, VisibilityGraph

# Steps without progress before a robot escapes [iterations].
STALL_STEPS = 2
# Progress is coming closer to the target by this fraction of v_max.
PROGRESS_FRACTION = 0.1
# A robot of some size stuck this long [iterations] among its peers, moving less than this
# fraction of v_max, sidesteps in a random direction (see particle.step).
JIGGLE_STEPS = 5
JIGGLE_FRACTION = 0.1
# The route keeps this much [units] off the inflated obstacles, so that a move along it is
# never taken for one into them through rounding.
ROUTE_CLEARANCE = 1e-6


@latest(4)
@functools.lru_cache(maxsize=128)
def _corner_routes(obstacles: Tuple[Rectangle, ...], target: Point,
                   world: World) -> Tuple[Tuple[Point, ...], Tuple[float, ...], np.ndarray]:
    # The visibility graph of the grown obstacles' corners and the target, solved once per
    # known map (the swarm shares it, and it changes only when an obstacle is discovered):
    # a pure function of its arguments, cached because every robot asks it every step.
    # The route's corners lie ROUTE_CLEARANCE outside the obstacles and its legs are checked
    # against the obstacles themselves: a leg that only grazes a corner is never taken for
    # one that crosses (at a corner the crossing test is at the mercy of rounding).
    grown = tuple(rect.inflated(ROUTE_CLEARANCE) for rect in obstacles)
    corners = [c for rect in grown for c in rect.corners
               if world.contains(c) and not any(other.contains(c) for other in obstacles)]
    nodes: List[Point] = [target] + corners
    remaining = VisibilityGraph(nodes, obstacles).route_lengths(0).tolist()
    return tuple(nodes[1:]), tuple(remaining[1:]), np.array(corners, dtype=float).reshape(-1, 2)


def detour_waypoint(position: Point, target: Point, obstacles: Sequence[Rectangle],
                    world: World, passage_margin: float = 0.0) -> Optional[Point]:
    """
    Return the next corner (or the target) on the shortest route around ``obstacles``.

    ``obstacles`` are the known ones, already grown by the robot radius; the route treats
    everything else as free. With ``passage_margin`` [units] the route between corners keeps
    that much farther from the obstacles, so it avoids gaps that robots can pass only one at
    a time, if there is another way; else it takes them. None if no route is known (the
    target is walled in).
    """
    waypoint = _recent_waypoints(target, tuple(obstacles), world, passage_margin).get(
        position, _UNKNOWN)
    if waypoint is _UNKNOWN:
        return detour_waypoints([position], target, obstacles, world, passage_margin)[0]
    return waypoint


def detour_waypoints(positions: Sequence[Point], target: Point, obstacles: Sequence[Rectangle],
                     world: World, passage_margin: float = 0.0) -> List[Optional[Point]]:
    """
    Return :func:`detour_waypoint` of each of ``positions``, all at once.

    The sight lines of every robot to the target and to every corner are one
    :func:`visibility.crossings` call each; among a robot's visible corners the nearest
    route is found on numpy's leg lengths, and the corners within rounding of it are
    measured again with ``math.dist`` and taken in order as one robot's loop takes them, so
    the answer is the one-robot answer exactly.
    """
    points = np.asarray(positions, dtype=float).reshape(-1, 2)
    obstacles = tuple(obstacles)
    bounds = rectangle_bounds(obstacles)
    goal = np.broadcast_to(np.asarray(target, dtype=float), points.shape)
    blocked = crossings(points, goal, bounds).any(axis=1)
    waypoints: List[Optional[Point]] = [None if cut else target for cut in blocked.tolist()]
    todo = np.flatnonzero(blocked)
    tries = [_grown(obstacles, passage_margin)] if passage_margin > 0 else []
    for graph in tries + [obstacles]:
        corners, remaining, corner_array = _corner_routes(graph, target, world)
        if not len(todo) or not corners:
            continue
        here = points[todo]
        rest = np.array(remaining)
        legs = np.hypot(corner_array[:, 0] - here[:, :1], corner_array[:, 1] - here[:, 1:])
        totals = np.where((legs >= 1e-6 * (1.0 - 1e-9)) & np.isfinite(rest), legs + rest,
                          math.inf)
        # The shortest routes first: most robots see one of their few best corners, so
        # only those sight lines are tested, and all of them only for the others.
        first = np.argsort(totals, axis=1, kind='stable')[:, :_FIRST_CORNERS]
        seen = _sees(here, corner_array, first, bounds)
        lowest = np.where(seen, np.take_along_axis(totals, first, axis=1), math.inf).min(axis=1)
        settled = np.isfinite(lowest) & (
            (first.shape[1] == len(corners))
            | (lowest * (1.0 + _TIE) < np.take_along_axis(totals, first[:, -1:], axis=1)[:, 0]))
        unsettled = np.flatnonzero(~settled)
        if len(unsettled):
            every = np.broadcast_to(np.arange(len(corners)), (len(unsettled), len(corners)))
            seen_all = _sees(here[unsettled], corner_array, every, bounds)
            for row, seen_row in zip(unsettled.tolist(), seen_all):
                waypoints[todo[row]] = _nearest_route(
                    here[row], corners, remaining, totals[row], np.flatnonzero(seen_row),
                    np.where(seen_row, totals[row], math.inf).min())
        for row in np.flatnonzero(settled).tolist():
            waypoints[todo[row]] = _nearest_route(here[row], corners, remaining, totals[row],
                                                  first[row][seen[row]], lowest[row])
        todo = np.array([robot for robot in todo.tolist() if waypoints[robot] is None],
                        dtype=int)
    known = _recent_waypoints(target, obstacles, world, passage_margin)
    if len(known) > _RECENT_WAYPOINTS:
        known.clear()
    known.update(zip(map(tuple, points.tolist()), waypoints))
    return waypoints


# How many waypoints _recent_waypoints holds for one known map at most, and what it answers
# for a position it does not hold.
_RECENT_WAYPOINTS = 4096
_UNKNOWN = object()


@latest(2)
def _recent_waypoints(target: Point, obstacles: Tuple[Rectangle, ...], world: World,
                      margin: float) -> Dict[Point, Optional[Point]]:
    # The waypoints found lately on one known map, by position: detour_waypoints' answer
    # is each position's own, so a robot whose waypoint the swarm's nominal moves found
    # this step (commitments.nominal_moves) looks it up.
    return {}


# How many of a robot's best corners detour_waypoints tries first, and the relative
# rounding within which two route lengths are measured again with math.dist.
_FIRST_CORNERS = 6
_TIE = 1e-12


def _sees(here: np.ndarray, corner_array: np.ndarray, chosen: np.ndarray,
          bounds: np.ndarray) -> np.ndarray:
    # Whether robot r (at here[r]) sees corner chosen[r, k] past every obstacle.
    count = chosen.shape[1]
    ends = corner_array[chosen].reshape(-1, 2)
    return ~crossings(np.repeat(here, count, axis=0), ends,
                      bounds).any(axis=1).reshape(len(here), count)


def _nearest_route(here: np.ndarray, corners: Tuple[Point, ...], remaining: Tuple[float, ...],
                   totals: np.ndarray, visible: np.ndarray, lowest: float) -> Optional[Point]:
    # The first visible corner of the shortest route, as one robot's loop over its corners
    # in order finds it: the corners within rounding of the lowest total, measured again.
    if math.isinf(lowest):
        return None
    position = (float(here[0]), float(here[1]))
    best, best_length = None, math.inf
    for k in sorted(k for k in visible.tolist() if totals[k] <= lowest * (1.0 + _TIE)):
        leg = math.dist(position, corners[k])
        if leg < 1e-6 or leg + remaining[k] >= best_length:
            continue
        best, best_length = corners[k], leg + remaining[k]
    return best


@latest(2)
@functools.lru_cache(maxsize=16)
def _grown(obstacles: Tuple[Rectangle, ...], margin: float) -> Tuple[Rectangle, ...]:
    # The obstacles grown by a passage margin, once per known map.
    return tuple(rect.inflated(margin) for rect in obstacles)


def towards(position: Point, waypoint: Point, reach: float) -> Point:
    """Return the move from ``position`` straight towards ``waypoint``, at most ``reach``."""
    dx, dy = waypoint[0] - position[0], waypoint[1] - position[1]
    length = math.hypot(dx, dy)
    if length <= reach:
        return (dx, dy)
    return (dx * reach / length, dy * reach / length)
