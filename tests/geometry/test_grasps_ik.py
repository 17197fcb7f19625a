"""Grasps from shapes, and IK that reaches them: verified by forward kinematics, within limits, free."""
import math
import random

import pytest

from tampcli.geometry.grasps import CYLINDER_BATCH, box_grasps, closing_width, cylinder_grasp, sample_grasps
from tampcli.geometry.ik import InverseKinematics
from tampcli.geometry.poses import quat_rotate
from tampcli.geometry.robots import PANDA, GripperSpec
from tampcli.geometry.scene import Box, Cylinder


def axis(pose, v):
    return quat_rotate(pose.orientation, v)


def test_flat_objects_are_grasped_from_the_top_only():
    # a plate 2 cm thick: the hand, grasping it from the side, would go through the counter
    plate = box_grasps("plate", Box((0.06, 0.16, 0.02)), PANDA.gripper)
    assert plate and {g.kind for g in plate} == {"top"}
    assert {g.kind for g in box_grasps("b", Box((0.06, 0.06, 0.06)), PANDA.gripper)} == {"top", "side"}
    coin = Cylinder(0.03, 0.04)
    assert cylinder_grasp("c", coin, PANDA.gripper, "side", 0.0) is None
    assert cylinder_grasp("c", coin, PANDA.gripper, "top", 0.0) is not None
    no_clearance = GripperSpec(PANDA.gripper.joints, PANDA.gripper.open, PANDA.gripper.max_opening,
                               PANDA.gripper.depth, 0.0)
    assert cylinder_grasp("c", coin, no_clearance, "side", 0.0) is not None


def test_the_width_between_the_fingers_is_read_back_from_the_grasp_pose():
    # what validate and replay close the fingers to, knowing only where the tool is on the object
    box, can = Box((0.05, 0.06, 0.1)), Cylinder(0.03, 0.12)
    grasps = [(box, g) for g in box_grasps("b", box, PANDA.gripper)]
    grasps += [(can, cylinder_grasp("c", can, PANDA.gripper, kind, a)) for kind in ("top", "side") for a in (0.0, 1.0)]
    assert {g.width for _, g in grasps} == {0.05, 0.06}
    for shape, g in grasps:
        assert closing_width(shape, g.tool_in_object) == pytest.approx(g.width, abs=1e-9)


def test_box_grasps_fit_the_gripper():
    grasps = box_grasps("b", Box((0.05, 0.06, 0.1)), PANDA.gripper)
    assert {g.kind for g in grasps} == {"top", "side"}
    assert all(g.width <= PANDA.gripper.max_opening for g in grasps)
    assert len(grasps) == 4 + 8
    # Too wide across one axis: only the grasps closing across the other remain.
    narrow = box_grasps("b", Box((0.05, 0.2, 0.1)), PANDA.gripper)
    assert narrow and all(g.width == pytest.approx(0.05) for g in narrow)
    assert box_grasps("b", Box((0.2, 0.2, 0.1)), PANDA.gripper) == []


def test_grasp_geometry():
    top = box_grasps("b", Box((0.05, 0.05, 0.1)), PANDA.gripper, kinds=("top",))[0]
    assert axis(top.tool_in_object, (0, 0, 1)) == pytest.approx((0, 0, -1), abs=1e-12)     # pointing down
    assert top.tool_in_object.position == pytest.approx((0, 0, 0.05 - 0.02))                # 2 cm deep
    # The pre-grasp is straight back along the approach axis.
    back = top.approach_in_object.position
    assert back == pytest.approx((0, 0, 0.03 + 0.08))
    side = cylinder_grasp("c", Cylinder(0.03, 0.1), PANDA.gripper, "side", math.pi / 2)
    assert axis(side.tool_in_object, (0, 0, 1)) == pytest.approx((0, 1, 0), abs=1e-12)      # towards +y
    assert abs(axis(side.tool_in_object, (0, 1, 0))[2]) < 1e-12                            # fingers level
    assert side.approach_in_object.position[2] == pytest.approx(0.08)                     # and raised


def test_a_cylinder_is_grasped_from_the_side_across_its_axis():
    # a flat pad meets a cylinder on the line through its axis: stopping short, the fingers close
    # on a chord, and the cylinder turns in the hand about the line between them
    cup = Cylinder(0.03, 0.1)
    for heading in (0.0, 1.0, -2.5):
        side = cylinder_grasp("c", cup, PANDA.gripper, "side", heading)
        assert side.tool_in_object.position == pytest.approx((0, 0, 0), abs=1e-12)
        assert closing_width(cup, side.tool_in_object) == pytest.approx(0.06)
    # a box's face is flat: its side grasps go as deep as the hand allows, up to its middle
    box = box_grasps("b", Box((0.05, 0.05, 0.1)), PANDA.gripper, kinds=("side",))[0]
    assert math.hypot(*box.tool_in_object.position[:2]) == pytest.approx(0.0, abs=1e-12)
    deep = box_grasps("b", Box((0.08, 0.05, 0.12)), PANDA.gripper, kinds=("side",))[0]
    assert math.hypot(*deep.tool_in_object.position[:2]) == pytest.approx(0.04 - (PANDA.gripper.palm - 0.005))


