"""The estimate of an unmoved object from its sightings: their inverse-variance weighted mean."""
import math

import pytest

from tampcli.execute.fusion import Track, yaw
from tampcli.geometry.poses import Pose, quat_from_rpy


def at(x: float, y: float = 0.0, turn: float = 0.0, z: float = 0.75) -> Pose:
    return Pose.of((x, y, z), quat_from_rpy(0.0, 0.0, turn))


def test_a_track_weighs_each_sighting_by_the_inverse_of_its_variance():
    track = Track("p0-cup")
    track.add(at(0.0), 0.01)
    track.add(at(0.02), 0.01)
    assert track.estimate().position[0] == pytest.approx(0.01)
    track.add(at(0.005, 0.004), 0.002)          # a closer look: as much as 25 sightings at 1 cm
    estimate = track.estimate()
    assert estimate.position[0] == pytest.approx((0.0 + 0.02 + 25 * 0.005) / 27)
    assert estimate.position[1] == pytest.approx(25 * 0.004 / 27)


def test_the_estimate_sharpens_with_the_square_root_of_the_sightings():
    track = Track("p0-cup")
    assert track.sigma == math.inf and track.estimate() is None
    for _ in range(6):
        track.add(at(0.0), 0.01)
    assert track.sigma == pytest.approx(0.01 / math.sqrt(6))


def test_an_exact_sighting_wins_and_height_comes_from_the_latest():
    track = Track("p0-cup")
    track.add(at(0.0), 0.01)
    track.add(at(0.03), 0.0)
    track.add(at(0.01, z=0.8), 0.01)
    assert track.sigma == 0.0 and track.estimate().position[0] == pytest.approx(0.03)
    track = Track("p0-cup")
    track.add(at(0.0, z=0.7), 0.01)
    track.add(at(0.0, z=0.8), 0.01)
    assert track.estimate().position[2] == pytest.approx(0.8)


def test_the_mean_yaw_does_not_wrap_at_half_a_turn():
    track = Track("p0-plate")
    track.add(at(0.0, turn=math.pi - 0.02), 0.01)
    track.add(at(0.0, turn=-math.pi + 0.02), 0.01)
    assert abs(abs(yaw(track.estimate())) - math.pi) < 1e-6
