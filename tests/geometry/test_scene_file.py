"""Scene files: what a good one gives, and a located error for each kind of mistake."""
import json
import math

import pytest
from scenes import PANDA_TABLE, panda_table

from tampcli.geometry.scene import Box, Cylinder
from tampcli.geometry.scene_file import load_scene, parse_scene
from tampcli.lang.errors import SourceError, UsageError

pytest.importorskip("pybullet", reason="the robots' URDFs come from pybullet_data")


def errors(text: str) -> list:
    with pytest.raises(SourceError) as e:
        parse_scene(text, "scene.json")
    return e.value.diagnostics


def line_col(text: str, needle: str) -> tuple[int, int]:
    """Where a piece of text starts in the file (1-based), to compare with error locations."""
    index = text.index(needle)
    line = text.count("\n", 0, index) + 1
    return line, index - (text.rfind("\n", 0, index) + 1) + 1


def test_a_panda_scene_with_its_defaults():
    scene = parse_scene(panda_table(), "scene.json")
    robot = scene.robot
    assert robot.urdf.endswith("franka_panda/panda.urdf")
    assert robot.joints == tuple(f"panda_joint{i}" for i in range(1, 8))
    assert robot.end_effector == "panda_grasptarget"
    assert robot.gripper.max_opening == pytest.approx(0.07)
    assert robot.base.position == (0.0, 0.0, 0.7)
    assert scene.body("box").shape == Box((0.05, 0.05, 0.1)) and scene.body("box").mass == 0.2
    assert scene.body("cup").shape == Cylinder(0.03, 0.1)
    table = scene.place("table")
    assert table.pose.position == pytest.approx((0.3, 0.0, 0.7)) and table.size == (1.2, 1.4)
    corner = scene.place("corner")
    assert corner.within == "table" and corner.pose.position == pytest.approx((0.65, -0.45, 0.7))
    assert scene.names() == {"robot": "robot", "table": "surface", "counter": "surface", "box": "movable",
                             "cup": "movable", "corner": "region"}


def test_poses_in_every_form():
    scene = json.loads(panda_table())
    scene["movable"][0]["pose"] = {"xyz": [0.5, 0.2, 0.75], "rpy_deg": [0, 0, 90]}
    scene["movable"][1]["pose"] = {"xyz": [0.5, -0.2, 0.75], "quat": [0, 0, 2, 2]}
    s = parse_scene(json.dumps(scene))
    a, b = s.body("box").pose, s.body("cup").pose
    assert a.distance(b)[1] == pytest.approx(0.0, abs=1e-6)      # both a quarter turn about z
    assert a.orientation == pytest.approx((0, 0, math.sqrt(0.5), math.sqrt(0.5)))


def test_a_surface_on_a_movable_object_lies_on_it_where_it_starts():
    scene = json.loads(panda_table())
    scene["movable"][0]["pose"] = {"xyz": [0.5, 0.2, 0.75], "rpy_deg": [0, 0, 30]}
    scene["surfaces"].append({"name": "box-top", "body": "box"})
    s = parse_scene(json.dumps(scene))
    top = s.place("box-top")
    assert top.body == "box" and top.size == pytest.approx((0.05, 0.05))
    assert top.pose.position == pytest.approx((0.5, 0.2, 0.8))          # the box's top face
    assert top.pose.distance(s.body("box").pose)[1] == pytest.approx(0.0, abs=1e-9)   # turned with it
    assert s.names()["box-top"] == "surface"


def test_a_surface_may_not_take_a_movable_objects_name():
    scene = json.loads(panda_table())
    scene["surfaces"].append({"name": "box"})
    text = json.dumps(scene)
    found = errors(text)
    assert len(found) == 1 and "already used" in found[0].message


def test_the_grasp_force_and_pad_offset_are_the_presets_unless_the_scene_gives_them():
    panda = parse_scene(panda_table(), "scene.json").robot.gripper
    assert (panda.force, panda.pad_offset) == (70.0, 0.0011)
    # another gripper field given: the preset's force and pad offset stay
    deeper = parse_scene(panda_table(gripper={"depth": 0.03}), "scene.json").robot.gripper
    assert (deeper.depth, deeper.force, deeper.pad_offset, deeper.palm) == (0.03, 70.0, 0.0011, 0.039)
    assert parse_scene(panda_table(gripper={"palm": 0}), "scene.json").robot.gripper.palm == 0.0
    assert (panda.pad_width, deeper.pad_width) == (0.0175, 0.0175)
    assert parse_scene(panda_table(gripper={"pad_width": 0.02}), "scene.json").robot.gripper.pad_width == 0.02
    assert errors(panda_table(gripper={"pad_width": -0.01}))
    own = parse_scene(panda_table(gripper={"force": 20, "pad_offset": 0.002}), "scene.json").robot.gripper
    assert (own.force, own.pad_offset) == (20.0, 0.002)
    assert own.closed(0.05) == pytest.approx((0.027, 0.027))
    suction = parse_scene('{"robot": {"model": "kuka_iiwa", "gripper": {"force": 50}}}').robot.gripper
    assert suction.joints == () and suction.force == 50.0