def test_top_grasps_go_the_grippers_depth_at_most_to_the_middle():
    # deeper top grasps held no better in physics, and stacked blocks held at their middle turned
    # in the hand when put down: a top grasp goes the gripper's depth (side grasps go deeper)
    for height in (0.1, 0.14):
        top = cylinder_grasp("c", Cylinder(0.03, height), PANDA.gripper, "top", 0.0)
        assert height / 2 - top.tool_in_object.position[2] == pytest.approx(PANDA.gripper.depth)
    low = box_grasps("b", Box((0.05, 0.05, 0.03)), PANDA.gripper, kinds=("top",))[0]
    assert low.tool_in_object.position[2] == pytest.approx(0.0)
    suction = box_grasps("b", Box((0.05, 0.05, 0.1)), GripperSpec(), kinds=("top",))[0]
    assert suction.tool_in_object.position[2] == pytest.approx(0.05)


def test_suction_and_cylinders():
    suction = GripperSpec()
    assert cylinder_grasp("c", Cylinder(0.03, 0.1), suction, "side", 0.0) is None
    grasps = sample_grasps("c", Cylinder(0.03, 0.1), suction, random.Random(0))
    assert all(next(grasps).kind == "top" for _ in range(5))
    wide = sample_grasps("c", Cylinder(0.1, 0.1), PANDA.gripper, random.Random(0))
    assert next(wide, None) is None


@pytest.mark.parametrize("name", ["box", "cup"])
def test_ik_reaches_grasps_within_a_millimetre(world, name):
    ik = InverseKinematics(world)
    rng = random.Random(7)
    body, pose = world.scene.body(name), world.pose(name)
    reached = 0
    for grasp, _ in zip(sample_grasps(name, body.shape, world.scene.robot.gripper, rng), range(6)):
        target = grasp.tool_pose(pose)
        q = ik.solve(target, rng)
        if q is None:
            continue
        reached += 1
        dpos, dang = world.tool_pose(q).distance(target)
        assert dpos < 1e-3 and dang < 1e-2
        assert world.within_limits(q)
        assert world.checker.conf_free(q)
    assert reached >= 3
    assert world.conf() == pytest.approx(world.start_conf)


def test_unreachable_pose_gives_none(world):
    from tampcli.geometry.poses import Pose
    ik = InverseKinematics(world)
    assert ik.solve(Pose.translation(3.0, 0.0, 1.0), random.Random(0)) is None


def hand_path(world, a, b) -> float:
    """How far the tool travels along the straight joint-space motion a -> b (m)."""
    from tampcli.geometry import paths
    return paths.path_length([world.tool_pose(q).position for q in paths.segment(a, b)])


def grasp_targets(world, name, count):
    rng = random.Random(5)
    body, pose = world.scene.body(name), world.pose(name)
    return [g.tool_pose(pose) for g, _ in zip(sample_grasps(name, body.shape, world.scene.robot.gripper, rng),
                                               range(count))]


def test_ik_seeded_from_the_current_configuration_moves_the_hand_less(world):
    """From where the arm holds the box, the cup's grasps: the answers seeded from there are
    reached with a shorter hand path than answers from random seeds."""
    from tampcli.geometry.ik import IkSettings
    anywhere = InverseKinematics(world, IkSettings(spread=None, candidates=1))
    current = InverseKinematics(world).solve(grasp_targets(world, "box", 1)[0], random.Random(0))
    seeded, random_seeded = [], []        # the hand's way beyond the straight distance (m)
    start = world.tool_pose(current).position
    for k, target in enumerate(grasp_targets(world, "cup", 4)):
        near = InverseKinematics(world).solve(target, random.Random(k), seed=current)
        far = next(anywhere.solutions(target, random.Random(k), include_start=False), None)
        straight = math.dist(start, target.position)
        if near is not None and far is not None:
            seeded.append(hand_path(world, current, near) - straight)
            random_seeded.append(hand_path(world, current, far) - straight)
    assert len(seeded) >= 3
    assert sum(seeded) < 0.5 * sum(random_seeded), (seeded, random_seeded)


def test_ik_answers_without_a_seed_stay_near_the_start(world):
    """Seeds drawn about the start, the nearer of two answers first: the first answers lie no
    farther from the start in joint space than the start seed's own, nearer in sum."""
    from tampcli.geometry import paths
    from tampcli.geometry.ik import IkSettings
    targets = grasp_targets(world, "cup", 4) + grasp_targets(world, "box", 4)
    near = InverseKinematics(world)
    start_only = InverseKinematics(world, IkSettings(spread=None, candidates=1))
    pairs = []
    for t in targets:
        a, b = near.solve(t, random.Random(3)), start_only.solve(t, random.Random(3))
        if a is not None and b is not None:
            pairs.append((paths.distance(a, world.start_conf), paths.distance(b, world.start_conf)))
    assert len(pairs) >= 6
    assert all(a <= b + 1e-9 for a, b in pairs), pairs
    assert sum(a for a, _ in pairs) < sum(b for _, b in pairs), pairs


def test_ranked_grasps_come_in_the_rankings_order():
    box, can = Box((0.05, 0.06, 0.1)), Cylinder(0.03, 0.12)

    def yaw_of(g):
        return abs(math.remainder(math.atan2(*axis(g.tool_in_object, (0, 1, 0))[:2]), math.pi))

    ranked = list(sample_grasps("b", box, PANDA.gripper, random.Random(1), rank=yaw_of))
    assert sorted(ranked, key=yaw_of) == ranked and len(ranked) == len(box_grasps("b", box, PANDA.gripper))
    cylinder = sample_grasps("c", can, PANDA.gripper, random.Random(1), rank=yaw_of)
    batches = [[next(cylinder) for _ in range(CYLINDER_BATCH)] for _ in range(3)]
    assert all(sorted(b, key=yaw_of) == b for b in batches)
    assert list(sample_grasps("b", box, PANDA.gripper, random.Random(1))) != ranked    # unranked: shuffled
