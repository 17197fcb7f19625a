"""htn-lifted's dive (lifted.search's `dive`, planners.DIVE_SHARE): depth first that has not
backtracked goes on past its slice, and the first backtrack ends it."""
from htn_helpers import parse

from tampcli.htn import lifted, planners

PLACES = 700


def walk_domain() -> str:
    return """(define (domain walk)
  (:requirements :typing :hierarchy :method-preconditions)
  (:types place)
  (:predicates (at ?p - place) (next ?p ?q - place) (last ?p - place))
  (:task walk :parameters (?p - place))
  (:method arrived :parameters (?p - place) :task (walk ?p)
    :precondition (and (at ?p) (last ?p)) :ordered-subtasks (and))
  (:method on :parameters (?p ?q - place) :task (walk ?p)
    :precondition (and (at ?p) (next ?p ?q)) :ordered-subtasks (and (step ?p ?q) (walk ?q)))
  (:action step :parameters (?p ?q - place) :precondition (and (at ?p) (next ?p ?q))
    :effect (and (not (at ?p)) (at ?q))))"""


def walk_problem(dead_end: bool) -> str:
    """A chain of PLACES places, one recursion level per step (as Towers'); with `dead_end`, the
    first place also leads, first, to a place that leads only back (where the loop check ends it)."""
    places = [f"p{k}" for k in range(PLACES)]
    nexts = " ".join(f"(next {a} {b})" for a, b in zip(places, places[1:]))
    side = "(next p0 back) (next back p0) " if dead_end else ""
    return f"""(define (problem far) (:domain walk)
  (:objects {' '.join(places)} back - place)
  (:htn :ordered-subtasks (walk p0))
  (:init (at p0) {side}{nexts} (last {places[-1]})))"""


def searched(dead_end: bool, **options):
    return lifted.search(lifted.LiftedProblem(parse(walk_domain()), parse(walk_problem(dead_end))), **options)


def test_a_search_that_has_not_backtracked_goes_on_past_its_time():
    status, decomposition, stats = searched(False, time_limit=0.0, dive=600)
    assert status == "solved" and len(decomposition.steps) == PLACES - 1
    assert stats["backtracked"] == 0 and stats["expanded"] > 256       # past the first clock check
    assert searched(False, time_limit=0.0)[0] == "timeout"


def test_the_first_backtrack_ends_the_dive():
    status, _, stats = searched(True, time_limit=0.0, dive=600)
    assert status == "timeout" and stats["backtracked"] >= 1
    assert searched(True, time_limit=600)[0] == "solved"


def test_auto_lets_htn_lifted_alone_dive_for_a_third_of_the_time_left(monkeypatch):
    given = []

    def exhausted(problem, time_limit, **options):
        given.append(options)
        return "exhausted", None, {}

    monkeypatch.setattr(lifted, "search", exhausted)
    planners.plan_loaded(parse(walk_domain()), parse(walk_problem(False)), time_limit=30)
    dives = [options.get("dive") for options in given]
    assert dives[0] is not None and 9 < dives[0] <= 10          # a third of the 30 s, less the start
    assert all(d is None for d in dives[1:]) and len(dives) >= 3
