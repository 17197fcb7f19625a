"""The partial-order search merges a network only with one it is isomorphic to, so running out of
networks is a proof that no plan exists (exit 11), not a give-up (exit 12). And a proof by the
top-down grounding is sound where the methods confine what the relaxation would let spread."""
from __future__ import annotations

from cli_support import tamp

from tampcli import exitcodes
from tampcli.htn import plan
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


# Minecraft-Player's false-looking proof in small: the player walks only along a floor (goto steps
# through `next`, which joins cells of one floor), so from floor 1 it reaches f1-b and f2-b but
# never f3-b, the top of the column. A plan's walks are what the demanded gotos name, so the
# top-down relaxation keeps (player-at) on the player's floor too and proves no plan exists; bottom
# up, (walk ?p ?n) reaches every floor, and only the complete search finds none.
FLOORS = """(define (domain floors)
  (:requirements :hierarchy :typing :negative-preconditions :method-preconditions)
  (:types cell num)
  (:predicates (empty ?c - cell) (block ?c - cell) (player-at ?c - cell) (next ?a ?b - cell)
               (above ?a ?b - cell) (reach ?p ?c - cell) (prev ?n ?m - num) (one ?n - num))
  (:task column :parameters (?c - cell ?h - num))
  (:task place :parameters (?c - cell))
  (:task goto :parameters (?from ?goal - cell))
  (:method column-top :parameters (?c - cell ?h - num) :task (column ?c ?h)
    :precondition (one ?h) :ordered-subtasks (place ?c))
  (:method column-more :parameters (?c ?c2 - cell ?h ?h2 - num) :task (column ?c ?h)
    :precondition (and (prev ?h ?h2) (above ?c ?c2)) :ordered-subtasks (and (place ?c) (column ?c2 ?h2)))
  (:method place-here :parameters (?c ?p - cell) :task (place ?c)
    :precondition (and (empty ?c) (player-at ?p) (reach ?p ?c)) :ordered-subtasks (put ?c))
  (:method place-after-going :parameters (?c ?p - cell) :task (place ?c)
    :precondition (and (player-at ?p) (not (reach ?p ?c))) :ordered-subtasks (and (goto ?p ?c) (place ?c)))
  (:method goto-stop :parameters (?from ?goal ?p - cell) :task (goto ?from ?goal)
    :precondition (and (reach ?from ?goal) (player-at ?p)) :ordered-subtasks (walk ?p ?from))
  (:method goto-step :parameters (?from ?goal ?n - cell) :task (goto ?from ?goal)
    :precondition (and (next ?from ?n) (empty ?n)) :ordered-subtasks (goto ?n ?goal))
  (:action walk :parameters (?p ?n - cell) :precondition (and (player-at ?p) (empty ?n))
    :effect (and (player-at ?n) (not (player-at ?p))))
  (:action put :parameters (?c - cell) :precondition (empty ?c) :effect (and (not (empty ?c)) (block ?c))))
"""


def floors_problem(player: str) -> str:
    """The column f1-b f2-b f3-b to build; a cell reaches its own column one floor up and down."""
    cells = [f"f{k}-{c}" for k in (1, 2, 3) for c in "ab"]
    reach = [f"(reach f{k}-{c} f{j}-{c})" for c in "ab" for k in (1, 2, 3) for j in (1, 2, 3) if abs(k - j) <= 1]
    return f"""(define (problem column) (:domain floors)
  (:objects {" ".join(cells)} - cell n1 n2 n3 - num)
  (:htn :ordered-subtasks (column f1-b n3))
  (:init (player-at {player}) (one n1) (prev n2 n1) (prev n3 n2) {" ".join(f"(empty {c})" for c in cells)}
    {" ".join(f"(next f{k}-a f{k}-b) (next f{k}-b f{k}-a)" for k in (1, 2, 3))}
    {" ".join(f"(above f{k}-{c} f{k + 1}-{c})" for c in "ab" for k in (1, 2))} {" ".join(reach)}))
"""


def _floors(tmp_path, player: str):
    (tmp_path / "d.hddl").write_text(FLOORS)
    (tmp_path / "p.hddl").write_text(floors_problem(player))
    return tmp_path / "d.hddl", tmp_path / "p.hddl"


def test_grounding_proves_a_player_kept_on_floor_1_cannot_top_the_column(tmp_path, capsys):
    domain, problem = _floors(tmp_path, "f1-a")
    code, _, err = tamp(capsys, "plan", domain, problem)
    assert code == exitcodes.UNSOLVABLE, err
    assert "grounding proved" in err


def test_the_complete_search_over_the_bottom_up_grounding_agrees(tmp_path):
    outcome = plan(*_floors(tmp_path, "f1-a"), planner="htn-gbfs", top_down=False)
    assert outcome.exit_code == exitcodes.UNSOLVABLE
    assert outcome.statistics["methods"] > 0 and outcome.statistics["expanded"] > 0


def test_a_player_on_floor_2_walks_along_it_and_builds_the_column(tmp_path, capsys):
    domain, problem = _floors(tmp_path, "f2-a")
    (tmp_path / "plan.txt").write_text("")
    code, out, err = tamp(capsys, "plan", domain, problem, "-p", "htn-dfs", "--plan-file", tmp_path / "plan.txt")
    assert code == exitcodes.SUCCESS, err
    assert "walk f2-a f2-b" in out and "put f3-b" in out
    code, _, err = tamp(capsys, "validate", domain, problem, tmp_path / "plan.txt")
    assert code == exitcodes.SUCCESS, err
