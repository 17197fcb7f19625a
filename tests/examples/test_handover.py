"""examples/handover through the command line: two Pandas hand a box over by the stand between them.

The plan is made with a fixed seed, validated (every robot's motions, each against the other
robot where it stands) and replayed with physics; a plan whose left arm stays over the stand
while the right one comes to it is refused by validate, the two robots touching.
"""
from __future__ import annotations

from dataclasses import replace

import pytest

pytest.importorskip("pybullet", reason="robot examples need the robot extra: pip install 'tamp[robot]'")
pytest.importorskip("ompl", reason="robot examples need the robot extra: pip install 'tamp[robot]'")

from cli_support import invoke_tamp as tamp, planned_example

from tampcli import exitcodes
from tampcli.record import read_run
from tampcli.record.robot import scene_of_run
from tampcli.validate.geometry import validate_geometry


@pytest.fixture(scope="module")
def handover_run(tmp_path_factory):
    return planned_example(tmp_path_factory, "handover", "--seed", 0, "--time-limit", "60")


def test_the_left_arm_hands_the_box_to_the_right_by_the_stand(handover_run):
    run = read_run(handover_run)
    steps = run.plan.steps
    handling = [(s.action, s.args[0], s.args[-1] if s.action == "place" else None)
                for s in steps if s.action in ("pick", "place")]
    # the geometry alone decides it: the domain does not say which arm reaches where
    assert handling == [("pick", "left", None), ("place", "left", "stand"),
                        ("pick", "right", None), ("place", "right", "goal")], [s.label for s in steps]
    code, out = tamp("validate", handover_run)
    assert code == exitcodes.SUCCESS and "geometry:" in out and ": ok" in out, out


def test_the_run_file_records_both_robots(handover_run):
    run = read_run(handover_run)
    names = run.channels["/joint_states"][0]["name"]
    assert [n for n in names if n.startswith("left/")] and [n for n in names if n.startswith("right/")]
    events = [(a["event"], a["link"]) for a in run.channels["/attachments"]]
    assert events == [("grasp", "left/panda_grasptarget"), ("release", "left/panda_grasptarget"),
                      ("grasp", "right/panda_grasptarget"), ("release", "right/panda_grasptarget")]
    assert {m["robot"] for m in run.channels["/trajectory"]} == {"left", "right"}
    assert [r["name"] for r in run.metadata["tamp.robot"]["robots"]] == ["left", "right"]


def test_the_handover_replays_with_physics(handover_run):
    code, out = tamp("replay", handover_run)
    assert code == exitcodes.SUCCESS and "the plan works physically" in out, out


def test_validate_sees_the_robots_collide_when_the_left_stays_over_the_stand(handover_run):
    run = read_run(handover_run)
    scene = scene_of_run(run)[0]
    steps = run.plan.steps
    # the left arm's way home after its place, left out: it stands over the stand as the right comes
    retreat = next(i for i, s in enumerate(steps) if s.action == "move-free" and s.args[0] == "left"
                   and i > 0 and steps[i - 1].action == "place")
    report = validate_geometry(scene, replace(run.plan, steps=steps[:retreat] + steps[retreat + 1:]))
    robots = [f for f in report.failures if f.kind == "collision" and any(b.startswith("left/") for b in f.bodies)]
    assert robots and robots[0].action.startswith("(move-free right"), report.render()