def test_kuka_out_of_the_box():
    s = parse_scene('{"robot": {"urdf": "kuka_iiwa/model.urdf"}}')
    assert s.robot.end_effector == "lbr_iiwa_link_7" and s.robot.gripper.joints == ()
    assert math.isinf(s.robot.gripper.max_opening)


@pytest.mark.parametrize("change, needle, words", [
    (lambda s: s["robot"].update(bsae=[0, 0, 0]), '"bsae"', "unknown field 'bsae' in the robot"),
    (lambda s: s["fixed"][0].update(box=[1, -1, 1]), "-1", "must be positive"),
    (lambda s: s["movable"][1].update(name="box"), '"box", "cylinder"', "already used"),
    (lambda s: s["movable"][0].update(urdf="x.urdf") or s["movable"][0].pop("box"), '"x.urdf"',
     "must be a box or a cylinder"),
    (lambda s: s["robot"].update(urdf="nowhere/robot.urdf"), '"nowhere/robot.urdf"', "no URDF file"),
    (lambda s: s["surfaces"].append({"name": "shelf"}), '"shelf"', "'shelf', which is not a body of the scene"),
    (lambda s: s["surfaces"].append({"name": "lid", "body": "bx"}), '"bx"', "'bx', which is not a body"),
    (lambda s: s["regions"][0].update(size=[3, 3]), "[3, 3]", "reaches past the edge"),
    (lambda s: s["movable"][1].update(pose={"xyz": [0, 0, 0], "rpy": [0, 0, 0], "quat": [0, 0, 0, 1]}),
     '"quat"', "gives both 'rpy' and 'quat'"),
    (lambda s: s["movable"][1].update(color=[1, 0]), "[1, 0]", "3 or 4 numbers"),
    (lambda s: s.update(version=2), "2", "version 2 is not supported"),
    (lambda s: s["robot"].update(gripper={"force": -5}), "-5", "'force' of the gripper must be positive"),
    (lambda s: s["robot"].update(gripper={"force": "strong"}), '"strong"', "'force' of the gripper must be a number"),
    (lambda s: s["robot"].update(gripper={"pad_offset": 0.04}), "0.04", "never close on anything"),
    (lambda s: s["robot"].update(gripper={"joints": [], "open": [], "pad_offset": 0.001}), "0.001",
     "no finger joints, so no pads"),
])
def test_each_mistake_is_located(change, needle, words):
    scene = json.loads(json.dumps(PANDA_TABLE))
    change(scene)
    text = json.dumps(scene)
    found = errors(text)
    assert len(found) == 1, [d.render() for d in found]
    d = found[0]
    assert words in d.message
    assert d.loc.file == "scene.json"
    assert (d.loc.line, d.loc.col) == line_col(text, needle), d.render()
    assert d.source_line is not None and d.render().startswith(f"scene.json:{d.loc.line}:{d.loc.col}: error:")


def test_all_mistakes_at_once_with_a_hint():
    text = '{"robot": {"urdf": "franka_panda/panda.urdf", "bsae": []},\n "fixed": [{"name": "t", "box": [1, 1]}]}'
    found = errors(text)
    assert [(d.loc.line, d.loc.col) for d in found] == [(1, 47), (2, 33)]
    assert found[0].hint == "did you mean 'base'?"


def test_missing_file_is_a_usage_error(tmp_path):
    with pytest.raises(UsageError):
        load_scene(tmp_path / "none.json")


def test_urdf_found_next_to_the_scene(tmp_path):
    import shutil

    from tampcli.geometry.robots import pybullet_data_path
    shutil.copy(pybullet_data_path() / "cube.urdf", tmp_path / "crate.urdf")
    (tmp_path / "scene.json").write_text(json.dumps({
        "robot": {"urdf": "kuka_iiwa/model.urdf"},
        "fixed": [{"name": "crate", "urdf": "crate.urdf", "scale": 0.5, "pose": [1, 0, 0.25]}],
        "surfaces": [{"name": "lid", "body": "crate", "pose": [0, 0, 0.25], "size": [0.4, 0.4]}]}))
    scene = load_scene(tmp_path / "scene.json")
    assert scene.body("crate").shape.path == str((tmp_path / "crate.urdf").resolve())
    assert scene.place("lid").pose.position == pytest.approx((1, 0, 0.5))


def test_errors_found_in_the_urdf_point_at_the_scene(make_world):
    text = panda_table(joints=["panda_joint1", "panda_joint9"])
    with pytest.raises(SourceError) as e:
        make_world(text)
    d = e.value.first
    assert "no joint 'panda_joint9'" in d.message and "panda_joint7" in d.hint
    assert (d.loc.line, d.loc.col) == line_col(text, '"panda_joint9"')

    text = panda_table(start={"panda_joint4": 1.0})
    with pytest.raises(SourceError) as e:
        make_world(text)
    assert "outside its limits" in e.value.first.message
    assert (e.value.first.loc.line, e.value.first.loc.col) == line_col(text, '"panda_joint4"')
