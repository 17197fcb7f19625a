"""htn-lifted's pruning of a deleted goal atom that no later task can add back (goal_atoms.py),
as Blocksworld-GTOHP's (do_on_table ?y) unstacks a block from a tower an earlier task built."""
from htn_helpers import parse

from tampcli.htn import lifted
from tampcli.htn.goal_atoms import GoalAtoms
from tampcli.htn.goal_reach import GoalReach
from tampcli.htn.lifted_methods import MethodSchemas

# (tidy ?x)'s first method undoes (done ?x); the works after it choose left or right ten times
# (2^10 states), and the last task adds a `done` atom, but only (done b): by predicates the goal
# is still in reach, by atoms (done a) is gone for good
TIDY = """(define (domain tidy)
  (:requirements :typing :hierarchy)
  (:types thing idx)
  (:predicates (done ?x - thing) (l ?i - idx) (r ?i - idx))
  (:task make :parameters (?x - thing))
  (:task tidy :parameters (?x - thing))
  (:task work :parameters (?i - idx))
  (:method m-make :parameters (?x - thing) :task (make ?x) :ordered-subtasks (and (finish ?x)))
  (:method m-undo :parameters (?x - thing) :task (tidy ?x) :ordered-subtasks (and (undo ?x)))
  (:method m-keep :parameters (?x - thing) :task (tidy ?x) :ordered-subtasks (and (keep ?x)))
  (:method m-left :parameters (?i - idx) :task (work ?i) :ordered-subtasks (and (left ?i)))
  (:method m-right :parameters (?i - idx) :task (work ?i) :ordered-subtasks (and (right ?i)))
  (:action finish :parameters (?x - thing) :effect (done ?x))
  (:action undo :parameters (?x - thing) :precondition (done ?x) :effect (not (done ?x)))
  (:action keep :parameters (?x - thing) :effect ())
  (:action left :parameters (?i - idx) :effect (l ?i))
  (:action right :parameters (?i - idx) :effect (r ?i)))"""
WORKS = [f"i{k}" for k in range(10)]
PROBLEM = f"""(define (problem tidy) (:domain tidy)
  (:objects a b - thing {' '.join(WORKS)} - idx)
  (:htn :ordered-subtasks (and (make a) (tidy a) {' '.join(f'(work {i})' for i in WORKS)} (make b)))
  (:init)
  (:goal (and (done a) (done b))))"""


def test_a_task_adds_only_the_goal_atoms_its_arguments_fit():
    reach = GoalReach(MethodSchemas(parse(TIDY), parse(PROBLEM)))
    atoms = GoalAtoms(reach)
    bit = reach.schemas.matcher.bit
    done_a, done_b = 1 << bit("done", ("a",)), 1 << bit("done", ("b",))
    assert atoms.adds("make", ("b",)) == done_b
    assert atoms.adds("make", (None,)) == done_a | done_b
    assert atoms.adds("tidy", ("a",)) == 0 and atoms.adds("work", ("i0",)) == 0


def test_undoing_a_goal_atom_no_later_task_adds_is_cut_at_once():
    for order in ("domain", "reverse"):
        status, decomposition, stats = lifted.solve(parse(TIDY), parse(PROBLEM), 30, method_order=order)
        assert status == "solved"
        assert "undo" not in [s.action for s in decomposition.steps]
        assert stats["expanded"] < 100
