"""A robot plan's run file carries its motion: /tf, /joint_states, /scene, /trajectory, /attachments.

A hand-made pick and place on the panda table (motions between chosen configurations, the box
picked where it stands and put down where the hand leaves it) goes through execution(),
frames_from_segments() and robot_channels() into a run file and back; the kitchen example is
planned once end to end.
"""
from __future__ import annotations

import json
import re
import sys
import time
from itertools import pairwise
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "geometry"))

pytest.importorskip("pybullet", reason="robot channels need pybullet (the robot extra)")

from scenes import panda_table

from tampcli.geometry.approach import Approach
from tampcli.geometry.execution import execution
from tampcli.geometry.grasps import Grasp
from tampcli.geometry.poses import Pose
from tampcli.geometry.scene_file import parse_scene
from tampcli.geometry.trajectory import timed
from tampcli.geometry.world import World
from tampcli.record.writer import shift_stamps
from tampcli.plan import Plan, PlanStep
from tampcli.record import read_run, schemas, write_run
from tampcli.record.robot import Frame, frames_from_segments, robot_channels

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "run-format.md"
KITCHEN = ROOT / "examples" / "kitchen"
TITLES = {topic: schema["title"] for topic, schema in schemas.ROBOT_CHANNELS.items()}


@pytest.fixture(scope="module")
def scene():
    return parse_scene(panda_table(), "scene.json")


@pytest.fixture(scope="module")
def world(scene):
    w = World(scene)
    yield w
    w.close()


def _conf(world, **changes) -> tuple[float, ...]:
    q = list(world.start_conf)
    for name, delta in changes.items():
        q[int(name[1:]) - 1] += delta
    return tuple(q)


def _approach(world, obj: str, pose: Pose, pre, at) -> Approach:
    """An approach from `pre` down to `at` for the object at `pose`, held where the hand finds it
    (the grasp need not be a good one: the channels only follow it)."""
    grasp = Grasp(obj, "top", pose.inverse() * world.tool_pose(at), pose.inverse() * world.tool_pose(pre), 0.05)
    return Approach(obj, pose, grasp, world.attachment_for(obj, grasp.tool_in_object), timed(world, [pre, at]))


@pytest.fixture(scope="module")
def plan(world, scene):
    """move to the box, pick it where it stands, carry it, place it where the hand puts it."""
    box = scene.body("box").pose
    q_pre, q_pick = _conf(world, j1=0.3, j2=0.2), _conf(world, j1=0.3, j2=0.35)
    q_pre2, q_place = _conf(world, j1=-0.4, j2=0.2), _conf(world, j1=-0.4, j2=0.35)
    pick = _approach(world, "box", box, q_pre, q_pick)
    placed = world.link_pose(world.ee_link, q_place) * pick.attachment.object_in_link
    place = Approach("box", placed, pick.grasp, pick.attachment, timed(world, [q_pre2, q_place]))
    free = timed(world, [world.start_conf, q_pre])
    carry = timed(world, [q_pre, q_pre2], pick.attachment)
    back = timed(world, [q_pre2, world.start_conf])

    def step(action, args, value):
        return PlanStep(action, args, 1, {args[-1]: {"value": value.to_json()}})
    return Plan((step("move-free", ("q0", "t1"), free), step("pick", ("box", "p0", "g1", "t2"), pick),
                 step("move-holding", ("q1", "t3"), carry), step("place", ("box", "p1", "g1", "t4"), place),
                 step("move-free", ("q2", "t5"), back)))


@pytest.fixture(scope="module")
def segments(plan):
    return execution(plan)


@pytest.fixture(scope="module")
def frames(world, segments):
    return frames_from_segments(world, segments)


@pytest.fixture(scope="module")
def run_file(tmp_path_factory, plan, scene, world, frames, segments):
    path = tmp_path_factory.mktemp("robot") / "run.mcap"
    write_run(path, plan, {}, channels=robot_channels(scene, world, frames, segments=segments))
    return path


@pytest.fixture(scope="module")
def run(run_file):
    return read_run(run_file)


def _pose(t: dict) -> Pose:
    v, q = t["translation"], t["rotation"]
    return Pose((v["x"], v["y"], v["z"]), (q["x"], q["y"], q["z"], q["w"]))


def _transforms(message: dict) -> dict[str, Pose]:
    return {t["child_frame_id"]: _pose(t) for t in message["transforms"]}


def _seconds(stamp: dict) -> float:
    return stamp["sec"] + stamp["nsec"] / 1e9


# ----------------------------------------------------------------------------- a tiny schema check

_TYPES = {"object": dict, "array": list, "string": str, "integer": int, "number": (int, float),
          "boolean": bool, "null": type(None)}


