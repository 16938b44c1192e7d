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
:class:`ScenarioError` naming the source, the key and the bad value (the checks are in
:mod:`scenario_checks`).
"""

from dataclasses import asdict, dataclass, field, replace
import hashlib
import json
import math
from typing import Any, Dict, List, Mapping, Optional, Tuple

import numpy as np
import yaml

from .drive.follower import FollowerLimits, planning_radius
from .method.readings import DEFAULT_READING, READING_KEYS
from .safe.arrival import arrival_radius
from .scenario_checks import (_DRIVE_KEYS, _limit_values, _moving_dict, _Reader, _rect_dict,
                              _validate, CORNERS, IDEAL_BASE, ScenarioError, sensing_dict,
                              SENSOR_KEYS, sensor_of)
# The choices and limits_difference, imported by callers from here too.
from .scenario_checks import BASES, CONVERGENCE_RULES, VELOCITY_CLAMPS  # noqa: F401
from .scenario_checks import EXTERNAL_BASE, limits_difference, UNICYCLE_BASE  # noqa: F401
from .scenario_checks import SCAN, SENSING_MODES  # noqa: F401
from .world.geometry import Point, Rectangle, sense, World
from .world.moving import MovingObstacle, obstacles_at, Sighting, sightings_at
from .world.raycast import Sensor

# Independent random streams of one scenario seed. Robot ``i`` uses ``[seed, i]``; these sit
# far above any robot id so the streams never collide.
OBSTACLE_STREAM = 1_000_000
START_STREAM = 1_000_001
# Bound on rejection sampling, per obstacle and per robot: impossible layouts fail, never hang.
PLACEMENT_TRIES = 1000
# The named sets of method options: the paper's method exactly, and the safe additions.
PROFILES = ('paper', 'safe')
# The safe profile's robot radius [units] (issue 9).
SAFE_ROBOT_RADIUS = 0.15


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
    ``sensing`` is corners (the paper's oracle) or scan; the ``sensor_`` fields are the
    range sensor's (YAML section ``sensor``, docs/sensing.md), read only with scans.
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
    sensing: str = CORNERS
    sensor_beams: int = 360
    sensor_fov_deg: float = 360.0
    sensor_range_max: Optional[float] = None   # None: the sensor_range
    sensor_noise_sigma: float = 0.0
    sensor_dropout: float = 0.0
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
    def sensor(self) -> Sensor:
        """Return the range sensor of ``sensing: scan`` (:class:`raycast.Sensor`)."""
        return sensor_of(self)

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
        data.update(sensing_dict(s))   # only with scans, like the sections above
        return data

    def digest(self) -> str:
        """Return a short hash of the resolved scenario, equal on every host."""
        text = json.dumps(self.to_dict(), sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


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
             'max_iterations', 'seed', 'base', 'drive', 'sensing', 'sensor')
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
    (None, 'sensing', 'sensing', 'string'),
) + tuple(('drive', key, field_name, 'number') for key, field_name in _DRIVE_KEYS.values()
          if key != 'max_step') + tuple(('sensor', *item) for item in SENSOR_KEYS)
_SUB_KEYS = {
    'world': ('width', 'height'),
    'start_region': ('min', 'max'),
    'random_obstacles': ('count', 'size'),
    'pso': ('inertia', 'correction_factor', 'velocity_clamp'),
    'drift': ('enabled', 'angle_deg'),
    'safety': tuple(key for section, key, _, _ in _FIELDS if section == 'safety'),
    'drive': tuple(key for section, key, _, _ in _FIELDS if section == 'drive'),
    'reading': READING_KEYS,
    'sensor': tuple(key for key, _, _ in SENSOR_KEYS),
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


def scenario_to_dict(scenario: Scenario) -> Dict[str, Any]:
    """
    Return ``scenario`` in the YAML format: :func:`scenario_from_dict` of it is ``scenario``.

    Unlike :meth:`ResolvedScenario.to_dict` the random obstacles stay random: the dict
    describes the scenario, not one seed's layout (the seed is in it).
    """
    data: Dict[str, Any] = {}
    for section, key, name, _ in _FIELDS:
        value = getattr(scenario, name)
        if value is None:
            continue   # a default that follows another field (sensor.range_max)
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
