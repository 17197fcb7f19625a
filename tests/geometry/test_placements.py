"""Placements: upright, on the surface or in the region, clear of the fixed bodies."""
import random

import pytest

from tampcli.geometry.placements import footprint, is_on, sample_placements
from tampcli.geometry.poses import Pose


@pytest.mark.parametrize("obj, place", [("box", "table"), ("cup", "counter"), ("box", "corner")])
def test_placements_are_stable_and_free(world, obj, place):
    rng = random.Random(1)
    surface, body = world.scene.place(place), world.scene.body(obj)
    poses = [p for p, _ in zip(sample_placements(world, obj, surface, rng), range(10))]
    assert len(poses) == 10
    for pose in poses:
        assert is_on(body, pose, surface)
        assert world.checker.pose_free(obj, pose, [b.name for b in world.scene.fixed])
        assert pose.position[2] == pytest.approx(surface.pose.position[2] + 0.05)
        if surface.within:
            assert is_on(body, pose, world.scene.place(surface.within))
    assert world.pose(obj) == world.scene.body(obj).pose


def test_placements_avoid_obstacles(wall_world):
    rng = random.Random(2)
    table = wall_world.scene.place("table")
    for pose, _ in zip(sample_placements(wall_world, "box", table, rng), range(30)):
        assert wall_world.checker.pose_free("box", pose, ["wall"])
        assert wall_world.checker.pose_free("box", pose, ["table"])


def test_is_on_rejects_poses_off_the_surface(world):
    body, table = world.scene.body("box"), world.scene.place("table")
    assert is_on(body, world.pose("box"), table)
    assert not is_on(body, Pose.translation(0.5, 0.2, 0.9), table)                 # floating
    assert not is_on(body, Pose.translation(0.9, 0.0, 0.75), table)                # over the edge
    assert not is_on(body, Pose.from_rpy((0.5, 0.2, 0.75), (1.0, 0.0, 0.0)), table)  # tipped over


def test_footprint_turns_with_the_box(world):
    box = world.scene.body("box")
    assert footprint(box, 0.0) == pytest.approx((0.025, 0.025))
    assert footprint(box, 0.785398)[0] == pytest.approx(0.025 * 2 ** 0.5)


def test_too_small_a_surface_gives_nothing(world):
    from dataclasses import replace
    tiny = replace(world.scene.place("table"), size=(0.03, 0.03))
    assert list(sample_placements(world, "box", tiny, random.Random(0), max_failures=5)) == []


def test_placements_keep_off_the_robot_base(world):
    base = world.scene.robot.base
    on_the_mount = Pose.translation(base.position[0], base.position[1], 0.75)
    assert not world.checker.pose_free("box", on_the_mount, ["robot"])
    rng = random.Random(4)
    table = world.scene.place("table")
    for pose, _ in zip(sample_placements(world, "box", table, rng), range(40)):
        assert world.checker.pose_free("box", pose, ["robot"])
