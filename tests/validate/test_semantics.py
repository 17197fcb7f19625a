"""The validator's PDDL semantics, each on a task small enough to check by hand."""
from __future__ import annotations

import pytest

from tampcli.lang import parse_text
from tampcli.lang.errors import UnsupportedError
from tampcli.planfile import parse_plan_text
from tampcli.validate import execute, validate_plan


def judge(domain: str, problem: str, plan: str, **options):
    d = parse_text(domain, "domain.pddl")
    p = parse_text(problem, "problem.pddl")
    pf = parse_plan_text(plan, "plan")
    options.setdefault("claimed_cost", pf.claimed_cost)
    return validate_plan(d, p, pf.plan, step_locs=pf.step_locs, **options)


SWITCH = """
(define (domain switch) (:requirements :adl)
  (:predicates (on) (p))
  (:action flip :effect (and (when (on) (not (on))) (when (not (on)) (on))))
  (:action touch :effect (and (not (p)) (p))))
"""


def switch_problem(init: str, goal: str) -> str:
    return f"(define (problem s) (:domain switch) (:init {init}) (:goal {goal}))"


def test_conditional_effects_read_the_state_before_the_action():
    # evaluated one after the other, the second `when` would switch the light back on
    assert judge(SWITCH, switch_problem("(on)", "(not (on))"), "(flip)").valid
    assert not judge(SWITCH, switch_problem("(on)", "(on)"), "(flip)").valid
    assert judge(SWITCH, switch_problem("(on)", "(on)"), "(flip)\n(flip)").valid


def test_an_action_that_deletes_and_adds_a_fact_leaves_it_true():
    assert judge(SWITCH, switch_problem("", "(p)"), "(touch)").valid


CLEANING = """
(define (domain cleaning) (:requirements :adl :typing)
  (:types item)
  (:predicates (dirty ?x - item) (clean ?x - item) (soap))
  (:action wash :precondition (soap)
    :effect (forall (?x - item) (when (dirty ?x) (and (clean ?x) (not (dirty ?x)))))))
"""


def test_universal_conditional_effect_applies_to_every_matching_object():
    problem = """(define (problem c) (:domain cleaning) (:objects a b c - item)
      (:init (soap) (dirty a) (dirty c)) (:goal (and (clean a) (clean c) (not (dirty a)))))"""
    execution = execute(parse_text(CLEANING), parse_text(problem), parse_plan_text("(wash)").plan)
    assert execution.report.valid
    (change,) = execution.changes
    assert set(change.added) == {("clean", "a"), ("clean", "c")}
    assert set(change.deleted) == {("dirty", "a"), ("dirty", "c")}


GRAPH = """
(define (domain graph) (:requirements :adl :derived-predicates :typing)
  (:types node)
  (:predicates (start ?x - node) (edge ?x ?y - node) (reach ?x - node) (unreached ?x - node))
  (:derived (reach ?x - node) (or (start ?x) (exists (?y - node) (and (reach ?y) (edge ?y ?x)))))
  (:derived (unreached ?x - node) (not (reach ?x)))
  (:action link :parameters (?x ?y - node) :precondition (unreached ?y) :effect (edge ?x ?y)))
"""
GRAPH_PROBLEM = """(define (problem g) (:domain graph) (:objects a b c d e - node)
  (:init (start a) (edge a b) (edge b c)) (:goal (and (reach d) (unreached e))))"""


def test_recursive_and_negated_derived_predicates_are_computed_stratum_by_stratum():
    assert judge(GRAPH, GRAPH_PROBLEM, "(link c d)").valid
    # d becomes reachable through c, so linking it again is not allowed: (unreached d) is false
    report = judge(GRAPH, GRAPH_PROBLEM, "(link c d)\n(link a d)")
    assert not report.valid
    failure = report.failures[0]
    assert (failure.kind, failure.step) == ("precondition", 2)
    (condition,) = failure.conditions
    assert (condition.text, condition.must_hold, condition.cause_step) == ("(unreached d)", True, 1)
    assert "derived predicate" in condition.hint


def test_a_derived_predicate_that_negates_itself_is_refused():
    domain = """(define (domain bad) (:requirements :adl :derived-predicates)
      (:predicates (p) (q)) (:derived (p) (not (p))) (:action a :effect (q)))"""
    with pytest.raises(UnsupportedError, match="its own negation"):
        judge(domain, "(define (problem b) (:domain bad) (:goal (q)))", "(a)")


