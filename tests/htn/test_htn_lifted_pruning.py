"""htn-lifted's pruning: networks that cannot reach the goal (goal_reach.py) are not searched."""
import pytest
from htn_helpers import lifted_under_hash_seeds, parse
from test_htn_lifted import assert_valid

from tampcli.htn.goal_reach import GoalReach
from tampcli.htn.lifted_methods import MethodSchemas
from tampcli.htn.planners import plan_loaded

# A plan-recognition compilation in miniature (Monroe Partially-Observable): the goal (seen) is
# added only by `observe`, which only the method instance of (cgo home p3) holds. The top-level
# task may be a tour of any place, and each tour wanders three times before its last move:
# without the pruning every tour of another place is searched to its end (hundreds of networks).
OBSERVED = """(define (domain observed)
  (:requirements :typing :hierarchy :method-preconditions :negative-preconditions :equality)
  (:types place)
  (:constants home p3 - place)
  (:predicates (at ?p - place) (watched) (seen) (stepped ?p - place))
  (:task tlt :parameters ())
  (:task tour :parameters (?p - place))
  (:task wander :parameters (?p - place))
  (:task cgo :parameters (?a - place ?b - place))
  (:method pick :parameters (?p - place) :task (tlt) :ordered-subtasks (and (tour ?p)))
  (:method tour-it :parameters (?p ?q ?r ?s - place) :task (tour ?p)
    :ordered-subtasks (and (wander ?q) (wander ?r) (wander ?s) (cgo home ?p)))
  (:method wander-there :parameters (?p - place) :task (wander ?p) :ordered-subtasks (and (step ?p)))
  (:method go-unobserved :parameters (?a ?b - place) :task (cgo ?a ?b) :ordered-subtasks (and (go ?a ?b)))
  (:method go-observed :parameters (?a ?b - place) :task (cgo ?a ?b)
    :precondition (and (= ?a home) (= ?b p3)) :ordered-subtasks (and (observe)))
  (:action step :parameters (?p - place) :effect (stepped ?p))
  (:action go :parameters (?a ?b - place) :precondition (at ?a) :effect (and (not (at ?a)) (at ?b)))
  (:action observe :parameters () :precondition (watched) :effect (and (seen) (not (watched)))))"""
WATCHED = """(define (problem watched) (:domain observed)
  (:objects p1 p2 p4 p5 p6 - place)
  (:htn :ordered-subtasks (tlt))
  (:init (at home) (watched))
  (:goal (seen)))"""


@pytest.mark.parametrize("planner", ["htn-lifted", "htn-lifted-reverse"])
def test_tasks_that_cannot_reach_the_goal_are_not_searched(planner):
    domain, problem = parse(OBSERVED), parse(WATCHED)
    outcome = assert_valid(domain, problem, plan_loaded(domain, problem, planner=planner))
    assert [s.label for s in outcome.plan.steps] == ["(step home)"] * 3 + ["(observe)"]
    # observe is the plan's only because p3's tour holds it: (cgo home p3) by go-observed
    held = {(n.task, n.args): (n.method, n.children) for n in outcome.decomposition.nodes}
    assert held[("tour", ("p3",))][0] == "tour-it"
    assert held[("cgo", ("home", "p3"))] == ("go-observed", (3,))
    # the root, tlt, the tour of p3, its three choices and wanders, the cgo and observe, the end:
    # a few networks more than the plan's, not the other places' tours
    assert outcome.statistics["expanded"] < 40


def test_a_task_reaches_the_achievers_its_arguments_allow():
    schemas = MethodSchemas(parse(OBSERVED), parse(WATCHED))
    reach = GoalReach(schemas)
    assert [a[0] for a in reach.achievers] == ["observe"]
    assert reach.task_mask("cgo", ("home", "p3")) == 1
    assert reach.task_mask("cgo", ("home", "p1")) == 0     # the observed method's equalities
    assert reach.task_mask("cgo", ("p3", None)) == 0
    assert reach.task_mask("cgo", (None, None)) == 1
    assert reach.task_mask("tour", ("p3",)) == 1 and reach.task_mask("tour", ("p4",)) == 0
    assert reach.task_mask("wander", ("p3",)) == 0
    watched = 1 << schemas.matcher.bit("watched", ())
    assert reach.possible(watched, 1) and not reach.possible(watched, 0)
    assert not reach.possible(0, 1)            # observe needs (watched), which nothing adds
    assert reach.possible(1 << schemas.matcher.bit("seen", ()), 0)


def test_a_domain_without_a_goal_has_no_achievers():
    domain = parse(OBSERVED)
    problem = parse(WATCHED.replace("(:goal (seen))", ""))
    assert GoalReach(MethodSchemas(domain, problem)).goal == ()
    outcome = assert_valid(domain, problem, plan_loaded(domain, problem, planner="htn-lifted"))
    assert "observe" not in [s.action for s in outcome.plan.steps]


