"""The grounded task behaves exactly like the PDDL task, checked against a naive semantics.

`ground_naive.compare` walks both state spaces in lockstep from the initial state and
asserts the same states, applicable actions, successors, costs, derived facts and goal
tests. The hand-written domains in tests/data/ground cover one normalisation each (see
their header comments); the IPC ones are small first problems.
"""
from __future__ import annotations

import pytest

from ground_helpers import load_data, load_text, reachable
from ground_naive import compare
from tampcli.ground import ground

CASES = [
    ("shapes", 400),
    ("network", 150),
    ("tolls", 400),
    ("untyped", 400),
    ("equalities", 400),
    ("ipc/briefcaseworld", 400),
    ("ipc/miconic-fulladl", 400),
    ("ipc/schedule", 150),
    ("ipc/childsnack", 400),
    ("ipc/blocks", 400),
    ("ipc/storage", 400),
    ("ipc/elevators", 25),
    ("ipc/psr-middle", 3),
]


@pytest.mark.parametrize("name,limit", CASES, ids=[c[0] for c in CASES])
def test_grounded_task_agrees_with_naive_semantics(name, limit):
    domain, problem = load_data(name)
    result = compare(domain, problem, ground(domain, problem, keep_irrelevant=True), limit=limit)
    assert result["states"] > 1


def test_small_state_spaces_are_explored_completely():
    # a full walk (no limit reached) also compares the set of all reachable states and goal reachability
    for name in ("tolls", "untyped", "equalities", "ipc/briefcaseworld", "ipc/childsnack", "ipc/miconic-fulladl"):
        domain, problem = load_data(name)
        task = ground(domain, problem, keep_irrelevant=True)
        result = compare(domain, problem, task, limit=10_000)
        states, solvable = reachable(task)
        assert result["states"] == states
        assert (result["goal_states"] > 0) == solvable


DISJUNCTIVE = """
(define (domain wide)
  (:requirements :adl)
  (:predicates (a ?x) (b ?x) (c ?x) (d ?x) (e ?x) (f ?x) (g ?x) (h ?x) (done ?x))
  (:action flip
    :parameters (?x)
    :precondition (and (or (a ?x) (b ?x)) (or (b ?x) (c ?x)) (or (c ?x) (d ?x)) (or (d ?x) (e ?x))
                       (or (e ?x) (f ?x)) (or (f ?x) (g ?x)) (or (g ?x) (h ?x)) (not (done ?x)))
    :effect (done ?x))
  (:action set
    :parameters (?x)
    :precondition (not (done ?x))
    :effect (and (when (a ?x) (and (not (a ?x)) (c ?x))) (when (not (a ?x)) (and (a ?x) (f ?x)))
                 (when (c ?x) (and (e ?x) (not (g ?x)))) (when (not (c ?x)) (and (g ?x) (not (h ?x)))))))
"""


def test_wide_disjunction_goes_through_axioms_and_keeps_its_meaning(tmp_path):
    problem = """(define (problem wide-1) (:domain wide) (:objects o1 o2)
      (:init (b o1) (d o1) (h o1) (b o2) (c o2) (e o2) (g o2)) (:goal (and (done o1) (done o2))))"""
    domain_model, problem_model = load_text(tmp_path, DISJUNCTIVE, problem)
    task = ground(domain_model, problem_model, keep_irrelevant=True)
    assert task.axioms   # 2**7 conjunctions exceed the DNF limit: the disjunctions became axioms
    result = compare(domain_model, problem_model, task, limit=10_000)
    assert result["goal_states"] > 0
