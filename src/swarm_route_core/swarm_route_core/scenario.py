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
Scenarios: the world, target, start region, obstacles and method parameters of a run.

Pure module: standard library, numpy and PyYAML. A :class:`Scenario` is what a YAML file (or
the paper's defaults) describes; :func:`resolve` turns it and a seed into concrete obstacles
and start positions with the paper's random placement rules. Every problem raises
:class:`ScenarioError` naming the source, the key and the bad value.
"""

from dataclasses import asdict, dataclass, field, replace
import hashlib
import json
import math
from typing import Any, Dict, List, Mapping, Optional, Tuple

import numpy as np
import yaml

from .drive.follower import FollowerLimits, limits_problem, planning_radius
from .method.readings import CHOICES_BY_FIELD, DEFAULT_READING, READING_KEYS
from .safe.arrival import arrival_radius
from .world.geometry import Point, Rectangle, sense, World
from .world.moving import MovingObstacle, obstacles_at, Sighting, sightings_at

# Independent random streams of one scenario seed. Robot ``i`` uses ``[seed, i]``; these sit
# far above any robot id so the streams never collide.
OBSTACLE_STREAM = 1_000_000
START_STREAM = 1_000_001
# Bound on rejection sampling, per obstacle and per robot: impossible layouts fail, never hang.
PLACEMENT_TRIES = 1000
VELOCITY_CLAMPS = ('norm', 'component')
# The safe profile's convergence rules: none keeps eq. 2 with the scenario's inertia;
# constriction is Clerc and Kennedy's coefficients (chi 0.7298, c1 = c2 = 2.05).
CONVERGENCE_RULES = ('none', 'constriction')
# The named sets of method options: the paper's method exactly, and the safe additions.
PROFILES = ('paper', 'safe')
# The safe profile's robot radius [units] (issue 9).
SAFE_ROBOT_RADIUS = 0.15
# What moves a robot: ideal (at once to its PSO position, the paper), unicycle (the
# kinematic stand-in, driven by the follower) or external (a base outside swarm_route).
BASES = ('ideal', 'unicycle', 'external')
IDEAL_BASE = 'ideal'
UNICYCLE_BASE = 'unicycle'
EXTERNAL_BASE = 'external'


class ScenarioError(ValueError):
    """A scenario that cannot be loaded or cannot be realised."""


@dataclass(frozen=True)
class Scenario:
    """
    Everything that defines a run, with the paper's setup as the defaults.

    Lengths are in world units, angles in degrees, ``max_iterations`` in PSO steps.
    ``random_obstacles`` is ``(count, width, height)``. ``moving_obstacles`` are where they
    are at iteration 0 with their velocity [units/iteration] (their ids here are their
    indices; :func:`resolve` numbers them after the static ones). The fields from
    ``swept_check`` to ``predict_motion`` are the safe profile's options (YAML section
    ``safety``); their defaults are the paper's method. ``base`` is what moves the robots
    (one of :data:`BASES`); the fields from ``drive_rate`` on are the driven bases' limits
    (YAML section ``drive``, :class:`follower.FollowerLimits`), unused by the ideal base.
    """

    width: float = 20.0
    height: float = 20.0
    target: Point = (18.0, 18.0)
    start_min: Point = (0.0, 0.0)
    start_max: Point = (2.0, 2.0)
    robots: int = 9
    sensor_range: float = 2.0
    obstacles: Tuple[Rectangle, ...] = ()
    random_obstacles: Tuple[int, float, float] = (4, 2.0, 2.0)
    moving_obstacles: Tuple[MovingObstacle, ...] = ()
    inertia: float = 1.0
    correction_factor: float = 2.0
    velocity_clamp: str = 'norm'
    drift_enabled: bool = True
    drift_angle_deg: float = 60.0
    swept_check: bool = False
    drift_fallback: bool = False
    robot_radius: float = 0.0
    convergence: str = 'none'
    stagnation_escape: bool = False
    target_attraction: bool = False
    predict_motion: bool = False
    # The paper's open choices (:mod:`choices`, YAML section ``reading``); defaults: today's.
    random_coefficients: str = 'scalar'
    initial_velocity: str = 'random'
    first_personal_best: str = 'start'
    drift_choice: str = 'spread'
    arrival: str = 'swarm_check'
    blocked: str = 'stop'
    max_iterations: int = 500
    seed: int = 1
    base: str = IDEAL_BASE
    drive_rate: float = 10.0
    max_linear_speed: float = 0.3
    max_angular_speed: float = 1.0
    heading_tolerance_deg: float = 5.0
    goal_tolerance: float = 0.05
    step_timeout: float = 30.0
    source: str = field(default='<paper defaults>', compare=False)

    def __post_init__(self):
        """Check every value and the geometry; raise ScenarioError on the first problem."""
        _validate(self)

    @property
    def world(self) -> World:
        """Return the world rectangle."""
        return World(self.width, self.height)

    @property
    def v_max(self) -> float:
        """Return the maximum speed [units/iteration], half the sensor range (eq. 4)."""
        return 0.5 * self.sensor_range

    @property
    def completion_radius(self) -> float:
        """Return the paper's completion distance to the target [units]."""
        return 0.5 * self.sensor_range

    @property
    def arrival_radius(self) -> float:
        """
        Return the distance [units] of the target within which every robot must be.

        The completion distance, or for robots of a radius that its disk cannot hold two
        radii apart the smallest disk that packs them (:func:`arrival.arrival_radius`).
        """
        return arrival_radius(self.completion_radius, self.robots, self.planning_radius)

    @property
    def is_driven(self) -> bool:
        """Return True if a base drives each step (any base but the ideal one)."""
        return self.base != IDEAL_BASE

    @property
    def drive_limits(self) -> FollowerLimits:
        """Return the follower's limits (``max_step`` is ``v_max``, the longest step)."""
        return FollowerLimits(**_limit_values(self))

    @property
    def planning_radius(self) -> float:
        """Return the robot radius [units] the safe profile plans with (see the function)."""
        return planning_radius(self.robot_radius, self.swept_check,
                               self.drive_limits if self.is_driven else None)

    def with_overrides(self, **changes: Any) -> 'Scenario':
        """Return a copy with the given fields replaced (None values are ignored)."""
        changes = {key: value for key, value in changes.items() if value is not None}
        return replace(self, **changes) if changes else self

    @property
    def safety_options(self) -> Dict[str, Any]:
        """Return the safe profile's options as the YAML section ``safety`` spells them."""
        return {key: getattr(self, name) for key, name in _SAFETY_KEYS}

    @property
    def is_paper(self) -> bool:
        """Return True if every safe-profile option is off: the paper's method exactly."""
        return self.safety_options == PROFILE_OPTIONS['paper']

    @property
    def drive_options(self) -> Dict[str, Any]:
        """Return the driven bases' limits as the YAML section ``drive`` spells them."""
        return {key: getattr(self, name) for key, name in _DRIVE_KEYS.values()
                if key != 'max_step'}

    def with_profile(self, name: str) -> 'Scenario':
        """
        Return the scenario with profile ``name``'s options (one of :data:`PROFILES`).

        ``paper`` turns every safe option off (the paper's method); ``safe`` turns them all
        on with the robot radius :data:`SAFE_ROBOT_RADIUS`. Other fields stay as they are.
        """
        if name not in PROFILE_OPTIONS:
            raise ScenarioError(f'{self.source}: profile: must be one of {", ".join(PROFILES)} '
                                f'(got {name!r})')
        return replace(self, **{field_name: PROFILE_OPTIONS[name][key]
                                for key, field_name in _SAFETY_KEYS})

    @property
    def reading(self) -> Dict[str, str]:
        """Return the open choices of the YAML section ``reading`` (:mod:`choices`)."""
        return {key: getattr(self, key) for key in READING_KEYS}

    @property
    def is_default_reading(self) -> bool:
        """Return True if every choice of the section ``reading`` is today's default."""
        return self.reading == DEFAULT_READING