LOGISTICS = """
(define (domain moving) (:requirements :typing :equality :negative-preconditions)
  (:types place vehicle - object truck - vehicle plane boat)
  (:constants depot - place)
  (:predicates (at ?v - object ?p - place))
  (:action drive :parameters (?t - vehicle ?from ?to - place)
    :precondition (and (at ?t ?from) (not (= ?from ?to)))
    :effect (and (not (at ?t ?from)) (at ?t ?to)))
  (:action fly :parameters (?x - (either plane boat) ?to - place)
    :effect (at ?x ?to)))
"""
MOVING = """(define (problem m) (:domain moving) (:objects home shop - place t1 - truck p1 - plane)
  (:init (at t1 depot)) (:goal (at t1 shop)))"""


def test_subtypes_constants_and_either_types():
    assert judge(LOGISTICS, MOVING, "(drive t1 depot shop)").valid           # truck is a vehicle; depot a constant
    assert judge(LOGISTICS, MOVING, "(fly p1 home)\n(drive t1 depot shop)").valid  # plane is (either plane boat)
    report = judge(LOGISTICS, MOVING, "(fly t1 shop)")
    assert report.failures[0].kind == "type"
    assert "'t1' is a truck" in report.failures[0].message and "plane or boat" in report.failures[0].message


def test_names_are_matched_whatever_their_case():
    assert judge(LOGISTICS, MOVING, "(DRIVE T1 Depot SHOP)").valid


def test_equality_failure_says_the_objects_are_the_same():
    report = judge(LOGISTICS, MOVING, "(drive t1 depot depot)")
    (condition,) = report.failures[0].conditions
    assert condition.text == "(= depot depot)" and not condition.must_hold
    assert "both are the object 'depot'" in condition.cause


def test_malformed_steps_are_named_with_their_line():
    report = judge(LOGISTICS, MOVING, "; a comment\n(drive t1 depot)")
    failure = report.failures[0]
    assert (failure.kind, failure.step, failure.loc.line) == ("arity", 1, 2)
    assert judge(LOGISTICS, MOVING, "(drve t1 depot shop)").failures[0].hint == "did you mean 'drive'?"
    assert judge(LOGISTICS, MOVING, "(drive t2 depot shop)").failures[0].kind == "unknown-object"


def test_blame_names_the_step_that_deleted_a_precondition():
    report = judge(LOGISTICS, MOVING, "(drive t1 depot home)\n(drive t1 depot shop)")
    failure = report.failures[0]
    assert (failure.step, report.steps_checked) == (2, 1)
    (condition,) = failure.conditions
    assert condition.text == "(at t1 depot)" and condition.must_hold
    assert condition.cause_step == 1 and "step 1 (drive t1 depot home) made it false" in condition.cause
    assert "drive" in condition.hint and "before step 2" in condition.hint


def test_goal_failure_lists_only_the_false_goal_literals():
    problem = MOVING.replace("(:goal (at t1 shop))", "(:goal (and (at t1 shop) (at p1 home) (at t1 depot)))")
    report = judge(LOGISTICS, problem, "(fly p1 home)")
    (failure,) = report.failures
    assert failure.kind == "goal"
    assert [c.text for c in failure.conditions] == ["(at t1 shop)"]
    assert "false in the initial state" in failure.conditions[0].cause


def test_an_empty_plan_is_valid_exactly_when_the_goal_holds_initially():
    assert judge(LOGISTICS, MOVING.replace("(at t1 shop)", "(at t1 depot)"), "").valid
    report = judge(LOGISTICS, MOVING, "; nothing to do")
    assert report.failures[0].kind == "goal" and "the plan is empty" in report.failures[0].message


QUANTIFIED = """
(define (domain party) (:requirements :adl :typing)
  (:types guest)
  (:predicates (invited ?g - guest) (arrived ?g - guest) (vip ?g - guest) (started))
  (:action start
    :precondition (and (forall (?g - guest) (imply (vip ?g) (arrived ?g)))
                       (exists (?g - guest) (arrived ?g)))
    :effect (started))
  (:action arrive :parameters (?g - guest) :precondition (invited ?g) :effect (arrived ?g)))
"""
PARTY = """(define (problem p) (:domain party) (:objects ann bob cy - guest)
  (:init (invited ann) (invited bob) (vip bob)) (:goal (started)))"""


