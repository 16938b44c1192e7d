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
The range sensor: a robot's scan at a pose, cast against the world as it really is.

Pure module: numpy. Every beam of a :class:`Sensor` is cast at once against every obstacle
rectangle (the slab test over a ``(beams, rectangles)`` array) and every other robot (a
disc of the robot radius), so a 360-beam scan costs a few dozen numpy operations. A scan
follows ``sensor_msgs/LaserScan``: beam ``j`` points at ``angle_min + j * angle_increment``
[rad] from the robot's heading, anticlockwise; its range is the distance to the first
thing the beam meets, ``+inf`` when nothing is within ``range_max`` (REP 117), and ``NaN``
for a dropout (the sensor returned nothing it could trust: unknown, not free). Angles and
ranges are rounded to ``float32`` as a LaserScan carries them, and the beams are cast at
exactly the rounded angles, so a scan that went over the wire is the scan cast here.

An obstacle's boundary is free space (:mod:`geometry`): a beam running exactly along an
edge, or touching a corner only, meets nothing. The noise, when there is any, is a
Gaussian of ``noise_sigma`` truncated at three sigma (a sensor's datasheet accuracy is such
a bound), drawn for every beam of every scan, then each beam drops out with probability
``dropout``: a scan always takes the same numbers from its generator, hit or miss.
"""

from dataclasses import dataclass, field
import functools
import math
from typing import Optional, Sequence, Tuple

import numpy as np

from .geometry import Point, Rectangle

# The noise is truncated at this many sigma.
NOISE_BOUND_SIGMAS = 3.0
# A robot's pose in the world frame: x, y [units] and heading [rad].
Pose = Tuple[float, float, float]


@dataclass(frozen=True)
class Sensor:
    """
    A planar range sensor at the robot's centre.

    ``beams`` evenly spread over ``fov_deg`` [deg] centred on the heading: with a full
    circle they are ``360 / beams`` apart starting behind the robot (``-pi``, no beam twice),
    otherwise from ``-fov/2`` to ``+fov/2`` inclusive. ``range_max`` [units], the range
    noise's ``noise_sigma`` [units] and the ``dropout`` share of beams that return nothing.
    """

    beams: int = 360
    fov_deg: float = 360.0
    range_max: float = 2.0
    noise_sigma: float = 0.0
    dropout: float = 0.0
    _unit: Tuple[np.ndarray, np.ndarray] = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        """Refuse a sensor that cannot scan; precompute its beams' directions."""
        if isinstance(self.beams, bool) or not isinstance(self.beams, int) or self.beams < 1:
            raise ValueError(f'sensor.beams: must be an integer >= 1 (got {self.beams!r})')
        if not (math.isfinite(self.fov_deg) and 0.0 < self.fov_deg <= 360.0):
            raise ValueError(f'sensor.fov_deg: must lie in (0, 360] (got {self.fov_deg!r})')
        if self.fov_deg < 360.0 and self.beams < 2:
            raise ValueError('sensor.beams: a field of view under 360 degrees needs at '
                             f'least 2 beams (got {self.beams!r})')
        if not (math.isfinite(self.range_max) and self.range_max > 0.0):
            raise ValueError(f'sensor.range_max: must be a positive number '
                             f'(got {self.range_max!r})')
        if not (math.isfinite(self.noise_sigma) and self.noise_sigma >= 0.0):
            raise ValueError(f'sensor.noise_sigma: must be a number >= 0 '
                             f'(got {self.noise_sigma!r})')
        if not (math.isfinite(self.dropout) and 0.0 <= self.dropout < 1.0):
            raise ValueError(f'sensor.dropout: must lie in [0, 1) (got {self.dropout!r})')
        angles = beam_angles(self.angle_min, self.angle_increment, self.beams)
        object.__setattr__(self, '_unit', (np.cos(angles), np.sin(angles)))

    @property
    def angle_min(self) -> float:
        """Return the first beam's angle from the heading [rad], as float32 carries it."""
        if self.fov_deg >= 360.0:
            return float(np.float32(-math.pi))
        return float(np.float32(-0.5 * math.radians(self.fov_deg)))

    @property
    def angle_increment(self) -> float:
        """Return the angle between two beams [rad], as float32 carries it."""
        if self.fov_deg >= 360.0:
            return float(np.float32(2.0 * math.pi / self.beams))
        return float(np.float32(math.radians(self.fov_deg) / (self.beams - 1)))

    @property
    def unit_vectors(self) -> Tuple[np.ndarray, np.ndarray]:
        """Return each beam's direction at heading 0: cosines and sines, ``(beams,)``."""
        return self._unit


