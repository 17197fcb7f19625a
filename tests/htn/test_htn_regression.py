"""Sink regression (tampcli/htn/regression.py) and the h^2 mutexes it uses (tampcli/htn/mutexes.py),
on Post correspondence problems written as HTN problems the way the IPC 2020 PCP domain writes
them: two recursive tasks choose tiles in turn and then spell the tiles' strings backwards, one
letter each in turn; a letter of the second string must match the letter the first just wrote."""
from __future__ import annotations

import pytest

from tampcli.htn.ground import ground_htn
from tampcli.htn.heuristics import NeededFacts
from tampcli.htn.ipc_format import read_plan, write_plan
from tampcli.htn.load import load_htn
from tampcli.htn.mutexes import mutexes
from tampcli.htn.planners import plan
from tampcli.search.result import Status
from tampcli.validate.htn import verify_htn_plan


def pcp_domain(tiles: list[tuple[str, str]]) -> str:
    """tiles: (top, bottom) strings over the letters a and b."""
    methods = []
    for side, g in ((0, "g1"), (1, "g2")):
        for i, tile in enumerate(tiles, 1):
            letters = [f"(s{j} (put-{c}-{g}))" for j, c in enumerate(tile[side])]
            for recursive in (True, False):
                subtasks = [f"(s-tile (tile{i}-{g}))"] + (["(s-rest (seq-" + g + "))"] if recursive else []) + letters
                names = [s.split()[0][1:] for s in subtasks]
                order = " ".join(f"(< {a} {b})" for a, b in zip(names, names[1:]))
                methods.append(f"""  (:method {g}-tile{i}{'-more' if recursive else ''} :parameters () :task (seq-{g})
    :subtasks (and {' '.join(subtasks)}) :ordering (and {order}))""")
    actions = []
    for i in range(1, len(tiles) + 1):
        actions.append(f"  (:action tile{i}-g1 :parameters () :precondition (turn-a) "
                       f":effect (and (not (turn-a)) (turn-b) (tile{i})))")
        actions.append(f"  (:action tile{i}-g2 :parameters () :precondition (and (turn-b) (tile{i})) "
                       f":effect (and (not (turn-b)) (turn-a) (not (tile{i}))))")
    for c in "ab":
        actions.append(f"  (:action put-{c}-g1 :parameters () :precondition (turn-a) "
                       f":effect (and (not (turn-a)) (turn-b) (letter-{c})))")
        actions.append(f"  (:action put-{c}-g2 :parameters () :precondition (and (turn-b) (letter-{c})) "
                       f":effect (and (not (turn-b)) (turn-a) (not (letter-{c}))))")
    tile_facts = " ".join(f"(tile{i})" for i in range(1, len(tiles) + 1))
    return f"""(define (domain pcp)
  (:requirements :negative-preconditions :hierarchy)
  (:predicates (turn-a) (turn-b) (letter-a) (letter-b) {tile_facts})
  (:task seq-g1 :parameters ())
  (:task seq-g2 :parameters ())
{chr(10).join(methods)}
{chr(10).join(actions)})
"""


PROBLEM = """(define (problem p) (:domain pcp)
  (:htn :parameters () :subtasks (and (t1 (seq-g1)) (t2 (seq-g2))))
  (:init (turn-a))
  (:goal (turn-a)))
"""
NO_MATCH = [("a", "b"), ("ab", "ba")]        # no tile's strings start (or end) with the same letter
MATCH = [("ab", "a"), ("b", "bb")]           # tiles 1 2: abb = abb


def _write(tmp_path, tiles):
    (tmp_path / "d.hddl").write_text(pcp_domain(tiles))
    (tmp_path / "p.hddl").write_text(PROBLEM)
    return tmp_path / "d.hddl", tmp_path / "p.hddl"


@pytest.mark.parametrize("planner", ["htn-gbfs", "htn-gbfs-tdg"])
def test_a_pcp_without_a_match_is_proved_unsolvable(tmp_path, planner):
    domain, problem = _write(tmp_path, NO_MATCH)
    outcome = plan(domain, problem, planner=planner, time_limit=30)
    assert outcome.status is Status.UNSOLVABLE
    assert outcome.statistics["pruned"] > 0
    # without the pruning the networks grow without end: the search cannot run out of them
    outcome = plan(domain, problem, planner=planner, time_limit=1, pruning="none")
    assert outcome.status is Status.OUT_OF_TIME


@pytest.mark.parametrize("planner", ["htn-gbfs", "htn-gbfs-tdg", "auto"])
def test_a_pcp_with_a_match_is_solved_and_the_plan_verified(tmp_path, planner):
    domain_path, problem_path = _write(tmp_path, MATCH)
    outcome = plan(domain_path, problem_path, planner=planner, time_limit=30)
    assert outcome.status is Status.SOLVED
    names = [s.action for s in outcome.plan.steps]
    assert names.count("tile1-g1") == names.count("tile2-g1") >= 1
    domain, problem, _ = load_htn(domain_path, problem_path)
    report = verify_htn_plan(domain, problem, read_plan(write_plan(outcome.decomposition), "plan"))
    assert report.valid


