"""`tamp validate` on a robot run: the plan's motions re-checked in a fresh pybullet world.

The kitchen is planned once; each test then breaks one thing in a copy of its run file (a
waypoint pushed into the table, a motion that starts elsewhere, a joint past its limit, a
motion sped up, an object placed away from the hand) and expects that verdict, at that step.
"""
from __future__ import annotations

import copy
import json
import re
import xml.etree.ElementTree as ET
from dataclasses import replace
from pathlib import Path

import pytest
from cli_support import invoke_tamp

pytest.importorskip("pybullet", reason="robot runs need pybullet (the robot extra)")
pytest.importorskip("ompl", reason="planning the kitchen needs OMPL's bindings (the robot extra)")

from tampcli import exitcodes
from tampcli.geometry.execution import execution
from tampcli.geometry.world import World
from tampcli.record import read_run, write_run
from tampcli.record.robot import scene_of_run
from tampcli.validate.geometry import validate_geometry, with_geometry
from tampcli.validate.stream_report import stream_report

ROOT = Path(__file__).resolve().parents[2]
KITCHEN = ROOT / "examples" / "kitchen"
# tamp.run keys write_run fills in itself; a rewritten run gets them anew
RESERVED = {"format_version", "clock_origin_ns", "tamp_version", "created", "planner", "steps", "cost", "unit_cost"}


@pytest.fixture(scope="module")
def kitchen_run(tmp_path_factory):
    path = tmp_path_factory.mktemp("kitchen") / "run.mcap"
    code, out = invoke_tamp("plan", KITCHEN / "domain.pddl", KITCHEN / "problem.pddl", "--algorithm", "focused", "-q",
                            "-o", path)
    assert code == exitcodes.SUCCESS, out
    return path


@pytest.fixture(scope="module")
def run(kitchen_run):
    return read_run(kitchen_run)


@pytest.fixture(scope="module")
def scene(run):
    return scene_of_run(run)[0]


def rewrite(run, path, steps=None, inputs=None, drop_metadata=()):
    """The run written again with other steps or inputs, its metadata kept."""
    meta = {k: v for k, v in run.metadata["tamp.run"].items() if k not in RESERVED and k not in drop_metadata}
    meta.update((name.removeprefix("tamp."), dict(values)) for name, values in run.metadata.items()
                if name not in ("tamp.run", "tamp.statistics"))
    plan = replace(run.plan, steps=tuple(steps if steps is not None else run.plan.steps))
    write_run(path, plan, inputs if inputs is not None else run.inputs, meta, claimed_cost=run.claimed_cost)
    return path


def step_index(run, action):
    """The first step (1-based) of this action."""
    return next(i for i, s in enumerate(run.plan.steps, 1) if s.action == action)


def motion_arg(step):
    """The name of the step's motion value (a trajectory or an approach)."""
    values = step.values
    return next(a for a in step.args if isinstance(values.get(a), dict) and isinstance(values[a].get("value"), dict)
                and ("positions" in values[a]["value"] or values[a]["value"].get("type") == "approach"))


def corrupt(run, number, change):
    """The plan with step `number`'s motion value changed in place by `change(value)`."""
    steps = list(run.plan.steps)
    step = steps[number - 1]
    values = copy.deepcopy(step.values)
    change(values[motion_arg(step)]["value"])
    steps[number - 1] = replace(step, values=values)
    return replace(run.plan, steps=tuple(steps))


def failures_of(report, kind):
    return [f for f in report.failures if f.kind == kind]


# --------------------------------------------------------------------------- the valid run

def test_the_planned_kitchen_is_geometrically_valid(run, scene):
    report = validate_geometry(scene, run.plan)
    assert report.valid, report.render()
    segments = execution(run.plan)
    moves = sum(1 for s in run.plan.steps if s.action.startswith("move"))
    hand = sum(1 for s in run.plan.steps if s.action in ("pick", "place"))
    assert report.checked.segments == len(segments) == moves + 2 * hand     # down and up at each pick/place
    assert report.checked.samples == sum(len(s.trajectory.positions) for s in segments)
    assert report.checked.interpolated > report.checked.samples     # 0.02 rad is finer than the samples
    assert report.summary.startswith(f"geometry: {len(segments)} segments, ")
    assert report.summary.endswith(" interpolated configurations checked at 0.02 rad: ok")
    assert report.to_json()["checked"]["segments"] == len(segments)