def _problems(value, schema: dict, where: str = "") -> list[str]:
    """Where `value` lacks a required field or has a field of the wrong type (type, required,
    properties, items, enum, oneOf/const: what the run's schemas use)."""
    if "oneOf" in schema:
        return [] if sum(not _problems(value, s, where) for s in schema["oneOf"]) == 1 else [f"{where}: no oneOf"]
    if "const" in schema:
        return [] if value == schema["const"] else [f"{where}: not {schema['const']!r}"]
    kinds = schema.get("type")
    if kinds is not None:
        kinds = [kinds] if isinstance(kinds, str) else kinds
        if not any(isinstance(value, _TYPES[k]) and not (isinstance(value, bool) and k in ("integer", "number"))
                   for k in kinds):
            return [f"{where}: {type(value).__name__} is not {'/'.join(kinds)}"]
    if "enum" in schema and value not in schema["enum"]:
        return [f"{where}: {value!r} not one of {schema['enum']}"]
    out = []
    if isinstance(value, dict):
        out += [f"{where}.{k}: missing" for k in schema.get("required", ()) if k not in value]
        for k, v in value.items():
            if k in schema.get("properties", {}):
                out += _problems(v, schema["properties"][k], f"{where}.{k}")
    if isinstance(value, list) and "items" in schema:
        for i, v in enumerate(value):
            out += _problems(v, schema["items"], f"{where}[{i}]")
    return out


def test_the_checker_catches_a_missing_field():
    assert _problems({"transforms": [{"parent_frame_id": "world"}]}, schemas.FRAME_TRANSFORMS)
    assert _problems({"name": ["a"], "position": ["x"], "timestamp": {"sec": 0, "nsec": 0}}, schemas.JOINT_STATES)


# ----------------------------------------------------------------------------- the run file

def test_every_robot_topic_is_there_with_its_schema(run):
    for topic, title in TITLES.items():
        assert run.schema_names[topic] == title, topic
        assert run.channels[topic], topic
    assert len(run.channels["/scene"]) == 1
    assert len(run.channels["/trajectory"]) == 7        # a move, two of each approach, a move, a move


def test_every_message_has_the_fields_its_schema_in_the_file_requires(run_file):
    from mcap.reader import make_reader

    seen = set()
    with open(run_file, "rb") as f:
        for schema, channel, message in make_reader(f).iter_messages():
            assert (schema.encoding, channel.message_encoding) == ("jsonschema", "json")
            problems = _problems(json.loads(message.data), json.loads(schema.data), channel.topic)
            assert not problems, problems[:5]
            seen.add((channel.topic, schema.name))
    assert set(TITLES.items()) <= seen


def test_tf_has_every_link_and_object_per_frame_and_the_hand_ends_where_the_plan_does(run, world, segments):
    tf = run.channels["/tf"]
    expected = set(world.link_names.values()) | set(world.movable)
    for message in tf:
        assert len(message["transforms"]) == len(expected)
        assert set(_transforms(message)) == expected
        assert {t["parent_frame_id"] for t in message["transforms"]} == {"world"}
    last = _transforms(tf[-1])[world.link_names[world.ee_link]]
    planned = world.link_pose(world.ee_link, segments[-1].trajectory.end)
    assert last.distance(planned)[0] < 1e-6 and last.distance(planned)[1] < 1e-6
    # and the base link at its URDF frame (pybullet places bodies by their inertial frame)
    base = _transforms(tf[0])[world.link_names[-1]]
    assert base.distance(world.scene.robot.base)[0] < 1e-9


def test_frames_are_in_time_order_on_the_timeline(run, run_file, segments):
    from mcap.reader import make_reader

    stamps = [_seconds(m["transforms"][0]["timestamp"]) for m in run.channels["/tf"]]
    assert stamps[0] == 0 and all(b > a for a, b in pairwise(stamps))
    assert stamps[-1] == pytest.approx(segments[-1].end_time, abs=1e-9)
    assert max(b - a for a, b in pairwise(stamps)) <= 0.05 + 1e-9
    with open(run_file, "rb") as f:
        log_times = [m.log_time for _, _, m in make_reader(f).iter_messages(topics=["/tf"])]
    # the file holds the wall clock: 0 on the run's clock is when the process started tamp
    origin = run.metadata["tamp.run"]["clock_origin_ns"]
    assert log_times == [origin + round(t * 1e9) for t in stamps]
    assert abs(origin - time.time_ns()) < 3600 * 1e9
    joint_times = [_seconds(m["timestamp"]) for m in run.channels["/joint_states"]]
    assert joint_times == stamps
    starts = [m["times"][0] for m in run.channels["/trajectory"]]
    assert starts == pytest.approx([s.start_time for s in segments])


