"""What the IPC 2020 HTN verifier (pandaPIparser -v) asks of a printed plan, beside being right:
names as the files spell them, root and method subtasks listed in execution order; and tamp's own
verifier checking orderings through subtasks with no steps below them."""
from __future__ import annotations

import pytest

from tampcli.htn import load_htn, plan
from tampcli.htn.decomposition import Decomposed, Decomposition, Step
from tampcli.htn.ipc_format import read_plan, write_plan
from tampcli.validate.htn import verify_htn_plan

DOMAIN = """(define (domain Orders) (:requirements :hierarchy :typing)
 (:types Thing)
 (:predicates (DoneA ?x - Thing) (DoneB ?x - Thing))
 (:task Work :parameters (?x - Thing))
 (:task Nothing :parameters ())
 (:method M-Work :parameters (?x - Thing) :task (Work ?x)
   :ordered-subtasks (and (t1 (Do-A ?x)) (t2 (Nothing)) (t3 (Do-B ?x))))
 (:method M-Nothing :parameters () :task (Nothing) :subtasks ())
 (:action Do-A :parameters (?x - Thing) :effect (DoneA ?x))
 (:action Do-B :parameters (?x - Thing) :effect (DoneB ?x)))"""
PROBLEM = """(define (problem P1) (:domain Orders) (:objects Box-1 Box-2 - Thing)
 (:htn :ordered-subtasks (and (s1 (Work Box-2)) (s2 (Work Box-1)))) (:init))"""


@pytest.fixture
def files(tmp_path):
    (tmp_path / "domain.hddl").write_text(DOMAIN)
    (tmp_path / "problem.hddl").write_text(PROBLEM)
    return tmp_path / "domain.hddl", tmp_path / "problem.hddl"


def test_an_empty_sibling_does_not_hide_a_broken_order(files):
    domain, problem, _ = load_htn(*files)
    # Do-B before Do-A under one M-Work, with the empty Nothing between them
    broken = Decomposition(
        steps=(Step(0, "do-b", ("box-2",)), Step(1, "do-a", ("box-2",)),
               Step(2, "do-a", ("box-1",)), Step(3, "do-b", ("box-1",))),
        nodes=(Decomposed(4, "work", ("box-2",), "m-work", (1, 6, 0)), Decomposed(6, "nothing", (), "m-nothing", ()),
               Decomposed(5, "work", ("box-1",), "m-work", (2, 7, 3)), Decomposed(7, "nothing", (), "m-nothing", ())),
        root=(4, 5))
    report = verify_htn_plan(domain, problem, read_plan(write_plan(broken), "broken.txt"), "broken.txt")
    assert not report.valid and report.failures[0].kind == "ordering"
    fixed = Decomposition(
        steps=(Step(0, "do-a", ("box-2",)), Step(1, "do-b", ("box-2",)),
               Step(2, "do-a", ("box-1",)), Step(3, "do-b", ("box-1",))),
        nodes=broken.nodes[:1] and (Decomposed(4, "work", ("box-2",), "m-work", (0, 6, 1)), broken.nodes[1],
                                    Decomposed(5, "work", ("box-1",), "m-work", (2, 7, 3)), broken.nodes[3]),
        root=(4, 5))
    assert verify_htn_plan(domain, problem, read_plan(write_plan(fixed), "fixed.txt"), "fixed.txt").valid


def test_the_printed_plan_spells_names_as_the_files_do_in_execution_order(files):
    from tampcli.lang.spelling import original_spellings

    domain, problem, _ = load_htn(*files)
    outcome = plan(*files)
    spelling = original_spellings(*(f.read_text() for f in files))
    text = write_plan(outcome.decomposition, spelling=spelling)
    lines = text.splitlines()
    assert lines[1:5] == ["0 Do-A Box-2", "1 Do-B Box-2", "2 Do-A Box-1", "3 Do-B Box-1"]
    tasks = {int(line.split()[0]): line for line in lines if "->" in line}
    root = [int(x) for x in next(line for line in lines if line.startswith("root")).split()[1:]]
    assert [tasks[x].split()[1:3] for x in root] == [["Work", "Box-2"], ["Work", "Box-1"]]
    for line in tasks.values():
        if "-> M-Work" in line:
            children = [int(c) for c in line.split("->")[1].split()[1:]]
            kinds = [tasks[c].split()[1] if c in tasks else "step" for c in children]
            assert kinds == ["step", "Nothing", "step"] and children[0] < children[2]
    # tamp reads its own output back as valid
    assert verify_htn_plan(domain, problem, read_plan(text, "out.txt"), "out.txt").valid


def test_execution_order_moves_siblings_listed_out_of_order():
    d = Decomposition(steps=(Step(0, "a", ()), Step(1, "b", ())),
                      nodes=(Decomposed(2, "t", (), "m", (1, 3, 0)), Decomposed(3, "e", (), "m-e", ())), root=(2,))
    assert "2 t -> m 0 1 3" in write_plan(d)             # 3 (empty) stays behind 1, its predecessor
    assert "2 T -> M 0 1 3" in write_plan(d, spelling={"t": "T", "m": "M"})


def test_a_name_is_spelled_as_declared_not_as_first_seen():
    from tampcli.lang.spelling import original_spellings

    domain = "(define (domain D) (:types A) (:constants a - A) (:task Do-It :parameters (?x - A)))"
    problem = "(define (problem p) (:domain D) (:objects Box-1 box-2 - A) (:init))"
    assert original_spellings(domain, problem) == {"a": "a", "do-it": "Do-It", "box-1": "Box-1", "box-2": "box-2"}


WALK = """(define (domain walk)
  (:requirements :typing :hierarchy)
  (:types spot)
  (:predicates (at ?s - spot) (next ?a ?b - spot) (end ?s - spot))
  (:task walk :parameters (?s - spot))
  (:method on :parameters (?s ?t - spot) :task (walk ?s)
    :precondition (and (next ?s ?t)) :ordered-subtasks (and (step ?s ?t) (walk ?t)))
  (:method there :parameters (?s - spot) :task (walk ?s) :precondition (and (end ?s)) :ordered-subtasks (and))
  (:action step :parameters (?a ?b - spot) :precondition (and (at ?a)) :effect (and (not (at ?a)) (at ?b))))"""


def test_a_decomposition_deeper_than_pythons_recursion_limit_is_planned_written_and_verified():
    # Towers pfile_11's plan is 2,000 tasks deep; the library, not only the CLI (which raises the
    # limit), must handle such a plan at Python's default limit
    import sys

    from htn_helpers import parse

    from tampcli.htn.planners import plan_loaded

    depth = sys.getrecursionlimit() + 200
    spots = [f"s{i}" for i in range(depth + 1)]
    problem_text = (f"(define (problem far) (:domain walk) (:objects {' '.join(spots)} - spot)"
                    f" (:htn :ordered-subtasks (and (walk s0)))"
                    f" (:init (at s0) (end {spots[-1]}) {' '.join(f'(next {a} {b})' for a, b in zip(spots, spots[1:]))}))")
    domain, problem = parse(WALK), parse(problem_text, "p.hddl")
    outcome = plan_loaded(domain, problem, time_limit=60)
    assert len(outcome.plan.steps) == depth
    text = write_plan(outcome.decomposition)
    assert text.count(" -> on ") == depth
    assert verify_htn_plan(domain, problem, read_plan(text, "far.txt"), "far.txt").valid