def test_h2_mutexes_of_the_turns_and_letters(tmp_path):
    domain, problem, _ = load_htn(*_write(tmp_path, MATCH))
    task = ground_htn(domain, problem).classical
    fact = {f"{name}{''.join(args)}": i for i, (name, args) in enumerate(task.facts)}
    mutex = mutexes(task)
    assert mutex[fact["turn-a"]] >> fact["turn-b"] & 1
    assert mutex[fact["letter-a"]] >> fact["letter-b"] & 1
    assert mutex[fact["letter-a"]] >> fact["turn-a"] & 1          # a letter waits for the other side's turn
    assert not mutex[fact["letter-a"]] >> fact["turn-b"] & 1
    assert not mutex[fact["turn-a"]] >> fact["turn-a"] & 1


CHAIN = """(define (domain chain)
  (:requirements :hierarchy)
  (:predicates (start) (p) (q) (r))
  (:task job :parameters ())
  (:method m :parameters () :task (job) :ordered-subtasks (and (make-p) (make-q) (swap-p-for-r)))
  (:action make-p :parameters () :precondition (start) :effect (and (p) (not (start))))
  (:action make-q :parameters () :precondition (p) :effect (q))
  (:action swap-p-for-r :parameters () :precondition (q) :effect (and (r) (not (p)))))
"""


def test_h2_keeps_what_an_action_leaves_and_drops_what_it_deletes(tmp_path):
    (tmp_path / "d.hddl").write_text(CHAIN)
    (tmp_path / "p.hddl").write_text("(define (problem c) (:domain chain) (:htn :parameters () :subtasks (job)) (:init (start)))")
    domain, problem, _ = load_htn(tmp_path / "d.hddl", tmp_path / "p.hddl")
    task = ground_htn(domain, problem).classical
    fact = {name: i for i, (name, _) in enumerate(task.facts)}
    mutex = mutexes(task)
    assert not mutex[fact["p"]] >> fact["q"] & 1       # make-q leaves p beside the q it adds
    assert not mutex[fact["q"]] >> fact["r"] & 1
    assert mutex[fact["p"]] >> fact["r"] & 1           # r comes with p deleted, and p cannot come again


# the observed actions must come in order (the Monroe plan-recognition encoding): seen-2 is the
# only action that adds step-2 and needs step-1, which only seen-1 adds
OBSERVED = """(define (domain observed)
  (:requirements :hierarchy)
  (:predicates (step-1) (step-2) (other))
  (:task top :parameters ())
  (:task grow :parameters ())
  (:method m-observed :parameters () :task (top) :ordered-subtasks (and (seen-1) (seen-2)))
  (:method m-grow :parameters () :task (top) :ordered-subtasks (and (grow)))
  (:method m-grow-more :parameters () :task (grow) :ordered-subtasks (and (busy) (grow) (grow)))
  (:method m-grow-stop :parameters () :task (grow) :ordered-subtasks (and (busy)))
  (:action seen-1 :parameters () :precondition () :effect (step-1))
  (:action seen-2 :parameters () :precondition (step-1) :effect (step-2))
  (:action busy :parameters () :precondition () :effect (other)))
"""


def _observed(tmp_path, goal):
    (tmp_path / "d.hddl").write_text(OBSERVED)
    (tmp_path / "p.hddl").write_text(f"(define (problem o) (:domain observed) (:htn :parameters () "
                                     f":subtasks (top)) (:init) (:goal {goal}))")
    return tmp_path / "d.hddl", tmp_path / "p.hddl"


def test_needed_facts_follow_the_one_achiever_back(tmp_path):
    domain, problem, _ = load_htn(*_observed(tmp_path, "(step-2)"))
    htn = ground_htn(domain, problem)
    fact = {name: 1 << i for i, (name, _) in enumerate(htn.classical.facts)}
    facts = NeededFacts(htn)
    assert facts.needed(0) == fact["step-1"] | fact["step-2"]
    assert facts.needed(fact["step-1"]) == fact["step-2"]
    grow = next(t for t in range(htn.n_primitive, htn.n_primitive + len(htn.compound))
                if htn.task_name(t)[0] == "grow")
    assert not facts.producible[grow] & (fact["step-1"] | fact["step-2"])
    assert facts.producible[htn.root] & fact["step-2"]


def test_a_network_that_cannot_add_a_needed_fact_is_a_dead_end(tmp_path):
    # m-observed cannot add (other), m-grow cannot add (step-2) and grows without end: only the
    # needed facts end the TDG search
    outcome = plan(*_observed(tmp_path, "(and (step-2) (other))"), planner="htn-gbfs-tdg", time_limit=30)
    assert outcome.status is Status.UNSOLVABLE


def test_the_tdg_search_finds_the_observed_actions(tmp_path):
    outcome = plan(*_observed(tmp_path, "(step-2)"), planner="htn-gbfs-tdg", time_limit=30)
    assert outcome.status is Status.SOLVED
    assert [s.action for s in outcome.plan.steps] == ["seen-1", "seen-2"]
