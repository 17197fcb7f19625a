"""The pybullet world: joints, configurations, held objects, and no state leaking out of queries."""
import json
import math

import pytest
from scenes import PANDA_TABLE

from tampcli.geometry.poses import Pose
from tampcli.geometry.scene_file import parse_scene


def test_joints_limits_and_tool(world):
    assert world.joint_names == tuple(f"panda_joint{i}" for i in range(1, 8))
    j4 = world.joints[3]
    assert (j4.lower, j4.upper) == (pytest.approx(-3.1416), 0.0)
    assert [j.max_velocity for j in world.joints] == pytest.approx([2.175] * 4 + [2.61] * 3)
    assert world.joints[1].max_acceleration == 7.5
    assert world.link_names[world.ee_link] == "panda_grasptarget"
    assert world.conf() == pytest.approx(world.start_conf)
    tool = world.tool_pose()
    assert tool.apply((0, 0, 1))[2] < tool.position[2]          # the hand points down at the start
    assert 0.2 < tool.position[0] < 0.5 and tool.position[2] > 0.9


def test_queries_leave_the_world_as_it_was(world):
    before = world.snapshot()
    q = (0.3, 0.2, -0.1, -2.0, 0.1, 2.0, 0.5)
    world.tool_pose(q)
    world.checker.conf_free(q)
    world.checker.contacts(q)
    world.checker.pose_free("box", Pose.translation(0.1, 0.1, 0.75))
    with world.placed(poses={"cup": Pose.translation(0.4, 0.4, 0.75)}, conf=q, park_others=True):
        assert world.conf() == pytest.approx(q)
        assert world.pose("box").position[0] > 100          # parked out of the way
    assert world.snapshot() == before


def test_saved_restores_even_on_errors(world):
    before = world.snapshot()
    with pytest.raises(RuntimeError), world.saved():
        world.set_conf([0.0] * 7)
        world.set_pose("box", Pose.translation(1, 1, 1))
        raise RuntimeError
    assert world.snapshot() == before


def test_a_held_object_moves_with_the_hand(world):
    grasp = Pose((0, 0, 0.03), (1, 0, 0, 0))                   # the tool pointing down onto the box
    with world.saved():
        world.attach(world.attachment_for("box", grasp))
        for q in [world.start_conf, (0.5, 0.1, 0.0, -2.2, 0.0, 2.3, 0.8)]:
            world.set_conf(q)
            expected = world.tool_pose() * grasp.inverse()
            dpos, dang = world.pose("box").distance(expected)
            assert dpos < 1e-6 and dang < 1e-5
        world.detach()
        world.set_conf(world.start_conf)
        assert world.pose("box").distance(expected)[0] < 1e-6      # released: it stays


def test_kuka_loads_with_its_preset(make_world):
    w = make_world('{"robot": {"urdf": "kuka_iiwa/model.urdf", "base": [0, 0, 0]}}')
    assert len(w.joints) == 7 and w.joints[0].max_velocity == 1.71
    assert w.checker.conf_free(w.start_conf)
    flange = w.link_pose(w.ee_link)
    assert math.dist(flange.apply((0, 0, 0.045)), w.tool_pose().position) < 1e-9


def test_non_planning_joints_held_where_start_says(make_world):
    scene = json.loads(json.dumps(PANDA_TABLE))
    scene["robot"].update(joints=["panda_joint1"], start={"panda_joint1": 0.5, "panda_joint2": 1.0})
    w = make_world(json.dumps(scene))
    assert w.start_conf == (0.5,)
    assert w.p.getJointState(w.robot_id, 1, physicsClientId=w.client)[0] == pytest.approx(1.0)


def test_two_worlds_do_not_share_state(make_world):
    text = json.dumps(PANDA_TABLE)
    a, b = make_world(text), make_world(text)
    assert a.client != b.client
    a.set_pose("box", Pose.translation(0, 0, 3))
    assert b.pose("box").position == pytest.approx((0.5, 0.2, 0.75))
    assert parse_scene(text).body("box").pose == b.pose("box")