def test_tamp_validate_prints_the_geometry_line(kitchen_run, run):
    code, out = invoke_tamp("validate", kitchen_run)
    assert code == exitcodes.SUCCESS, out
    lines = out.splitlines()
    assert lines[0].startswith(f"{kitchen_run}: valid: {len(run.plan)} steps, cost ")
    assert lines[1].startswith(f"  geometry: {len(execution(run.plan))} segments, ") and lines[1].endswith(": ok")
    code, out = invoke_tamp("validate", kitchen_run, "--json", "--resolution", "0.05")
    doc = json.loads(out)["plans"][0]
    assert doc["valid"] and doc["geometry"]["valid"] and doc["geometry"]["resolution"] == 0.05
    assert doc["geometry"]["scene"].endswith("scene.json")


# --------------------------------------------------------------------------- corrupted runs

FIXED = {"table", "counter", "pedestal"}


def colliding_waypoint(scene, run):
    """(step, sample index, configuration, body): a move-free's sample with the arm bent down into
    a fixed body and nothing else, found with the world (the plan differs from run to run, so every move-free and
    every inner sample is tried: an arm leaning back bends into nothing)."""
    moves = [i for i, s in enumerate(run.plan.steps, 1) if s.action == "move-free"]
    with World(scene) as world:
        for number in moves:
            seg = next(s for s in execution(run.plan) if s.step == number)
            positions = seg.trajectory.positions
            for sample in range(1, len(positions) - 1):
                q = list(positions[sample])
                for k in range(1, 100):
                    bent = list(q)
                    bent[1] = min(world.upper[1], q[1] + 0.02 * k)       # shoulder forward
                    bent[3] = max(world.lower[3], q[3] - 0.02 * k)       # elbow down
                    contacts = world.checker.contacts(bent)
                    if not contacts:
                        continue
                    # the first contact of the bend: a fixed body, or this sample is no good (the
                    # hand meets the arm's own base first when the arm folds back on itself)
                    fixed = [({c.a, c.b} & FIXED).pop() for c in contacts if {c.a, c.b} & FIXED]
                    if len(fixed) == len(contacts):
                        return number, sample, bent, fixed[0]
                    break
    raise AssertionError("no bend of the arm reaches a fixed body")


def test_a_waypoint_in_the_table_is_a_collision_naming_both_bodies(run, scene):
    number, sample, bent, body = colliding_waypoint(scene, run)

    def push(value):
        value["positions"][sample] = bent
    report = validate_geometry(scene, corrupt(run, number, push))
    assert not report.valid
    hit = failures_of(report, "collision")
    assert hit and hit[0].step == number, report.render()
    first = hit[0]
    assert body in first.bodies and any(b.startswith("panda_") for b in first.bodies)
    assert first.action == run.plan.steps[number - 1].label
    seg = next(s for s in execution(run.plan) if s.step == number)
    assert seg.start_time < first.time <= seg.end_time
    assert first.message.startswith(f"step {number} {first.action} at t={first.time:.2f} s: ")
    assert re.fullmatch(r"panda_\w+ touches (table|counter|pedestal) \(penetration \d+\.\d mm(; \d+ more contacts?)?\)",
                        first.detail)
    assert first.depth > 0


def test_a_robot_plan_file_is_validated_with_its_geometry_in_the_scene_beside_the_code(run, scene, tmp_path):
    """What `tamp plan` prints on a pipe (plan_output.plan_text): its `; value` lines carry the
    motions, which `tamp validate DOMAIN PROBLEM PLAN` re-checks in the stream code's scene."""
    from tampcli.commands.plan_output import plan_text

    files = (KITCHEN / "domain.pddl", KITCHEN / "problem.pddl")
    (tmp_path / "plan.txt").write_text(plan_text(run.plan))
    code, out = invoke_tamp("validate", *files, tmp_path / "plan.txt")
    assert code == exitcodes.SUCCESS, out
    assert out.splitlines()[1].startswith(f"  geometry: {len(execution(run.plan))} segments, ")
    number, sample, bent, body = colliding_waypoint(scene, run)

    def push(value):
        value["positions"][sample] = bent
    (tmp_path / "bent.txt").write_text(plan_text(corrupt(run, number, push)))
    code, out = invoke_tamp("validate", *files, tmp_path / "bent.txt")
    assert code == exitcodes.PLAN_INVALID and f"step {number} " in out and body in out, out


def test_a_motion_that_starts_elsewhere_is_a_jump(run, scene):
    number = [i for i, s in enumerate(run.plan.steps, 1) if s.action == "move-free"][1]

    def skip_start(value):              # the first samples dropped: it starts mid-way
        t0 = value["times"][10]
        value["positions"] = value["positions"][10:]
        value["times"] = [t - t0 for t in value["times"][10:]]
    report = validate_geometry(scene, corrupt(run, number, skip_start))
    jumps = failures_of(report, "continuity")
    assert [f.step for f in jumps] == [number], report.render()
    assert f"from where step {number - 1} " in jumps[0].detail