def test_forall_imply_preconditions_report_the_counterexample():
    assert judge(QUANTIFIED, PARTY, "(arrive bob)\n(start)").valid
    report = judge(QUANTIFIED, PARTY, "(arrive ann)\n(start)")
    (condition,) = report.failures[0].conditions
    assert condition.text == "(arrived bob)"
    assert "for ?g = bob" in condition.note and "because (vip bob) holds" in condition.note


def test_a_false_exists_is_reported_whole():
    report = judge(QUANTIFIED, PARTY.replace("(vip bob)", ""), "(start)")
    (condition,) = report.failures[0].conditions
    assert condition.text == "(exists (?g - guest) (arrived ?g))"


COSTS = """
(define (domain travel) (:requirements :typing :action-costs)
  (:types city)
  (:predicates (at ?c - city))
  (:functions (road ?a ?b - city) - number (total-cost) - number)
  (:action go :parameters (?a ?b - city) :precondition (at ?a)
    :effect (and (not (at ?a)) (at ?b) (increase (total-cost) (road ?a ?b))))
  (:action wait :parameters (?a - city) :precondition (at ?a) :effect (at ?a)))
"""
TRAVEL = """(define (problem t) (:domain travel) (:objects x y z - city)
  (:init (at x) (= (road x y) 4) (= (road y z) 2.5) (= (total-cost) 0))
  (:goal (at z)) (:metric minimize (total-cost)))"""


def test_action_costs_come_from_static_functions_and_the_claim_is_checked():
    report = judge(COSTS, TRAVEL, "(go x y)\n(wait y)\n(go y z)\n; cost = 6.5 (general cost)")
    assert report.valid and report.cost == 6.5 and report.step_costs == (4, 0, 2.5)
    wrong = judge(COSTS, TRAVEL, "(go x y)\n(go y z)\n; cost = 6 (general cost)")
    assert [f.kind for f in wrong.failures] == ["cost"]
    assert "claims cost 6, but its steps cost 6.5" in wrong.failures[0].message


def test_a_cost_read_from_an_undefined_function_value_is_an_error():
    report = judge(COSTS, TRAVEL, "(go x z)")
    assert report.failures[0].kind == "undefined-value"
    assert "(road x z)" in report.failures[0].message


def test_without_a_metric_every_step_costs_one():
    report = judge(COSTS, TRAVEL.replace("(:metric minimize (total-cost))", ""), "(go x y)\n(go y z)\n; cost = 2")
    assert report.valid and report.cost == 2 and report.unit_cost


def test_recorded_step_costs_are_checked_when_asked():
    d, p = parse_text(COSTS), parse_text(TRAVEL)
    plan = parse_plan_text("(go x y)\n(go y z)").plan  # read from a plan file: every step says cost 1
    report = validate_plan(d, p, plan, check_step_costs=True)
    assert report.failures[0].kind == "cost" and report.failures[0].step == 1
    assert "recorded with cost 1, but it costs 4" in report.failures[0].message


def test_report_json_carries_the_verdict_and_the_reasons():
    doc = judge(LOGISTICS, MOVING, "(drive t1 depot home)\n(drive t1 depot shop)").to_json()
    assert doc["valid"] is False and doc["steps"] == 2 and doc["steps_checked"] == 1
    (failure,) = doc["failures"]
    assert failure["kind"] == "precondition" and failure["step"] == 2 and failure["line"] == 2
    assert failure["conditions"][0]["literal"] == "(at t1 depot)"
    assert failure["conditions"][0]["cause_step"] == 1


def test_a_metric_the_plan_cannot_evaluate_counts_steps():
    problem = TRAVEL.replace("(:metric minimize (total-cost))", "(:metric minimize (total-time))")
    report = judge(COSTS, problem, "(go x y)\n(go y z)\n; cost = 2")
    assert report.valid and report.unit_cost and report.cost == 2


def test_a_negated_conjunction_is_reported_whole_and_blamed_on_the_step_that_falsified_it():
    domain = """(define (domain lamps) (:requirements :adl)
      (:predicates (p) (q) (done))
      (:action light-p :effect (p)) (:action light-q :effect (q))
      (:action finish :precondition (not (and (p) (q))) :effect (done)))"""
    report = judge(domain, "(define (problem l) (:domain lamps) (:init (p)) (:goal (done)))", "(light-q)\n(finish)")
    (condition,) = report.failures[0].conditions
    assert condition.text == "(not (and (p) (q)))" and condition.must_hold
    assert condition.cause == "step 1 (light-q) made it false" and condition.cause_step == 1
