"""htn-lifted-landmarks: best first by the action landmarks left (landmark_chain.py)."""
from htn_helpers import parse
from test_htn_lifted import assert_valid

from tampcli.htn.goal_reach import GoalReach
from tampcli.htn.landmark_chain import LandmarkChain
from tampcli.htn.lifted import LiftedProblem, solve
from tampcli.htn.lifted_methods import MethodSchemas

# A plan recognition in miniature: two observations, p1 then p2 (each the only adder of its
# marker). The first top-level task, a tour of robots over roads, reads as if it could observe
# (look needs a robot at the watch point, which no road reaches), so depth first searches the
# whole tour; only the visit, which flies there, observes.
WATCH = """(define (domain watch)
  (:requirements :typing :hierarchy :method-preconditions :negative-preconditions)
  (:types robot place)
  (:constants spot - place)
  (:predicates (at ?r - robot ?p - place) (road ?a ?b - place) (l1) (l2) (l3))
  (:task tlt :parameters ())
  (:task tour :parameters ())
  (:task visit :parameters (?r - robot))
  (:task look :parameters ())
  (:method pick-tour :parameters () :task (tlt) :ordered-subtasks (and (tour)))
  (:method pick-visit :parameters (?r - robot) :task (tlt) :ordered-subtasks (and (visit ?r)))
  (:method tour-step :parameters (?r - robot ?a ?b - place) :task (tour) :precondition (and (at ?r ?a) (road ?a ?b))
    :ordered-subtasks (and (move ?r ?a ?b) (tour)))
  (:method tour-look :parameters () :task (tour) :ordered-subtasks (and (look)))
  (:method visit-it :parameters (?r - robot ?a - place) :task (visit ?r) :precondition (at ?r ?a)
    :ordered-subtasks (and (fly ?r ?a) (look)))
  (:method look-twice :parameters () :task (look) :ordered-subtasks (and (p1) (p2)))
  (:action move :parameters (?r - robot ?a ?b - place) :precondition (and (at ?r ?a) (road ?a ?b))
    :effect (and (not (at ?r ?a)) (at ?r ?b)))
  (:action fly :parameters (?r - robot ?a - place) :precondition (at ?r ?a)
    :effect (and (not (at ?r ?a)) (at ?r spot)))
  (:action p1 :parameters () :precondition (and (l1) (exists (?r - robot) (at ?r spot))) :effect (and (l2) (not (l1))))
  (:action p2 :parameters () :precondition (l2) :effect (and (l3) (not (l2)))))"""
ROBOTS = """(define (problem robots) (:domain watch)
  (:objects r1 r2 r3 - robot a b c d - place)
  (:htn :ordered-subtasks (tlt))
  (:init (l1) (at r1 a) (at r2 b) (at r3 c) (road a b) (road b c) (road c d) (road d a) (road a c) (road b d))
  (:goal (l3)))"""
NO_GOAL = ROBOTS.replace("(:goal (l3))", "")


def test_the_landmarks_left_are_the_observations_still_to_make():
    schemas = MethodSchemas(parse(WATCH), parse(ROBOTS))
    chain, bit = LandmarkChain(GoalReach(schemas)), schemas.matcher.bit
    at = (1 << bit("at", ("r1", "a"))) | (1 << bit("at", ("r2", "spot")))
    assert chain.remaining(at | 1 << bit("l1", ())) == 2
    assert chain.remaining(at | 1 << bit("l2", ())) == 1
    assert chain.remaining(at | 1 << bit("l3", ())) == 0


def test_best_first_observes_before_touring_everywhere():
    domain, problem = parse(WATCH), parse(ROBOTS)
    status, decomposition, stats = solve(domain, problem, 10, landmarks=True)
    assert status == "solved"
    assert [s.action for s in decomposition.steps] == ["fly", "p1", "p2"]
    depth_first = solve(domain, problem, 10)
    assert depth_first[0] == "solved"
    # depth first tours every placing of the robots first; nothing is pruned either way
    assert stats["expanded"] * 5 < depth_first[2]["expanded"]


def test_the_plan_is_valid_through_the_portfolio():
    from tampcli.htn.planners import plan_loaded

    domain, problem = parse(WATCH), parse(ROBOTS)
    outcome = plan_loaded(domain, problem, "htn-lifted-landmarks", 10)
    assert_valid(domain, problem, outcome)


def test_without_landmarks_it_gives_up_at_once():
    status, _, stats = solve(parse(WATCH), parse(NO_GOAL), 10, landmarks=True)
    assert status == "exhausted" and "expanded" not in stats


