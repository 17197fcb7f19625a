"""keep_upright: read from the scene file, and enforced by the IK and motion streams."""
import json
import math
import random

import pytest
from scenes import PANDA_TABLE

from tampcli.geometry.scene_file import parse_scene
from tampcli.lang.errors import SourceError

BOUND = 15.0      # degrees


def scene_text(bound=None) -> str:
    scene = json.loads(json.dumps(PANDA_TABLE))
    if bound is not None:
        scene["movable"][1]["keep_upright"] = bound      # the cup
    return json.dumps(scene, indent=2)


def test_keep_upright_is_read_in_degrees_and_kept_in_radians():
    scene = parse_scene(scene_text(BOUND), "scene.json")
    assert scene.body("cup").keep_upright == pytest.approx(math.radians(BOUND))
    assert scene.body("box").keep_upright is None


@pytest.mark.parametrize("value, message", [
    ("200", "field 'keep_upright' of movable body 'cup' must be at most 180 degrees, not 200"),
    ("-5", "field 'keep_upright' of movable body 'cup' must be at least 0, not -5"),
    ('"15"', "field 'keep_upright' of movable body 'cup' must be a number"),
])
def test_a_bad_keep_upright_is_a_located_error(value, message):
    text = scene_text(12345).replace("12345", value)
    with pytest.raises(SourceError) as error:
        parse_scene(text, "scene.json")
    shown = str(error.value)
    line = next(i for i, row in enumerate(text.splitlines(), 1) if "keep_upright" in row)
    assert f"scene.json:{line}:" in shown and message in shown, shown


def test_a_fixed_body_has_no_keep_upright():
    scene = json.loads(scene_text())
    scene["fixed"][0]["keep_upright"] = 10
    with pytest.raises(SourceError, match="unknown field 'keep_upright' in fixed body 'table'"):
        parse_scene(json.dumps(scene), "scene.json")


# --------------------------------------------------------------------------- planning

pytest.importorskip("pybullet", reason="robot streams need pybullet (the robot extra)")
pytest.importorskip("ompl", reason="motion streams need OMPL's bindings (the robot extra)")
from tampcli.geometry import upright  # noqa: E402
from tampcli.geometry.streams import GeometricStreams  # noqa: E402


def first(stream):
    return next((out for out in stream if out), None)


def carry_ends(geo):
    """(grasp, pick configuration, place configuration) taking the cup from the table to the
    counter in a top grasp, whose straight joint-space line tilts the cup past the bound (the
    streams' answers keep one posture of the arm, and most of their lines tilt it less)."""
    from itertools import islice

    from tampcli.geometry.trajectory import timed

    rng = random.Random(1)
    w, cup = geo.world, geo.values()["p0-cup"]
    for grasp in islice(geo.sample_grasp("cup", rng=rng), 8):
        if grasp.kind != "top":
            continue
        pick = first(geo.inverse_kinematics("cup", cup, grasp, rng=rng))
        if pick is None:
            continue
        attachment = w.attachment_for("cup", grasp.tool_in_object, grasp.width)
        for pose in islice(geo.sample_pose("cup", "counter", rng=rng), 10):
            for place in islice((a for a in geo.inverse_kinematics("cup", pose, grasp, rng=rng) if a), 3):
                line = timed(w, [pick[0], place[0]])
                line = type(line)(line.joint_names, line.positions, line.times, attachment)
                if worst_tilt(geo, line) > BOUND + 5:
                    return grasp, pick[0], place[0]
    raise AssertionError("no pick and place of the cup whose straight line tilts it")


def worst_tilt(geo, trajectory) -> float:
    return math.degrees(max(a for _, a in upright.tilts(geo.world, trajectory)))


@pytest.fixture(scope="module")
def streams():
    made = {bound: GeometricStreams(parse_scene(scene_text(bound), "scene.json")) for bound in (None, BOUND)}
    yield made
    for geo in made.values():
        geo.close()


def test_a_carrying_motion_keeps_the_cup_within_its_bound(streams):
    free, bound = streams[None], streams[BOUND]
    grasp, q1, q2 = carry_ends(free)
    box = [("AtPose", "box", free.values()["p0-box"])]
    loose = first(free.plan_holding_motion(q1, q2, "cup", grasp, fluents=box))
    assert worst_tilt(free, loose) > BOUND + 5         # unconstrained, the motion tilts the cup
    kept = first(bound.plan_holding_motion(q1, q2, "cup", grasp, fluents=box))
    assert kept is not None and kept.start == q1 and kept.end == pytest.approx(q2)
    assert worst_tilt(bound, kept) <= BOUND
    assert upright.first_tilt(bound.world, kept) is None


def test_a_motion_that_must_tilt_the_cup_is_refused(streams):
    free, bound = streams[None], streams[BOUND]
    grasp, q1, _ = carry_ends(free)
    tipped = list(q1)
    tipped[5] += 0.8                  # the wrist bent: the cup leans about 45 degrees at the goal
    tipped = tuple(tipped)
    loose = first(free.plan_holding_motion(q1, tipped, "cup", grasp))
    assert loose is not None and worst_tilt(free, loose) > 30
    assert first(bound.plan_holding_motion(q1, tipped, "cup", grasp)) is None


def test_the_tilt_is_measured_from_the_scene_pose_up_axis():
    from tampcli.geometry.poses import Pose, quat_from_rpy
    lying = Pose((0, 0, 0), quat_from_rpy(math.pi / 2, 0, 0))        # its y axis up
    up = upright.up_axis(lying)
    assert upright.tilt_of(lying.orientation, up) == pytest.approx(0.0, abs=1e-9)
    assert upright.tilt_of(quat_from_rpy(0, 0, 0), up) == pytest.approx(math.pi / 2)
