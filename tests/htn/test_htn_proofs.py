"""The partial-order search merges a network only with one it is isomorphic to, so running out of
networks is a proof that no plan exists (exit 11), not a give-up (exit 12)."""
from __future__ import annotations

from cli_support import tamp

from tampcli import exitcodes
from tampcli.htn.progression import _canonical, _same_network

E = frozenset()

# a's delete of (ready) comes before b needs it: relaxed reachability cannot see that no order works
DOMAIN = """(define (domain order)
  (:requirements :hierarchy :negative-preconditions)
  (:predicates (ready) (done-a))
  (:task job :parameters ())
  (:method m-job :parameters () :task (job)
    :ordered-subtasks (and (t1 (do-a)) (t2 (do-b))))
  (:action do-a :parameters () :precondition (ready) :effect (and (not (ready)) (done-a)))
  (:action do-b :parameters () :precondition (and (ready) (done-a)) :effect ()))
"""
PROBLEM = """(define (problem p) (:domain order)
  (:htn :parameters () :subtasks (and (job)))
  (:init (ready)))
"""


# m-paired and m-first give networks with the same tasks and the same canonical form; only
# m-first's wiring allows x y y x, the one order do-y's second run (it clears p) lets through
WIRING = """(define (domain wiring)
  (:requirements :hierarchy :negative-preconditions :conditional-effects)
  (:predicates (p) (q))
  (:task job :parameters ())
  (:method m-paired :parameters () :task (job)
    :subtasks (and (x1 (do-x)) (x2 (do-x)) (y1 (do-y)) (y2 (do-y)))
    :ordering (and (< x1 y1) (< x2 y2)))
  (:method m-first :parameters () :task (job)
    :subtasks (and (x1 (do-x)) (x2 (do-x)) (y1 (do-y)) (y2 (do-y)))
    :ordering (and (< x1 y1) (< x1 y2)))
  (:action do-x :parameters () :precondition (not (p)) :effect (p))
  (:action do-y :parameters () :precondition (p) :effect (and (q) (when (q) (not (p))))))
"""
WIRING_PROBLEM = """(define (problem w) (:domain wiring)
  (:htn :parameters () :subtasks (and (job)))
  (:init))
"""


def test_a_network_merged_on_its_key_alone_is_searched_before_giving_up(tmp_path, capsys):
    (tmp_path / "d.hddl").write_text(WIRING)
    (tmp_path / "p.hddl").write_text(WIRING_PROBLEM)
    (tmp_path / "plan.txt").write_text("")
    code, out, err = tamp(capsys, "plan", tmp_path / "d.hddl", tmp_path / "p.hddl", "-p", "htn-gbfs",
                             "--plan-file", tmp_path / "plan.txt")
    assert code == exitcodes.SUCCESS, err
    assert "m-first" in out
    code, _, err = tamp(capsys, "validate", tmp_path / "d.hddl", tmp_path / "p.hddl", tmp_path / "plan.txt")
    assert code == exitcodes.SUCCESS, err


def test_networks_with_the_same_tasks_wired_differently_are_not_the_same():
    # a1 < b1 and a2 < b2, against a1 < b1 and a1 < b2 (a2 free): the same canonical form
    one = ((1, 10, E), (2, 10, E), (3, 20, frozenset({1})), (4, 20, frozenset({2})))
    two = ((1, 10, E), (2, 10, E), (3, 20, frozenset({1})), (4, 20, frozenset({1})))
    assert _canonical(one) == _canonical(two)
    assert not _same_network(one, two) and not _same_network(two, one)


def test_networks_equal_up_to_their_uids_are_the_same():
    one = ((1, 10, E), (2, 10, E), (3, 20, frozenset({1})), (4, 30, frozenset({2, 3})))
    renamed = ((9, 30, frozenset({7, 5})), (5, 20, frozenset({6})), (6, 10, E), (7, 10, E))
    assert _same_network(one, renamed)
    assert not _same_network(one, renamed[:3])


def test_symmetric_instances_are_matched_by_backtracking():
    # 1 and 2 look alike, and so do 3 and 4: only what follows those tells 1 goes to 12, not 11
    one = ((1, 10, E), (2, 10, E), (3, 20, frozenset({1})), (4, 20, frozenset({2})),
           (5, 40, frozenset({3})), (6, 50, frozenset({4})))
    two = ((11, 10, E), (12, 10, E), (13, 20, frozenset({11})), (14, 20, frozenset({12})),
           (15, 50, frozenset({13})), (16, 40, frozenset({14})))
    assert _same_network(one, two)
    wrong = two[:4] + ((15, 40, frozenset({13})), (16, 40, frozenset({14})))
    assert not _same_network(one, wrong)


def test_an_exhausted_partial_order_search_is_a_proof(tmp_path, capsys):
    (tmp_path / "d.hddl").write_text(DOMAIN)
    (tmp_path / "p.hddl").write_text(PROBLEM)
    code, out, err = tamp(capsys, "plan", tmp_path / "d.hddl", tmp_path / "p.hddl", "-p", "htn-gbfs")
    assert code == exitcodes.UNSOLVABLE, err
    assert "proved unsolvable" in err and "gave up" not in err