def test_a_joint_beyond_its_limit(run, scene):
    number = step_index(run, "move-holding")
    with World(scene) as world:
        upper = world.joints[3].upper

    def overextend(value):
        value["positions"][5][3] = upper + 0.05
    report = validate_geometry(scene, corrupt(run, number, overextend))
    broken = failures_of(report, "joint-limit")
    assert [f.step for f in broken] == [number], report.render()
    assert broken[0].detail.startswith("panda_joint4 is at ")


def test_a_motion_sped_up_breaks_the_velocity_limit(run, scene):
    number = step_index(run, "move-holding")

    def compress(value):
        value["times"] = [t / 5 for t in value["times"]]
    report = validate_geometry(scene, corrupt(run, number, compress))
    fast = failures_of(report, "velocity")
    assert [f.step for f in fast] == [number], report.render()
    assert "beyond its limit" in fast[0].detail and fast[0].time is not None
    assert not failures_of(report, "continuity")


def test_a_place_away_from_the_hand(run, scene):
    number = [i for i, s in enumerate(run.plan.steps, 1) if s.action == "place"][-1]

    def shift(value):
        value["pose"]["xyz"][0] += 0.05
    report = validate_geometry(scene, corrupt(run, number, shift))
    wrong = failures_of(report, "place")
    assert [f.step for f in wrong] == [number], report.render()
    assert "50.0 mm" in wrong[0].detail and "from where the hand holds it" in wrong[0].detail


def test_a_pick_away_from_the_object(run, scene):
    number = step_index(run, "pick")

    def shift(value):
        value["pose"]["xyz"][1] += 0.03
    report = validate_geometry(scene, corrupt(run, number, shift))
    assert [f.step for f in failures_of(report, "grasp")] == [number], report.render()


def test_fingers_left_open_on_a_grasp_are_rejected_at_that_step(run, scene):
    number = step_index(run, "pick")

    def open_fingers(value):
        assert value["attachment"]["fingers"] != [0.04, 0.04]    # the kitchen's Panda closes them
        value["attachment"]["fingers"] = [0.04, 0.04]
    report = validate_geometry(scene, corrupt(run, number, open_fingers))
    wrong = failures_of(report, "fingers")
    assert [f.step for f in wrong] == [number], report.render()
    held = run.plan.steps[number - 1].args[0]
    assert re.search(rf"the fingers close on {held} at \(0\.0400, 0\.0400\) m; its width of \d+\.\d mm "
                     r"between them gives \(0\.0\d{3}, 0\.0\d{3}\) m", wrong[0].detail), wrong[0].detail
    assert report.failures == tuple(wrong)      # open fingers touch nothing: only the check sees them


def test_an_invalid_robot_run_fails_tamp_validate(run, tmp_path):
    number = step_index(run, "move-holding")

    def compress(value):
        value["times"] = [t / 5 for t in value["times"]]
    path = rewrite(run, tmp_path / "fast.mcap", corrupt(run, number, compress).steps)
    junit = tmp_path / "junit.xml"
    code, out = invoke_tamp("validate", path, "--junit", junit)
    assert code == exitcodes.PLAN_INVALID, out
    label = run.plan.steps[number - 1].label
    assert out.splitlines()[0] == (f"{path}: INVALID: step {number} of {len(run.plan)}, {label}: "
                                   "a joint moves faster than its velocity limit")
    assert f"  geometry: {len(execution(run.plan))} segments, " in out and ": 1 failure" in out
    assert f"  step {number} {label} at t=" in out
    case = ET.parse(junit).getroot().find("testsuite/testcase/failure")
    assert case.get("type") == "velocity"
    code, out = invoke_tamp("validate", path, "--json")
    doc = json.loads(out)
    assert doc["exit_code"] == exitcodes.PLAN_INVALID
    plan = doc["plans"][0]
    assert not plan["valid"] and not plan["geometry"]["valid"]
    assert plan["failures"][0]["kind"] == "velocity" and plan["failures"][0]["step"] == number
    assert plan["geometry"]["failures"][0]["time"] > 0


# --------------------------------------------------------------------------- where the scene comes from

def without_scene(run):
    return {role: f for role, f in run.inputs.items() if role != "scene"}


def test_an_attached_scene_is_preferred_and_sits_beside_attached_code(run, tmp_path):
    from tampcli import streams

    inputs = dict(run.inputs)
    inputs.setdefault("scene", KITCHEN / "scene.json")
    path = rewrite(run, tmp_path / "scene.mcap", inputs=inputs, drop_metadata=("stream_code",))
    attached = read_run(path)
    scene, origin = scene_of_run(attached)
    assert origin == "attached scene.json" and scene.name == "kitchen"
    # the code runs from a temporary folder, where GeometricStreams.next_to looks for scene.json
    symbolic = streams.validate_run(attached, trust_run_code=True)
    assert symbolic.valid
    report = with_geometry(attached, stream_report(symbolic, str(path), attached.plan))
    assert report.valid and report.geometry.scene == "attached scene.json"


