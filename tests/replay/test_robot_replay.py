"""`tamp replay` of robot plans: the physics re-simulation, its events, the GIF and PNG writers.

The image writers are checked against decoders written here from the specifications (LZW as
GIF89a describes it, PNG's chunks and zlib stream), not against the encoders' own helpers.
"""
from __future__ import annotations

import json
import random
import re
import struct
import subprocess
import sys
import zlib
from dataclasses import replace
from pathlib import Path

import pytest

pytest.importorskip("pybullet", reason="robot replays need pybullet: pip install 'tamp[robot]'")
np = pytest.importorskip("numpy", reason="rendering needs numpy: pip install 'tamp[robot]'")

from cli_support import tamp

from tampcli import exitcodes
from tampcli.geometry.execution import MOVE, Segment, execution
from tampcli.record import read_run, write_run
from tampcli.replay import gif, png
from tampcli.replay.rendering import render
from tampcli.replay.simulation import CONTACT, DISPLACED, FELL, SLIPPED, planned_poses, simulate

ROOT = Path(__file__).resolve().parents[2]
KITCHEN = ROOT / "examples" / "kitchen"


# --------------------------------------------------------------------------- independent decoders

def lzw_decode(data: bytes, min_code_size: int) -> bytes:
    """GIF's LZW, read back: codes least-significant bit first, widening as the table grows."""
    clear, end = 1 << min_code_size, (1 << min_code_size) + 1
    size = min_code_size + 1
    table = [bytes([i]) for i in range(clear)] + [b"", b""]
    out = bytearray()
    previous = None
    bitpos = 0
    total = len(data) * 8
    value = int.from_bytes(data, "little")
    while bitpos + size <= total:
        code = (value >> bitpos) & ((1 << size) - 1)
        bitpos += size
        if code == clear:
            size = min_code_size + 1
            table = table[:end + 1]
            previous = None
            continue
        if code == end:
            return bytes(out)
        if previous is None:
            entry = table[code]
        elif code < len(table):
            entry = table[code]
            table.append(previous + entry[:1])
        elif code == len(table):          # the string being defined by this very code
            entry = previous + previous[:1]
            table.append(entry)
        else:
            raise AssertionError(f"code {code} beyond the table ({len(table)} entries)")
        out += entry
        previous = entry
        if len(table) == (1 << size) and size < 12:
            size += 1
    raise AssertionError("no end-of-information code")


def read_gif(data: bytes):
    """(width, height, palette, loop count, frames); a frame is (left, top, w, h, delay,
    transparent index or None, disposal, indices as an h x w array)."""
    assert data[:6] == b"GIF89a"
    width, height, packed, _, _ = struct.unpack("<HHBBB", data[6:13])
    assert packed & 0x80, "a global colour table"
    entries = 2 << (packed & 7)
    palette = np.frombuffer(data[13:13 + 3 * entries], np.uint8).reshape(entries, 3)
    pos = 13 + 3 * entries
    frames, loop, control = [], None, None
    while True:
        kind = data[pos]
        if kind == 0x3B:
            assert pos == len(data) - 1, "the trailer ends the file"
            return width, height, palette, loop, frames
        if kind == 0x21:
            label, size = data[pos + 1], data[pos + 2]
            body = data[pos + 3:pos + 3 + size]
            pos += 3 + size
            blocks = b""
            while data[pos]:
                blocks += data[pos + 1:pos + 1 + data[pos]]
                pos += 1 + data[pos]
            pos += 1
            if label == 0xFF:
                assert body == b"NETSCAPE2.0" and blocks[0] == 1
                loop = struct.unpack("<H", blocks[1:3])[0]
            elif label == 0xF9:
                flags, delay, index = struct.unpack("<BHB", body)
                control = (delay, index if flags & 1 else None, (flags >> 2) & 7)
            continue
        assert kind == 0x2C, f"unexpected block 0x{kind:02x} at byte {pos}"
        left, top, w, h, flags = struct.unpack("<HHHHB", data[pos + 1:pos + 10])
        assert not flags & 0x80, "no local colour table"
        code_size = data[pos + 10]
        pos += 11
        lzw = b""
        while data[pos]:
            lzw += data[pos + 1:pos + 1 + data[pos]]
            pos += 1 + data[pos]
        pos += 1
        pixels = np.frombuffer(lzw_decode(lzw, code_size), np.uint8)
        assert pixels.size == w * h
        frames.append((left, top, w, h, *(control or (0, None, 0)), pixels.reshape(h, w)))
        control = None


