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
Episodes of a serving swarm: the scenario a reset asks for, and why one may be refused.

Pure module. A reset (``swarm_route_msgs/srv/Reset``, ``/swarm/reset``) carries scenario
YAML text, a seed and YAML overrides; every node of the swarm turns them into the same
:class:`ResolvedScenario` with :func:`episode_scenario` and the coordinator compares the
digests. :func:`scenario_text` writes a :class:`Scenario` as that text (``experiments --ros``
sends every run's scenario so). :func:`episode_refusal` says why a running swarm cannot take
an episode: one swarm has one robot count, one base and one set of drive limits, and only the
stand-in world (ideal bases, or the stand-in's unicycles) can put the robots back at their
starts.
"""

from typing import Any, Dict, Optional

import yaml

from .drive.follower import FollowerLimits
from .judge.broadcast_check import BroadcastCheck, profile_moves_of
from .scenario import (EXTERNAL_BASE, limits_difference, parse_scenario, resolve, ResolvedScenario,
                       SCAN, Scenario, scenario_to_dict, ScenarioError)
from .scenario_checks import SENSOR_KEYS
from .simulator import method_parameters
from .world.raycast import Sensor

# The overrides a reset's options may set: option key -> (Scenario field, kind).
OPTION_KINDS = {'robots': int, 'max_iterations': int, 'drift_enabled': bool,
                'drift_angle_deg': float, 'profile': str, 'base': str}
REQUEST_SOURCE = '<reset request>'


def scenario_text(scenario: Scenario) -> str:
    """Return ``scenario`` as YAML text that :func:`episode_scenario` reads back equal."""
    return yaml.safe_dump(scenario_to_dict(scenario), sort_keys=False)


def parse_options(text: str) -> Dict[str, Any]:
    """Return a reset's options (a YAML mapping; '' for none), each checked for its kind."""
    try:
        options = yaml.safe_load(text) if text.strip() else {}
    except yaml.YAMLError as error:
        problem = getattr(error, 'problem', None) or str(error).splitlines()[0]
        raise ScenarioError(f'{REQUEST_SOURCE}: options: malformed YAML: {problem}') from None
    if not isinstance(options, dict):
        raise ScenarioError(f'{REQUEST_SOURCE}: options: must be a mapping of '
                            f'{", ".join(OPTION_KINDS)} (got {options!r})')
    checked = {}
    for key, value in options.items():
        kind = OPTION_KINDS.get(key)
        if kind is None:
            raise ScenarioError(f'{REQUEST_SOURCE}: options.{key}: unknown key; allowed: '
                                f'{", ".join(OPTION_KINDS)} (got {key!r})')
        fits = (isinstance(value, (int, float)) and not isinstance(value, bool)
                if kind is float else isinstance(value, kind)
                and (kind is bool or not isinstance(value, bool)))
        if not fits:
            raise ScenarioError(f'{REQUEST_SOURCE}: options.{key}: must be '
                                f'{"a number" if kind is float else kind.__name__} '
                                f'(got {value!r})')
        checked[key] = float(value) if kind is float else value
    return checked


def episode_scenario(text: str, seed: int, options: str = '') -> ResolvedScenario:
    """
    Return the scenario a reset asks for, resolved for its seed.

    ``text`` is scenario YAML ('' for the paper's setup), ``seed`` the seed (-1 keeps the
    scenario's), ``options`` a YAML mapping of :data:`OPTION_KINDS` (the profile first, then
    the others). Raises ScenarioError naming what is wrong.
    """
    scenario = parse_scenario(text, source=REQUEST_SOURCE) if text.strip() else Scenario(
        source=REQUEST_SOURCE)
    changes = parse_options(options)
    profile = changes.pop('profile', None)
    if profile is not None:
        scenario = scenario.with_profile(profile)
    if seed < -1:
        raise ScenarioError(f'{REQUEST_SOURCE}: seed: must be 0 or more, or -1 for the '
                            f"scenario's (got {seed})")
    try:
        scenario = scenario.with_overrides(seed=seed if seed >= 0 else None, **changes)
    except TypeError as error:   # an override the Scenario does not have
        raise ScenarioError(f'{REQUEST_SOURCE}: options: {error}') from None
    return resolve(scenario)


def episode_refusal(robots: int, base: str, episode: Scenario,
                    limits: Optional[FollowerLimits] = None,
                    sensing: Optional[str] = None,
                    sensors: Optional[Scenario] = None) -> Optional[str]:
    """
    Return why a swarm of ``robots`` on ``base`` cannot begin ``episode`` (None: it can).

    With ``limits`` (the stand-in's bases), a driven episode must drive with those; with
    ``sensing`` (the node's: corners or scan), the episode must sense that way; with
    ``sensors`` (the scenario the world started with) see :func:`sensors_refusal`.
    """
    if episode.robots != robots:
        return (f'the episode has {episode.robots} robots, the swarm {robots}: one swarm '
                'serves one robot count; start another swarm for that count')
    if EXTERNAL_BASE in (episode.base, base):
        return (f'base {EXTERNAL_BASE}: only the stand-in world can put the robots back at '
                'their starts; restart the swarm instead')
    if sensing is not None and episode.sensing != sensing:
        return (f'the episode senses by {episode.sensing}, the swarm by {sensing}: one swarm '
                'senses one way; start another swarm for that')
    refusal = sensors_refusal(sensors, episode) if sensors is not None else None
    if refusal:
        return refusal
    if episode.base != base:
        return (f'the episode runs base {episode.base}, the swarm {base}: one swarm serves '
                'one base')
    difference = (limits_difference(limits, episode.drive_limits)
                  if limits is not None and episode.is_driven else None)
    if difference:
        return (f'the episode drives with {difference}: the bases keep the limits they were '
                'started with; start another swarm for these')
    return None


def sensors_refusal(started: Scenario, episode: Scenario) -> Optional[str]:
    """
    Return why a swarm started for ``started`` cannot scan ``episode`` (None: it can).

    Its robots perceive with the noise, and track moving obstacles or not, as they were
    started: an episode with scans must have the same ``sensor:`` section, and moving
    obstacles if and only if ``started`` had them.
    """
    if episode.sensing != SCAN or started.sensing != SCAN:
        return None
    difference = sensor_difference(started.sensor, episode.sensor)
    if difference:
        return (f'the episode scans with {difference}: the sensors stay as the swarm was '
                'started; start another swarm for these')
    if bool(episode.moving_obstacles) != bool(started.moving_obstacles):
        has = 'has' if episode.moving_obstacles else 'has no'
        return (f'the episode {has} moving obstacles, unlike the scenario the swarm was '
                'started with: its robots track moving obstacles in their scans only if '
                'started so; start another swarm for it')
    return None


def sensor_difference(ours: Sensor, theirs: Sensor) -> Optional[str]:
    """Return the first key of ``theirs`` that differs from ``ours`` (None: the same)."""
    for key, _, _ in SENSOR_KEYS:
        mine, other = getattr(ours, key), getattr(theirs, key)
        if mine != other:
            return f'sensor.{key} {other:g} (ours {mine:g})'
    return None


def broadcast_check_for(resolved: ResolvedScenario) -> BroadcastCheck:
    """Return the check that a run of ``resolved`` holds every broadcast to."""
    s = resolved.scenario
    return BroadcastCheck(s.robots, s.world, s.target, s.v_max, s.velocity_clamp,
                          s.drift_angle_deg, resolved.starts,
                          profile_moves_of(method_parameters(s)),
                          s.drive_limits.goal_tolerance if s.is_driven else 0.0,
                          resized_sightings=s.sensing == SCAN)