def test_without_the_attachment_no_scene_is_looked_for_where_the_run_says(run, tmp_path):
    # the run records its stream code's path, and a scene.json is there: a run file does not
    # decide which files tamp opens
    bare = read_run(rewrite(run, tmp_path / "older.mcap", inputs=without_scene(run)))
    assert (KITCHEN / "scene.json").is_file() and scene_of_run(bare) is None
    report = with_geometry(bare, Symbolic())
    assert report.geometry is None and "no scene attachment" in report.render()


class Symbolic:
    """A symbolic verdict that passes, standing in for the stream validation's."""
    valid, headline, failures, name = True, "run.mcap: valid", (), "run.mcap"

    def to_json(self):
        return {"name": self.name, "valid": True, "failures": []}


def test_without_any_scene_the_geometry_is_not_checked(run, tmp_path):
    path = rewrite(run, tmp_path / "bare.mcap", inputs=without_scene(run), drop_metadata=("stream_code",))
    report = with_geometry(read_run(path), Symbolic())
    assert report.valid and report.geometry is None
    assert report.render() == "run.mcap: valid\n  geometry: not checked: the run has no scene attachment"
    assert report.to_json()["geometry"]["checked"] is False


# --------------------------------------------------------------------------- keep_upright

def with_bound(scene, name, degrees):
    """The scene with `name`'s keep_upright bound set (None: no bound)."""
    import math
    bound = None if degrees is None else math.radians(degrees)
    return replace(scene, movable=tuple(replace(b, keep_upright=bound) if b.name == name else b
                                        for b in scene.movable))


def tipped_carry(run, scene):
    """The plan with a middle sample of its first carrying move bent at a joint of the wrist or
    the elbow, the one that tilts the carried object most there (which it is depends on the
    grasp), the step's number and the object it carries."""
    from tampcli.geometry.upright import hanging_up, tilt_of
    number = step_index(run, "move-holding")
    seg = next(s for s in execution(run.plan) if s.step == number)
    middle = len(seg.trajectory.positions) // 2
    q = seg.trajectory.positions[middle]
    with World(scene) as world:
        up = hanging_up(world, seg.attachment)

        def bent(bend):
            joint, by = bend
            out = list(q)
            out[joint] = min(max(out[joint] + by, world.lower[joint]), world.upper[joint])
            return out

        def tilt(bend):
            return tilt_of(world.link_pose(world.ee_link, bent(bend)).orientation, up)
        most = max(((j, d) for j in (3, 4, 5) for d in (-0.8, 0.8)), key=tilt)
        assert tilt(most) > 0.5
        tipped = bent(most)

    def tip(value):
        value["positions"][middle] = tipped
    return corrupt(run, number, tip), number, seg.holding


def test_a_carried_object_tilted_beyond_its_bound_is_named_with_its_tilt(run, scene):
    plan, number, carried = tipped_carry(run, scene)
    report = validate_geometry(with_bound(scene, carried, 15), plan)
    tilted = failures_of(report, "upright")
    assert [f.step for f in tilted] == [number], report.render()
    found = re.search(rf"{carried} tilts up to (\d+\.\d) deg from upright, beyond its keep_upright bound of 15 deg",
                      tilted[0].detail)
    assert found and float(found.group(1)) > 30, tilted[0].detail
    assert tilted[0].message.startswith(f"step {number} ")
    assert report.to_json()["failures"][0]["kind"] in {f.kind for f in report.failures}


def test_without_the_bound_the_tilt_is_no_failure_but_is_reported(run, scene):
    plan, number, carried = tipped_carry(run, scene)
    report = validate_geometry(with_bound(scene, carried, None), plan)
    assert not failures_of(report, "upright"), report.render()
    worst = report.paths.max_tilt
    assert worst.carried == carried and worst.step == number and worst.tilt > 0.3
    assert "max carried tilt" in report.render()


def test_the_report_gives_joint_and_hand_path_lengths(run, scene):
    report = validate_geometry(scene, run.plan)
    lengths = report.paths
    assert len(lengths.motions) == report.checked.segments
    for m in lengths.motions:
        assert m.hand >= m.straight - 1e-9 and m.joint >= 0     # no path is shorter than the straight line
    assert lengths.ratio >= 1.0
    doc = report.to_json()["paths"]
    assert doc["plan_hand_path"] == pytest.approx(lengths.hand, abs=1e-3)
    assert len(doc["motions"]) == len(lengths.motions)
