"""htn-lifted's pruning of a deleted goal atom that no later task can add back (goal_atoms.py),
as Blocksworld-GTOHP's (do_on_table ?y) unstacks a block from a tower an earlier task built."""
from htn_helpers import WORK_DECLARATIONS, WORK_OBJECTS, WORK_PREDICATES, WORK_TASKS, lifted_under_hash_seeds, parse

from tampcli.htn import lifted
from tampcli.htn.goal_atoms import GoalAtoms
from tampcli.htn.goal_reach import GoalReach
from tampcli.htn.lifted_methods import MethodSchemas

# (tidy ?x)'s first method undoes (done ?x); the works after it choose left or right ten times
# (2^10 states), and the last task adds a `done` atom, but only (done b): by predicates the goal
# is still in reach, by atoms (done a) is gone for good
TIDY = f"""(define (domain tidy)
  (:requirements :typing :hierarchy)
  (:types thing idx)
  (:predicates (done ?x - thing) {WORK_PREDICATES})
  (:task make :parameters (?x - thing))
  (:task tidy :parameters (?x - thing))
  (:method m-make :parameters (?x - thing) :task (make ?x) :ordered-subtasks (and (finish ?x)))
  (:method m-undo :parameters (?x - thing) :task (tidy ?x) :ordered-subtasks (and (undo ?x)))
  (:method m-keep :parameters (?x - thing) :task (tidy ?x) :ordered-subtasks (and (keep ?x)))
  (:action finish :parameters (?x - thing) :effect (done ?x))
  (:action undo :parameters (?x - thing) :precondition (done ?x) :effect (not (done ?x)))
  (:action keep :parameters (?x - thing) :effect ())
  {WORK_DECLARATIONS})"""
PROBLEM = f"""(define (problem tidy) (:domain tidy)
  (:objects a b - thing {WORK_OBJECTS})
  (:htn :ordered-subtasks (and (make a) (tidy a) {WORK_TASKS} (make b)))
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


# (on a b) needs (holding a) and (clear b) first, each of which needs more: the atoms followed
# back from the goal are numbered in the order they are found
STACK = """(define (domain stack)
  (:requirements :typing :hierarchy)
  (:types block)
  (:predicates (on ?x ?y - block) (holding ?x - block) (clear ?x - block) (ontable ?x - block) (handempty))
  (:task put :parameters (?x ?y - block))
  (:method m-put :parameters (?x ?y - block) :task (put ?x ?y) :ordered-subtasks (and (pickup ?x) (stack ?x ?y)))
  (:action pickup :parameters (?x - block) :precondition (and (clear ?x) (ontable ?x) (handempty))
    :effect (and (holding ?x) (not (ontable ?x)) (not (handempty))))
  (:action stack :parameters (?x ?y - block) :precondition (and (holding ?x) (clear ?y))
    :effect (and (on ?x ?y) (handempty) (not (holding ?x)) (not (clear ?y)))))"""
STACK_PROBLEM = """(define (problem stack) (:domain stack)
  (:objects a b c d - block)
  (:htn :ordered-subtasks (and (put a b) (put c d)))
  (:init (clear a) (clear b) (clear c) (clear d) (ontable a) (ontable b) (ontable c) (ontable d) (handempty))
  (:goal (and (on a b) (on c d))))"""


def test_the_atoms_followed_from_the_goal_do_not_depend_on_the_hash_seed(tmp_path):
    # what each achiever needs was a set, so the atoms were numbered in the hash seed's order
    assert len(lifted_under_hash_seeds(tmp_path, STACK, STACK_PROBLEM, "list(lifted.schemas.matcher.ids), "
                                       "lifted.atoms.by_predicate, lifted.atoms.before")) == 1
