"""Time parameterisation: through every waypoint, within velocity and acceleration limits, round-trips."""
import json
import random

import pytest

from tampcli.geometry.poses import Pose
from tampcli.geometry.trajectory import Trajectory, check_limits, time_parameterize
from tampcli.geometry.world import Attachment

NAMES = ("a", "b", "c")
VMAX = (1.0, 2.0, 0.5)
AMAX = (2.0, 8.0, 1.0)


def random_path(rng, n=6):
    return [tuple(rng.uniform(-2, 2) for _ in NAMES) for _ in range(n)]


@pytest.mark.parametrize("seed", range(5))
def test_limits_hold_and_waypoints_are_visited(seed):
    rng = random.Random(seed)
    path = random_path(rng)
    path.insert(2, path[1])                           # a repeated waypoint is skipped, not divided by 0
    traj = time_parameterize(path, NAMES, VMAX, AMAX)
    assert check_limits(traj, VMAX, AMAX) is None
    for waypoint in path:
        assert any(max(abs(x - y) for x, y in zip(row, waypoint)) < 1e-12 for row in traj.positions)
    assert traj.start == path[0] and traj.end == pytest.approx(path[-1])
    assert all(b > a for a, b in zip(traj.times, traj.times[1:]))


def test_the_slowest_joint_sets_the_pace():
    # Joint c moves 1 rad at <= 0.5 rad/s with <= 1 rad/s^2: ramp 0.5 s, cruise 1.5 s, total 2.5 s.
    traj = time_parameterize([(0, 0, 0), (0.1, 0.1, 1.0)], NAMES, VMAX, AMAX)
    assert traj.duration == pytest.approx(2.5)
    assert traj.at(1.25) == pytest.approx((0.05, 0.05, 0.5))            # halfway, all together
    # A short move never reaches cruise speed: a triangle, 2 * sqrt(d / a).
    short = time_parameterize([(0, 0, 0), (0, 0, 0.1)], NAMES, VMAX, AMAX)
    assert short.duration == pytest.approx(2 * (0.1 / 1.0) ** 0.5)


def test_limit_violations_are_found():
    traj = time_parameterize([(0, 0, 0), (1, 1, 1)], NAMES, VMAX, AMAX)
    fast = Trajectory(NAMES, traj.positions, tuple(t / 2 for t in traj.times))
    assert "joint c moves at" in check_limits(fast, VMAX)
    jump = Trajectory(NAMES, ((0, 0, 0), (1, 0, 0)), (0.0, 0.0))
    assert "jump" in check_limits(jump, VMAX)


def test_json_round_trip_and_reverse():
    rng = random.Random(9)
    attachment = Attachment("cup", "panda_grasptarget", Pose((0, 0, 0.1), (1, 0, 0, 0)))
    traj = time_parameterize(random_path(rng, 3), NAMES, VMAX, AMAX, attachment=attachment)
    data = json.loads(json.dumps(traj.to_json()))
    assert set(data) == {"joint_names", "positions", "times", "attachment"}
    assert Trajectory.from_json(data) == traj
    back = traj.reversed()
    assert back.start == traj.end and back.end == traj.start and back.duration == pytest.approx(traj.duration)
    assert check_limits(back, VMAX, AMAX) is None


def test_bad_shapes_are_refused():
    with pytest.raises(ValueError):
        Trajectory(NAMES, ((0, 0, 0),), (0.0, 1.0))
    with pytest.raises(ValueError):
        Trajectory(NAMES, ((0, 0, 0), (1, 1, 1)), (1.0, 0.0))


def test_each_waypoint_is_a_sample_exactly():
    # joints of mixed magnitudes: a + (b - a) is then often not b in floating point, and the next
    # motion, which starts at b, would not start where this one ends
    rng = random.Random(3)
    path = [tuple(rng.uniform(-2.9, 2.9) * rng.choice((1, 0.1, 0.01)) for _ in NAMES) for _ in range(20)]
    traj = time_parameterize(path, NAMES, VMAX, AMAX)
    assert all(waypoint in traj.positions for waypoint in path) and traj.end == path[-1]