def test_the_held_object_moves_with_the_hand_between_grasp_and_release(run, world, scene):
    hand = world.link_names[world.ee_link]
    events = run.channels["/attachments"]
    assert [(e["event"], e["object"], e["link"]) for e in events] == [("grasp", "box", hand), ("release", "box", hand)]
    grasped, released = (_seconds(e["timestamp"]) for e in events)
    states = {_seconds(m["timestamp"]): m for m in run.channels["/joint_states"]}
    relative, before, after, carried, hands_after = [], [], [], [], []
    for message in run.channels["/tf"]:
        t = _seconds(message["transforms"][0]["timestamp"])
        frames = _transforms(message)
        if t < grasped:
            before.append(frames["box"])
            assert states[t]["holding"] is None
        elif t < released:
            relative.append(frames[hand].inverse() * frames["box"])
            carried.append(frames["box"])
            assert states[t]["holding"] == "box"
        else:
            after.append(frames["box"])
            hands_after.append(frames[hand])
    assert all(p.distance(scene.body("box").pose)[0] < 1e-6 for p in before)
    assert all(r.distance(relative[0])[0] < 1e-6 and r.distance(relative[0])[1] < 1e-6 for r in relative)
    assert carried[0].distance(carried[-1])[0] > 0.1                 # it did go somewhere
    assert all(p.distance(after[0])[0] < 1e-9 for p in after)        # and stays where it was left
    assert (hands_after[0] * relative[0]).distance(after[0])[0] < 1e-6   # let go of where the hand held it
    grasp = events[0]["grasp"]
    assert Pose((grasp["position"]["x"], grasp["position"]["y"], grasp["position"]["z"]),
                tuple(grasp["orientation"][k] for k in "xyzw")).distance(relative[0])[0] < 1e-6


def test_the_scene_draws_every_body_and_link_in_its_frame(run, world, scene):
    (update,) = run.channels["/scene"]
    entities = {e["id"]: e for e in update["entities"]}
    for body in scene.fixed:
        assert entities[body.name]["frame_id"] == "world" and not entities[body.name]["frame_locked"]
    box, cup = entities["box"], entities["cup"]
    assert (box["frame_id"], box["frame_locked"], cup["frame_id"], cup["frame_locked"]) == ("box", True, "cup", True)
    assert box["cubes"][0]["size"] == {"x": 0.05, "y": 0.05, "z": 0.1}
    assert cup["cylinders"][0]["size"] == pytest.approx({"x": 0.06, "y": 0.06, "z": 0.1})
    links = [e for e in update["entities"] if e["id"].startswith(scene.robot.name + "/")]
    assert {e["frame_id"] for e in links} >= {"panda_link0", "panda_link3", "panda_hand", "panda_leftfinger"}
    assert all(e["frame_locked"] and (e["cubes"] or e["models"]) for e in links)
    table = entities["table"]["cubes"][0]
    assert table["pose"]["position"] == {"x": 0.3, "y": 0.0, "z": 0.35}


def test_every_robot_link_with_a_mesh_is_drawn_as_that_mesh_embedded(run, world, scene):
    """Foxglove shows the Panda, not boxes: each link's collision meshes as model primitives
    whose data is the mesh file itself, placed in the link's URDF frame."""
    import base64

    (update,) = run.channels["/scene"]
    links = {e["id"].split("/", 1)[1]: e for e in update["entities"] if e["id"].startswith(scene.robot.name + "/")}
    p = world.p
    meshes = {}
    for index, link in world.link_names.items():
        files = [shape[4].decode() for shape in p.getCollisionShapeData(world.robot_id, index,
                                                                       physicsClientId=world.client)
                 if shape[2] == p.GEOM_MESH]
        if files:
            meshes[link] = files
    assert {"panda_link0", "panda_link3", "panda_hand", "panda_leftfinger"} <= set(meshes)
    for link, files in meshes.items():
        models = links[link]["models"]
        assert [m["media_type"] for m in models] == ["model/obj"] * len(files)
        assert [base64.b64decode(m["data"]) for m in models] == [Path(f).read_bytes() for f in files]
        assert all(m["override_color"] and m["url"] == "" for m in models)
    # read back with the mcap library as Foxglove reads it: one SceneUpdate, its schema names the models
    from mcap.reader import make_reader

    with open(run.path, "rb") as f:
        ((schema, channel, message),) = [m for m in make_reader(f).iter_messages(topics=["/scene"])]
    assert schema.name == "foxglove.SceneUpdate"
    entity = json.loads(schema.data)["properties"]["entities"]["items"]
    assert entity["properties"]["models"]["items"]["title"] == "foxglove.ModelPrimitive"
    origin = run.metadata["tamp.run"]["clock_origin_ns"]
    assert json.loads(message.data)["entities"] == shift_stamps(update, origin)["entities"]


