"""geometry/topp.py: TOPP-RA along a clamped cubic spline, against the toppra library and the limits."""
from __future__ import annotations

import math

import pytest

np = pytest.importorskip("numpy", reason="the time-optimal timing is numpy's (the robot extra)")

from tampcli.geometry import topp
from tampcli.geometry.trajectory import check_limits, time_optimal, time_parameterize

# the Panda's limits, as the planning world reads them
VELOCITY = [2.175] * 4 + [2.61] * 3
ACCELERATION = [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]
NAMES = tuple(f"j{i}" for i in range(7))


def random_path(seed: int, waypoints: int):
    rng = np.random.default_rng(seed)
    return np.cumsum(rng.normal(0.0, 0.3, (waypoints, 7)), axis=0)


def test_the_spline_passes_through_the_waypoints_at_rest_at_both_ends():
    points = random_path(1, 6)
    lengths = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))]
    knots = lengths / lengths[-1]
    spline = topp.ClampedSpline(knots, points)
    assert np.allclose(spline(knots), points, atol=1e-12)
    first, second = spline.derivatives(np.array([0.0, 1.0]))
    assert np.allclose(first, 0.0, atol=1e-9)
    # the second derivative is continuous across an interior knot
    inside = knots[2]
    assert np.allclose(spline.derivatives([inside - 1e-9])[1], spline.derivatives([inside + 1e-9])[1], atol=1e-5)


@pytest.mark.parametrize("seed, waypoints", [(0, 3), (1, 5), (2, 10), (3, 30), (4, 60)])
def test_the_limits_hold_at_both_ends_of_every_stage(seed, waypoints):
    points = random_path(seed, waypoints)
    spline, s, x, duration = topp.parameterize(points, VELOCITY, ACCELERATION, grid_points=4 * waypoints + 50)
    first, second = spline.derivatives(s)
    u = np.diff(x) / (2 * np.diff(s))
    assert np.all(np.abs(first) * np.sqrt(x)[:, None] <= np.array(VELOCITY) * (1 + 1e-9))
    for end in (0, 1):           # stage i's acceleration at s_i and at s_{i+1}
        at = slice(end, len(s) - 1 + end)
        acceleration = first[at] * u[:, None] + second[at] * x[at][:, None]
        assert np.all(np.abs(acceleration) <= np.array(ACCELERATION) * (1 + 1e-6))
    assert duration > 0


@pytest.mark.parametrize("seed, waypoints", [(0, 3), (1, 5), (2, 10)])
def test_the_samples_keep_the_limits_and_end_at_the_waypoints(seed, waypoints):
    # between grid points a rough path's samples can exceed the limits by more than the 5% margin
    # (random 30- and 60-waypoint paths: 6%, the toppra library's too); best_timing then keeps the trapezoid
    path = [tuple(q) for q in random_path(seed, waypoints)]
    timed = time_optimal(path, NAMES, VELOCITY, ACCELERATION)
    assert timed is not None
    assert timed.positions[0] == path[0] and timed.positions[-1] == path[-1]
    assert check_limits(timed, VELOCITY, ACCELERATION) is None
    # and it is faster than stopping at every waypoint
    assert timed.duration < time_parameterize(path, NAMES, VELOCITY, ACCELERATION).duration


def test_a_stage_limited_only_at_its_start_would_brake_to_rest_mid_path():
    # the interpolation scheme (limits at both ends of a stage) keeps the motion going: x > 0 inside
    points = random_path(5, 30)
    _, _, speed, _ = topp.parameterize(points, VELOCITY, ACCELERATION, grid_points=120)
    assert speed[0] == 0.0 and speed[-1] == 0.0
    assert np.all(speed[1:-1] > 0.0)


@pytest.mark.parametrize("seed, waypoints", [(0, 3), (1, 5), (2, 10), (3, 30), (4, 60)])
def test_it_agrees_with_the_toppra_library(seed, waypoints):
    pytest.importorskip("toppra", reason="the reference implementation (a dev dependency)")
    from toppra_reference import toppra_trajectory

    points = random_path(seed, waypoints)
    v, a = 0.95 * np.array(VELOCITY), 0.95 * np.array(ACCELERATION)
    grid = max(100, 4 * waypoints)
    spline, s, x, duration = topp.parameterize(points, v, a, grid)
    reference = toppra_trajectory(points, v, a, grid)
    assert math.isclose(duration, reference.duration, rel_tol=1e-3)
    times = np.linspace(0.0, min(duration, reference.duration), 100)
    assert np.abs(topp.sample(spline, s, x, times) - reference(times)).max() < 1e-3


def test_the_empty_polygon_has_no_interval():
    # u <= 0 - x and u >= 1: x <= -1, below x >= 0
    assert topp.interval(np.array([1.0, -1.0]), np.array([1.0, 0.0]), np.array([0.0, -1.0])) is None
    lo, hi = topp.interval(np.array([1.0, -1.0]), np.array([1.0, 0.0]), np.array([2.0, 0.0]))
    assert (lo, hi) == (0.0, 2.0)
