"""htn-lifted's prunings for Woodworking-like problems: the atoms the goal needs backward
(goal_atoms.py), the atoms that can ever hold (static_reach.py), and tasks alike but for
arguments only static tests read (static_reach.py's canonical)."""
from htn_helpers import WORK_DECLARATIONS, WORK_OBJECTS, WORK_PREDICATES, WORK_TASKS, parse
from test_htn_lifted import assert_valid

from tampcli.htn import lifted
from tampcli.htn.goal_atoms import GoalAtoms
from tampcli.htn.goal_reach import GoalReach
from tampcli.htn.lifted_methods import MethodSchemas
from tampcli.htn.planners import plan_loaded
from tampcli.htn.static_reach import StaticReach


# (prep a)'s first method spoils (ready a), which (finish a), the only adder of the goal (done a),
# needs; nothing makes a thing ready again. By predicates the goal stays in reach ((ready b)
# holds) and by goal atoms too (make a is still to come): only following (done a) back to
# (ready a) shows the spoiled network dead at once, before the ten works' 2^10 states.
SPOIL = f"""(define (domain spoil)
  (:requirements :typing :hierarchy)
  (:types thing idx)
  (:predicates (ready ?x - thing) (done ?x - thing) {WORK_PREDICATES})
  (:task prep :parameters (?x - thing))
  (:task make :parameters (?x - thing))
  (:method m-spoil :parameters (?x - thing) :task (prep ?x) :ordered-subtasks (and (spoil ?x)))
  (:method m-keep :parameters (?x - thing) :task (prep ?x) :ordered-subtasks (and (keep ?x)))
  (:method m-make :parameters (?x - thing) :task (make ?x) :ordered-subtasks (and (finish ?x)))
  (:action spoil :parameters (?x - thing) :precondition (ready ?x) :effect (not (ready ?x)))
  (:action keep :parameters (?x - thing) :effect ())
  (:action finish :parameters (?x - thing) :precondition (ready ?x) :effect (done ?x))
  {WORK_DECLARATIONS})"""
SPOILED = f"""(define (problem spoiled) (:domain spoil)
  (:objects a b - thing {WORK_OBJECTS})
  (:htn :ordered-subtasks (and (prep a) {WORK_TASKS} (make a)))
  (:init (ready a) (ready b))
  (:goal (done a)))"""


def test_an_atom_the_goal_needs_backward_is_needed_where_the_state_lacks_it():
    schemas = MethodSchemas(parse(SPOIL), parse(SPOILED))
    atoms = GoalAtoms(GoalReach(schemas))
    bit = schemas.matcher.bit
    done_a, ready_a = 1 << bit("done", ("a",)), 1 << bit("ready", ("a",))
    assert atoms.needed(ready_a) == done_a
    assert atoms.needed(0) == done_a | ready_a       # (finish a), the only adder, needs (ready a)
    assert atoms.needed(done_a) == 0
    assert atoms.adds("make", ("a",)) == done_a and atoms.adds("prep", ("a",)) == 0


def test_a_network_that_cannot_add_what_the_goal_needs_is_cut_at_once():
    domain, problem = parse(SPOIL), parse(SPOILED)
    for planner in ("htn-lifted", "htn-lifted-deepening"):
        outcome = assert_valid(domain, problem, plan_loaded(domain, problem, planner=planner, time_limit=30))
        assert "spoil" not in [s.action for s in outcome.plan.steps]
    status, _, stats = lifted.solve(domain, problem, 30)
    assert status == "solved" and stats["expanded"] < 100