def test_trajectory_messages_are_the_segments_on_the_run_clock(run, segments):
    for message, segment in zip(run.channels["/trajectory"], segments, strict=True):
        assert (message["step"], message["kind"], message["action"], message["holding"]) == (
            segment.step, segment.kind, segment.action, segment.holding)
        assert message["times"] == pytest.approx([segment.start_time + t for t in segment.trajectory.times])
        assert [tuple(r) for r in message["positions"]] == list(segment.trajectory.positions)


def test_the_world_is_left_as_it_was(world, segments, scene):
    p = world.p
    fingers = [p.getJointState(world.robot_id, j, physicsClientId=world.client)[0] for j in world.gripper_joints]
    with world.saved():
        world.set_conf(_conf(world, j3=0.4))
        world.set_pose("cup", Pose.translation(0.4, -0.3, 0.75))
        before = world.snapshot()
        frames = frames_from_segments(world, segments)
        robot_channels(scene, world, frames, segments=segments)
        assert world.snapshot() == before and world.attachment is None
    assert [p.getJointState(world.robot_id, j, physicsClientId=world.client)[0]
            for j in world.gripper_joints] == fingers


def test_simulated_frames_with_a_prefix_have_their_own_topics_and_frames(world, scene, frames):
    """What tamp replay hands over: Frames of its own, fingers closed, no segments."""
    fingers = {n: 0.02 for n in ("panda_finger_joint1", "panda_finger_joint2")}
    sim = [Frame(f.time, {**f.joints, **fingers}, f.poses, f.step, f.holding) for f in frames]
    channels = {c.topic: c for c in robot_channels(scene, world, sim, prefix="/sim")}
    assert set(channels) == {"/sim/tf", "/sim/joint_states", "/sim/scene", "/sim/attachments"}
    first = channels["/sim/tf"].messages[0][1]
    assert {t["child_frame_id"] for t in first["transforms"]} == {
        "sim/" + n for n in (*world.link_names.values(), *world.movable)}
    assert {t["parent_frame_id"] for t in first["transforms"]} == {"world"}
    assert all(e["frame_id"] == "world" or e["frame_id"].startswith("sim/")
               for e in channels["/sim/scene"].messages[0][1]["entities"])
    states = channels["/sim/joint_states"].messages[0][1]
    assert dict(zip(states["name"], states["position"]))["panda_finger_joint1"] == 0.02
    with pytest.raises(ValueError, match="does not have"):
        robot_channels(scene, world, [Frame(0.0, {"elbow": 1.0}, {}, None, None)])


def test_the_format_doc_lists_every_robot_channel_and_field():
    doc = DOC.read_text()
    for topic, schema in schemas.ROBOT_CHANNELS.items():
        assert re.search(rf"`{re.escape(topic)}` \| `{re.escape(schema['title'])}`", doc), topic
        for field in schema["properties"]:
            assert f"`{field}`" in doc, (schema["title"], field)
    assert "`tamp.robot`" in doc and "## Robot runs" in doc


# ----------------------------------------------------------------------------- end to end

def test_tamp_plan_records_the_kitchen_motion_and_its_scene(tmp_path):
    pytest.importorskip("ompl", reason="planning the kitchen needs OMPL's bindings (the robot extra)")
    from click.testing import CliRunner

    from tampcli.cli import cli

    path = tmp_path / "run.mcap"
    result = CliRunner().invoke(cli, ["plan", str(KITCHEN / "domain.pddl"), str(KITCHEN / "problem.pddl"),
                                      "--algorithm", "focused", "-q", "-o", str(path)],
                                catch_exceptions=False, standalone_mode=False)
    assert result.return_value == 0, result.output
    run = read_run(path)
    for topic, title in TITLES.items():
        assert run.schema_names[topic] == title and run.channels[topic], topic
    assert run.inputs["scene"].name == "scene.json"
    assert run.inputs["scene"].text == (KITCHEN / "scene.json").read_text()
    robot = run.metadata["tamp.robot"]
    assert robot["joints"] == [f"panda_joint{i}" for i in range(1, 8)] and robot["period"] == 0.05
    assert robot["frames"] == len(run.channels["/tf"])
    events = [(e["event"], e["object"]) for e in run.channels["/attachments"]]
    assert events == [("grasp" if s.action == "pick" else "release", s.args[0])
                      for s in run.plan.steps if s.action in ("pick", "place")]
    assert {o for _, o in events} == {"cup", "plate"}
