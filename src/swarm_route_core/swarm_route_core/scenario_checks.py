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
The checks of a scenario: the choices it is held to and the first problem of its values.

Pure module: standard library. :func:`_validate` checks a whole :class:`scenario.Scenario`
(every value and the geometry), :class:`_Reader` the type of each value a YAML file gives;
both raise :class:`ScenarioError` naming the source, the key and the bad value. The
follower's limits in the scenario's words (section ``drive``) are here too.
"""

import math
from typing import Any, Dict, Mapping, Optional, Tuple

from .drive.follower import FollowerLimits, limits_problem
from .method.readings import CHOICES_BY_FIELD, READING_KEYS
from .world.geometry import Point, Rectangle, World
from .world.moving import MovingObstacle
from .world.raycast import Sensor

# The checks' subject is a scenario.Scenario, typed Any here: scenario imports this module.
VELOCITY_CLAMPS = ('norm', 'component')
# The safe profile's convergence rules: none keeps eq. 2 with the scenario's inertia;
# constriction is Clerc and Kennedy's coefficients (chi 0.7298, c1 = c2 = 2.05).
CONVERGENCE_RULES = ('none', 'constriction')
# What moves a robot: ideal (at once to its PSO position, the paper), unicycle (the
# kinematic stand-in, driven by the follower) or external (a base outside swarm_route).
BASES = ('ideal', 'unicycle', 'external')
IDEAL_BASE = 'ideal'
UNICYCLE_BASE = 'unicycle'
EXTERNAL_BASE = 'external'
# How a robot learns obstacles: corners (the paper: the world tells it every corner within
# range) or scan (its own range sensor and perception, docs/sensing.md).
CORNERS = 'corners'
SCAN = 'scan'
SENSING_MODES = (CORNERS, SCAN)
# The section ``sensor``: (YAML key, Scenario field, kind).
SENSOR_KEYS = (('beams', 'sensor_beams', 'integer'), ('fov_deg', 'sensor_fov_deg', 'number'),
               ('range_max', 'sensor_range_max', 'number'),
               ('noise_sigma', 'sensor_noise_sigma', 'number'),
               ('dropout', 'sensor_dropout', 'number'))


class ScenarioError(ValueError):
    """A scenario that cannot be loaded or cannot be realised."""


def _fail(scenario: Any, key: str, problem: str, value: Any) -> None:
    raise ScenarioError(f'{scenario.source}: {key}: {problem} (got {value!r})')


def _validate(s: Any) -> None:
    # The first problem of ``s``, in the order of the scenario's sections.
    world = _check_layout(s)
    _check_options(s)
    _check_obstacles(s, world)


def _check_layout(s: Any) -> World:
    # The world, target, start region, robots, random obstacles, PSO, drift and radius;
    # returns the world.
    for key, value in (('world.width', s.width), ('world.height', s.height),
                       ('sensor_range', s.sensor_range)):
        if not (math.isfinite(value) and value > 0):
            _fail(s, key, 'must be a positive number', value)
    world = World(s.width, s.height)
    for key, point in (('target', s.target), ('start_region.min', s.start_min),
                       ('start_region.max', s.start_max)):
        if not all(math.isfinite(v) for v in point) or not world.contains(point):
            _fail(s, key, f'must lie inside the world [0, {s.width}] x [0, {s.height}]',
                  list(point))
    if not (s.start_min[0] <= s.start_max[0] and s.start_min[1] <= s.start_max[1]):
        _fail(s, 'start_region', 'min must not exceed max',
              {'min': list(s.start_min), 'max': list(s.start_max)})
    if s.robots < 1:
        _fail(s, 'robots', 'must be at least 1', s.robots)
    count, size_x, size_y = s.random_obstacles
    if count < 0:
        _fail(s, 'random_obstacles.count', 'must be 0 or more', count)
    if not (size_x > 0 and size_y > 0 and math.isfinite(size_x) and math.isfinite(size_y)):
        _fail(s, 'random_obstacles.size', 'must be two positive numbers', [size_x, size_y])
    if count and (size_x > s.width or size_y > s.height):
        _fail(s, 'random_obstacles.size', 'does not fit in the world', [size_x, size_y])
    if not math.isfinite(s.inertia):
        _fail(s, 'pso.inertia', 'must be a finite number', s.inertia)
    if not (math.isfinite(s.correction_factor) and s.correction_factor >= 0):
        _fail(s, 'pso.correction_factor', 'must be a number >= 0', s.correction_factor)
    if s.velocity_clamp not in VELOCITY_CLAMPS:
        _fail(s, 'pso.velocity_clamp', f'must be one of {", ".join(VELOCITY_CLAMPS)}',
              s.velocity_clamp)
    if not (0.0 < s.drift_angle_deg < 180.0):
        _fail(s, 'drift.angle_deg', 'must lie strictly between 0 and 180 degrees',
              s.drift_angle_deg)
    if not (math.isfinite(s.robot_radius) and s.robot_radius >= 0):
        _fail(s, 'safety.robot_radius', 'must be a number >= 0', s.robot_radius)
    return world


def _check_options(s: Any) -> None:
    # The safety options, the reading, the run's length, seed and base, the drive limits.
    if s.convergence not in CONVERGENCE_RULES:
        _fail(s, 'safety.convergence', f'must be one of {", ".join(CONVERGENCE_RULES)}',
              s.convergence)
    for key in ('swept_check', 'drift_fallback', 'stagnation_escape', 'target_attraction'):
        if not isinstance(getattr(s, key), bool):
            _fail(s, f'safety.{key}', 'must be true or false', getattr(s, key))
    for key in READING_KEYS:
        values = CHOICES_BY_FIELD[key].values
        if getattr(s, key) not in values:
            _fail(s, f'reading.{key}', f'must be one of {", ".join(values)}', getattr(s, key))
    if not s.is_default_reading and not s.is_paper:
        _fail(s, 'reading', "the open choices are readings of the paper's method; the safe "
              'profile fixes them its own way (use the paper profile)', s.reading)
    if s.max_iterations < 1:
        _fail(s, 'max_iterations', 'must be at least 1', s.max_iterations)
    if s.seed < 0:
        _fail(s, 'seed', 'must be 0 or more', s.seed)
    if s.base not in BASES:
        _fail(s, 'base', f'must be one of {", ".join(BASES)}', s.base)
    problem = limits_problem(_limit_values(s)) if s.is_driven else None
    if problem:
        name, text = problem
        key, field_name = _DRIVE_KEYS[name]
        _fail(s, f'drive.{key}', text, getattr(s, field_name))
    _check_sensing(s)


def _check_sensing(s: Any) -> None:
    # The sensing mode and the sensor (the sensor's own checks name its keys).
    if s.sensing not in SENSING_MODES:
        _fail(s, 'sensing', f'must be one of {", ".join(SENSING_MODES)}', s.sensing)
    try:
        sensor_of(s)
    except ValueError as error:
        raise ScenarioError(f'{s.source}: {error}') from None


def sensor_of(s: Any) -> Sensor:
    """Return the :class:`raycast.Sensor` of scenario ``s`` (ValueError naming a key)."""
    range_max = s.sensor_range if s.sensor_range_max is None else s.sensor_range_max
    return Sensor(s.sensor_beams, s.sensor_fov_deg, range_max, s.sensor_noise_sigma,
                  s.sensor_dropout)


def sensing_dict(s: Any) -> Dict[str, Any]:
    """Return the sections ``sensing`` and ``sensor`` of a scenario with scans, else none."""
    if s.sensing != SCAN:
        return {}   # corners keep the digest they had before scans
    sensor = sensor_of(s)
    return {'sensing': s.sensing, 'sensor': {
        'beams': sensor.beams, 'fov_deg': sensor.fov_deg, 'range_max': sensor.range_max,
        'noise_sigma': sensor.noise_sigma, 'dropout': sensor.dropout}}


def _check_obstacles(s: Any, world: World) -> None:
    # The static and moving obstacles against the world, the target and the start region.
    start_region = (s.start_min, s.start_max)
    for rect in s.obstacles:
        key = f'obstacles[{rect.id}]'
        if not world.contains_rectangle(rect):
            _fail(s, key, 'lies (partly) outside the world', _rect_dict(rect))
        if rect.contains(s.target):
            _fail(s, 'target', f'lies inside obstacle {rect.id}', list(s.target))
        if _covers(rect, start_region):
            _fail(s, 'start_region', f'lies entirely inside obstacle {rect.id}, no robot fits',
                  {'min': list(s.start_min), 'max': list(s.start_max)})
    for moving in s.moving_obstacles:
        key = f'moving_obstacles[{moving.id}]'
        rect = moving.rect
        if not world.contains_rectangle(rect):
            _fail(s, key, 'lies (partly) outside the world', _moving_dict(moving))
        if not all(abs(v) <= s.sensor_range for v in moving.velocity):
            _fail(s, f'{key}.velocity', 'must not exceed the sensor range per iteration in '
                  'either axis', list(moving.velocity))
        if rect.contains(s.target):
            _fail(s, 'target', f'lies inside moving obstacle {moving.id} at iteration 0',
                  list(s.target))
        if _covers(rect, start_region):
            _fail(s, 'start_region', f'lies entirely inside moving obstacle {moving.id} at '
                  'iteration 0, no robot fits',
                  {'min': list(s.start_min), 'max': list(s.start_max)})


# The follower's limits: FollowerLimits field -> (YAML key in section drive, Scenario field);
# max_step is v_max, half the sensor range.
_DRIVE_KEYS = {
    'rate': ('rate_hz', 'drive_rate'),
    'max_linear_speed': ('max_linear_speed', 'max_linear_speed'),
    'max_angular_speed': ('max_angular_speed', 'max_angular_speed'),
    'heading_tolerance': ('heading_tolerance_deg', 'heading_tolerance_deg'),
    'goal_tolerance': ('goal_tolerance', 'goal_tolerance'),
    'step_timeout': ('step_timeout_s', 'step_timeout'),
    'max_step': ('max_step', 'sensor_range'),
}


def limits_difference(ours: FollowerLimits, theirs: FollowerLimits) -> Optional[str]:
    """
    Return the first of ``theirs`` that differs from ``ours``, in the scenario's words.

    As ``drive.<key> <theirs> (ours <ours>)``, ``v_max`` for the longest step (half the sensor
    range); None when they are the same.
    """
    for name, (key, _) in _DRIVE_KEYS.items():
        mine, other = getattr(ours, name), getattr(theirs, name)
        if mine != other:
            if name == 'heading_tolerance':
                mine, other = math.degrees(mine), math.degrees(other)
            label = 'v_max' if name == 'max_step' else f'drive.{key}'
            return f'{label} {other:g} (ours {mine:g})'
    return None


def _limit_values(s: Any) -> Dict[str, Any]:
    return _limits_of({key: getattr(s, field_name) for key, field_name in _DRIVE_KEYS.values()},
                      s.v_max)


def _limits_of(options: Mapping[str, Any], v_max: float) -> Dict[str, Any]:
    values = {name: options[key] for name, (key, _) in _DRIVE_KEYS.items()}
    values['max_step'] = v_max
    heading = values['heading_tolerance']
    if isinstance(heading, (int, float)) and not isinstance(heading, bool):
        values['heading_tolerance'] = math.radians(heading)
    return values


def drive_limits(options: Mapping[str, Any], v_max: float) -> FollowerLimits:
    """
    Return the follower's limits from the section ``drive``'s keys (:attr:`drive_options`).

    ``v_max`` is the longest step. Bad limits raise ValueError naming the key, as a scenario
    file's do (``drive.goal_tolerance: must be smaller than a step ...``).
    """
    values = _limits_of({**options, 'max_step': v_max}, v_max)
    problem = limits_problem(values)
    if problem:
        name, text = problem
        key = _DRIVE_KEYS[name][0]
        raise ValueError(f'drive.{key}: {text} (got {options.get(key)!r})')
    return FollowerLimits(**values)


def _covers(rect: Rectangle, region: Tuple[Point, Point]) -> bool:
    (x0, y0), (x1, y1) = region
    return rect.min_x < x0 and x1 < rect.max_x and rect.min_y < y0 and y1 < rect.max_y


def _rect_dict(rect: Rectangle) -> Dict[str, list]:
    return {'min': [rect.min_x, rect.min_y], 'max': [rect.max_x, rect.max_y]}


def _moving_dict(moving: MovingObstacle) -> Dict[str, list]:
    return {**_rect_dict(moving.rect), 'velocity': list(moving.velocity)}


class _Reader:
    """Type checks for YAML values, raising ScenarioError that names source and key."""

    def __init__(self, source: str):
        self.source = source

    def fail(self, key: str, problem: str, value: Any):
        raise ScenarioError(f'{self.source}: {key}: {problem} (got {value!r})')

    def check_keys(self, prefix: str, data: Mapping[str, Any], allowed: Tuple[str, ...]):
        for key in data:
            if key not in allowed:
                where = f'{prefix}.{key}' if prefix else str(key)
                self.fail(where, f'unknown key; allowed: {", ".join(allowed)}', key)

    def mapping(self, key: str, value: Any) -> Mapping[str, Any]:
        if not isinstance(value, dict):
            self.fail(key, 'must be a mapping', value)
        return value

    def number(self, key: str, value: Any) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(key, 'must be a number', value)
        if not math.isfinite(value):
            self.fail(key, 'must be a finite number', value)
        return float(value)

    def integer(self, key: str, value: Any) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            self.fail(key, 'must be an integer', value)
        return int(value)

    def boolean(self, key: str, value: Any) -> bool:
        if not isinstance(value, bool):
            self.fail(key, 'must be true or false', value)
        return value

    def string(self, key: str, value: Any) -> str:
        if not isinstance(value, str):
            self.fail(key, 'must be a string', value)
        return value

    def point(self, key: str, value: Any) -> Point:
        if not isinstance(value, (list, tuple)) or len(value) != 2:
            self.fail(key, 'must be a list of two numbers [x, y]', value)
        return (self.number(key, value[0]), self.number(key, value[1]))

    def obstacles(self, value: Any, key: str = 'obstacles',
                  extra: Tuple[str, ...] = ()) -> Tuple[Rectangle, ...]:
        if not isinstance(value, list):
            self.fail(key, 'must be a list of {min: [x, y], max: [x, y]'
                      + ''.join(f', {k}: [x, y]' for k in extra) + '}', value)
        rects = []
        for index, item in enumerate(value):
            where = f'{key}[{index}]'
            self.check_keys(where, self.mapping(where, item), ('min', 'max') + extra)
            if 'min' not in item or 'max' not in item:
                self.fail(where, 'needs both min and max', item)
            low = self.point(f'{where}.min', item['min'])
            high = self.point(f'{where}.max', item['max'])
            if not (high[0] > low[0] and high[1] > low[1]):
                self.fail(where, 'max must exceed min in both axes (positive size)', item)
            rects.append(Rectangle(index, low[0], low[1], high[0], high[1]))
        return tuple(rects)

    def moving_obstacles(self, value: Any) -> Tuple[MovingObstacle, ...]:
        rects = self.obstacles(value, 'moving_obstacles', ('velocity',))
        moving = []
        for index, (rect, item) in enumerate(zip(rects, value)):
            key = f'moving_obstacles[{index}].velocity'
            if 'velocity' not in item:
                self.fail(f'moving_obstacles[{index}]', 'needs a velocity [vx, vy]', item)
            moving.append(MovingObstacle(rect, self.point(key, item['velocity'])))
        return tuple(moving)