# Rover in miniature: each goal atom needs its own prepare and mark, so the two landmark schemas
# are no more than the goal atoms the initial state lacks, and the count stays while they are made
MARKS = """(define (domain marks)
  (:requirements :typing :hierarchy)
  (:types item)
  (:predicates (ready ?x - item) (marked ?x - item))
  (:task mark-all :parameters ())
  (:task mark-one :parameters (?x - item))
  (:method all-more :parameters (?x - item) :task (mark-all) :ordered-subtasks (and (mark-one ?x) (mark-all)))
  (:method all-done :parameters () :task (mark-all) :ordered-subtasks (and))
  (:method one :parameters (?x - item) :task (mark-one ?x) :ordered-subtasks (and (prepare ?x) (mark ?x)))
  (:action prepare :parameters (?x - item) :effect (ready ?x))
  (:action mark :parameters (?x - item) :precondition (ready ?x) :effect (marked ?x)))"""
TWO_ITEMS = """(define (problem two) (:domain marks)
  (:objects a b - item)
  (:htn :ordered-subtasks (mark-all))
  (:init)
  (:goal (and (marked a) (marked b))))"""


def test_auto_runs_best_first_first_on_a_chain_of_observations():
    from tampcli.htn.planners import OBSERVED_PORTFOLIO, lifted_portfolio, plan_loaded

    domain, problem = parse(WATCH), parse(ROBOTS)
    assert lifted_portfolio(LiftedProblem(domain, problem)) == OBSERVED_PORTFOLIO   # p1 and p2 for the one goal atom (l3)
    outcome = plan_loaded(domain, problem, "auto", 10)
    assert outcome.planner == "htn-lifted-landmarks-reverse"    # depth first would find a plan too
    assert_valid(domain, problem, outcome)
    assert lifted_portfolio(LiftedProblem(domain, parse(NO_GOAL))) != OBSERVED_PORTFOLIO


def test_auto_keeps_depth_first_first_where_each_goal_atom_needs_the_landmarks_again():
    from tampcli.htn.planners import LIFTED_PORTFOLIO, lifted_portfolio, plan_loaded

    domain, problem = parse(MARKS), parse(TWO_ITEMS)
    schemas = MethodSchemas(domain, problem)
    assert LandmarkChain(GoalReach(schemas)).remaining(0) == 2       # prepare and mark, for two atoms
    assert lifted_portfolio(LiftedProblem(domain, problem)) == LIFTED_PORTFOLIO
    outcome = plan_loaded(domain, problem, "auto", 10)
    assert outcome.planner == "htn-lifted"      # best first would find a plan too
    assert_valid(domain, problem, outcome)


def test_on_a_chain_best_first_gets_a_short_first_turn_then_depth_first_its_own(monkeypatch):
    # a chain whose landmarks fall at the plan's ends (Assembly) leaves the count flat: depth
    # first must still come before best first's long turn
    from tampcli.htn import planners

    tried = []
    monkeypatch.setattr(planners, "plan_lifted", lambda domain, problem, name, budget, **k: tried.append((name, budget)))
    planners.plan_loaded(parse(WATCH), parse(ROBOTS), time_limit=60)
    names = [name for name, _ in tried]
    assert names == ["htn-lifted-landmarks-reverse", "htn-lifted", "htn-lifted-reverse", "htn-lifted-landmarks-reverse"]
    assert tried[0][1] <= tried[2][1] < tried[3][1]


def test_of_equal_keys_the_one_with_fewer_landmarks_left_goes_first():
    # keys 2 * left + actions applied: q (2 left, 3 actions) and p (3 left, 1 action) both 7;
    # p is the newer, but q has made one more observation
    from tampcli.htn.landmark_chain import best_first

    left = {0: 3, 1: 2, 2: 2, 3: 2, 4: 3}           # state -> landmarks left
    below = {"root": [(1, "q2"), (0, "p1")], "q2": [(2, "q1")], "q1": [(3, "q")], "p1": [(4, "p")],
             "q": [], "p": []}
    expanded = []

    def children(state, network, trace):
        expanded.append(network)
        return [(after, rest, trace) for after, rest in below[network]]
    status, _ = best_first((0, "root", None), children, lambda state, network: True, lambda state: False,
                           left.__getitem__, {"expanded": 0}, None)
    assert status == "exhausted"
    assert expanded == ["root", "q2", "q1", "p1", "q", "p"]