# Entertainment in miniature: (connect ?a ?c) is (connect ?a ?b) then (link ?b ?c) for any ?b, so
# depth first builds chains of nodes before it tries their first link. A link is new (its check
# needs a wire) or already made, and (linked ?a ?b) is added only by join, which only the new
# link's plug holds: a link along no wire can never be decomposed.
WIRING = """(define (domain wiring)
  (:requirements :typing :hierarchy :negative-preconditions)
  (:types node)
  (:predicates (wire ?a ?b - node) (free ?a - node) (linked ?a ?b - node))
  (:task connect :parameters (?a ?b - node))
  (:task link :parameters (?a ?b - node))
  (:task plug :parameters (?a ?b - node))
  (:method connect-direct :parameters (?a ?b - node) :task (connect ?a ?b) :ordered-subtasks (and (link ?a ?b)))
  (:method connect-via :parameters (?a ?b ?c - node) :task (connect ?a ?c)
    :ordered-subtasks (and (connect ?a ?b) (link ?b ?c)))
  (:method link-new :parameters (?a ?b - node) :task (link ?a ?b) :ordered-subtasks (and (check ?a ?b) (plug ?a ?b)))
  (:method link-old :parameters (?a ?b - node) :task (link ?a ?b) :ordered-subtasks (and (already ?a ?b)))
  (:method plug-it :parameters (?a ?b - node) :task (plug ?a ?b) :ordered-subtasks (and (join ?a ?b)))
  (:action check :parameters (?a ?b - node) :precondition (wire ?a ?b))
  (:action already :parameters (?a ?b - node) :precondition (linked ?a ?b))
  (:action join :parameters (?a ?b - node) :precondition (free ?a) :effect (and (linked ?a ?b) (not (free ?a)))))"""
LINE = """(define (problem line) (:domain wiring)
  (:objects n1 n2 n3 n4 n5 n6 n7 n8 - node)
  (:htn :ordered-subtasks (connect n1 n5))
  (:init (wire n1 n2) (wire n2 n3) (wire n3 n4) (wire n4 n5) (wire n6 n7) (wire n7 n8)
         (free n1) (free n2) (free n3) (free n4) (free n5) (free n6) (free n7) (free n8)))"""


@pytest.mark.parametrize("planner", ["htn-lifted", "htn-lifted-reverse"])
def test_subtasks_whose_static_conditions_fail_are_not_searched(planner):
    domain, problem = parse(WIRING), parse(LINE)
    outcome = assert_valid(domain, problem, plan_loaded(domain, problem, planner=planner))
    assert [s.label for s in outcome.plan.steps if s.action == "join"] == [
        "(join n1 n2)", "(join n2 n3)", "(join n3 n4)", "(join n4 n5)"]
    # chains only along the wires: tens of networks, not the thousands of chains of the eight nodes
    assert outcome.statistics["expanded"] < 150


def test_a_compound_task_needs_the_static_conditions_of_what_it_can_hold():
    from tampcli.ground.normalize import Literal
    from tampcli.htn.static_reach import StaticReach

    reach = StaticReach(MethodSchemas(parse(WIRING), parse(LINE)))
    # join is held only by plug, plug only by the new link, whose check needs the wire
    assert Literal("wire", ("#0", "#1")) in reach.context["join"]
    assert reach.feasible(("link", ("n2", "n3"))) and reach.feasible(("connect", ("n1", "n8")))
    assert not reach.feasible(("link", ("n3", "n2")))        # neither a wire nor a way to link them
    assert not reach.feasible(("link", ("n5", "n6")))


def test_a_task_is_prepared_when_the_planner_first_meets_it():
    from tampcli.htn.static_reach import StaticReach

    reach = StaticReach(MethodSchemas(parse(WIRING), parse(LINE)))
    assert reach.conditions == {}
    assert not reach.feasible(("link", ("n3", "n2")))
    assert set(reach.conditions) == {"link"}        # only the task asked about, both its methods
    assert len(reach.conditions["link"]) == 2
    reach.methods("connect")
    assert set(reach.conditions) == {"link", "connect"}


# drive is held only where a road and a safe place are (two static literals: its context), and
# either way of visiting needs both (the common needs of `visit`, which `tour` is strengthened by)
SURVEY = """(define (domain survey)
  (:requirements :typing :hierarchy)
  (:types rover place)
  (:predicates (road ?a ?b - place) (safe ?a - place) (lit ?a - place) (at ?r - rover ?a - place) (seen ?a - place))
  (:task tour :parameters (?r - rover ?a ?b - place))
  (:task visit :parameters (?r - rover ?a ?b - place))
  (:method m-tour :parameters (?r - rover ?a ?b - place) :task (tour ?r ?a ?b) :ordered-subtasks (and (visit ?r ?a ?b)))
  (:method m-day :parameters (?r - rover ?a ?b - place) :task (visit ?r ?a ?b)
    :precondition (and (road ?a ?b) (safe ?b) (lit ?b)) :ordered-subtasks (and (drive ?r ?a ?b) (look ?b)))
  (:method m-night :parameters (?r - rover ?a ?b - place) :task (visit ?r ?a ?b)
    :precondition (and (road ?a ?b) (safe ?b)) :ordered-subtasks (and (drive ?r ?a ?b)))
  (:action drive :parameters (?r - rover ?a ?b - place) :precondition (at ?r ?a) :effect (and (at ?r ?b) (not (at ?r ?a))))
  (:action look :parameters (?a - place) :effect (seen ?a)))"""
SURVEY_PROBLEM = """(define (problem survey) (:domain survey)
  (:objects r - rover p q s - place)
  (:htn :ordered-subtasks (and (tour r p q) (tour r q s)))
  (:init (at r p) (road p q) (road q s) (safe q) (safe s) (lit s)))"""


def test_the_static_needs_found_as_sets_do_not_depend_on_the_hash_seed(tmp_path):
    # a context and a task's common needs were frozensets of literals, so a method's literals, and
    # the order the matcher enumerates them in, were the hash seed's
    shown = "lifted.static.context, [m.literals for t in lifted.schemas.methods for m in lifted.static.methods(t)]"
    assert len(lifted_under_hash_seeds(tmp_path, SURVEY, SURVEY_PROBLEM, shown)) == 1
