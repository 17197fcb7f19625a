"""`forall` over untyped variables, with the hundreds of objects of a stream run.

A `forall` becomes a negated derived predicate, never a conjunction over the objects. The
forall's free variables (the action's `?b ?p` in `(forall (?b2 ?p2) (imply (at-pose ?b2 ?p2)
(cfree ?b ?p ?b2 ?p2)))`) appear in no positive atom of its axiom, so without more the axiom
would be instantiated for every pair of objects; the static atoms next to the forall (`(kin ?b
?q ?p)`) restrict it to the bindings the action can have. The counts below are of the
instances the grounder builds (before unused axioms are pruned), which is where the time went.
"""
from __future__ import annotations

import pytest

from ground_helpers import load_text
from ground_naive import compare
from tampcli.ground import GroundingStats, ground
from tampcli.ground.instantiate import instantiate
from tampcli.ground.normalize import normalize
from tampcli.ground.reachability import explore

PLACE_CONDITIONS = {
    "forall": "(forall (?b2 ?p2) (imply (at-pose ?b2 ?p2) (cfree ?b ?p ?b2 ?p2)))",
    # the same, hand-compiled the way examples/continuous-blocks writes it
    "derived": "(not (unsafe ?b ?p))",
}


def blocks_domain(variant: str) -> str:
    unsafe = """(:derived (unsafe ?b ?p)
                   (exists (?b2 ?p2) (and (pose ?b ?p) (at-pose ?b2 ?p2) (not (cfree ?b ?p ?b2 ?p2)))))"""
    return f"""(define (domain blocks-forall) (:requirements :adl :derived-predicates)
      (:predicates (pose ?b ?p) (conf ?q) (kin ?b ?q ?p) (at-pose ?b ?p) (at-conf ?q) (holding ?b)
                   (hand-empty) (cfree ?b ?p ?b2 ?p2) (unsafe ?b ?p))
      {unsafe if variant == "derived" else ""}
      (:action pick :parameters (?b ?p ?q)
        :precondition (and (kin ?b ?q ?p) (at-pose ?b ?p) (hand-empty) (at-conf ?q))
        :effect (and (holding ?b) (not (at-pose ?b ?p)) (not (hand-empty))))
      (:action move :parameters (?q1 ?q2) :precondition (and (conf ?q1) (conf ?q2) (at-conf ?q1))
        :effect (and (at-conf ?q2) (not (at-conf ?q1))))
      (:action place :parameters (?b ?p ?q)
        :precondition (and (kin ?b ?q ?p) (at-conf ?q) (holding ?b) {PLACE_CONDITIONS[variant]})
        :effect (and (at-pose ?b ?p) (hand-empty) (not (holding ?b)))))"""


def blocks_problem(objects: int, poses: int = 12) -> str:
    """Three blocks, `poses` poses and confs with kinematics, and placeholders up to `objects`."""
    blocks = ["b0", "b1", "b2"]
    ps = [f"p{i}" for i in range(poses)]
    qs = [f"q{i}" for i in range(poses)]
    rest = [f"v{i}" for i in range(objects - len(blocks) - len(ps) - len(qs))]
    init = ["(hand-empty)", "(at-conf q0)"] + [f"(conf {q})" for q in qs]
    init += [f"(at-pose {b} {ps[i]})" for i, b in enumerate(blocks)]
    for i, p in enumerate(ps):
        b = blocks[i % 3]
        init += [f"(pose {b} {p})", f"(kin {b} {qs[i]} {p})"]
        init += [f"(cfree {b} {p} {blocks[j % 3]} {p2})" for j, p2 in enumerate(ps) if p2 != p and (i + j) % 7]
    return f"""(define (problem blocks-{objects}) (:domain blocks-forall)
      (:objects {' '.join(blocks + ps + qs + rest)}) (:init {' '.join(init)}) (:goal (at-pose b0 {ps[3]})))"""


def instances(domain, problem) -> tuple[int, int]:
    """(action instances, axiom instances) the grounder builds."""
    normal = normalize(domain, problem)
    raw = instantiate(normal, explore(normal))
    return len(raw.actions), len(raw.axioms)