def composite(width: int, height: int, frames) -> list:
    """What a viewer shows after each frame: patches drawn over the canvas, transparent pixels
    leaving what was there."""
    canvas = np.zeros((height, width), np.uint8)
    shown = []
    for left, top, w, h, _, transparent, _, pixels in frames:
        region = canvas[top:top + h, left:left + w]
        canvas[top:top + h, left:left + w] = pixels if transparent is None else np.where(
            pixels == transparent, region, pixels)
        shown.append(canvas.copy())
    return shown


def read_png(data: bytes):
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, chunks = 8, []
    while pos < len(data):
        length = struct.unpack(">I", data[pos:pos + 4])[0]
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        crc = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])[0]
        assert crc == zlib.crc32(kind + body), f"CRC of {kind}"
        chunks.append((kind, body))
        pos += 12 + length
    assert chunks[0][0] == b"IHDR" and chunks[-1] == (b"IEND", b"")
    width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", chunks[0][1])
    assert (depth, colour, interlace) == (8, 2, 0)
    raw = zlib.decompress(b"".join(body for kind, body in chunks if kind == b"IDAT"))
    rows = np.frombuffer(raw, np.uint8).reshape(height, 1 + 3 * width)
    assert not rows[:, 0].any(), "filter type 0 on every row"
    return rows[:, 1:].reshape(height, width, 3)


# --------------------------------------------------------------------------- the encoders

@pytest.mark.parametrize("data", [
    bytes(random.Random(1).randrange(256) for _ in range(20000)),     # fills the table: clear codes
    bytes(5000),                                                       # one long run (the KwKwK case)
    b"\x07",
    bytes([1, 2, 1, 2, 1, 2, 3] * 300),
])
def test_lzw_round_trips(data):
    assert lzw_decode(gif.lzw_encode(data), 8) == data


def test_quantize_keeps_palette_colours_and_picks_near_ones():
    palette = gif.palette()
    colours = palette[:gif.TRANSPARENT].reshape(1, -1, 3)
    assert (palette[gif.quantize(colours)] == colours).all()      # dithering moves no exact colour
    assert gif.TRANSPARENT not in gif.quantize(np.random.default_rng(0).integers(0, 256, (40, 40, 3), np.uint8))
    flat = np.full((8, 8, 3), (150, 110, 60), np.uint8)          # a table brown: between palette colours
    shown = palette[gif.quantize(flat)].reshape(-1, 3).astype(int)
    assert np.abs(shown.mean(axis=0) - (150, 110, 60)).max() < 15    # dithered, its average is the colour


def test_gif_structure_and_pixels_round_trip(tmp_path):
    rng = np.random.default_rng(3)
    base = rng.integers(0, 256, (30, 41, 3), np.uint8)
    moved = base.copy()
    moved[5:9, 10:30] = (255, 0, 0)
    images = [base, moved, moved, base]                          # a repeat becomes a longer delay
    path = gif.write_gif(tmp_path / "anim.gif", images, delay=0.1)
    width, height, palette, loop, frames = read_gif(path.read_bytes())
    assert (width, height, loop, len(palette)) == (41, 30, 0, 256)
    assert [f[4] for f in frames] == [10, 20, 10]
    assert frames[0][:4] == (0, 0, 41, 30) and frames[1][:4] == (10, 5, 20, 4)   # only what changed
    shown = composite(width, height, frames)
    expected = [gif.quantize(image) for image in (base, moved, base)]
    for got, want in zip(shown, expected):
        assert (got == want).all()
    assert not list(tmp_path.glob(".*")), "no temporary file left"


def test_png_writer_and_frame_folders(tmp_path):
    image = np.random.default_rng(5).integers(0, 256, (7, 11, 3), np.uint8)
    assert (read_png(png.encode_png(image)) == image).all()
    folder = png.write_frames(tmp_path / "frames", [image, image[::-1]])
    assert sorted(p.name for p in folder.iterdir()) == ["frame-0000.png", "frame-0001.png"]
    assert (read_png((folder / "frame-0001.png").read_bytes()) == image[::-1]).all()
    png.write_frames(tmp_path / "frames", [image])                # an earlier render is replaced whole
    assert [p.name for p in folder.iterdir()] == ["frame-0000.png"]
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("keep")
    with pytest.raises(FileExistsError):
        png.write_frames(tmp_path / "mine", [image])
    assert (tmp_path / "mine" / "notes.txt").read_text() == "keep"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["frames", "mine"], "no temporary folder left"


