"""The route geometry behind the reward: closed-form distances on unit-round layouts."""

import math

import numpy as np
import pytest

from odometry.errors import ConfigError
from wheelchair_sim.envs.route import (
    RewardWeights,
    RouteProgress,
    segment_distance,
    square_waypoints,
)


def test_square_is_the_papers_counter_clockwise_6_m_square():
    # Table III: corners (6, 0), (6, 6), (0, 6), back to the start.
    np.testing.assert_array_equal(square_waypoints(6.0), [[6, 0], [6, 6], [0, 6], [0, 0]])


@pytest.mark.parametrize(
    ("p", "expected"),
    [
        ((0.5, 2.0), 2.0),  # beside the segment: the perpendicular distance
        ((-3.0, 4.0), 5.0),  # behind the start: distance to a = hypot(3, 4)
        ((4.0, -4.0), 5.0),  # beyond the end b = (1, 0): hypot(3, 4)
    ],
)
def test_segment_distance(p, expected):
    assert segment_distance(np.array(p), np.array([0.0, 0.0]), np.array([1.0, 0.0])) == (
        pytest.approx(expected)
    )


def test_progress_is_the_approach_to_the_active_waypoint():
    route = RouteProgress(np.array([[3.0, 0.0]]), radius_m=0.3)
    progress, reached = route.advance(np.array([1.0, 0.0]))
    # From 3 m away to 2 m away.
    assert progress == pytest.approx(1.0)
    assert reached == 0
    progress, _ = route.advance(np.array([1.0, 2.0]))
    # From 2 m to hypot(2, 2) m: moving sideways loses ground.
    assert progress == pytest.approx(2.0 - math.hypot(2.0, 2.0))
    # The path is the start-to-goal segment along x: 2 m off it.
    assert route.cross_track(np.array([1.0, 2.0])) == pytest.approx(2.0)


def test_waypoints_advance_within_the_radius_and_the_route_ends():
    route = RouteProgress(square_waypoints(2.0), radius_m=0.25)
    assert route.advance(np.array([1.8, 0.1]))[1] == 1  # hypot(0.2, 0.1) = 0.22 <= 0.25
    np.testing.assert_array_equal(route.active, [2.0, 2.0])
    # The active segment now runs from (2, 0) to (2, 2): (1, 1) is 1 m off it.
    assert route.cross_track(np.array([1.0, 1.0])) == pytest.approx(1.0)
    for corner in ([2.0, 2.0], [0.0, 2.0], [0.0, 0.0]):
        route.advance(np.array(corner))
    assert route.done and route.index == 4


def test_reward_weights_reject_negative_values():
    with pytest.raises(ConfigError, match="'effort'"):
        RewardWeights(effort=-1.0)
