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

"""A robot and a moving rectangle in continuous time, against a fine time-sampled brute force."""

from hypothesis import assume, given, settings
from hypothesis import strategies as st
import pytest
from swarm_route_core.world.geometry import Rectangle, World
from swarm_route_core.world.moving import MovingObstacle, Sighting
from swarm_route_core.world.swept import contact_intervals, first_contact, meets

WORLD = World(10.0, 6.0)
# The brute force samples the step this finely; it and the exact test must agree wherever
# the robot is this far inside (or outside) the grown rectangle.
SAMPLES = 1000
DEPTH = 1e-7


def depth(point, rect, radius):
    """Return how far inside the grown rectangle ``point`` is, along the nearer axis."""
    return min(point[0] - (rect.min_x - radius), rect.max_x + radius - point[0],
               point[1] - (rect.min_y - radius), rect.max_y + radius - point[1])


def robot_at(start, end, s):
    """Return where a robot moving from start to end is at fraction s of its move."""
    return (start[0] + s * (end[0] - start[0]), start[1] + s * (end[1] - start[1]))


def brute_depths(start, end, mover, t0, t1, radius):
    """Yield (fraction, depth) at every sample: the obstacle by its closed form at the time."""
    for i in range(SAMPLES + 1):
        s = i / SAMPLES
        yield s, depth(robot_at(start, end, s), mover.at(t0 + s * (t1 - t0), WORLD), radius)


