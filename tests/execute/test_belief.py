"""What a replan takes over from earlier plans: never a certified fact whose inputs moved."""
from __future__ import annotations

from pathlib import Path

import pytest

from tampcli.execute.belief import Knowledge
from tampcli.plan import Plan, PlanStep

KITCHEN = Path(__file__).resolve().parents[2] / "examples" / "kitchen"


@pytest.fixture(scope="module")
def streams():
    from tampcli.lang import parse_text

    return parse_text((KITCHEN / "stream.pddl").read_text(), "stream.pddl", "stream")


def _entry(value, stream, inputs, output=0, call=1):
    return {"value": value, "stream": stream, "inputs": inputs, "output": output, "call": call}


def _plan():
    """Two steps as a stream plan records them: the values with the stream calls that made them."""
    move = PlanStep("move-free", ("q0", "t5", "q1"), 1, {
        "t5": _entry("motion", "plan-free-motion", ["q0", "q1"]),
        "q1": _entry("conf", "inverse-kinematics", ["cup", "p0-cup", "g1"], 0)})
    pick = PlanStep("pick", ("cup", "p0-cup", "g1", "q1", "t1"), 1, {
        "g1": _entry("grasp", "sample-grasp", ["cup"]),
        "q1": _entry("conf", "inverse-kinematics", ["cup", "p0-cup", "g1"], 0),
        "t1": _entry("approach", "inverse-kinematics", ["cup", "p0-cup", "g1"], 1)})
    place = PlanStep("place", ("cup", "p2", "g1", "q2", "t2"), 1, {
        "p2": _entry("pose", "sample-pose", ["cup", "counter"]),
        "q2": _entry("conf2", "inverse-kinematics", ["cup", "p2", "g1"], 0),
        "t2": _entry("approach2", "inverse-kinematics", ["cup", "p2", "g1"], 1)})
    return Plan((move, pick, place))


def test_the_facts_of_a_plan_are_handed_on_but_a_fluent_streams(streams):
    knowledge = Knowledge()
    knowledge.learn(_plan(), lambda v: v)
    facts = set(knowledge.certified_facts(streams, {"cup", "counter", "p0-cup", "q0"}))
    assert ("kin", "cup", "p0-cup", "g1", "q1", "t1") in facts
    assert ("supported", "cup", "p2", "counter") in facts and ("grasp", "cup", "g1") in facts
    assert not any(f[0] == "free-motion" for f in facts)      # certified around where the objects stood


def test_a_moved_pose_retires_every_fact_made_from_it_and_nothing_else(streams):
    knowledge = Knowledge()
    knowledge.learn(_plan(), lambda v: v)
    knowledge.retire("p0-cup")
    assert {"q1", "t1"} <= knowledge.retired and not {"g1", "p2", "q2", "t2"} & knowledge.retired
    facts = knowledge.certified_facts(streams, {"cup", "counter", "q0", "p0-cup"})   # p0-cup: a problem object
    assert facts and not any(name in knowledge.retired for f in facts for name in f[1:])
    assert ("kin", "cup", "p2", "g1", "q2", "t2") in facts


def test_forgetting_keeps_only_the_task_s_names(streams):
    knowledge = Knowledge()
    knowledge.learn(_plan(), lambda v: v)
    knowledge.keep_only({"cup", "counter", "p2", "g1"})
    facts = set(knowledge.certified_facts(streams, {"cup", "counter"}))
    assert facts == {("grasp", "cup", "g1"), ("pose", "cup", "p2"), ("supported", "cup", "p2", "counter")}


def test_a_block_stacked_on_a_moved_block_is_on_its_top_where_that_block_is_now():
    """examples/stacking's tower built 15 cm from b1's start: each block rests on the top of the
    one under it as that one stands in the belief, so the goal holds."""
    pytest.importorskip("pybullet", reason="the stacking scene's streams need pybullet: pip install 'tamp[robot]'")
    from tampcli.execute.belief import Belief, task_from_belief
    from tampcli.execute.executor import goal_holds
    from tampcli.geometry.placements import stable_pose, surface_at
    from tampcli.geometry.poses import Pose
    from tampcli.streams import load_task

    stacking = Path(__file__).resolve().parents[2] / "examples" / "stacking"
    base = load_task(stacking / "domain.pddl", stacking / "problem.pddl")
    scene = base.code.module.GEOMETRY.scene
    start = scene.body("b1").pose
    b1 = Pose((start.position[0] + 0.1, start.position[1] - 0.12, start.position[2]), start.orientation)
    b2 = stable_pose(scene.body("b2"), surface_at(scene, scene.place("b1-top"), b1), 0.0, 0.0, 0.0)
    b3 = stable_pose(scene.body("b3"), surface_at(scene, scene.place("b2-top"), b2), 0.0, 0.0, 0.0)
    belief = Belief({"b1": ("seen-b1", b1), "b2": ("seen-b2", b2), "b3": ("seen-b3", b3)}, None,
                    ("q0", tuple(base.values.by_name["q0"].value)))
    task, _ = task_from_belief(base, belief, Knowledge(), scene)
    init = {(a.predicate, *a.args) for a in task.problem.init}
    assert ("supported-on", "b2", "seen-b2", "b1-top", "seen-b1") in init
    assert ("supported-on", "b3", "seen-b3", "b2-top", "seen-b2") in init
    assert ("supported", "b1", "seen-b1", "table") in init
    assert goal_holds(task)