# Only parts get a wood (saw), so a board has its initial wood for good: (pick b1 p oak) with b1
# of pine can never be done, though `wood` is a fluent predicate. (make-from ?b ?p ?w) is
# (pick ?b ?p ?w), whose two methods need different things (a wood, a grain): it is refused only
# by looking at that subtask. (make-both ?p ?w) needs a board that (saw ?b ?p ?w) and (polish ?b)
# can both use: both of polish's methods need it rough, and only b1 is, which is pine.
WOOD = """(define (domain wood)
  (:requirements :typing :hierarchy)
  (:types board part machine awood)
  (:predicates (wood ?o - object ?w - awood) (unused ?p - part) (done ?p - part) (glazer ?m - machine)
               (has ?m - machine ?w - awood) (glazed ?p - part) (grain ?b - board ?w - awood)
               (rough ?o - object))
  (:task make :parameters (?p - part ?w - awood))
  (:task make-from :parameters (?b - board ?p - part ?w - awood))
  (:task pick :parameters (?b - board ?p - part ?w - awood))
  (:task make-both :parameters (?p - part ?w - awood))
  (:task polish :parameters (?b - board))
  (:task finish :parameters (?p - part ?m - machine))
  (:task finish-with :parameters (?p - part ?m - machine ?w - awood))
  (:method m-make :parameters (?b - board ?p - part ?w - awood) :task (make ?p ?w)
    :ordered-subtasks (and (pick ?b ?p ?w)))
  (:method m-make-from :parameters (?b - board ?p - part ?w - awood) :task (make-from ?b ?p ?w)
    :ordered-subtasks (and (pick ?b ?p ?w)))
  (:method m-make-both :parameters (?b - board ?p - part ?w - awood) :task (make-both ?p ?w)
    :ordered-subtasks (and (saw ?b ?p ?w) (polish ?b)))
  (:method m-polish :parameters (?b - board) :task (polish ?b) :ordered-subtasks (and (rub ?b)))
  (:method m-polish-hard :parameters (?b - board) :task (polish ?b) :ordered-subtasks (and (rub-hard ?b)))
  (:method m-saw :parameters (?b - board ?p - part ?w - awood) :task (pick ?b ?p ?w)
    :ordered-subtasks (and (saw ?b ?p ?w)))
  (:method m-saw-fast :parameters (?b - board ?p - part ?w - awood) :task (pick ?b ?p ?w)
    :ordered-subtasks (and (saw-fast ?b ?p ?w)))
  (:method m-finish :parameters (?p - part ?m ?n - machine) :task (finish ?p ?m)
    :precondition (glazer ?m) :ordered-subtasks (and (glaze ?p ?n)))
  (:method m-finish-with :parameters (?p - part ?m - machine ?w - awood) :task (finish-with ?p ?m ?w)
    :precondition (has ?m ?w) :ordered-subtasks (and (glaze ?p ?m)))
  (:action saw :parameters (?b - board ?p - part ?w - awood) :precondition (and (wood ?b ?w) (unused ?p))
    :effect (and (not (unused ?p)) (wood ?p ?w)))
  (:action rub :parameters (?b - board) :precondition (rough ?b) :effect (not (rough ?b)))
  (:action rub-hard :parameters (?b - board) :precondition (rough ?b) :effect (not (rough ?b)))
  (:action saw-fast :parameters (?b - board ?p - part ?w - awood) :precondition (and (grain ?b ?w) (unused ?p))
    :effect (and (not (unused ?p)) (wood ?p ?w) (done ?p)))
  (:action glaze :parameters (?p - part ?m - machine) :precondition (done ?p) :effect (glazed ?p)))"""
BOARDS = """(define (problem boards) (:domain wood)
  (:objects b1 b2 - board p q - part m1 m2 m3 - machine oak pine - awood)
  (:htn :ordered-subtasks (and (make p oak)))
  (:init (wood b1 pine) (wood b2 oak) (rough b1) (unused p) (unused q) (glazer m1) (glazer m2) (has m1 oak) (has m2 oak)))"""


def test_an_atom_no_effect_can_make_for_its_types_never_holds():
    schemas = MethodSchemas(parse(WOOD), parse(BOARDS))
    reach = StaticReach(schemas)
    assert reach.feasible(("pick", ("b2", "p", "oak")))
    assert not reach.feasible(("pick", ("b1", "p", "oak")))        # b1 is pine for good
    assert reach.feasible(("pick", ("b1", "p", "pine")))
    # a part's wood can come from an effect: (wood p pine) can hold, (wood b1 oak) cannot
    possible = schemas.matcher.static[reach.possible["wood"]]
    assert ("p", "pine") in possible and ("b1", "oak") not in possible


def test_a_task_is_feasible_only_where_its_subtasks_are():
    reach = StaticReach(MethodSchemas(parse(WOOD), parse(BOARDS)))
    assert reach.feasible(("make-from", ("b1", "p", "pine")))
    assert not reach.feasible(("make-from", ("b1", "p", "oak")))    # (pick b1 p oak), by either method


def test_what_every_method_of_a_subtask_needs_its_method_needs():
    reach = StaticReach(MethodSchemas(parse(WOOD), parse(BOARDS)))
    assert reach.feasible(("make-both", ("p", "pine")))
    assert not reach.feasible(("make-both", ("p", "oak")))          # b2 is oak but not rough
    assert reach.feasible(("make", ("p", "oak"))) and reach.feasible(("make", ("q", "pine")))  # some board


def test_arguments_only_tests_read_make_tasks_alike():
    schemas = MethodSchemas(parse(WOOD), parse(BOARDS))
    reach = StaticReach(schemas)
    # (finish ?p ?m): ?m only in (glazer ?m), the machine glazing is another: m1 and m2 are alike,
    # m3 (not a glazer) is not
    assert reach.canonical(("finish", ("p", "m1"))) == reach.canonical(("finish", ("p", "m2")))
    assert reach.canonical(("finish", ("p", "m1"))) != reach.canonical(("finish", ("p", "m3")))
    assert reach.canonical(("finish", ("p", "m1"))) != reach.canonical(("finish", ("q", "m1")))
    # (finish-with ?p ?m ?w): ?m is the glazing machine (a subtask names it): not a test only
    assert reach.canonical(("finish-with", ("p", "m1", "oak"))) != reach.canonical(("finish-with", ("p", "m2", "oak")))
    # the action (glaze ?p ?m) reads ?m nowhere: any machine is alike
    assert reach.canonical(("glaze", ("p", "m1"))) == reach.canonical(("glaze", ("p", "m3")))


