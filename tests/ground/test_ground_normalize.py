"""Each normalisation step, on tiny domains written inline."""
from __future__ import annotations

import pytest

from ground_helpers import ground_text, load_text
from tampcli.ground.normalize import EQUALITY, TypeTable, normalize

HEADER = "(define (domain t) (:requirements :adl :typing :derived-predicates)"


def problem(objects: str, init: str = "", goal: str = "(and)") -> str:
    return f"(define (problem t1) (:domain t) (:objects {objects}) (:init {init}) (:goal {goal}))"


def normal(tmp_path, domain: str, prob: str):
    return normalize(*load_text(tmp_path, domain, prob))


def test_imply_becomes_two_variants_with_the_negated_condition(tmp_path):
    n = normal(tmp_path, HEADER + """(:predicates (p ?x) (q ?x) (r ?x))
      (:action a :parameters (?x) :precondition (imply (p ?x) (q ?x)) :effect (r ?x)))""", problem("o"))
    pres = [{(l.predicate, l.negated) for l in a.precondition} for a in n.actions]
    assert len(pres) == 2
    assert ("p", True) in pres[0] | pres[1] and ("q", False) in pres[0] | pres[1]
    assert all(a.name == "a" and a.args == ("?x",) for a in n.actions)


def test_negation_is_pushed_through_and_or_exists(tmp_path):
    n = normal(tmp_path, HEADER + """(:predicates (p ?x) (q ?x) (r ?x))
      (:action a :parameters (?x) :precondition (not (or (p ?x) (exists (?y) (q ?y)))) :effect (r ?x)))""",
               problem("o"))
    [a] = n.actions
    lits = {(l.predicate, l.negated) for l in a.precondition}
    assert ("p", True) in lits
    # not exists q == forall not q: the negation of an axiom that says some q holds
    derived = [l for l in a.precondition if l.predicate in n.derived]
    assert len(derived) == 1 and derived[0].negated
    [ax] = [x for x in n.axioms if x.predicate == derived[0].predicate]
    assert ("q", False) in {(l.predicate, l.negated) for l in ax.body}


def test_forall_precondition_becomes_a_negated_derived_predicate(tmp_path):
    n = normal(tmp_path, HEADER + """(:types b) (:predicates (bad ?x - b) (ok))
      (:action a :parameters () :precondition (forall (?x - b) (not (bad ?x))) :effect (ok)))""",
               problem("o1 o2 - b"))
    [a] = n.actions
    [lit] = [l for l in a.precondition]
    assert lit.negated and lit.predicate in n.derived and lit.args == ()
    [ax] = n.axioms
    assert ax.predicate == lit.predicate
    assert ("bad", False) in {(l.predicate, l.negated) for l in ax.body}


def test_existential_becomes_a_parameter_that_is_not_printed(tmp_path):
    n = normal(tmp_path, HEADER + """(:predicates (p ?x ?y) (q ?x))
      (:action a :parameters (?x) :precondition (exists (?y) (p ?x ?y)) :effect (q ?x)))""", problem("o1 o2"))
    [a] = n.actions
    assert a.args == ("?x",) and len(a.params) == 2
    task = ground_text(tmp_path, HEADER + """(:predicates (p ?x ?y) (q ?x))
      (:action a :parameters (?x) :precondition (exists (?y) (p ?x ?y)) :effect (q ?x)))""",
                       problem("o1 o2", "(p o1 o1) (p o1 o2)"))
    # both witnesses give the same ground action, which is kept once
    assert [(x.name, x.args) for x in task.actions] == [("a", ("o1",))]


def test_forall_when_effect_has_its_own_parameters(tmp_path):
    n = normal(tmp_path, HEADER + """(:types b) (:predicates (p ?x - b) (q ?x - b) (go))
      (:action a :parameters () :precondition (go)
         :effect (forall (?x - b) (when (p ?x) (not (q ?x))))))""", problem("o1 o2 - b", "(go)"))
    [a] = n.actions
    [e] = a.effects
    assert len(e.params) == 1 and e.literal.negated and e.literal.predicate == "q"
    assert ("p", False) in {(l.predicate, l.negated) for l in e.condition}


def test_types_follow_multiple_inheritance_and_either(tmp_path):
    domain, prob = load_text(tmp_path, HEADER + """(:types a b c - object d - a d - b e - c)
      (:predicates (p ?x - (either b e))) (:action n :parameters (?x - (either b e)) :precondition (p ?x)
       :effect (not (p ?x))))""", problem("od - d oe - e oa - a oc - c"))
    types = TypeTable(domain, prob)
    assert sorted(types.extension(("a",))) == ["oa", "od"]
    assert sorted(types.extension(("b",))) == ["od"]
    assert sorted(types.extension(("either", "b", "e")[1:])) == ["od", "oe"]
    assert sorted(types.extension(("object",))) == ["oa", "oc", "od", "oe"]


def test_equality_with_a_constant_is_substituted_into_the_arguments(tmp_path):
    domain = HEADER + """(:constants k) (:predicates (p ?x) (q ?x))
      (:action a :parameters (?x) :precondition (and (= ?x k) (p ?x)) :effect (q ?x)))"""
    n = normal(tmp_path, domain, problem("o", "(p k)"))
    [a] = n.actions
    assert a.args == ("k",) and a.params == ()
    assert all(l.predicate != EQUALITY for l in a.precondition)