@dataclass(frozen=True)
class Scan:
    """
    One scan as ``sensor_msgs/LaserScan`` carries it (angles [rad], ranges [units]).

    ``ranges`` is a ``float32`` array of ``beams`` values: a distance, ``+inf`` (nothing
    within ``range_max``) or ``NaN`` (no reading).
    """

    angle_min: float
    angle_increment: float
    range_max: float
    ranges: np.ndarray
    range_min: float = 0.0


def beam_angles(angle_min: float, angle_increment: float, beams: int) -> np.ndarray:
    """Return the beams' angles from the heading [rad], ``(beams,)``, in float64."""
    return angle_min + np.arange(beams, dtype=float) * angle_increment


def directions(sensor: Sensor, heading: float) -> Tuple[np.ndarray, np.ndarray]:
    """Return each beam's direction in the world frame at ``heading`` [rad]."""
    cos, sin = sensor.unit_vectors
    if heading == 0.0:
        return cos, sin
    ch, sh = math.cos(heading), math.sin(heading)
    return cos * ch - sin * sh, sin * ch + cos * sh


def rectangle_entries(origin: Point, cos: np.ndarray, sin: np.ndarray,
                      bounds: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """
    Return where each ray enters and leaves each rectangle's interior, ``(B, R)`` each [units].

    Rays start at ``origin`` with unit directions ``cos, sin`` (``(B,)``); ``bounds`` is an
    ``(R, 4)`` array of ``min_x, min_y, max_x, max_y``. A ray that misses (or only runs
    along the boundary) has entry ``+inf``; a ray from inside enters at 0.
    """
    ox, oy = origin
    with np.errstate(divide='ignore', invalid='ignore'):
        inv_x, inv_y = (1.0 / cos)[:, None], (1.0 / sin)[:, None]
        x1, x2 = (bounds[:, 0] - ox) * inv_x, (bounds[:, 2] - ox) * inv_x
        y1, y2 = (bounds[:, 1] - oy) * inv_y, (bounds[:, 3] - oy) * inv_y
    # fmin / fmax skip the NaN of 0 * inf: a ray along an edge's line then misses.
    enter = np.fmax(np.fmin(x1, x2), np.fmin(y1, y2))
    leave = np.fmin(np.fmax(x1, x2), np.fmax(y1, y2))
    start = np.maximum(enter, 0.0)
    hit = (enter < leave) & (leave > 0.0)
    # A piece counts only if its middle lies in the interior (as Rectangle.entry_fraction has
    # it): a ray that grazes a corner by 1e-22 meets nothing.
    middle = 0.5 * (start + leave)
    with np.errstate(invalid='ignore'):
        mx, my = ox + middle * cos[:, None], oy + middle * sin[:, None]
        hit &= ((bounds[:, 0] < mx) & (mx < bounds[:, 2]) & (bounds[:, 1] < my)
                & (my < bounds[:, 3]))
    return np.where(hit, start, np.inf), np.where(hit, leave, -np.inf)


def disc_entries(origin: Point, cos: np.ndarray, sin: np.ndarray, centres: np.ndarray,
                 radius: float) -> np.ndarray:
    """Return where each ray first meets each disc, ``(B, N)`` [units], ``+inf`` if never."""
    rel_x, rel_y = centres[:, 0] - origin[0], centres[:, 1] - origin[1]
    along = cos[:, None] * rel_x + sin[:, None] * rel_y
    square = along * along - (rel_x * rel_x + rel_y * rel_y - radius * radius)
    with np.errstate(invalid='ignore'):
        near = along - np.sqrt(square)
    inside = rel_x * rel_x + rel_y * rel_y < radius * radius
    met = (square >= 0.0) & (near >= 0.0)
    return np.where(inside, 0.0, np.where(met, near, np.inf))


def disc_ranges(sensor: Sensor, pose: Pose, cos: np.ndarray, sin: np.ndarray,
                centres: np.ndarray, radius: float) -> np.ndarray:
    """
    Return where each beam first meets any of the discs, ``(B,)`` [units], ``+inf`` if never.

    :func:`disc_entries`' very arithmetic, only for the beams within each disc's angular
    width (and one beam more each side), which a disc of a robot's radius keeps to a few.
    """
    x, y, heading = pose
    rel_x, rel_y = centres[:, 0] - x, centres[:, 1] - y
    square_distance = rel_x * rel_x + rel_y * rel_y
    if (square_distance < radius * radius).any():
        return np.zeros(sensor.beams)   # inside a peer: everything is there
    increment, beams = sensor.angle_increment, sensor.beams
    half = np.arcsin(np.minimum(radius / np.sqrt(square_distance), 1.0)) + increment
    # Each disc's bearing from the first beam, in [0, 2 pi); a full circle wraps its beam
    # numbers, a narrower view also tries the window a turn lower and higher.
    bearing = np.mod(np.arctan2(rel_y, rel_x) - heading - sensor.angle_min, 2.0 * math.pi)
    index = np.arange(len(centres))
    full = sensor.fov_deg >= 360.0
    if not full:
        turn = 2.0 * math.pi
        bearing = np.concatenate([bearing, bearing - turn, bearing + turn])
        half, index = np.tile(half, 3), np.tile(index, 3)
    low = np.ceil((bearing - half) / increment).astype(int)
    counts = np.maximum(np.floor((bearing + half) / increment).astype(int) - low + 1, 0)
    window = np.repeat(np.arange(len(bearing)), counts)
    beam = low[window] + np.arange(len(window)) - np.repeat(np.cumsum(counts) - counts, counts)
    disc = index[window]
    if full:
        beam = np.mod(beam, beams)
    else:
        keep = (beam >= 0) & (beam < beams)
        beam, disc = beam[keep], disc[keep]
    along = cos[beam] * rel_x[disc] + sin[beam] * rel_y[disc]
    square = along * along - (square_distance[disc] - radius * radius)
    with np.errstate(invalid='ignore'):
        near = along - np.sqrt(square)
    met = (square >= 0.0) & (near >= 0.0)
    ranges = np.full(beams, np.inf)
    np.minimum.at(ranges, beam[met], near[met])
    return ranges


@functools.lru_cache(maxsize=64)
def _bounds(obstacles: Tuple[Rectangle, ...]) -> np.ndarray:
    return np.array([(r.min_x, r.min_y, r.max_x, r.max_y) for r in obstacles],
                    dtype=float).reshape(-1, 4)


def cast(sensor: Sensor, pose: Pose, obstacles: Sequence[Rectangle],
         peers: Sequence[Point] = (), robot_radius: float = 0.0,
         rng: Optional[np.random.Generator] = None) -> Scan:
    """
    Return the scan a robot at ``pose`` takes of ``obstacles`` and its ``peers``.

    ``obstacles`` are where they are now (moving ones at this iteration); each peer is a
    disc of ``robot_radius`` [units] about its position (none for radius 0, a point robot).
    ``rng`` (the robot's own sensor stream) is needed only for noise or dropouts.
    """
    x, y, heading = pose
    reach = sensor.range_max
    # Only what lies within range can be seen: the rest costs nothing.
    near = [r for r in obstacles if r.min_x - x <= reach and x - r.max_x <= reach
            and r.min_y - y <= reach and y - r.max_y <= reach]
    reach += robot_radius
    close = [p for p in peers if abs(p[0] - x) <= reach and abs(p[1] - y) <= reach]
    ranges = np.full(sensor.beams, np.inf)
    if near or (robot_radius > 0.0 and close):
        cos, sin = directions(sensor, heading)
        if near:
            ranges = rectangle_entries((x, y), cos, sin, _bounds(tuple(near)))[0].min(axis=1)
        if robot_radius > 0.0 and close:
            centres = np.asarray(close, dtype=float).reshape(-1, 2)
            ranges = np.minimum(ranges, disc_ranges(sensor, pose, cos, sin, centres,
                                                    robot_radius))
    if sensor.noise_sigma > 0.0 or sensor.dropout > 0.0:
        if rng is None:
            raise ValueError('cast: a sensor with noise or dropouts needs a generator')
        ranges = _degraded(sensor, ranges, rng)
    ranges = np.where(ranges > sensor.range_max, np.inf, ranges).astype(np.float32)
    return Scan(sensor.angle_min, sensor.angle_increment, sensor.range_max, ranges)


def _degraded(sensor: Sensor, ranges: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    # Every beam draws its noise and its dropout, hit or not: the stream stays aligned.
    bound = NOISE_BOUND_SIGMAS
    noise = np.clip(rng.standard_normal(sensor.beams), -bound, bound) * sensor.noise_sigma
    dropped = rng.random(sensor.beams) < sensor.dropout
    ranges = np.maximum(ranges + noise, 0.0)
    return np.where(dropped, np.nan, ranges)


# The sensor's own stream of robot ``i``: ``[seed, i, SENSOR_STREAM]``, beside the robot's
# ``[seed, i]`` and the scenario's ``[seed, 1_000_000]`` (obstacles) and ``[seed, 1_000_001]``
# (starts), so that noise never shifts a robot's PSO draws.
SENSOR_STREAM = 1_000_002


def sensor_generator(seed: int, robot_id: int) -> np.random.Generator:
    """Return robot ``robot_id``'s sensor noise stream of the scenario ``seed``."""
    return np.random.default_rng([seed, robot_id, SENSOR_STREAM])
