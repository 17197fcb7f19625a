"""The hand touching what it grasps: a suction face on the box, fingers closed to its width."""
import json
import random

import pytest

from tampcli.geometry.approach import plan_approach
from tampcli.geometry.checks import first_collision
from tampcli.geometry.grasps import box_grasps
from tampcli.geometry.ik import InverseKinematics

IIWA_TABLE = {
    "version": 1,
    "robot": {"urdf": "kuka_iiwa/model.urdf"},
    "fixed": [{"name": "table", "box": [0.4, 0.6, 0.4], "pose": [0.6, 0, 0.2]}],
    "movable": [{"name": "box", "box": [0.05, 0.05, 0.1], "pose": [0.55, 0, 0.45]},
                {"name": "other", "box": [0.05, 0.05, 0.1], "pose": [0.55, 0.2, 0.45]}],
    "surfaces": [{"name": "table"}],
}


@pytest.fixture(scope="module")
def iiwa(request):
    pytest.importorskip("pybullet", reason="robot worlds need pybullet (the robot extra)")
    from tampcli.geometry.scene_file import parse_scene
    from tampcli.geometry.world import World

    with World(parse_scene(json.dumps(IIWA_TABLE), "scene.json")) as world:
        yield world


def test_the_iiwa_suction_tool_grasps_a_box_from_the_top_with_its_defaults(iiwa):
    world = iiwa
    box = world.scene.body("box")
    top = [g for g in box_grasps("box", box.shape, world.scene.robot.gripper) if g.kind == "top"]
    approach = next(a for g in top if (a := plan_approach(world, InverseKinematics(world), "box", box.pose, g,
                                                           random.Random(0))) is not None)
    q = approach.grasp_conf
    with world.placed(poses={"box": box.pose}):
        # the flange's mesh reaches past the suction face: at the grasp it overlaps the box
        assert not world.checker.compile()(q)
        assert [c.b for c in world.checker.contacts(q)] == ["box"]
        assert world.checker.compile(touching="box")(q) and world.checker.contacts(q, touching="box") == []
        # the exemption is the grasped object's alone
        assert not world.checker.compile(touching="other")(q)
        # and only at the grasp configuration: the same pick's approach, checked without it, collides
        down, _ = approach.executed(holding=False)
        found = first_collision(world, down)
        assert found is not None and found.conf == q
        assert first_collision(world, down, grasp=approach.touching) is None


def test_an_attachment_closes_the_fingers_on_the_object_and_a_release_opens_them(world):
    gripper = world.scene.robot.gripper
    box = world.scene.body("box")
    grasp = next(g for g in box_grasps("box", box.shape, gripper) if g.kind == "top")
    attachment = world.attachment_for("box", grasp.tool_in_object, grasp.width)
    assert attachment.fingers == pytest.approx((grasp.width / 2 + gripper.pad_offset,) * 2)
    assert type(attachment).from_json(json.loads(json.dumps(attachment.to_json()))) == attachment
    with world.placed(attachment=attachment):
        assert world.fingers() == pytest.approx(attachment.fingers)
        # the pads touch the box's faces: neither apart nor inside it by more than half a millimetre
        p, rid = world.p, world.robot_id
        for finger in world.gripper_joints:
            gap = min(c[8] for c in p.getClosestPoints(world.body_ids["box"], rid, 0.05, linkIndexB=finger,
                                                       physicsClientId=world.client))
            assert abs(gap) < 5e-4
    assert world.fingers() == pytest.approx(gripper.open)
    # a suction tool has no fingers to close
    assert world.attachment_for("box", grasp.tool_in_object).fingers == ()