def test_a_forall_next_to_static_atoms_is_instantiated_only_where_they_hold(tmp_path):
    sizes, tasks = {}, {}
    for variant in PLACE_CONDITIONS:
        folder = tmp_path / variant
        folder.mkdir()
        domain, problem = load_text(folder, blocks_domain(variant), blocks_problem(500))
        sizes[variant] = instances(domain, problem)
        stats = GroundingStats()
        tasks[variant] = (ground(domain, problem, stats, keep_irrelevant=True), stats)
    actions, axioms = sizes["forall"]
    # 12 kinematic (block, pose) pairs times a few reachable at-pose facts: tens, where
    # every pair of the 500 objects would give 500**2 times as many
    assert axioms <= sizes["derived"][1] <= 1000
    assert actions == sizes["derived"][0] <= 1000
    forall_task, forall_stats = tasks["forall"]
    derived_task, derived_stats = tasks["derived"]
    assert forall_stats.actions == derived_stats.actions
    assert forall_stats.axioms <= derived_stats.axioms
    assert sorted(a.label for a in forall_task.actions) == sorted(a.label for a in derived_task.actions)


def test_the_relevance_guard_keeps_the_meaning(tmp_path):
    # the naive semantics tries every triple of objects: a handful of them
    domain, problem = load_text(tmp_path, blocks_domain("forall"), blocks_problem(12, poses=4))
    task = ground(domain, problem, keep_irrelevant=True)
    result = compare(domain, problem, task, limit=400)
    assert result["goal_states"] > 0


GUARDS = """(define (domain guards) (:requirements :adl :derived-predicates)
  (:constants k0)
  (:predicates (link ?a ?b ?c) (mark ?a) (on ?a) (ok ?a ?b) (done ?a) (free))
  (:action toggle :parameters (?a) :precondition (mark ?a) :effect (and (when (on ?a) (not (on ?a)))
                                                                      (when (not (on ?a)) (on ?a))))
  ; static atoms with other variables, a constant and a repeated variable; the forall under an
  ; or and an exists, in an effect condition and in the goal
  (:action fire :parameters (?a ?b)
    :precondition (and (link ?a ?b k0) (link ?b ?a ?a)
                       (or (free) (exists (?c) (and (mark ?c) (forall (?d) (imply (on ?d) (ok ?c ?d))))))
                       (forall (?d) (imply (on ?d) (ok ?a ?d))))
    :effect (and (done ?a) (not (free))
                 (forall (?e) (when (and (mark ?e) (forall (?d) (imply (on ?d) (ok ?e ?d)))) (done ?e))))))"""


@pytest.mark.parametrize("init", [
    "(free) (mark o1) (mark o3) (on o1) (on o2)",
    "(mark o2) (on o3)",
    "(mark o1) (mark o2) (mark o3)",
])
def test_guards_under_or_exists_and_in_effects_agree_with_the_naive_semantics(tmp_path, init):
    links = "(link o1 o2 k0) (link o2 o1 o1) (link o2 o3 k0) (link o3 o2 o2) (link o3 o3 k0) (link o1 o1 o1)"
    oks = "(ok o1 o1) (ok o1 o2) (ok o2 o2) (ok o2 o3) (ok o3 o1) (ok o3 o2) (ok o3 o3) (ok k0 o1)"
    problem = f"""(define (problem guards-1) (:domain guards) (:objects o1 o2 o3)
      (:init {links} {oks} {init}) (:goal (and (done o2) (forall (?d) (imply (on ?d) (ok o3 ?d))))))"""
    domain, prob = load_text(tmp_path, GUARDS, problem)
    result = compare(domain, prob, ground(domain, prob, keep_irrelevant=True), limit=5000)
    assert result["states"] > 1


def test_an_unguarded_forall_stays_linear_in_the_objects(tmp_path):
    # nothing binds ?x but its type: one axiom instance per object, no expansion of the goal
    domain = """(define (domain plain) (:requirements :adl)
      (:predicates (safe ?x) (item ?x))
      (:action secure :parameters (?x) :precondition (item ?x) :effect (safe ?x)))"""
    objects = " ".join(f"o{i}" for i in range(500))
    items = " ".join(f"(item o{i})" for i in range(500))
    problem = f"""(define (problem plain-500) (:domain plain) (:objects {objects}) (:init {items})
      (:goal (forall (?x) (safe ?x))))"""
    actions, axioms = instances(*load_text(tmp_path, domain, problem))
    assert actions == 500
    assert axioms <= 502
