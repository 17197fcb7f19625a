import math
import random

import pytest

from tampcli.geometry.poses import Pose, quat_from_rpy, quat_rotate, quat_yaw


def random_pose(rng):
    return Pose.from_rpy([rng.uniform(-1, 1) for _ in range(3)], [rng.uniform(-math.pi, math.pi) for _ in range(3)])


def test_compose_and_inverse():
    rng = random.Random(3)
    for _ in range(20):
        a, b = random_pose(rng), random_pose(rng)
        back = (a * b) * b.inverse()
        dpos, dang = back.distance(a)
        assert dpos < 1e-12 and dang < 1e-6
        point = (0.3, -0.2, 0.5)
        assert math.dist((a * b).apply(point), a.apply(b.apply(point))) < 1e-12


def test_rpy_matches_pybullet():
    p = pytest.importorskip("pybullet", reason="compares with pybullet's conversion")
    for rpy in [(0.1, 0.2, 0.3), (math.pi, 0, 0), (0, math.pi / 2, 1.0), (-2.0, 0.4, 3.0)]:
        ours, theirs = quat_from_rpy(*rpy), p.getQuaternionFromEuler(rpy)
        assert abs(abs(sum(x * y for x, y in zip(ours, theirs))) - 1) < 1e-9


def test_yaw_turns_x_towards_y():
    x = quat_rotate(quat_from_rpy(0, 0, math.pi / 2), (1, 0, 0))
    assert math.dist(x, (0, 1, 0)) < 1e-12


def test_quat_yaw_reads_back_the_yaw_written():
    for yaw in (-3.0, -1.2, 0.0, 0.5, 2.9):
        assert abs(quat_yaw(quat_from_rpy(0, 0, yaw)) - yaw) < 1e-12
        assert abs(quat_yaw(quat_from_rpy(0.01, -0.02, yaw)) - yaw) < 0.001      # a slight tilt barely moves it
