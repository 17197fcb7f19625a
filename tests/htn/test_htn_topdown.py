"""Top-down grounding: only what the initial network demands is ground, and plans do not change."""
import pytest
from htn_helpers import COFFEE, DATA, feature, parse

from tampcli.htn import load_htn, plan_task
from tampcli.htn.ground import ground_htn
from tampcli.htn.ipc_format import read_plan, write_plan
from tampcli.validate.htn import verify_htn_plan

# `side` is in no network the root reaches, and only its method unlocks. Bottom up, (unlocked) is
# reachable, so `open` is a method, so `arm` is used, so (armed) is reachable and `armed-finish`
# survives every pass; top down, none of them is demanded.
DOMAIN = """
(define (domain vault)
  (:requirements :hierarchy :method-preconditions)
  (:predicates (unlocked) (armed) (done))
  (:task main :parameters ())
  (:task step :parameters ())
  (:task arm-it :parameters ())
  (:task finish :parameters ())
  (:task side :parameters ())
  (:method whole :parameters () :task (main) :ordered-subtasks (and (step) (finish)))
  (:method open :parameters () :task (step) :precondition (unlocked) :ordered-subtasks (arm-it))
  (:method plain-step :parameters () :task (step) :ordered-subtasks (noop))
  (:method arming :parameters () :task (arm-it) :ordered-subtasks (arm))
  (:method armed-finish :parameters () :task (finish) :precondition (armed) :ordered-subtasks (fire))
  (:method plain-finish :parameters () :task (finish) :ordered-subtasks (noop))
  (:method sideways :parameters () :task (side) :ordered-subtasks (unlock))
  (:action unlock :parameters () :effect (unlocked))
  (:action arm :parameters () :effect (armed))
  (:action fire :parameters () :precondition (armed) :effect (done))
  (:action noop :parameters ()))
"""
PROBLEM = """
(define (problem p) (:domain vault)
  (:htn :subtasks (main))
  (:init))
"""


def _methods(htn) -> list[str]:
    return sorted(htn.methods[k].name for ks in htn.methods_of for k in ks)


def test_a_method_the_root_cannot_reach_is_not_ground():
    domain, problem = parse(DOMAIN, "d.hddl"), parse(PROBLEM, "p.hddl")
    bottom_up, top_down = ground_htn(domain, problem, top_down=False), ground_htn(domain, problem)
    assert "armed-finish" in _methods(bottom_up)
    assert _methods(top_down) == ["@root", "plain-finish", "plain-step", "whole"]
    assert ("armed", ()) in bottom_up.classical.facts and top_down.classical.facts == ()
    for htn in (bottom_up, top_down):
        outcome = plan_task(htn, "htn-dfs", 10)
        assert [s.action for s in outcome.plan.steps] == ["noop", "noop"]


FIXTURES = [
    (COFFEE / "domain.hddl", COFFEE / "problem.hddl"),
    (DATA / "coffee-handwritten" / "domain.hddl", DATA / "coffee-handwritten" / "problem.hddl"),
    (DATA / "transport" / "domain.hddl", DATA / "transport" / "p01.hddl"),
    (DATA / "transport-po" / "domain.hddl", DATA / "transport-po" / "p01.hddl"),
    (DATA / "pcp-po" / "domain-p04.hddl", DATA / "pcp-po" / "p04.hddl"),
    *(feature(name) for name in ("abort-iteration", "constants", "empty-methods-empty-plan", "forall", "sortof",
                                 "synonymes")),
]


@pytest.mark.parametrize("files", FIXTURES, ids=lambda f: f"{f[1].parent.name}/{f[1].stem}")
def test_top_down_plans_as_bottom_up_does(files):
    domain, problem, _ = load_htn(*files)
    bottom_up, top_down = ground_htn(domain, problem, top_down=False), ground_htn(domain, problem)
    assert top_down.statistics["methods"] <= bottom_up.statistics["methods"]
    planner = "htn-dfs" if bottom_up.total_order else "htn-dfs-linear"
    outcomes = [plan_task(htn, planner, 30) for htn in (bottom_up, top_down)]
    assert outcomes[0].status is outcomes[1].status
    if outcomes[0].plan is None:
        return
    # depth first, the methods are tried in the same order, and top down only drops methods whose
    # precondition can never hold: the same plan
    assert outcomes[0].plan.steps == outcomes[1].plan.steps
    text = write_plan(outcomes[1].decomposition)
    assert verify_htn_plan(domain, problem, read_plan(text, "plan")).valid


OPEN = """
(define (domain fetch)
  (:requirements :typing :hierarchy :method-preconditions)
  (:types item)
  (:predicates (wanted ?x - item) (held ?x - item))
  (:task main :parameters ())
  (:task fetch :parameters (?x - item))
  (:method go :parameters (?x - item) :task (main) :ordered-subtasks (fetch ?x))
  (:method fetch-it :parameters (?x - item) :task (fetch ?x) :precondition (wanted ?x)
    :ordered-subtasks (take ?x))
  (:action take :parameters (?x - item) :effect (held ?x)))
"""
OPEN_PROBLEM = """
(define (problem p) (:domain fetch)
  (:objects i1 i2 i3 - item)
  (:htn :subtasks (main))
  (:init (wanted i2)))
"""


@pytest.mark.parametrize("split", [True, False])
def test_an_argument_the_demanding_method_leaves_open_is_bound_below(split):
    # `go` names no ?x: (fetch ?x) is demanded for any item, and fetch-it's precondition picks i2
    htn = ground_htn(parse(OPEN, "d.hddl"), parse(OPEN_PROBLEM, "p.hddl"), split=split)
    assert [htn.methods[k].args for ks in htn.methods_of for k in ks if htn.methods[k].name == "fetch-it"] == [("i2",)]
    assert [a.args for a in htn.classical.actions] == [("i2",)]
    outcome = plan_task(htn, "htn-dfs", 10)
    assert [(s.action, s.args) for s in outcome.plan.steps] == [("take", ("i2",))]
