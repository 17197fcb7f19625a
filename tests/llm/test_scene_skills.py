"""The scene skills on examples/stacking with b1 moved from its start: its top goes with it, for
`on` and for `place` alike."""
import math
from pathlib import Path

import pytest

pytest.importorskip("pybullet", reason="the stacking scene needs pybullet (the robot extra)")

STACKING = Path(__file__).resolve().parents[2] / "examples" / "stacking"


@pytest.fixture
def moved():
    """Scene skills with b1 12 cm from its start (as a policy's own moves could leave it)."""
    from tampcli.geometry.poses import Pose
    from tampcli.llm.policy.scene_skills import SceneSkills
    from tampcli.streams import load_task

    skills = SceneSkills(load_task(STACKING / "domain.pddl", STACKING / "problem.pddl"))
    start = skills.values[skills.poses["b1"]]
    skills.values["moved-b1"] = Pose((start.position[0] + 0.1, start.position[1] - 0.07, start.position[2]),
                                     start.orientation)
    skills.poses["b1"] = "moved-b1"
    return skills


def test_a_block_is_on_the_top_of_a_moved_block_where_that_block_is_now(moved):
    from tampcli.geometry.placements import stable_pose, surface_at

    scene = moved.scene
    top = scene.place("b1-top")
    moved.values["on-b1"] = stable_pose(scene.body("b3"), surface_at(scene, top, moved.values["moved-b1"]), 0, 0, 0)
    moved.values["where-b1-was"] = moved.values[moved.poses["b3"]]          # p0-b3: on b1's start top
    moved.poses["b3"] = "on-b1"
    assert moved.skill_on("b3", "b1-top") and moved.where("b3") == "on b1-top"
    moved.poses["b3"] = "where-b1-was"
    assert not moved.skill_on("b3", "b1-top") and moved.where("b3") == "on no surface"


def test_place_on_the_top_of_a_moved_block_sets_the_block_down_where_that_block_is_now(moved):
    from tampcli.geometry.placements import is_on, surface_at

    scene = moved.scene
    moved.call("grasp", ("b2",))
    moved.call("place", ("b2", "b1-top"))
    pose = moved.poses["b2"]
    assert moved.entries[pose]["stream"] == "sample-pose-on"
    assert moved.entries[pose]["inputs"] == ["b2", "b1-top", "b1", "moved-b1"]
    on_b1 = surface_at(scene, scene.place("b1-top"), moved.values["moved-b1"])
    assert is_on(scene.body("b2"), moved.values[pose], on_b1)
    assert math.dist(moved.values[pose].position[:2], on_b1.pose.position[:2]) < 0.01


def test_a_tower_the_skills_build_is_a_plan_of_the_stacking_domain_that_validates():
    """Place on the table names its surface (the domain's place has ?r), place on a block's top
    is a stack with the block's pose at that moment: tamp validate accepts the plan."""
    from tampcli.llm.policy.loop import validated
    from tampcli.llm.policy.scene_skills import SceneSkills
    from tampcli.streams import load_task

    task = load_task(STACKING / "domain.pddl", STACKING / "problem.pddl")
    skills = SceneSkills(task)
    for obj, surface in (("b3", "table"), ("b2", "b1-top"), ("b3", "b2-top")):
        skills.call("grasp", (obj,))
        skills.call("place", (obj, surface))
    steps = [s for s in skills.plan().steps if s.action in ("place", "stack")]
    assert [s.action for s in steps] == ["place", "stack", "stack"]
    assert steps[2].args[5:] == ("b2-top", "b2", skills.poses["b2"])
    assert validated(task, skills.plan())[3] is None
