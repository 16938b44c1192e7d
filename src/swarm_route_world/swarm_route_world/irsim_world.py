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
IR-SIM as the swarm's world: our scenario built in IR-SIM, its robots moved by our commands.

IR-SIM (PyPI ``ir-sim``, pinned in requirements.txt) is a 2-D robot simulator: a world of
shapes, differential-drive robots, a 2-D LiDAR, and its own collision check. The IR-SIM
bridge node (:mod:`.irsim_node`) drives it through :class:`IrsimWorld`, a
:class:`stand_in.Motion`: every tick the stand-in's lock-step (or free-running) protocol
decides, IR-SIM integrates the bases (its diff-drive model, Euler at the drive rate) and
judges which shapes touch. Its quirks, handled here:

- ``import irsim`` tries interactive matplotlib backends and prints each failure to stdout
  when there is no display: :func:`load_irsim` imports it with stdout captured (the lines go
  to the node's log at debug level) and puts the backend back.
- a world file IR-SIM cannot find gives an empty world (logged, not raised): no file of the
  user's is handed over; the world is written from the resolved scenario
  (:func:`world_description`) into a temporary file, and the environment built from it must
  hold every robot and obstacle written, or :class:`IrsimError` says what is missing.
- each object's trajectory list grows by a state a step: trimmed to
  :data:`TRAJECTORY_KEPT` after every step.
- the collision mode is chosen explicitly: ``unobstructed``. IR-SIM then still flags every
  contact (its status check runs in every mode) but moves every robot as commanded; its
  default ``stop`` would freeze a robot that touched anything for good, and the lock-step
  would wait on it until its step timed out.
- IR-SIM spaces a LiDAR's ``number`` beams over the closed range ``[-fov/2, fov/2]``: the
  angle increment is ``angle_range / (number - 1)``, so a 360-degree scan of 360 beams would
  have its first beam and its last both at pi. A full circle is cast with one beam more and
  the repeated last one left out (:class:`LidarSettings`): the beams are the core
  ray-caster's, ``360 / beams`` degrees apart from -pi, and the LaserScan holds
  ``(angle_max - angle_min) / angle_increment + 1`` ranges (REP 117).
- scanning is the bulk of a step (some 13 ms per LiDAR of 360 beams on the loaded 2-core
  machine, against some 3 ms for everything else of a 2-robot step): the robots' sensors are
  kept out of IR-SIM's step, and a robot's LiDAR is cast only when its scan is asked for.
- IR-SIM logs through loguru to stdout: its sinks are closed, and its records go to the log
  callable given (the node's logger).
"""

import contextlib
from dataclasses import dataclass
import io
import math
import os
import shutil
import tempfile
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

from swarm_route_core.drive.follower import FollowerLimits, Pose, wrap_angle
from swarm_route_core.drive.lockstep import STOP
from swarm_route_core.judge.contacts import ContactTally
from swarm_route_core.scenario import ResolvedScenario, SAFE_ROBOT_RADIUS
import yaml

# The states each IR-SIM object keeps of its trajectory (the drawing shows the latest).
TRAJECTORY_KEPT = 1000
# IR-SIM's collision mode (see the module docstring).
COLLISION_MODE = 'unobstructed'
SIMULATOR = 'irsim'

Log = Callable[[str, str], None]   # (level: debug, info, warning or error; one line)


class IrsimError(RuntimeError):
    """IR-SIM could not be loaded, or built another world than the scenario's."""


@dataclass(frozen=True)
class LidarSettings:
    """
    A 2-D LiDAR: ``beams`` rays over ``fov_deg`` [deg] about the heading, ranges [units].

    Spread as the core's ray-caster spreads them (``world.raycast.Sensor``): a full circle
    ``360 / beams`` degrees apart from ``-pi`` (no beam twice), a narrower view from
    ``-fov/2`` to ``+fov/2`` inclusive. IR-SIM spaces ``number`` beams over the closed range
    (``angle_range / (number - 1)`` apart), so a full circle is cast with one beam more
    (:attr:`cast_beams`), whose last, at ``+pi``, repeats the first and is dropped.
    ``noise_sigma`` [units] is IR-SIM's range noise. The defaults: :func:`lidar_settings`.
    """

    beams: int = 360
    fov_deg: float = 360.0
    range_min: float = 0.0
    range_max: float = 2.0
    noise_sigma: float = 0.0

    def __post_init__(self):
        """Refuse a LiDAR IR-SIM cannot cast (a ValueError naming the value)."""
        if not (isinstance(self.beams, int) and self.beams >= 2):
            raise ValueError(f'lidar beams must be an integer of at least 2 (got {self.beams!r})')
        if not 0.0 < self.fov_deg <= 360.0:
            raise ValueError(f'lidar fov_deg must be in (0, 360] (got {self.fov_deg!r})')
        if not 0.0 <= self.range_min < self.range_max < math.inf:
            raise ValueError(f'lidar ranges must satisfy 0 <= range_min < range_max '
                             f'(got {self.range_min!r}, {self.range_max!r})')
        if not (math.isfinite(self.noise_sigma) and self.noise_sigma >= 0.0):
            raise ValueError(f'lidar noise_sigma must be >= 0 (got {self.noise_sigma!r})')

    @property
    def full_circle(self) -> bool:
        """Return True for a 360-degree view."""
        return self.fov_deg == 360.0

    @property
    def cast_beams(self) -> int:
        """Return the beams IR-SIM casts: one more for a full circle (see above)."""
        return self.beams + 1 if self.full_circle else self.beams

    @property
    def angle_range(self) -> float:
        """Return the field of view [rad]."""
        return math.radians(self.fov_deg)

    @property
    def angle_increment(self) -> float:
        """Return the angle between two beams [rad]."""
        return self.angle_range / (self.cast_beams - 1)


def lidar_settings(resolved: ResolvedScenario) -> LidarSettings:
    """
    Return the LiDAR of ``resolved``'s robots: its scenario's ``sensor`` section.

    Raises IrsimError for a sensor IR-SIM has no counterpart of (beams that drop out).
    """
    s = resolved.scenario
    sensor = s.sensor
    if sensor.dropout > 0:
        raise IrsimError(f"{s.source}: sensor.dropout: IR-SIM's lidar2d drops no beam "
                         f'(got {sensor.dropout!r}); use 0 with --sim irsim')
    return LidarSettings(beams=sensor.beams, fov_deg=sensor.fov_deg,
                         range_max=sensor.range_max, noise_sigma=sensor.noise_sigma)


def body_radius(resolved: ResolvedScenario, radius: Optional[float] = None) -> float:
    """
    Return the radius [units] of the robots' discs in IR-SIM: ``radius``, else the planning one.

    The paper's robots are points (radius 0): IR-SIM needs a body, so they get the safe
    profile's robot radius, against which their contacts are then judged.
    """
    if radius is not None:
        if not (math.isfinite(radius) and radius > 0):
            raise ValueError(f'robot radius must be a positive number (got {radius!r})')
        return float(radius)
    planned = resolved.scenario.planning_radius
    return planned if planned > 0 else SAFE_ROBOT_RADIUS


def world_description(resolved: ResolvedScenario, limits: FollowerLimits,
                      lidar: LidarSettings, radius: Optional[float] = None) -> Dict[str, Any]:
    """
    Return IR-SIM's world YAML for ``resolved`` as a dict.

    The world's rectangle; one diff-drive robot of :func:`body_radius` per start, heading +x,
    its speeds bounded by ``limits`` (commands beyond them are clipped by IR-SIM, ours never
    are), with a noise-free ``lidar2d``; every static obstacle as a polygon of its corners.
    """
    s = resolved.scenario
    radius = body_radius(resolved, radius)
    sensor = {'name': 'lidar2d', 'range_min': lidar.range_min, 'range_max': lidar.range_max,
              'angle_range': lidar.angle_range, 'number': lidar.cast_beams,
              'noise': lidar.noise_sigma > 0, 'std': lidar.noise_sigma}
    top = [limits.max_linear_speed, limits.max_angular_speed]
    robots = [{'name': f'robot_{robot}', 'kinematics': {'name': 'diff'},
               'shape': {'name': 'circle', 'radius': radius},
               'state': [float(x), float(y), 0.0], 'goal': None,
               'vel_min': [-v for v in top], 'vel_max': top,
               'acce': [math.inf, math.inf], 'sensors': [dict(sensor)]}
              for robot, (x, y) in enumerate(resolved.starts)]
    obstacles = [{'name': f'obstacle_{rect.id}', 'kinematics': None, 'static': True,
                  'shape': {'name': 'polygon',
                            'vertices': [[float(x), float(y)] for x, y in rect.corners]},
                  'state': [0.0, 0.0, 0.0]}
                 for rect in resolved.obstacles]
    world = {'width': float(s.width), 'height': float(s.height),
             'offset': [0.0, 0.0], 'step_time': limits.period, 'sample_time': limits.period,
             'collision_mode': COLLISION_MODE, 'control_mode': 'auto'}
    return {'world': world, 'robot': robots, 'obstacle': obstacles}


def load_irsim(log: Log):
    """
    Import IR-SIM and return the module, its stdout given to ``log`` and matplotlib's backend kept.

    Raises IrsimError naming the pin if IR-SIM is not installed.
    """
    import matplotlib
    backend = matplotlib.get_backend()
    captured = io.StringIO()
    try:
        with contextlib.redirect_stdout(captured):
            import irsim
    except ImportError as error:
        raise IrsimError(f'IR-SIM is not installed ({error}): pip install the ir-sim pinned '
                         'in requirements.txt') from None
    finally:
        for line in captured.getvalue().splitlines():
            log('debug', f'irsim: {line}')
    if matplotlib.get_backend().lower() != backend.lower():
        matplotlib.use(backend)
    return irsim


class IrsimWorld:
    """
    The scenario in IR-SIM: robots moved tick by tick, their LiDARs cast on demand, contacts.

    A :class:`stand_in.Motion` (``move``, ``place``, ``rest``). Robots are IR-SIM's objects
    ``0 .. n-1`` in start order, then the obstacles. ``tally`` counts IR-SIM's own contacts
    per tick. A base at rest (placed, or at its step's end) is scanned at once, as the world
    is then; :meth:`take_scans` hands those scans over, ``(robot, tick, scan)`` in order.
    With ``render_file`` (a ``.gif``), IR-SIM draws the world off screen: :meth:`draw` has
    IR-SIM save a frame (its animation buffer, in a temporary folder) and keeps it, at half
    size, for the GIF that :meth:`write_drawing` writes (the bridge does when a goal ends: a
    node stopped by SIGTERM has 2 s before SIGKILL, too little to write a run's animation).
    """

    def __init__(self, resolved: ResolvedScenario, limits: FollowerLimits,
                 lidar: LidarSettings, log: Log, radius: Optional[float] = None,
                 render_file: str = '', scanning: bool = True):
        """Build ``resolved``'s world in IR-SIM; raise IrsimError if it differs from it."""
        self.limits, self.lidar, self.log, self.scanning = limits, lidar, log, scanning
        self.radius, self.render_file = radius, render_file
        if render_file and not render_file.endswith('.gif'):
            raise IrsimError(f'render_file must end in .gif (got {render_file!r})')
        self._frames = None
        self._gif = None
        self._scans: List[Tuple[int, int, Dict[str, Any]]] = []
        self._irsim = load_irsim(log)
        from loguru import logger
        self._loguru = logger
        self._sink = logger.add(self._forward, level='WARNING',
                                filter=lambda record: 'irsim_env' in record['extra'])
        self.env = None
        self.tally = ContactTally()
        self.load(resolved)

    def _forward(self, message) -> None:
        record = message.record
        level = 'error' if record['level'].no >= 40 else 'warning'
        self.log(level, f"irsim: {record['message']}")

    def load(self, resolved: ResolvedScenario) -> None:
        """Build (or build again, for an episode) ``resolved``'s world; forget the contacts."""
        if resolved.moving:
            raise IrsimError(f'{resolved.scenario.source}: moving_obstacles: the IR-SIM bridge '
                             'builds static obstacles only so far')
        try:
            description = world_description(resolved, self.limits, self.lidar, self.radius)
        except ValueError as error:
            raise IrsimError(str(error)) from None
        if self.render_file:
            # A figure gets IR-SIM's keyboard control; matplotlib's needs no pynput.
            description['gui'] = {'keyboard': {'backend': 'mpl'}}
            for robot in description['robot']:
                # The driven trajectory; not the LiDAR, cast only at rest (its last scan).
                robot['plot'] = {'show_trajectory': True, 'show_sensor': False}
        self.close()
        handle, path = tempfile.mkstemp(prefix='swarm_route_irsim_', suffix='.yaml')
        try:
            with os.fdopen(handle, 'w') as file:
                yaml.safe_dump(description, file)
            captured = io.StringIO()
            with contextlib.redirect_stdout(captured):
                env = self._irsim.make(path, headless=not self.render_file, display=False,
                                       save_ani=bool(self.render_file), log_file=None,
                                       log_level='WARNING')
                env.logger.close()   # its stdout sink; _forward takes its records
        finally:
            os.remove(path)
        if self.render_file:
            from irsim.config import path_param
            self._frames = tempfile.mkdtemp(prefix='swarm_route_irsim_frames_')
            # This environment's paths (IR-SIM binds one path manager per environment; its
            # default is the working directory's animation_buffer/).
            path_param.path_manager.ani_buffer_path = self._frames
            import imageio.v2 as imageio
            self._imageio = imageio
            self._gif = []
        # Its log records went to _forward already; anything else it printed goes on record.
        for line in captured.getvalue().splitlines():
            self.log('debug', f'irsim: {line}')
        self.env = env
        self._check(resolved, description)
        self.robots = list(env.robot_list)
        for robot in self.robots:
            # Cast on demand (scan): IR-SIM's step would cast every LiDAR every tick.
            robot.sensors = []
        self.tally = ContactTally()

    def _check(self, resolved: ResolvedScenario, description: Dict[str, Any]) -> None:
        env = self.env
        found = (env.robot_number, env.obstacle_number)
        wanted = (len(description['robot']), len(description['obstacle']))
        if found != wanted:
            raise IrsimError(f'IR-SIM built {found[0]} robots and {found[1]} obstacles from '
                             f'{resolved.scenario.source}, not {wanted[0]} and {wanted[1]}')
        if env.world_param.collision_mode != COLLISION_MODE:
            raise IrsimError(f'IR-SIM runs collision mode {env.world_param.collision_mode!r}, '
                             f'not {COLLISION_MODE!r}')
        if not math.isclose(env.step_time, self.limits.period):
            raise IrsimError(f'IR-SIM steps {env.step_time} s, not the drive period '
                             f'{self.limits.period} s')
        if any(robot.lidar is None for robot in env.robot_list):
            raise IrsimError('IR-SIM built a robot without its lidar2d')

    def draw(self) -> None:
        """Add a frame of IR-SIM's drawing of the world as it is now (with ``render_file``)."""
        if self._gif is None:
            return
        self.env.render(mode='dynamic')
        for name in sorted(os.listdir(self._frames)):
            frame = os.path.join(self._frames, name)
            self._gif.append(self._imageio.imread(frame)[::2, ::2, :3])
            os.remove(frame)

    def write_drawing(self) -> None:
        """Write the frames drawn so far into ``render_file`` (again, if drawn again since)."""
        if self._gif:
            # A tenth of a second a frame [ms], as IR-SIM's own animations play; written
            # aside and moved into place, so a write cut short leaves the last whole one.
            partial = f'{self.render_file}.partial.gif'
            self._imageio.mimsave(partial, self._gif, loop=0, duration=100)
            os.replace(partial, self.render_file)

    def close(self) -> None:
        """End the current IR-SIM environment, if any, and its drawing (``render_file``)."""
        if self._gif is not None:
            self.write_drawing()
            self._gif = None
        if self.env is not None:
            self.env.save_ani = False   # its frames went into the GIF already
            with contextlib.redirect_stdout(io.StringIO()):
                self.env.end(ending_time=0.0)
            self.env = None
        if self._frames:
            shutil.rmtree(self._frames, ignore_errors=True)
            self._frames = None

    def shutdown(self) -> None:
        """End the environment and stop taking IR-SIM's log records."""
        self.close()
        with contextlib.suppress(ValueError):
            self._loguru.remove(self._sink)

    def poses(self) -> List[Pose]:
        """Return every robot's pose as IR-SIM holds it."""
        return [_pose(robot.state) for robot in self.robots]

    def place(self, poses: Sequence[Pose], tick: int) -> None:
        """Put every robot at ``poses`` (tick ``tick``), still, and scan it; contacts from 0."""
        for robot, pose in zip(self.robots, poses):
            robot.set_state([pose.x, pose.y, pose.heading])
        self.env.build_tree()
        self.tally = ContactTally()
        self._scans.clear()
        for robot in range(len(self.robots)):
            self.rest(robot, tick)

    def rest(self, robot: int, tick: int) -> None:
        """Scan robot ``robot``, at rest at ``tick`` (the world as it is now; if scanning)."""
        if not self.scanning:
            return
        self._scans.append((robot, tick, self.scan(robot)))

    def take_scans(self) -> List[Tuple[int, int, Dict[str, Any]]]:
        """Return the scans of bases at rest since the last call, in order, and forget them."""
        scans, self._scans = self._scans, []
        return scans

    def move(self, poses: Sequence[Pose], twists: Sequence[Tuple[float, float]]) -> List[Pose]:
        """Step IR-SIM one tick under ``twists`` (poses are IR-SIM's own); count the contacts."""
        actions = [[float(v), float(w)] if (v, w) != STOP else [0.0, 0.0] for v, w in twists]
        self.env.step(actions, action_id=list(range(len(self.robots))))
        for obj in self.env.objects:
            if len(obj.trajectory) > TRAJECTORY_KEPT:
                del obj.trajectory[:-TRAJECTORY_KEPT]
        self.tally.add(*self.contacts())
        return self.poses()

    def contacts(self) -> Tuple[List[int], List[Tuple[int, int]]]:
        """Return IR-SIM's flags of the last step: robots on obstacles, pairs of robots."""
        index = {robot.id: i for i, robot in enumerate(self.robots)}
        on_obstacles, pairs = [], set()
        for i, robot in enumerate(self.robots):
            others = [obj for obj in robot.collision_obj if obj.id != robot.id]
            if any(obj.id not in index for obj in others):
                on_obstacles.append(i)
            pairs.update((min(i, index[o.id]), max(i, index[o.id]))
                         for o in others if o.id in index)
        return on_obstacles, sorted(pairs)

    def scan(self, robot: int) -> Dict[str, Any]:
        """
        Cast robot ``robot``'s LiDAR where it stands; return IR-SIM's scan dict.

        A full circle's last beam (``+pi``, the first again) is left out, and ``angle_max``
        is the last beam kept (see :class:`LidarSettings`).
        """
        body = self.robots[robot]
        body.lidar.step(body.state[0:3])
        scan = dict(body.get_lidar_scan())
        if self.lidar.full_circle:
            beams = self.lidar.beams
            scan['ranges'], scan['valid'] = scan['ranges'][:beams], scan['valid'][:beams]
            scan['angle_max'] = scan['angle_min'] + (beams - 1) * scan['angle_increment']
        return scan


def _pose(state) -> Pose:
    return Pose(float(state[0, 0]), float(state[1, 0]), wrap_angle(float(state[2, 0])))
