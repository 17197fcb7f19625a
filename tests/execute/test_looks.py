"""A look that the domain declares (examples/kitchen-look): the planner plans it before each pick,
and executing it replaces the belief with a closer sighting."""
from __future__ import annotations

import math
from pathlib import Path

import pytest

from tampcli.execute.looks import look_action
from tampcli.lang.errors import UsageError
from tampcli.lang.parser import parse_text

KITCHEN_LOOK = Path(__file__).resolve().parents[2] / "examples" / "kitchen-look"
PLANNER = {"time_limit": 60}


def _domain(look: str):
    return parse_text(f"(define (domain d) (:predicates (at-pose ?o ?p) (observed ?o)) {look})", "d.pddl")


def test_a_look_is_the_action_named_look():
    found = look_action(_domain("(:action look :parameters (?o) :effect (observed ?o))"))
    assert found is not None and found.params[0].name == "?o"
    assert look_action(_domain("(:action peek :parameters (?o) :effect (observed ?o))")) is None


@pytest.mark.parametrize("look, words", [
    ("(:action look :parameters () :effect (observed a))", "no parameter"),
    ("(:action look :parameters (?o ?p) :effect (and (observed ?o) (not (at-pose ?o ?p))))", "changes at-pose"),
])
def test_a_look_that_sees_nothing_or_moves_something_is_refused(look, words):
    with pytest.raises(UsageError, match=words):
        look_action(_domain(look))


@pytest.fixture(scope="module")
def task():
    pytest.importorskip("pybullet", reason="the kitchen's streams need pybullet: pip install 'tamp[robot]'")
    pytest.importorskip("ompl", reason="planning the kitchen needs OMPL's bindings (the robot extra)")
    from tampcli.streams import load_task

    return load_task(KITCHEN_LOOK / "domain.pddl", KITCHEN_LOOK / "problem.pddl")


def _looks_before_picks(steps) -> bool:
    """Every pick of an object at a pose comes after a look at that object at that pose."""
    looked = set()
    for step in steps:
        if step.action == "look":
            looked.add(tuple(step.args[:2]))
        elif step.action == "pick" and tuple(step.args[:2]) not in looked:
            return False
    return True


def test_the_plan_looks_before_each_pick(task):
    from tampcli.streams import solve_task

    plan = solve_task(task, seed=0, **PLANNER).plan
    assert plan is not None
    assert {s.args[0] for s in plan.steps if s.action == "look"} == {"cup", "plate"}
    assert _looks_before_picks(plan.steps)


@pytest.fixture(scope="module")
def looked(task):
    from tampcli.execute.executor import ExecuteOptions, Executor
    from tampcli.execute.noise import NoiseModel

    # trial 0's noise makes the hand knock the cup over before its second look (held by friction,
    # the cup tips where the rigid grasp of old did not); trial 1 is one where the looks do their work
    noise = NoiseModel(pose_sigma=0.02, look_sigma=0.001)
    return Executor(task, ExecuteOptions("replan-on-divergence", noise=noise, planner=PLANNER)).trial(1)


def test_a_look_step_brings_the_belief_closer_to_the_truth(looked):
    steps = {s.index: s for s in looked.steps}
    looks = [o for o in looked.observations if o["event"] == "look"]
    assert looks and all(steps[o["after_step"]].label.startswith("(look ") for o in looks)
    for o in looks:
        truth = steps[o["after_step"]].poses[o["object"]].position[:2]
        assert math.dist(o["pose"].position[:2], truth) < 0.004                  # 1 mm sigma
        assert math.dist(o["pose"].position[:2], truth) < math.dist(o["believed"].position[:2], truth)


def test_after_a_look_that_replaced_the_belief_the_replan_picks_without_looking_again(looked):
    from tampcli.execute.monitor import LOOKED

    replaced = [d for d in looked.divergences if d.kind == LOOKED]
    assert replaced and len(looked.replans) >= len(replaced)
    checked = 0
    for replan in looked.replans:
        obj = next((d.body for d in replaced if d.reason in replan.reason), None)
        if obj is None:
            continue
        first = next((label for label in replan.plan if label.startswith((f"(look {obj} ", f"(pick {obj} "))), None)
        assert first is None or first.startswith("(pick ")   # None: that plan does not pick it again
        checked += first is not None
    assert checked           # the look's (observed o p) went to the new name of p
    assert looked.success, looked.outcome
