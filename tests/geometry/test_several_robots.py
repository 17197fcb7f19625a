"""Scenes of several robots: the `robots` section, one World per arm over one client, each arm's
validity check seeing the others where they stand, and the streams that take the arm first."""
import json
import math
import random
from pathlib import Path

import pytest

from tampcli.lang.errors import SourceError

pytest.importorskip("pybullet", reason="the robots' URDFs come from pybullet_data")

from tampcli.geometry.ik import InverseKinematics
from tampcli.geometry.poses import Pose, quat_from_rpy
from tampcli.geometry.scene_file import parse_scene
from tampcli.geometry.world import World

HANDOVER = Path(__file__).resolve().parents[2] / "examples" / "handover" / "scene.json"


def two_arms(**right) -> str:
    """Two Pandas 1.2 m apart facing each other, a box on a table between them."""
    return json.dumps({
        "robots": [{"name": "left", "model": "panda", "base": [0, 0, 0.7]},
                   {"name": "right", "model": "panda", "base": {"xyz": [1.2, 0, 0.7], "rpy_deg": [0, 0, 180]},
                    **right}],
        "fixed": [{"name": "table", "box": [0.8, 0.6, 0.7], "pose": [0.6, 0, 0.35]}],
        "movable": [{"name": "box", "box": [0.05, 0.05, 0.05], "pose": [0.6, 0.2, 0.725]}],
        "surfaces": [{"name": "table"}]})


def errors(text: str) -> list[str]:
    with pytest.raises(SourceError) as e:
        parse_scene(text, "scene.json")
    return [d.message for d in e.value.diagnostics]


def test_robots_are_read_in_order_each_with_its_name_and_the_first_is_the_robot():
    scene = parse_scene(two_arms(), "scene.json")
    assert [r.name for r in scene.robots] == ["left", "right"]
    assert scene.robot is scene.robots[0] and scene.robot_named("right") is scene.robots[1]
    assert all(r.urdf.endswith("franka_panda/panda.urdf") for r in scene.robots)   # "model": "panda"
    assert scene.robots[1].base.position == (1.2, 0.0, 0.7)
    assert scene.names()["left"] == scene.names()["right"] == "robot"


def test_a_single_robot_is_one_robot_named_robot():
    scene = parse_scene(json.dumps({"robot": {"model": "panda"}}), "scene.json")
    assert [r.name for r in scene.robots] == ["robot"]


@pytest.mark.parametrize("change, message", [
    (lambda s: s.update(robot={"model": "panda"}), "the scene gives both 'robot' and 'robots'"),
    (lambda s: s["robots"][1].pop("name"), "robot 'right'"),
    (lambda s: s["robots"][1].update(name="left"), "the name 'left' is already used"),
    (lambda s: s["robots"][1].update(name="box"), None),
    (lambda s: s["robots"][1].update(model="ur5"), "unknown model 'ur5'"),
    (lambda s: s["robots"][1].update(urdf="franka_panda/panda.urdf"), "gives both 'urdf' and 'model'"),
    (lambda s: s.update(robots=[]), "'robots' is empty"),
])
def test_each_mistake_in_robots_is_an_error(change, message):
    scene = json.loads(two_arms())
    change(scene)
    found = errors(json.dumps(scene))
    if message == "robot 'right'":        # without its name the entry is robots[1]
        assert any("has no 'name' field" in m for m in found), found
    elif message is None:                  # a robot named like a body: one namespace
        assert any("already used" in m for m in found), found
    else:
        assert any(message in m for m in found), found


@pytest.fixture(scope="module")
def arms():
    w = World(parse_scene(two_arms(), "scene.json"))
    yield w
    w.close()


def test_each_robot_has_its_own_world_over_one_client(arms):
    left, right = arms.arm("left"), arms.arm("right")
    assert left is arms and left.client == right.client and left.robot_id != right.robot_id
    assert left.others == (right,) and right.others == (left,)
    assert left.joint_names == right.joint_names and left.start_conf == right.start_conf
    # the same start configuration, the arms facing each other: the hands far apart, mirrored
    a, b = left.tool_pose().position, right.tool_pose().position
    assert a[0] == pytest.approx(1.2 - b[0], abs=1e-6) and a[2] == pytest.approx(b[2], abs=1e-6)


def reaching(world, x: float, z: float = 0.95) -> tuple:
    """A configuration of `world`'s arm that puts its hand at (x, 0, z) in the world, top down."""
    target = Pose((x, 0.0, z), quat_from_rpy(math.pi, 0, 0))
    q = InverseKinematics(world).solve(target, random.Random(0), collision_free=False)
    assert q is not None
    return q


