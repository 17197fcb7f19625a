"""htn-lifted's choice tasks and action effects: what each pruning and the effect memo save."""
from htn_helpers import parse
from test_htn_lifted import assert_valid

from tampcli.htn import lifted
from tampcli.htn.lifted_methods import MethodSchemas
from tampcli.htn.planners import plan_loaded
from tampcli.search.result import Status

# The spot to park at is named only by (park ?b), and only by the static (near ?a ?b): it is
# chosen where (park ?b) starts (a choice task). Only a dock can be parked at (park's one method
# needs the static (dock ?b)). drive and ride make the same networks through two choice tasks.
# unlock, in no method, only makes (open) a fluent (static, it would make every park infeasible).
PARKING = """(define (domain parking)
  (:requirements :typing :hierarchy :method-preconditions)
  (:types spot)
  (:predicates (near ?a ?b - spot) (dock ?b - spot) (open) (gone ?a - spot) (parked ?b - spot))
  (:task top :parameters (?a - spot))
  (:task park :parameters (?b - spot))
  (:method drive :parameters (?a ?b - spot) :task (top ?a) :precondition (near ?a ?b)
    :ordered-subtasks (and (leave ?a) (park ?b)))
  (:method ride :parameters (?a ?b - spot) :task (top ?a) :precondition (near ?a ?b)
    :ordered-subtasks (and (leave ?a) (park ?b)))
  (:method park-at-dock :parameters (?b - spot) :task (park ?b) :precondition (dock ?b)
    :ordered-subtasks (and (stop ?b)))
  (:action leave :parameters (?a - spot) :effect (gone ?a))
  (:action stop :parameters (?b - spot) :precondition (open) :effect (parked ?b))
  (:action unlock :parameters () :effect (open)))"""
NEAR = "(near s0 s1) (near s0 s2) (near s0 s3) (near s0 s4) (near s0 s5) (near s0 s6)"


def parking(init: str):
    return parse(f"""(define (problem lot) (:domain parking) (:objects s0 s1 s2 s3 s4 s5 s6 - spot)
      (:htn :ordered-subtasks (top s0)) (:init {NEAR} {init}))""")


def test_the_spots_to_park_are_choices():
    schemas = MethodSchemas(parse(PARKING), parking(""))
    assert sorted(c[:3] for c in schemas.choices.values()) == [("park", ("?b",), ("?a",))] * 2


def test_a_choice_that_cannot_be_decomposed_is_not_searched():
    domain, problem = parse(PARKING), parking("(open) (dock s6)")
    outcome = assert_valid(domain, problem, plan_loaded(domain, problem, planner="htn-lifted"))
    assert [s.label for s in outcome.plan.steps] == ["(leave s0)", "(stop s6)"]
    # the initial network, (top s0), (leave s0), the choice, (park s6), (stop s6), the end:
    # not (park s1) to (park s5), whose method needs a dock
    assert outcome.statistics["expanded"] == 7


def test_a_choice_met_again_in_the_same_state_is_not_searched_again():
    every_dock = " ".join(f"(dock s{k})" for k in range(1, 7))
    # park brakes first: a choice of the spot binds by what park's method needs where it starts
    # (its first action's precondition), and brake needs nothing, stop (open)
    braking = PARKING.replace("(and (stop ?b))", "(and (brake) (stop ?b))").replace(
        "(:action unlock", "(:action brake :parameters () :effect ())\n  (:action unlock")
    outcome = plan_loaded(parse(braking), parking(every_dock), planner="htn-lifted")
    assert outcome.status is Status.INCOMPLETE       # nothing is open: no stop applies
    # the initial network, (top s0); by drive: (leave s0), its choice, the six parks and their
    # six (brake)s and (stop)s; by ride: (leave s0) and its choice, whose parks are drive's in
    # the same state
    assert outcome.statistics["expanded"] == 24


# A shuttle between two places: (go a b) and (go b a) are applied twice each, in different states.
SHUTTLE = """(define (domain shuttle)
  (:requirements :typing :hierarchy :negative-preconditions)
  (:types place)
  (:predicates (at ?p - place) (lit ?p - place))
  (:task rounds :parameters ())
  (:method twice :parameters () :task (rounds)
    :ordered-subtasks (and (go a b) (go b a) (go a b) (go b a) (flip b) (flip b) (dark b)))
  (:action go :parameters (?x ?y - place) :precondition (at ?x) :effect (and (not (at ?x)) (at ?y)))
  (:action flip :parameters (?p - place)
    :effect (and (when (lit ?p) (not (lit ?p))) (when (not (lit ?p)) (lit ?p))))
  (:action dark :parameters (?p - place) :precondition (not (lit ?p))))"""
LOOP = """(define (problem loop) (:domain shuttle) (:objects a b - place)
  (:htn :ordered-subtasks (rounds)) (:init (at a)))"""


def test_plain_effects_are_computed_once_per_ground_action(monkeypatch):
    calls = []
    effects = lifted._effects

    def counted(matcher, a, conditions, binding, state):
        calls.append((a.name, tuple(binding.get(x, x) for x in a.args)))
        return effects(matcher, a, conditions, binding, state)

    monkeypatch.setattr(lifted, "_effects", counted)
    domain, problem = parse(SHUTTLE), parse(LOOP)
    outcome = assert_valid(domain, problem, plan_loaded(domain, problem, planner="htn-lifted"))
    assert [s.label for s in outcome.plan.steps] == [
        "(go a b)", "(go b a)", "(go a b)", "(go b a)", "(flip b)", "(flip b)", "(dark b)"]
    # each go once (the second of each is the memo's); a flip's when effects depend on the state
    assert sorted(calls) == [("dark", ("b",)), ("flip", ("b",)), ("flip", ("b",)),
                             ("go", ("a", "b")), ("go", ("b", "a"))]