@dataclass(frozen=True)
class ResolvedScenario:
    """A scenario made concrete for one seed: every obstacle and start position fixed."""

    scenario: Scenario
    obstacles: Tuple[Rectangle, ...]
    starts: Tuple[Point, ...]
    moving: Tuple[MovingObstacle, ...] = ()

    def obstacles_at(self, iteration: int) -> Tuple[Rectangle, ...]:
        """Return every obstacle where it is at ``iteration``: the static, then the moving."""
        return obstacles_at(self.obstacles, self.moving, iteration, self.scenario.world)

    def sense(self, position: Point,
              iteration: int) -> Tuple[List[Rectangle], List[Sighting]]:
        """
        Return what a robot at ``position`` senses at ``iteration``.

        The static obstacles within the sensor range, and the moving ones within it where
        they are then, as sightings (with their velocity).
        """
        reach = self.scenario.sensor_range
        static = sense(position, self.obstacles, reach)
        if not self.moving:
            return static, []
        world = self.scenario.world
        seen = [s for s in sightings_at(self.moving, iteration, world)
                if s.rect.distance_to(position) <= reach]
        return static, seen

    def to_dict(self) -> Dict[str, Any]:
        """Return the resolved scenario in the YAML format, with explicit obstacles."""
        s = self.scenario
        data = {
            'world': {'width': s.width, 'height': s.height},
            'target': list(s.target),
            'start_region': {'min': list(s.start_min), 'max': list(s.start_max)},
            'robots': s.robots,
            'sensor_range': s.sensor_range,
            'obstacles': [{'min': [r.min_x, r.min_y], 'max': [r.max_x, r.max_y]}
                          for r in self.obstacles],
            'random_obstacles': {'count': 0, 'size': list(s.random_obstacles[1:])},
            'pso': {'inertia': s.inertia, 'correction_factor': s.correction_factor,
                    'velocity_clamp': s.velocity_clamp},
            'drift': {'enabled': s.drift_enabled, 'angle_deg': s.drift_angle_deg},
            'max_iterations': s.max_iterations,
            'seed': s.seed,
            'starts': [list(p) for p in self.starts],
        }
        if not s.is_paper:
            # Only then: a paper-profile scenario keeps the digest it had before the section.
            data['safety'] = s.safety_options
        if self.moving:
            data['moving_obstacles'] = [_moving_dict(m) for m in self.moving]
        if s.is_driven:
            # Only then: an ideal-base scenario keeps the digest it had before the base.
            data['base'] = s.base
            data['drive'] = s.drive_options
        if not s.is_default_reading:
            # Only then, like the safety section: the default reading keeps its digest.
            data['reading'] = s.reading
        return data

    def digest(self) -> str:
        """Return a short hash of the resolved scenario, equal on every host."""
        text = json.dumps(self.to_dict(), sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


# ---------------------------------------------------------------- validation

def _fail(scenario: Scenario, key: str, problem: str, value: Any) -> None:
    raise ScenarioError(f'{scenario.source}: {key}: {problem} (got {value!r})')


def _validate(s: Scenario) -> None:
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


def _limit_values(s: Scenario) -> Dict[str, Any]:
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


# ---------------------------------------------------------------- resolution

def resolve(scenario: Scenario, seed: Optional[int] = None) -> ResolvedScenario:
    """
    Place the random obstacles and the robots for ``seed`` (default: the scenario's).

    Random obstacles are uniform inside the world, overlapping neither each other, the
    explicit obstacles, the moving ones at iteration 0, the start region, nor the completion
    disk around the target. Start positions are uniform in the start region and never
    strictly inside an obstacle (moving ones where they are at iteration 0); with a robot
    radius ``r > 0`` also at least ``r`` from every obstacle and ``2 r`` from the robots
    placed before (for ``r = 0`` the draws are exactly the paper profile's). The moving
    obstacles are numbered after the static ones.
    """
    if seed is not None and seed != scenario.seed:
        scenario = replace(scenario, seed=seed)
    seed = scenario.seed
    obstacles = list(scenario.obstacles)
    moving_at_start = [m.rect for m in scenario.moving_obstacles]
    rng = np.random.default_rng([seed, OBSTACLE_STREAM])
    count, size_x, size_y = scenario.random_obstacles
    start_zone = Rectangle(-1, scenario.start_min[0], scenario.start_min[1],
                           max(scenario.start_max[0], scenario.start_min[0] + 1e-9),
                           max(scenario.start_max[1], scenario.start_min[1] + 1e-9))
    for _ in range(count):
        for _ in range(PLACEMENT_TRIES):
            x = rng.uniform(0.0, scenario.width - size_x)
            y = rng.uniform(0.0, scenario.height - size_y)
            rect = Rectangle(len(obstacles), float(x), float(y),
                             float(x + size_x), float(y + size_y))
            if (not rect.overlaps(start_zone)
                    and rect.distance_to(scenario.target) > scenario.completion_radius
                    and not any(rect.overlaps(other) for other in obstacles)
                    and not any(rect.overlaps(other) for other in moving_at_start)):
                obstacles.append(rect)
                break
        else:
            raise ScenarioError(
                f'{scenario.source}: random_obstacles: could not place obstacle '
                f'{len(obstacles) - len(scenario.obstacles) + 1} of {count} '
                f'({size_x} x {size_y}) in {PLACEMENT_TRIES} tries with seed {seed}; '
                f'use fewer or smaller obstacles (got {count})')
    moving = numbered_moving(scenario, len(obstacles))
    blocking = obstacles + [m.rect for m in moving]
    rng = np.random.default_rng([seed, START_STREAM])
    starts: list = []
    radius = scenario.planning_radius
    for robot in range(scenario.robots):
        for _ in range(PLACEMENT_TRIES):
            point = (float(rng.uniform(scenario.start_min[0], scenario.start_max[0])),
                     float(rng.uniform(scenario.start_min[1], scenario.start_max[1])))
            if any(rect.contains(point) for rect in blocking):
                continue
            if radius > 0 and (
                    any(rect.distance_to(point) < radius for rect in blocking)
                    or any(math.dist(point, other) < 2.0 * radius for other in starts)):
                continue
            starts.append(point)
            break
        else:
            raise ScenarioError(
                f'{scenario.source}: start_region: no free start position for robot {robot} '
                f'in {PLACEMENT_TRIES} tries (got min {list(scenario.start_min)}, '
                f'max {list(scenario.start_max)})')
    return ResolvedScenario(scenario, tuple(obstacles), tuple(starts), moving)


def numbered_moving(scenario: Scenario, static_count: int) -> Tuple[MovingObstacle, ...]:
    """Return the scenario's moving obstacles numbered after ``static_count`` static ones."""
    return tuple(MovingObstacle(replace(m.rect, id=static_count + index), m.velocity)
                 for index, m in enumerate(scenario.moving_obstacles))


# ---------------------------------------------------------------- YAML

_TOP_KEYS = ('world', 'target', 'start_region', 'robots', 'sensor_range', 'obstacles',
             'random_obstacles', 'moving_obstacles', 'pso', 'drift', 'safety', 'reading',
             'max_iterations', 'seed', 'base', 'drive')
# The plain values: (YAML section or None for the top level, key, Scenario field, kind).
_FIELDS = (
    ('world', 'width', 'width', 'number'),
    ('world', 'height', 'height', 'number'),
    (None, 'target', 'target', 'point'),
    ('start_region', 'min', 'start_min', 'point'),
    ('start_region', 'max', 'start_max', 'point'),
    (None, 'robots', 'robots', 'integer'),
    (None, 'sensor_range', 'sensor_range', 'number'),
    ('pso', 'inertia', 'inertia', 'number'),
    ('pso', 'correction_factor', 'correction_factor', 'number'),
    ('pso', 'velocity_clamp', 'velocity_clamp', 'string'),
    ('drift', 'enabled', 'drift_enabled', 'boolean'),
    ('drift', 'angle_deg', 'drift_angle_deg', 'number'),
    ('safety', 'swept_check', 'swept_check', 'boolean'),
    ('safety', 'drift_fallback', 'drift_fallback', 'boolean'),
    ('safety', 'robot_radius', 'robot_radius', 'number'),
    ('safety', 'convergence', 'convergence', 'string'),
    ('safety', 'stagnation_escape', 'stagnation_escape', 'boolean'),
    ('safety', 'target_attraction', 'target_attraction', 'boolean'),
    ('safety', 'predict_motion', 'predict_motion', 'boolean'),
    *(('reading', key, key, 'string') for key in READING_KEYS),
    (None, 'max_iterations', 'max_iterations', 'integer'),
    (None, 'seed', 'seed', 'integer'),
    (None, 'base', 'base', 'string'),
) + tuple(('drive', key, field_name, 'number') for key, field_name in _DRIVE_KEYS.values()
          if key != 'max_step')
_SUB_KEYS = {
    'world': ('width', 'height'),
    'start_region': ('min', 'max'),
    'random_obstacles': ('count', 'size'),
    'pso': ('inertia', 'correction_factor', 'velocity_clamp'),
    'drift': ('enabled', 'angle_deg'),
    'safety': tuple(key for section, key, _, _ in _FIELDS if section == 'safety'),
    'drive': tuple(key for section, key, _, _ in _FIELDS if section == 'drive'),
    'reading': READING_KEYS,
}
# The safety section's (YAML key, Scenario field) pairs, in the table's order.
_SAFETY_KEYS = tuple((key, name) for section, key, name, _ in _FIELDS if section == 'safety')
# Each profile's safety options, by YAML key.
PROFILE_OPTIONS: Dict[str, Dict[str, Any]] = {
    'paper': {'swept_check': False, 'drift_fallback': False, 'robot_radius': 0.0,
              'convergence': 'none', 'stagnation_escape': False, 'target_attraction': False,
              'predict_motion': False},
    'safe': {'swept_check': True, 'drift_fallback': True, 'robot_radius': SAFE_ROBOT_RADIUS,
             'convergence': 'constriction', 'stagnation_escape': True,
             'target_attraction': True, 'predict_motion': True},
}


def load_scenario(path: str) -> Scenario:
    """Read and validate a scenario YAML file."""
    try:
        with open(path, encoding='utf-8') as stream:
            text = stream.read()
    except OSError as error:
        raise ScenarioError(f'{path}: cannot read scenario file: {error.strerror}') from None
    return parse_scenario(text, source=path)


def parse_scenario(text: str, source: str = '<string>') -> Scenario:
    """Parse and validate scenario YAML text; ``source`` names it in error messages."""
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as error:
        mark = getattr(error, 'problem_mark', None)
        where = f':{mark.line + 1}' if mark is not None else ''
        problem = getattr(error, 'problem', None) or str(error).splitlines()[0]
        raise ScenarioError(f'{source}{where}: malformed YAML: {problem}') from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ScenarioError(f'{source}: a scenario must be a mapping of keys '
                            f'(got {type(data).__name__})')
    return scenario_from_dict(data, source)


def scenario_from_dict(data: Mapping[str, Any], source: str = '<dict>') -> Scenario:
    """Build a Scenario from the YAML structure; missing keys take the paper's defaults."""
    reader = _Reader(source)
    reader.check_keys('', data, _TOP_KEYS)
    for key, allowed in _SUB_KEYS.items():
        if key in data:
            reader.check_keys(key, reader.mapping(key, data[key]), allowed)
    values: Dict[str, Any] = {'source': source}
    for section, key, name, kind in _FIELDS:
        mapping = data.get(section, {}) if section else data
        if key in mapping:
            where = f'{section}.{key}' if section else key
            values[name] = getattr(reader, kind)(where, mapping[key])
    if 'obstacles' in data:
        values['obstacles'] = reader.obstacles(data['obstacles'])
    if 'moving_obstacles' in data:
        values['moving_obstacles'] = reader.moving_obstacles(data['moving_obstacles'])
    if 'random_obstacles' in data:
        spec = data['random_obstacles']
        count = reader.integer('random_obstacles.count', spec.get('count', 4))
        size = reader.point('random_obstacles.size', spec.get('size', [2.0, 2.0]))
        values['random_obstacles'] = (count, size[0], size[1])
    elif 'obstacles' in data:
        # Explicit obstacles alone mean exactly those; the paper's 4 random ones are the
        # default only of a scenario that names no obstacles at all.
        values['random_obstacles'] = (0, 2.0, 2.0)
    return Scenario(**values)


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


def scenario_to_dict(scenario: Scenario) -> Dict[str, Any]:
    """
    Return ``scenario`` in the YAML format: :func:`scenario_from_dict` of it is ``scenario``.

    Unlike :meth:`ResolvedScenario.to_dict` the random obstacles stay random: the dict
    describes the scenario, not one seed's layout (the seed is in it).
    """
    data: Dict[str, Any] = {}
    for section, key, name, _ in _FIELDS:
        value = getattr(scenario, name)
        value = list(value) if isinstance(value, tuple) else value
        (data.setdefault(section, {}) if section else data)[key] = value
    count, size_x, size_y = scenario.random_obstacles
    data['random_obstacles'] = {'count': count, 'size': [size_x, size_y]}
    data['obstacles'] = [_rect_dict(rect) for rect in scenario.obstacles]
    data['moving_obstacles'] = [_moving_dict(m) for m in scenario.moving_obstacles]
    return data


def scenario_summary(scenario: Scenario) -> Dict[str, Any]:
    """Return the scenario's fields as plain data (for logs and JSON)."""
    data = asdict(scenario)
    data['obstacles'] = [_rect_dict(rect) for rect in scenario.obstacles]
    data['moving_obstacles'] = [_moving_dict(m) for m in scenario.moving_obstacles]
    return data