# --------------------------------------------------------------------------- the kitchen

@pytest.fixture(scope="module")
def kitchen_run(tmp_path_factory) -> Path:
    # in a process of its own: OMPL's seed takes effect once a process, so a plan made after other
    # plans in this one would have other motions than `tamp plan --seed 0` gives (and one of those
    # lets the cup slip 1 cm under friction)
    path = tmp_path_factory.mktemp("kitchen") / "run.mcap"
    done = subprocess.run([sys.executable, "-m", "tampcli", "plan", str(KITCHEN / "domain.pddl"),
                           str(KITCHEN / "problem.pddl"), "--algorithm", "focused", "--seed", "0", "-q", "-o", str(path)],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    return path


@pytest.fixture(scope="module")
def kitchen_scene():
    from tampcli.geometry.scene_file import load_scene

    return load_scene(KITCHEN / "scene.json")


@pytest.fixture(scope="module")
def kitchen_sim(kitchen_run, kitchen_scene):
    return simulate(kitchen_scene, execution(read_run(kitchen_run).plan))


def test_the_kitchen_plan_works_with_physics(kitchen_run, kitchen_sim, kitchen_scene):
    sim = kitchen_sim
    assert sim.events == () and not sim.failed
    planned = planned_poses(kitchen_scene, sim.segments)
    for name in ("cup", "plate"):
        final = sim.final_poses[name]
        assert final.distance(planned[name])[0] < 0.015, name     # within 1.5 cm of its place pose
        assert planned[name] != kitchen_scene.body(name).pose       # and it was moved there
    assert sim.tracking_error < 0.05
    assert len(sim.frames) > 150 and sim.frames[-1].time == pytest.approx(sim.duration, abs=0.05)
    assert {f.holding for f in sim.frames} == {None, "cup", "plate"}


def test_the_command_prints_steps_poses_and_writes_the_simulation(kitchen_run, tmp_path, capsys):
    out_path = tmp_path / "replay.mcap"
    code, out, err = tamp(capsys, "replay", kitchen_run, "-o", out_path)
    assert code == exitcodes.SUCCESS, out + err
    steps = len(read_run(kitchen_run).plan)
    assert f"robot plan, {steps} steps, scene kitchen, physics" in out
    assert "(pick " in out and "sim time" in out and "planned x y z" in out
    assert "the plan works physically" in out
    assert f"wrote {out_path}:" in out
    replayed = read_run(out_path)
    # the plan's motion as `tamp plan` records it, the simulated one beside it under /sim
    planned = {"/tf", "/joint_states", "/scene", "/trajectory", "/attachments"}
    assert planned | {"/sim" + t for t in planned - {"/trajectory"}} <= set(replayed.channels)
    assert {"domain", "problem", "stream", "scene"} <= set(replayed.inputs)
    assert replayed.metadata["tamp.replay"]["valid"] is True and replayed.metadata["tamp.replay"]["physics"] is True
    for topic in ("/attachments", "/sim/attachments"):
        grasps = [m["object"] for m in replayed.channels[topic] if m["event"] == "grasp"]
        assert grasps == [s.args[0] for s in replayed.plan.steps if s.action == "pick"], topic
    held = [m for m in replayed.channels["/sim/joint_states"] if m["holding"] == "cup"]
    fingers = [dict(zip(m["name"], m["position"]))["panda_finger_joint1"] for m in held]
    assert held and min(fingers) < 0.035        # closed on the cup (it takes a few frames to close)
    # the replay log is a run file again, with its scene attached: it replays
    assert tamp(capsys, "replay", out_path, "--no-physics")[0] == exitcodes.SUCCESS


def test_json_is_one_document_with_each_steps_span_and_the_simulation(kitchen_run, tmp_path, capsys):
    code, out, err = tamp(capsys, "replay", kitchen_run, "--json", "--no-physics")
    assert code == exitcodes.SUCCESS, err
    doc = json.loads(out)
    plan = read_run(kitchen_run).plan
    assert doc["schema"] == "tamp.replay/1" and doc["kind"] == "robot" and doc["scene"] == "kitchen"
    assert doc["valid"] is True and doc["exit_code"] == 0 and doc["simulation"]["physics"] is False
    assert [s["action"] for s in doc["steps"]] == [s.label for s in plan.steps]
    spans = [(s["start"], s["end"]) for s in doc["steps"] if s["start"] is not None]
    assert spans and all(start <= end for start, end in spans) and spans == sorted(spans)
    assert set(doc["simulation"]["objects"]) == {"cup", "plate"}


def raised_place(run_path: Path, scene, out: Path, lift: float = 0.1) -> Path:
    """The run with its last place made `lift` metres higher: the object's pose and the approach's
    end (found by IK), so the hand lets go of the object in the air."""
    from tampcli.geometry.approach import Approach
    from tampcli.geometry.ik import InverseKinematics
    from tampcli.geometry.poses import Pose
    from tampcli.geometry.trajectory import timed
    from tampcli.geometry.world import World

    run = read_run(run_path)
    steps = list(run.plan.steps)
    k = max(i for i, s in enumerate(steps) if s.action == "place")
    values = json.loads(json.dumps(steps[k].values))
    for entry in values.values():
        data = entry.get("value") if isinstance(entry, dict) else None
        if isinstance(data, dict) and data.get("type") == "approach":
            approach = Approach.from_json(data)
            higher = Pose.translation(0, 0, lift) * approach.pose
            with World(scene) as world:
                conf = InverseKinematics(world).solve(approach.grasp.tool_pose(higher), random.Random(0),
                                                      seed=approach.grasp_conf, collision_free=False)
                assert conf is not None
                path = timed(world, [approach.approach_conf, conf])
            entry["value"] = replace(approach, pose=higher, path=path).to_json()
    steps[k] = replace(steps[k], values=values)
    write_run(out, replace(run.plan, steps=tuple(steps)), run.inputs,
              {"stream_code": run.metadata["tamp.run"]["stream_code"]})
    return out


def test_a_place_in_mid_air_drops_the_object_and_fails(kitchen_run, kitchen_scene, tmp_path, capsys):
    run = raised_place(kitchen_run, kitchen_scene, tmp_path / "raised.mcap")
    code, out, _ = tamp(capsys, "replay", run)
    assert code == exitcodes.PLAN_INVALID
    plan = read_run(run).plan
    last = max(i for i, s in enumerate(plan.steps, 1) if s.action == "place")
    body = plan.steps[last - 1].args[0]
    assert f"FAILED: {body} fell" in out
    # 10 cm lower than planned, give or take what opening the fingers shifts it by
    ended = re.search(rf"{body} ended ([0-9.]+) cm from where the plan left it", out)
    assert ended and float(ended.group(1)) == pytest.approx(10.0, abs=0.5)
    sim = simulate(kitchen_scene, execution(plan))
    fell = [e for e in sim.events if e.kind == FELL]
    assert [(e.body, e.step) for e in fell] == [(body, last)] and fell[0].failure
    assert [e.body for e in sim.events if e.kind == DISPLACED] == [body]
    # played back without physics, nothing falls: the kinematic playback has nothing to report
    code, out, _ = tamp(capsys, "replay", run, "--no-physics")
    assert code == exitcodes.SUCCESS and "kinematic playback" in out


def test_an_arm_driven_into_the_table_is_a_contact(kitchen_scene):
    from tampcli.geometry.trajectory import time_parameterize

    start = (0, -0.785, 0, -2.356, 0, 1.571, 0.785)
    down = (0, 1.2, 0, -1.0, 0, 1.571, 0.785)          # the shoulder folds forward into the table
    names = tuple(f"panda_joint{i}" for i in range(1, 8))
    sweep = Segment(1, "(sweep)", MOVE, time_parameterize([start, down, start], names, [1.0] * 7, [2.0] * 7),
                    0.0, None)
    for physics in (True, False):
        sim = simulate(kitchen_scene, [sweep], physics=physics)
        contacts = [e for e in sim.events if e.kind == CONTACT]
        assert contacts and all(e.other == "table" and e.step == 1 and not e.failure for e in contacts)
        assert any("finger" in e.body for e in contacts) and not sim.failed


def test_render_writes_an_animated_gif(kitchen_run, tmp_path, capsys):
    out = tmp_path / "out.gif"
    code, text, _ = tamp(capsys, "replay", kitchen_run, "--no-physics", "--render", out)
    assert code == exitcodes.SUCCESS and f"wrote {out}:" in text
    width, height, _, loop, frames = read_gif(out.read_bytes())
    assert (width, height, loop) == (320, 240, 0) and len(frames) > 10
    shown = composite(width, height, frames)
    assert len(np.unique(shown[0])) > 10, "the first frame shows a scene, not a blank"
    assert not (shown[0] == shown[len(shown) // 2]).all(), "the robot moves"


def test_render_into_a_folder_of_pngs(kitchen_sim, kitchen_scene, tmp_path):
    written, count = render(kitchen_scene, kitchen_sim.frames[::8], tmp_path / "frames/", fps=2.5)
    assert written == tmp_path / "frames" and count > 3
    names = sorted(p.name for p in written.iterdir())
    assert names == [f"frame-{k:04d}.png" for k in range(count)]
    image = read_png((written / names[0]).read_bytes())
    assert image.shape == (240, 320, 3) and len(np.unique(image.reshape(-1, 3), axis=0)) > 20


# --------------------------------------------------------------------------- scenes, errors, options

def test_a_run_without_a_scene_attachment_is_not_replayed_from_a_folder_it_names(kitchen_run, tmp_path, capsys):
    # the run names a stream code file with a scene.json beside it: the run does not choose the files tamp opens
    run = read_run(kitchen_run)
    inputs = {role: f for role, f in run.inputs.items() if role != "scene"}
    old = write_run(tmp_path / "old.mcap", run.plan, inputs, {"stream_code": str(KITCHEN / "streams.py")})
    assert (KITCHEN / "scene.json").is_file()
    code, _, err = tamp(capsys, "replay", old, "--no-physics")
    assert code == exitcodes.INPUT_ERROR and "attaches no scene" in err


def test_an_unreadable_run_file_exits_31(tmp_path, capsys):
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(b"\x89MCAP0\r\n" + bytes(40))
    code, _, err = tamp(capsys, "replay", bad, "--render", tmp_path / "x.gif")
    assert code == exitcodes.INPUT_ERROR and "bad.mcap" in err


def test_options_are_checked_before_simulating(kitchen_run, tmp_path, capsys, monkeypatch):
    code, _, err = tamp(capsys, "replay", kitchen_run, "--render", tmp_path / "out.mp4")
    assert code == exitcodes.USAGE_ERROR and ".gif" in err
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr("sys.platform", "linux")
    code, _, err = tamp(capsys, "replay", kitchen_run, "--gui")
    assert code == exitcodes.USAGE_ERROR and "display" in err


def test_robot_options_on_a_symbolic_run_are_refused(tmp_path, capsys):
    from run_fixtures import make_run

    code, _, err = tamp(capsys, "replay", make_run(tmp_path / "run.mcap", "blocks"), "--no-physics")
    assert code == exitcodes.USAGE_ERROR and "robot plans only" in err


def test_the_fingers_close_to_the_objects_width_after_the_approach_and_open_at_the_release(kitchen_run,
                                                                                           kitchen_scene):
    from tampcli.geometry.approach import GRIP_SECONDS

    gripper = kitchen_scene.robot.gripper
    closed = 0.06 / 2 + gripper.pad_offset      # the cup and the plate are 6 cm across every grasp that fits
    states = read_run(kitchen_run).channels["/joint_states"]
    rows = [(m["timestamp"]["sec"] + m["timestamp"]["nsec"] * 1e-9, m["holding"],
             dict(zip(m["name"], m["position"]))["panda_finger_joint1"]) for m in states]
    grasped = {}                                 # object -> when the hand closed on it
    for t, holding, finger in rows:
        if holding is not None:
            since = grasped.setdefault(holding, t)
            if t >= since + GRIP_SECONDS:
                assert finger == pytest.approx(closed, abs=1e-9), (t, holding)
        else:
            grasped.clear()
    assert {h for _, h, _ in rows} == {None, "cup", "plate"}
    fingers = [f for *_, f in rows]
    assert fingers[0] == fingers[-1] == pytest.approx(gripper.open[0])      # open before and after
    closing = [f for _, h, f in rows if h is not None and closed + 1e-6 < f < gripper.open[0] - 1e-6]
    opening = [f for _, h, f in rows if h is None and closed + 1e-6 < f < gripper.open[0] - 1e-6]
    assert closing and opening                   # neither is a jump: the arm waits while they move


def test_a_grip_too_weak_for_the_objects_weight_slips_and_fails(kitchen_run, kitchen_scene, kitchen_sim):
    plan = read_run(kitchen_run).plan
    weak = simulate(kitchen_scene, execution(plan), grip_force=1.0)
    slipped = [e for e in weak.events if e.kind == SLIPPED]
    picked = [s.args[0] for s in plan.steps if s.action == "pick"]
    # every object picked slips (one that slipped may lie elsewhere when a later pick comes for it)
    assert {e.body for e in slipped} == set(picked) and slipped[0].body == picked[0]
    assert all(e.failure for e in slipped) and weak.failed
    assert "slipped in the hand" in slipped[0].detail and "press 1 N each at friction 0.5" in slipped[0].detail
    # the gripper's own force holds both (test_the_kitchen_plan_works_with_physics: no event at all)
    assert not any(e.kind == SLIPPED for e in kitchen_sim.events)


def _with_gripper(folder: Path, tmp_path: Path, **gripper):
    """The scene in `folder` with these gripper fields added to its robot, loaded from a copy."""
    from tampcli.geometry.scene_file import load_scene

    scene = json.loads(re.sub(r"^\s*//.*$", "", (folder / "scene.json").read_text(), flags=re.M))
    scene["robot"]["gripper"] = gripper
    (tmp_path / "scene.json").write_text(json.dumps(scene))
    return load_scene(tmp_path / "scene.json")


def test_the_scenes_grasp_force_is_what_the_fingers_hold_with(kitchen_run, tmp_path):
    plan = read_run(kitchen_run).plan
    weak = simulate(_with_gripper(KITCHEN, tmp_path, force=1.0), execution(plan))
    slipped = [e for e in weak.events if e.kind == SLIPPED]
    assert slipped and weak.failed and "press 1 N each" in slipped[0].detail
    # the preset's 70 N holds both (test_the_kitchen_plan_works_with_physics: no event at all)


def test_the_kitchen_with_the_iiwa_and_its_suction_tool_plans_validates_and_replays(tmp_path, capsys):
    import shutil

    folder = tmp_path / "kitchen-iiwa"
    shutil.copytree(KITCHEN, folder)
    scene = (folder / "scene.json").read_text()
    assert '"franka_panda/panda.urdf"' in scene
    (folder / "scene.json").write_text(scene.replace('"franka_panda/panda.urdf"', '"kuka_iiwa/model.urdf"'))
    run = tmp_path / "run.mcap"
    # planned in a process of its own: OMPL takes its seed once a process, so in this one the
    # plan would depend on the motions the tests before planned (one such plan carries the plate
    # into the cup in physics: docs/performance.md, session 15)
    planned = subprocess.run([sys.executable, "-m", "tampcli", "plan", str(folder / "domain.pddl"),
                              str(folder / "problem.pddl"), "--seed", "0", "--time-limit", "60", "-q", "-o", str(run)],
                             capture_output=True, text=True)
    assert planned.returncode == exitcodes.SUCCESS, planned.stdout + planned.stderr
    code, out, err = tamp(capsys, "validate", run)
    assert code == exitcodes.SUCCESS and "geometry:" in out and ": ok" in out, out + err
    code, out, err = tamp(capsys, "replay", run)
    assert code == exitcodes.SUCCESS and "the plan works physically" in out, out + err
    # a suction hold weaker than the objects' weight (the scene's `force`) lets them go
    (tmp_path / "weak").mkdir()
    weak = simulate(_with_gripper(folder, tmp_path / "weak", force=0.5), execution(read_run(run).plan))
    assert weak.failed and {e.kind for e in weak.events} & {FELL, DISPLACED}, weak.events


def test_a_carried_plate_keeps_clear_of_the_standing_cup_so_the_kitchen_replays(tmp_path, capsys):
    # seed 16, planned alone: without the motion planner's clearance for held objects the plate
    # was carried 0.2 mm into the cup (within validation's tolerance) and physics knocked it over
    run = tmp_path / "run.mcap"
    planned = subprocess.run([sys.executable, "-m", "tampcli", "plan", str(KITCHEN / "domain.pddl"),
                              str(KITCHEN / "problem.pddl"), "--seed", "16", "-q", "-o", str(run)],
                             capture_output=True, text=True)
    assert planned.returncode == exitcodes.SUCCESS, planned.stdout + planned.stderr
    code, out, err = tamp(capsys, "replay", run)
    assert code == exitcodes.SUCCESS and "the plan works physically" in out, out + err