def test_an_arms_check_sees_the_other_robot_where_it_stands(arms):
    left, right = arms.arm("left"), arms.arm("right")
    q_left = reaching(left, 0.6)
    assert left.checker.conf_free(q_left)                # the right arm at its start: far away
    with left.placed(arms={"right": reaching(right, 0.6)}):
        assert not left.checker.conf_free(q_left)        # both hands at one point
        contacts = left.checker.contacts(q_left)
        assert any(c.a.startswith("right/") or c.b.startswith("right/") for c in contacts), contacts
    assert right.conf() == right.start_conf                # placed() puts the other arm back
    assert left.checker.conf_free(q_left)


@pytest.mark.parametrize("name, x", [("left", 0.5), ("right", 0.7)])
def test_every_arm_still_collides_with_the_fixed_bodies(arms, name, x):
    arm = arms.arm(name)         # each checker's set-up leaves the other robots robots, not obstacles
    assert arm.checker.conf_free(reaching(arm, x))
    assert not arm.checker.conf_free(reaching(arm, x, z=0.65))       # the hand 5 cm into the table


def test_a_snapshot_restores_the_other_robots(arms):
    left, right = arms.arm("left"), arms.arm("right")
    with left.saved():
        right.set_conf(reaching(right, 0.6))
    assert right.conf() == pytest.approx(right.start_conf)


def test_an_arms_trajectory_names_its_robot(arms):
    from tampcli.geometry.trajectory import Trajectory, timed

    right = arms.arm("right")
    t = timed(right, [right.start_conf, reaching(right, 0.8)])
    assert t.robot == "right" and Trajectory.from_json(t.to_json()).robot == "right"
    assert arms.arm_for(t) is right


def test_the_streams_take_the_arm_first_and_plan_around_the_other_robot():
    from tampcli.geometry.streams import GeometricStreams

    g = GeometricStreams.from_file(HANDOVER)
    try:
        code, values = g.streams(), g.values()
        assert {"q0-left", "q0-right"} <= set(values) and "q0" not in values
        left, right = g.world.arm("left"), g.world.arm("right")
        q_left, q_right = reaching(left, 0.6), reaching(right, 0.6)
        home = values["q0-left"]
        # the left arm to the stand: free with the right arm at home, blocked with it over the stand
        free = next(t for t in code["plan-free-motion"]("left", home, q_left,
                                                        fluents=[("at-conf", "right", values["q0-right"])]) if t)
        assert free.robot == "left"
        assert code["test-cfree-traj-conf"](free, "right", values["q0-right"])
        assert not code["test-cfree-traj-conf"](free, "right", q_right)
        assert code["test-cfree-traj-conf"](free, "left", q_left)        # no obstacle to itself
        blocked = list(code["plan-free-motion"]("left", home, q_left, fluents=[("at-conf", "right", q_right)]))
        assert not any(blocked)
    finally:
        g.close()


def test_another_robots_load_moves_with_it_and_is_put_back(arms):
    from tampcli.geometry.grasps import box_grasps

    left, right = arms.arm("left"), arms.arm("right")
    start = arms.pose("box")
    grasp = next(g for g in box_grasps("box", arms.scene.body("box").shape, right.robot.gripper) if g.kind == "top")
    held = right.attachment_for("box", grasp.tool_in_object, grasp.width)
    q = reaching(right, 0.7)
    with left.placed(arms={"right": q}, holding={"right": held}, park_others=True):
        assert right.attachment == held                   # held, so not parked with the free objects
        hangs = right.link_pose(right.ee_link) * held.object_in_link
        assert arms.pose("box").distance(hangs)[0] < 1e-6
        # the left hand where the right one holds the box: it meets the box too, an obstacle there
        contacts = left.checker.contacts(reaching(left, 0.7, z=0.95 - 0.03))
        assert any("box" in (c.a, c.b) for c in contacts), contacts
    assert right.attachment is None and right.conf() == pytest.approx(right.start_conf)
    assert arms.pose("box").distance(start)[0] < 1e-9


def test_the_motion_streams_read_the_other_robots_from_the_fluents():
    from tampcli.geometry.grasps import Grasp
    from tampcli.geometry.streams import GeometricStreams

    g = GeometricStreams.from_file(HANDOVER)
    try:
        grasp = next(iter(g.sample_grasp("box")))
        fluents = [("at-conf", "left", (0.0,) * 7), ("AtConf", "right", (0.1,) * 7),
                   ("at-grasp", "right", "box", grasp), ("at-pose", "box", None)]
        assert g._confs(fluents, "left") == {"right": (0.1,) * 7}
        assert set(g._held(fluents, "left")) == {"right"} and g._held(fluents, "right") == {}
        assert g._held(fluents, "left")["right"].body == "box" and isinstance(grasp, Grasp)
    finally:
        g.close()