# Where the robot starts and ends, as fractions of a box 2 units wider all round than the
# obstacle where it is at the step's start: most moves pass near it, many through it.
fraction = st.floats(0.0, 1.0)
speed = st.floats(-3.0, 3.0, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(x=st.floats(0.0, 7.0), y=st.floats(0.0, 4.0), w=st.floats(0.2, 3.0),
       h=st.floats(0.2, 2.0), vx=speed, vy=speed, sx=fraction, sy=fraction, ex=fraction,
       ey=fraction, k=st.integers(1, 40), radius=st.sampled_from([0.0, 0.15, 0.5]))
def test_the_exact_test_agrees_with_a_fine_brute_force(x, y, w, h, vx, vy, sx, sy, ex, ey, k,
                                                       radius):
    assume(x + w <= WORLD.width and y + h <= WORLD.height)
    mover = MovingObstacle(Rectangle(0, x, y, x + w, y + h), (vx, vy))
    near = mover.at(k - 1, WORLD)
    start, end = ((near.min_x - 2.0 + fx * (w + 4.0), near.min_y - 2.0 + fy * (h + 4.0))
                  for fx, fy in ((sx, sy), (ex, ey)))
    path = mover.knots(k - 1, k, WORLD)
    intervals = contact_intervals(start, end, path, radius)
    for s, d in brute_depths(start, end, mover, k - 1, k, radius):
        if d > DEPTH:   # inside at a sample: the exact test has it inside then
            assert any(a - 1e-9 <= s <= b + 1e-9 for a, b in intervals), (s, d, intervals)
    for a, b in intervals:   # and every exact interval holds the robot inside in its middle
        assert 0.0 <= a <= b <= 1.0
        middle = (a + b) / 2.0
        rect = mover.at(k - 1 + middle, WORLD)
        assert depth(robot_at(start, end, middle), rect, radius) > -DEPTH
    assert meets(start, end, path, radius) == bool(intervals)
    assert first_contact(start, end, path, radius) == (intervals[0][0] if intervals else None)


@settings(max_examples=200, deadline=None)
@given(x=st.floats(0.0, 7.0), vx=st.floats(-3.0, 3.0), vy=speed, t0=st.floats(0.0, 50.0),
       length=st.floats(0.0, 3.0))
def test_knots_hold_the_closed_form_and_the_motion_is_straight_between(x, vx, vy, t0, length):
    mover = MovingObstacle(Rectangle(0, x, 1.0, x + 3.0, 3.0), (vx, vy))
    path = mover.knots(t0, t0 + length, WORLD)
    assert path[0][0] == t0 and path[-1][0] == t0 + length
    assert all(a[0] < b[0] for a, b in zip(path[:-1], path[1:]))
    for t, rect in path:
        assert rect == mover.at(t, WORLD)
    # Between knots the closed form is the straight line between them.
    for (ta, ra), (tb, rb) in zip(path[:-1], path[1:]):
        for u in (0.25, 0.5, 0.75):
            mid = mover.at(ta + u * (tb - ta), WORLD)
            assert mid.min_x == pytest.approx(ra.min_x + u * (rb.min_x - ra.min_x), abs=1e-9)
            assert mid.min_y == pytest.approx(ra.min_y + u * (rb.min_y - ra.min_y), abs=1e-9)


def test_a_bounce_within_the_step_is_a_knot():
    # x in [0, 8]: from 7 at time 0 moving 1.5 a step, it reaches 8 at 2/3 and comes back.
    mover = MovingObstacle(Rectangle(1, 7.0, 2.0, 9.0, 3.0), (1.5, 0.0))
    path = mover.knots(0, 1, WORLD)
    assert [t for t, _ in path] == pytest.approx([0.0, 2.0 / 3.0, 1.0])
    assert path[1][1].min_x == pytest.approx(8.0) and path[2][1].min_x == pytest.approx(7.5)
    # A robot standing at x = 9.8 meets it only round the bounce (9 + 1.5 t > 9.8 ...).
    intervals = contact_intervals((9.8, 2.5), (9.8, 2.5), path)
    entry, exit_ = intervals[0][0], intervals[-1][1]
    assert entry == pytest.approx(0.8 / 1.5) and exit_ == pytest.approx(2.0 / 3.0 + 0.2 / 1.5)
    # Sampled at the step's ends alone it is never there.
    assert not path[0][1].contains((9.8, 2.5)) and not path[-1][1].contains((9.8, 2.5))


def test_the_issue_example_passes_through_between_the_ends():
    """Issue 34: moving.yaml, safe profile, seed 9, robot 4 at iteration 48."""
    # The obstacle given with velocity (-0.6, 0.3), travelling back after a bounce: from
    # [14.2, 12.9]-[16.2, 14.4] at iteration 47 to [14.8, 12.6]-[16.8, 14.1] at 48.
    sighting = Sighting(Rectangle(6, 14.2, 12.9, 16.2, 14.4), (0.6, -0.3), 47)
    path = sighting.knots(47, 48, World(20.0, 20.0))
    assert path[-1][1].min_x == pytest.approx(14.8) and path[-1][1].min_y == pytest.approx(12.6)
    start, end = (14.55, 12.65), (14.52, 13.65)
    # Neither end is inside it where it is then: the end-of-step check sees nothing.
    assert not path[0][1].contains(start) and not path[-1][1].contains(end)
    assert not path[-1][1].crossed_by(start, end)
    # A point is inside from 0.25 / 1.3 to 0.35 / 0.63 of the step: about a third of it.
    (entry, exit_), = contact_intervals(start, end, path)
    assert entry == pytest.approx(0.25 / 1.3) and exit_ == pytest.approx(0.35 / 0.63)
    # A disc of the safe profile's radius 0.15 meets it for longer.
    (entry, exit_), = contact_intervals(start, end, path, 0.15)
    assert entry == pytest.approx(0.1 / 1.3) and exit_ == pytest.approx(0.5 / 0.63)


def test_touching_the_boundary_is_no_contact():
    # The paper's strictness: a point on an edge is not inside (Rectangle.contains).
    still = MovingObstacle(Rectangle(0, 2.0, 2.0, 4.0, 4.0), (0.0, 0.0))
    path = still.knots(0, 1, WORLD)
    assert not meets((1.0, 2.0), (5.0, 2.0), path)            # along the bottom edge
    assert meets((1.0, 2.0), (5.0, 2.0), path, 1e-6)          # but a disc of any size does
    sliding = MovingObstacle(Rectangle(0, 2.0, 2.0, 4.0, 4.0), (1.0, 0.0))
    assert not meets((1.0, 3.0), (2.0, 3.0), sliding.knots(0, 1, WORLD))   # just behind it
    assert meets((1.0, 3.0), (3.5, 3.0), sliding.knots(0, 1, WORLD))   # catches it up


def test_a_single_knot_is_a_point_in_time():
    rect = Rectangle(0, 2.0, 2.0, 4.0, 4.0)
    assert contact_intervals((3.0, 3.0), (3.0, 3.0), ((5.0, rect),)) == [(0.0, 0.0)]
    assert contact_intervals((4.1, 3.0), (4.1, 3.0), ((5.0, rect),)) == []
    assert contact_intervals((4.1, 3.0), (4.1, 3.0), ((5.0, rect),), 0.2) == [(0.0, 0.0)]


def test_bad_input_is_refused():
    mover = MovingObstacle(Rectangle(0, 2.0, 2.0, 4.0, 4.0), (1.0, 0.0))
    with pytest.raises(ValueError, match='must not end before it begins'):
        mover.knots(2.0, 1.0, WORLD)
    with pytest.raises(ValueError, match='robot radius must be >= 0'):
        contact_intervals((0.0, 0.0), (1.0, 1.0), mover.knots(0, 1, WORLD), -0.1)
