"""Each noise model of `tamp execute` changes what it should, and nothing else."""
from __future__ import annotations

import math
import random
from pathlib import Path

import pytest

from tampcli.execute.noise import (DISTURB_DISTANCE, NoiseModel, disturbed_pose, grasp_offset, observe, slips)
from tampcli.execute.monitor import tilt, yaw_between
from tampcli.geometry.placements import is_on
from tampcli.geometry.poses import Pose
from tampcli.geometry.scene_file import load_scene

KITCHEN = Path(__file__).resolve().parents[2] / "examples" / "kitchen"
POSE = Pose.from_rpy((0.45, -0.25, 0.75), (0.0, 0.0, 0.3))


def _spread(values):
    mean = sum(values) / len(values)
    return math.sqrt(sum((v - mean) ** 2 for v in values) / len(values))


def test_pose_noise_moves_x_y_and_yaw_by_its_sigmas_and_never_height_or_tilt():
    rng = random.Random(0)
    noise = NoiseModel(pose_sigma=0.01, angle_sigma=0.05)
    seen = [observe(POSE, noise, rng) for _ in range(2000)]
    assert _spread([p.position[0] for p in seen]) == pytest.approx(0.01, rel=0.1)
    assert _spread([p.position[1] for p in seen]) == pytest.approx(0.01, rel=0.1)
    assert _spread([yaw_between(p, POSE) for p in seen]) > 0.02
    assert all(p.position[2] == POSE.position[2] and tilt(p) < 1e-9 for p in seen)


def test_without_pose_noise_the_robot_sees_the_truth():
    assert observe(POSE, NoiseModel(), random.Random(0)) == POSE


def test_grasp_noise_shifts_and_turns_the_object_in_the_hand_and_pose_noise_does_not():
    rng = random.Random(1)
    shifted = [grasp_offset(POSE, NoiseModel(grasp_sigma=0.005, grasp_angle_sigma=0.1), rng) for _ in range(500)]
    assert _spread([p.position[0] for p in shifted]) == pytest.approx(0.005, rel=0.15)
    assert max(yaw_between(p, POSE) for p in shifted) > 0.1
    assert grasp_offset(POSE, NoiseModel(pose_sigma=0.02), rng) == POSE


def test_slip_fails_grasps_at_its_rate():
    rng = random.Random(2)
    assert sum(slips(NoiseModel(slip=0.3), rng) for _ in range(5000)) == pytest.approx(1500, rel=0.1)
    assert not any(slips(NoiseModel(), rng) for _ in range(100))
    assert all(slips(NoiseModel(slip=1.0), rng) for _ in range(100))


def test_a_disturbance_pushes_an_object_across_its_surface_clear_of_the_others():
    scene = load_scene(KITCHEN / "scene.json")
    poses = {b.name: b.pose for b in scene.movable}
    table = scene.place("table")
    for seed in range(20):
        pose = disturbed_pose(scene, "cup", poses, random.Random(seed))
        assert pose is not None
        moved = math.dist(pose.position[:2], poses["cup"].position[:2])
        assert DISTURB_DISTANCE[0] - 1e-9 <= moved <= DISTURB_DISTANCE[1] + 1e-9
        assert is_on(scene.body("cup"), pose, table)
        assert math.dist(pose.position[:2], poses["plate"].position[:2]) > 0.05


def test_a_closer_look_sees_with_its_own_sigma_or_a_fifth_of_the_pose_noise():
    default = NoiseModel(pose_sigma=0.01, angle_sigma=0.05).looking()
    assert (default.pose_sigma, default.angle_sigma) == pytest.approx((0.002, 0.01))
    told = NoiseModel(pose_sigma=0.01, angle_sigma=0.05, look_sigma=0.001, look_angle_sigma=0.0).looking()
    assert (told.pose_sigma, told.angle_sigma) == (0.001, 0.0)
    assert NoiseModel(pose_sigma=0.01, look_sigma=0.001).to_json()["look_sigma"] == 0.001


STACKING = Path(__file__).resolve().parents[2] / "examples" / "stacking"


def _stacking_with_b1_moved():
    """examples/stacking's scene with b1-top as wide as a tray (room to push b3 across it), b1
    moved 20 cm from its start and b3 on its top there."""
    from dataclasses import replace

    from tampcli.geometry.placements import stable_pose, surface_at

    scene = load_scene(STACKING / "scene.json")
    scene = replace(scene, surfaces=tuple(replace(s, size=(0.4, 0.4)) if s.name == "b1-top" else s
                                          for s in scene.surfaces))
    poses = {b.name: b.pose for b in scene.movable}
    poses["b1"] = Pose(((0.55, -0.05, poses["b1"].position[2])), poses["b1"].orientation)
    top = surface_at(scene, scene.place("b1-top"), poses["b1"])
    poses["b3"] = stable_pose(scene.body("b3"), top, 0.0, 0.0, 0.0)
    return scene, poses, top


def test_a_disturbance_pushes_an_object_across_the_top_of_a_moved_block_where_the_block_is_now():
    scene, poses, top = _stacking_with_b1_moved()
    pushed = [disturbed_pose(scene, "b3", poses, random.Random(seed)) for seed in range(10)]
    assert all(p is not None and is_on(scene.body("b3"), p, top) for p in pushed)
    moved = [math.dist(p.position[:2], poses["b3"].position[:2]) for p in pushed]
    assert min(moved) >= DISTURB_DISTANCE[0] - 1e-9
    # b1 is under b3, not in its way: a push shorter than their radii plus the clearance is fine
    assert min(moved) < 0.08
