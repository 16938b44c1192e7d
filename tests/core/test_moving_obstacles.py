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

"""Moving obstacles: constant velocity, bouncing off the world's edges, in closed form."""

from hypothesis import given, settings, strategies as st
import pytest
from swarm_route_world.geometry import Rectangle, World
from swarm_route_world.moving import MovingObstacle, obstacles_at

WORLD = World(10.0, 6.0)


def test_it_travels_then_bounces_off_the_right_edge():
    box = MovingObstacle(Rectangle(7, 1.0, 2.0, 3.0, 3.0), (1.5, 0.0))   # 2 wide: x in [0, 8]
    assert box.at(0, WORLD) == Rectangle(7, 1.0, 2.0, 3.0, 3.0)
    assert box.at(4, WORLD) == Rectangle(7, 7.0, 2.0, 9.0, 3.0)
    # 1 + 1.5 * 5 = 8.5 lies 0.5 beyond the end of the span 8: reflected to 7.5, moving left.
    assert box.state_at(5, WORLD) == (Rectangle(7, 7.5, 2.0, 9.5, 3.0), (-1.5, 0.0))
    # Back at the left edge (1 + 1.5 * 10 = 16 = 2 x 8) and moving right again.
    assert box.state_at(10, WORLD) == (Rectangle(7, 0.0, 2.0, 2.0, 3.0), (1.5, 0.0))


def test_both_axes_bounce_independently():
    box = MovingObstacle(Rectangle(1, 0.5, 4.0, 1.5, 5.0), (-1.0, 0.5))   # y span [0, 5]
    rect, velocity = box.state_at(2, WORLD)
    assert (rect.min_x, rect.min_y) == (1.5, 5.0) and velocity == (1.0, 0.5)
    rect, velocity = box.state_at(3, WORLD)
    assert (rect.min_x, rect.min_y) == (2.5, 4.5) and velocity == (1.0, -0.5)


def test_a_resting_obstacle_and_a_world_filling_one_stay_put():
    still = MovingObstacle(Rectangle(2, 1.0, 1.0, 2.0, 2.0), (0.0, 0.0))
    wide = MovingObstacle(Rectangle(3, 0.0, 1.0, 10.0, 2.0), (2.0, 0.0))   # no room in x
    assert still.at(99, WORLD) == still.rect
    assert wide.state_at(7, WORLD) == (wide.rect, (0.0, 0.0))


def test_obstacles_at_lists_the_static_then_the_moving():
    static = [Rectangle(0, 4.0, 4.0, 5.0, 5.0)]
    moving = [MovingObstacle(Rectangle(1, 0.0, 0.0, 1.0, 1.0), (1.0, 0.0))]
    assert obstacles_at(static, moving, 3, WORLD) == (static[0],
                                                      Rectangle(1, 3.0, 0.0, 4.0, 1.0))
    assert obstacles_at(static, [], 3, WORLD) == tuple(static)


def test_a_non_finite_velocity_is_refused():
    with pytest.raises(ValueError, match='moving obstacle 4: non-finite velocity'):
        MovingObstacle(Rectangle(4, 0.0, 0.0, 1.0, 1.0), (float('nan'), 0.0))


@settings(max_examples=200, deadline=None)
@given(x=st.floats(0.0, 7.0), y=st.floats(0.0, 4.0), vx=st.floats(-3.0, 3.0),
       vy=st.floats(-3.0, 3.0), iteration=st.integers(0, 500))
def test_it_always_stays_inside_the_world_and_keeps_its_size(x, y, vx, vy, iteration):
    box = MovingObstacle(Rectangle(0, x, y, x + 3.0, y + 2.0), (vx, vy))
    rect, velocity = box.state_at(iteration, WORLD)
    assert WORLD.contains_rectangle(rect)
    assert rect.max_x - rect.min_x == pytest.approx(3.0)
    assert rect.max_y - rect.min_y == pytest.approx(2.0)
    assert (abs(velocity[0]), abs(velocity[1])) == (abs(vx), abs(vy))
    # One iteration on, it has moved by its speed along each axis, or less at a bounce.
    after = box.at(iteration + 1, WORLD)
    assert abs(after.min_x - rect.min_x) <= abs(vx) + 1e-9
    assert abs(after.min_y - rect.min_y) <= abs(vy) + 1e-9