def test_contradictory_equalities_remove_the_variant(tmp_path):
    domain = HEADER + """(:constants k m) (:predicates (p ?x) (q ?x))
      (:action a :parameters (?x) :precondition (or (and (= ?x k) (= ?x m)) (p ?x)) :effect (q ?x)))"""
    n = normal(tmp_path, domain, problem("o"))
    assert len(n.actions) == 1


def test_inequality_between_parameters_is_checked_on_bindings(tmp_path):
    task = ground_text(tmp_path, HEADER + """(:predicates (p ?x ?y) (q ?x))
      (:action a :parameters (?x ?y) :precondition (and (q ?x) (q ?y) (not (= ?x ?y))) :effect (p ?x ?y)))""",
                       problem("o1 o2", "(q o1) (q o2)"))
    assert sorted(a.args for a in task.actions) == [("o1", "o2"), ("o2", "o1")]


def test_conjunctive_goal_needs_no_axiom_and_complex_goal_gets_one(tmp_path):
    domain = HEADER + """(:predicates (p ?x) (q ?x)) (:action a :parameters (?x) :precondition (p ?x) :effect (q ?x)))"""
    simple = normal(tmp_path, domain, problem("o1 o2", "(p o1)", "(and (q o1) (not (q o2)))"))
    assert not simple.axioms and len(simple.goal) == 2
    complex_ = normal(tmp_path, domain, problem("o1 o2", "(p o1)", "(and (q o1) (forall (?x) (q ?x)))"))
    assert any(l.predicate == "@goal" for l in complex_.goal)
    assert ("q", ("o1",)) in {(l.predicate, l.args) for l in complex_.goal}


def test_static_facts_are_folded_away(tmp_path):
    task = ground_text(tmp_path, HEADER + """(:predicates (link ?x ?y) (at ?x))
      (:action go :parameters (?x ?y) :precondition (and (at ?x) (link ?x ?y)) :effect (and (at ?y) (not (at ?x)))))""",
                       problem("o1 o2 o3", "(at o1) (link o1 o2) (link o2 o3)"))
    assert {pred for pred, _ in task.facts} == {"at"}
    assert sorted(a.args for a in task.actions) == [("o1", "o2"), ("o2", "o3")]
    assert all(len(a.pre) == 1 for a in task.actions)


def test_facts_that_no_action_changes_are_folded_away(tmp_path):
    # (light) is a fluent predicate, but nothing reachable deletes it: it is always true
    task = ground_text(tmp_path, HEADER + """(:predicates (light) (at ?x) (never))
      (:action go :parameters (?x) :precondition (and (light) (not (never))) :effect (at ?x))
      (:action off :parameters () :precondition (never) :effect (not (light))))""",
                       problem("o1", "(light)", "(at o1)"))
    assert [name for name, _ in task.facts] == ["at"]
    [a] = task.actions
    assert a.pre == () and a.pre_neg == ()


def test_a_fact_deleted_and_added_by_one_action_is_not_deleted(tmp_path):
    # rovers' communicate actions: (not (available ?r)) ... (available ?r); add wins over delete, so
    # (free) stays true in every state; (busy) is deleted for real (only conditionally re-added)
    task = ground_text(tmp_path, HEADER + """(:predicates (free) (busy) (done ?x) (ok))
      (:action talk :parameters (?x) :precondition (and (free) (busy))
        :effect (and (not (free)) (free) (done ?x) (not (busy)) (when (ok) (busy))))
      (:action fix :parameters () :precondition () :effect (ok)))""",
                       problem("o1 o2", "(free) (busy)", "(and (done o1) (done o2))"))
    assert sorted(name for name, _ in task.facts) == ["busy", "done", "done", "ok"]
    busy = task.facts.index(("busy", ()))
    assert [a.pre for a in task.actions if a.name == "talk"] == [(busy,), (busy,)]


def test_unreachable_goal_gives_a_task_without_goal_state(tmp_path):
    task = ground_text(tmp_path, HEADER + """(:predicates (p ?x) (q ?x))
      (:action a :parameters (?x) :precondition (p ?x) :effect (q ?x)))""", problem("o1 o2", "(p o1)", "(q o2)"))
    from ground_helpers import reachable
    states, solvable = reachable(task)
    assert states == 2 and not solvable


COSTED = """(define (domain t) (:requirements :action-costs) (:predicates (p) (q))
  {functions}
  (:action a :parameters () :precondition (p) :effect (and (q) {increase}))
  (:action b :parameters () :precondition (q) :effect (not (q))))"""


@pytest.mark.parametrize("metric", ["", "(:metric minimize (total-cost))"])
def test_declared_total_cost_gives_action_costs(tmp_path, metric):
    domain = COSTED.format(functions="(:functions (total-cost) - number)", increase="(increase (total-cost) 5)")
    task = ground_text(tmp_path, domain, f"(define (problem t1) (:domain t) (:init (p)) (:goal (q)) {metric})")
    assert task.uses_costs
    assert sorted(a.cost for a in task.actions) == [0, 5]   # no increase effect: cost 0, as in Fast Downward


def test_without_total_cost_every_action_costs_one(tmp_path):
    domain = COSTED.format(functions="", increase="")
    task = ground_text(tmp_path, domain, "(define (problem t1) (:domain t) (:init (p)) (:goal (q)))")
    assert not task.uses_costs
    assert [a.cost for a in task.actions] == [1, 1]
