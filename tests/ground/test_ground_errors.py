"""What grounding refuses, and how it says so."""
from __future__ import annotations

import pytest

from ground_helpers import ground_text
from tampcli import exitcodes
from tampcli.lang.errors import SourceError, UnsupportedError

PROBLEM = "(define (problem t1) (:domain t) (:objects o) (:init (p o)) (:goal (q o)) {metric})"


def test_numeric_precondition_is_unsupported(tmp_path):
    domain = """(define (domain t) (:requirements :numeric-fluents) (:predicates (p ?x) (q ?x))
      (:functions (level ?x) - number)
      (:action a :parameters (?x) :precondition (and (p ?x) (> (level ?x) 1)) :effect (q ?x)))"""
    with pytest.raises(UnsupportedError, match="numeric condition") as err:
        ground_text(tmp_path, domain, PROBLEM.format(metric=""))
    assert err.value.exit_code == exitcodes.UNSUPPORTED
    assert "domain.pddl:" in str(err.value)   # located


def test_numeric_effect_other_than_total_cost_is_unsupported(tmp_path):
    domain = """(define (domain t) (:requirements :numeric-fluents) (:predicates (p ?x) (q ?x))
      (:functions (level ?x) - number)
      (:action a :parameters (?x) :precondition (p ?x) :effect (and (q ?x) (increase (level ?x) 1))))"""
    with pytest.raises(UnsupportedError, match="numeric effect .*level"):
        ground_text(tmp_path, domain, PROBLEM.format(metric=""))


def test_conditional_cost_is_unsupported(tmp_path):
    domain = """(define (domain t) (:requirements :action-costs :conditional-effects) (:predicates (p ?x) (q ?x))
      (:functions (total-cost) - number)
      (:action a :parameters (?x) :precondition (p ?x)
        :effect (and (q ?x) (when (q ?x) (increase (total-cost) 1)))))"""
    with pytest.raises(UnsupportedError, match="conditional action costs"):
        ground_text(tmp_path, domain, PROBLEM.format(metric="(:metric minimize (total-cost))"))


def test_other_metric_is_unsupported(tmp_path):
    domain = """(define (domain t) (:requirements :action-costs) (:predicates (p ?x) (q ?x))
      (:functions (total-cost) - number)
      (:action a :parameters (?x) :precondition (p ?x) :effect (and (q ?x) (increase (total-cost) 1))))"""
    with pytest.raises(UnsupportedError, match="metric"):
        ground_text(tmp_path, domain, PROBLEM.format(metric="(:metric maximize (total-cost))"))


def test_unstratifiable_axioms_are_a_located_error(tmp_path):
    domain = """(define (domain t) (:requirements :derived-predicates :negative-preconditions)
      (:predicates (p ?x) (q ?x) (win ?x) (lose ?x))
      (:derived (win ?x) (and (p ?x) (not (lose ?x))))
      (:derived (lose ?x) (and (p ?x) (not (win ?x))))
      (:action a :parameters (?x) :precondition (win ?x) :effect (q ?x)))"""
    with pytest.raises(SourceError, match="stratified") as err:
        ground_text(tmp_path, domain, PROBLEM.format(metric=""))
    assert err.value.exit_code == exitcodes.INPUT_ERROR
    assert err.value.first.loc is not None
