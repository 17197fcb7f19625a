"""htn-lifted-deepening: depth first bounded by the decomposition's depth, the goal reachable
within the bound (goal_reach.py's levels), arguments confined by unary static literals (value_sets.py)."""
import pytest
from htn_helpers import feature, parse
from test_htn_lifted import FEATURES, TRANSPORT, assert_valid

from tampcli.htn.goal_reach import GoalReach
from tampcli.htn.lifted import solve
from tampcli.htn.lifted_methods import MethodSchemas
from tampcli.htn.load import load_htn
from tampcli.htn.planners import plan_loaded

# A plan recognition in miniature: the goal (seen) is added only by `observe`. A report calls an
# office, and only the call of hq (a desk, not an office) is observed: no report can reach the
# goal. A visit routes from home (a road at a time, route-via first) and then observes at p3.
ROUTES = """(define (domain routes)
  (:requirements :typing :hierarchy :method-preconditions :negative-preconditions :equality)
  (:types place office desk - object)
  (:constants home p3 - place hq - desk)
  (:predicates (at ?p - place) (road ?a ?b - place) (watched) (seen))
  (:task tlt :parameters ())
  (:task report :parameters (?w - office))
  (:task ccall :parameters (?x - object))
  (:task visit :parameters (?p - place))
  (:task route :parameters (?a ?b - place))
  (:task cobserve :parameters (?p - place))
  (:method pick-report :parameters (?w - office) :task (tlt) :ordered-subtasks (and (report ?w)))
  (:method pick-visit :parameters (?p - place) :task (tlt) :ordered-subtasks (and (visit ?p)))
  (:method report-it :parameters (?w - office) :task (report ?w) :ordered-subtasks (and (ccall ?w)))
  (:method call-plain :parameters (?x - object) :task (ccall ?x) :ordered-subtasks (and (call ?x)))
  (:method call-observed :parameters (?x - object) :task (ccall ?x) :precondition (= ?x hq)
    :ordered-subtasks (and (observe)))
  (:method visit-it :parameters (?p - place) :task (visit ?p) :ordered-subtasks (and (route home ?p) (cobserve ?p)))
  (:method route-via :parameters (?a ?b ?c - place) :task (route ?a ?b) :precondition (road ?a ?c)
    :ordered-subtasks (and (move ?a ?c) (route ?c ?b)))
  (:method route-direct :parameters (?a ?b - place) :task (route ?a ?b) :precondition (road ?a ?b)
    :ordered-subtasks (and (move ?a ?b)))
  (:method observe-there :parameters (?p - place) :task (cobserve ?p) :precondition (and (= ?p p3) (at p3))
    :ordered-subtasks (and (observe)))
  (:action call :parameters (?x - object))
  (:action move :parameters (?a ?b - place) :precondition (and (at ?a) (road ?a ?b))
    :effect (and (not (at ?a)) (at ?b)))
  (:action observe :parameters () :precondition (watched) :effect (and (seen) (not (watched)))))"""
HOME = """(define (problem home) (:domain routes)
  (:objects p1 p2 - place o1 o2 - office)
  (:htn :ordered-subtasks (tlt))
  (:init (at home) (watched) (road home p1) (road p1 p2) (road p2 p3) (road home p3))
  (:goal (seen)))"""


def test_an_unknown_argument_takes_only_the_values_its_types_allow():
    reach = GoalReach(MethodSchemas(parse(ROUTES), parse(HOME)))
    assert [a[0] for a in reach.achievers] == ["observe"]
    assert reach.task_mask("ccall", (None,)) == 1          # any value: hq too
    assert reach.task_mask("ccall", (frozenset({"o1", "o2"}),)) == 0
    assert reach.task_mask("report", ("o1",)) == 0
    assert reach.task_mask("report", (None,)) == 0          # ?w - office: never hq
    assert reach.task_mask("tlt", ()) == 1


def test_the_goal_must_be_reachable_within_the_levels_left():
    reach = GoalReach(MethodSchemas(parse(ROUTES), parse(HOME)))
    # visit (1) -> cobserve (2) -> observe
    assert reach.task_mask("visit", ("p3",), 2) == 1
    assert reach.task_mask("visit", ("p3",), 1) == 0
    assert reach.task_mask("cobserve", ("p3",), 0) == 0
    assert reach.task_mask("observe", (), 0) == 1
    assert reach.task_mask("visit", ("p3",)) == 1


@pytest.mark.parametrize("order", ["domain", "reverse"])
def test_deepening_finds_the_shallowest_decomposition(order):
    domain, problem = parse(ROUTES), parse(HOME)
    status, decomposition, stats = solve(domain, problem, 10, method_order=order, deepening=True)
    assert status == "solved"
    assert [s.action for s in decomposition.steps] == ["move", "observe"]     # the direct road
    # root, tlt, visit, route, the move: the bound at which the plan was found
    assert stats["depth_bound"] == 4
    plain = solve(domain, problem, 10)[1]
    assert [s.action for s in plain.steps] == ["move", "move", "move", "observe"]   # route-via first


def test_deepening_ends_where_no_bound_would_find_a_plan():
    domain = parse(ROUTES)
    problem = parse(HOME.replace("(watched) ", ""))     # observe can never run
    status, _, stats = solve(domain, problem, 10, deepening=True)
    # once the bound is deep enough for the tasks' least levels (least_levels.py), nothing is cut
    # but what the goal's reach cuts without a bound too: the deepening ends
    assert status == "exhausted"
    assert stats["depth_bound"] <= 6


@pytest.mark.parametrize("planner", ["htn-lifted-deepening", "htn-lifted-deepening-reverse"])
@pytest.mark.parametrize("files", [TRANSPORT, *(feature(name) for name in FEATURES)], ids=lambda f: f[1].stem)
def test_deepening_plans_are_valid(files, planner):
    domain, problem, _ = load_htn(*files)
    assert_valid(domain, problem, plan_loaded(domain, problem, planner=planner, time_limit=10))


def test_deepening_plans_are_valid_on_the_miniature():
    domain, problem = parse(ROUTES), parse(HOME)
    outcome = assert_valid(domain, problem, plan_loaded(domain, problem, planner="htn-lifted-deepening"))
    assert outcome.statistics["depth_bound"] == 4


def test_a_task_needs_the_levels_of_its_cheapest_method():
    from tampcli.htn.least_levels import least_levels

    least = least_levels(MethodSchemas(parse(ROUTES), parse(HOME)))
    assert least["move"] == least["observe"] == 0
    assert least["route"] == 1                   # route-direct, not route-via's nested route
    assert least["visit"] == 2 and least["tlt"] == 3


def test_a_method_whose_subtask_needs_more_levels_than_are_left_is_not_generated():
    # at bound 4 the route is at the last level: route-via's inner route (1 level more) is cut
    # when the method is tried, not made into a network that is then cut
    status, _, stats = solve(parse(ROUTES), parse(HOME), 10, deepening=True)
    assert status == "solved" and stats["depth_bound"] == 4
    assert stats["generated"] == 7
