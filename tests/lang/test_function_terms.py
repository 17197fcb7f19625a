"""The function terms of formulas, effects and expressions (model.function_terms), and the ones a
domain's actions read (stream_checks.function_uses), at every depth and in the order of the source."""
from __future__ import annotations

from tampcli.lang import parse_text
from tampcli.lang.model import function_terms
from tampcli.lang.stream_checks import function_uses

DOMAIN = """(define (domain d) (:requirements :adl :numeric-fluents :action-costs)
  (:predicates (p ?x) (q ?x))
  (:functions (fuel ?x) (cap ?x) (far ?x) (slow) (wear ?x) (total-cost))
  (:action go :parameters (?x)
    :precondition (and (p ?x) (or (q ?x) (> (fuel ?x) (* 2 (- (cap ?x) (far ?x)))))
                       (imply (q ?x) (>= (fuel ?x) 1)) (forall (?y) (< (slow) 3)))
    :effect (and (decrease (fuel ?x) (+ (far ?x) (slow)))
                 (forall (?y) (when (>= (wear ?y) 2) (increase (total-cost) (wear ?y)))))))"""


def names(terms) -> list[str]:
    return [f"({' '.join((t.name, *t.args))})" for t in terms]


def test_every_term_of_the_action_in_the_order_of_the_source():
    action = parse_text(DOMAIN, "d.pddl").actions[0]
    assert names(function_terms(action.precondition)) == ["(fuel ?x)", "(cap ?x)", "(far ?x)", "(fuel ?x)",
                                                          "(slow)"]
    # an effect's assigned fluents are terms too
    assert names(function_terms(action.effect)) == ["(fuel ?x)", "(far ?x)", "(slow)", "(wear ?y)",
                                                    "(total-cost)", "(wear ?y)"]


def test_the_terms_an_action_reads_leave_out_the_fluents_it_assigns():
    assert names(function_uses(parse_text(DOMAIN, "d.pddl"))) == [
        "(fuel ?x)", "(cap ?x)", "(far ?x)", "(fuel ?x)", "(slow)", "(far ?x)", "(slow)", "(wear ?y)", "(wear ?y)"]