# (finish p ?m) for any of ten glazers: every one fails the same way ((done p) never holds), so
# depth first tries one of them, not each
GLAZERS = [f"g{k}" for k in range(10)]
FINISH = f"""(define (problem finish) (:domain wood)
  (:objects b1 - board p - part {' '.join(GLAZERS)} - machine oak - awood)
  (:htn :parameters (?m - machine) :ordered-subtasks (and (finish p ?m) (make p oak)))
  (:init (wood b1 oak) (unused p) {' '.join(f'(glazer {g})' for g in GLAZERS)}))"""


def test_tasks_alike_are_searched_once():
    status, _, stats = lifted.solve(parse(WOOD), parse(FINISH), 30)
    assert status == "exhausted"
    assert stats["expanded"] < 8


# Every method of (recolour ?p ?c) needs (colour ?p ?c) where it starts: a choice of ?c, and a
# method whose first subtask it is, bind ?c by the part's colour, not by each of the ten (and
# here, none: nothing is stripped, so no recolour is even tried). prime and dye, in no method,
# make `stripped` and `colour` fluents that any atom of can hold.
RECOLOUR = """(define (domain recolour)
  (:requirements :typing :hierarchy)
  (:types part colour)
  (:predicates (colour ?p - part ?c - colour) (stripped ?p - part))
  (:task paint :parameters (?p - part))
  (:task paint-first :parameters (?p - part))
  (:task recolour :parameters (?p - part ?c - colour))
  (:method m-paint :parameters (?p - part ?c - colour) :task (paint ?p) :ordered-subtasks (and (look) (recolour ?p ?c)))
  (:method m-paint-first :parameters (?p - part ?c - colour) :task (paint-first ?p)
    :ordered-subtasks (and (recolour ?p ?c) (look)))
  (:method m-strip :parameters (?p - part ?c - colour) :task (recolour ?p ?c) :ordered-subtasks (and (strip ?p ?c)))
  (:method m-scrape :parameters (?p - part ?c - colour) :task (recolour ?p ?c) :ordered-subtasks (and (scrape ?p ?c)))
  (:action look :parameters () :effect ())
  (:action prime :parameters (?p - part) :effect (stripped ?p))
  (:action dye :parameters (?p - part ?c - colour) :effect (colour ?p ?c))
  (:action strip :parameters (?p - part ?c - colour) :precondition (and (colour ?p ?c) (stripped ?p))
    :effect (not (colour ?p ?c)))
  (:action scrape :parameters (?p - part ?c - colour) :precondition (and (stripped ?p) (colour ?p ?c))
    :effect (not (colour ?p ?c))))"""


def test_what_every_method_needs_where_it_starts_binds_its_choice():
    colours = " ".join(f"c{k}" for k in range(10))
    for task in ("paint", "paint-first"):
        problem = parse(f"""(define (problem recolour) (:domain recolour) (:objects p - part {colours} - colour)
          (:htn :ordered-subtasks (and ({task} p))) (:init (colour p c3)))""")
        status, _, stats = lifted.solve(parse(RECOLOUR), problem, 30)
        assert status == "exhausted"
        assert stats["expanded"] <= 4       # the root, the task (and look and the choice): no recolour


# Nothing makes a place free again: settling at home (settle's first method) leaves the last
# (build home) unable to apply, a dead end at once, not after the ten works' 2^10 states
# (Factories: a factory built on the place the last one needs). No goal: only the network's own
# actions say what must hold.
SETTLE = f"""(define (domain settle)
  (:requirements :typing :hierarchy)
  (:types place idx)
  (:constants home yard - place)
  (:predicates (free ?l - place) (built ?l - place) {WORK_PREDICATES})
  (:task settle :parameters ())
  (:method m-settle-home :parameters () :task (settle) :ordered-subtasks (and (build home)))
  (:method m-settle-yard :parameters () :task (settle) :ordered-subtasks (and (build yard)))
  (:action build :parameters (?l - place) :precondition (free ?l) :effect (and (not (free ?l)) (built ?l)))
  {WORK_DECLARATIONS})"""
SETTLED = f"""(define (problem settled) (:domain settle)
  (:objects {WORK_OBJECTS})
  (:htn :ordered-subtasks (and (settle) {WORK_TASKS} (build home)))
  (:init (free home) (free yard)))"""


def test_an_action_left_whose_precondition_nothing_adds_back_is_a_dead_end_at_once():
    domain, problem = parse(SETTLE), parse(SETTLED)
    outcome = assert_valid(domain, problem, plan_loaded(domain, problem, planner="htn-lifted", time_limit=30))
    assert outcome.plan.steps[0].label == "(build yard)"
    assert outcome.statistics["expanded"] < 60
