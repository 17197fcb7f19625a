"""htn-lifted: plans without grounding, binding parameters by matching in the state; and auto trying it first."""
import pytest
from htn_helpers import DATA, feature, parse

from tampcli.htn import load_htn, plan
from tampcli.htn.ipc_format import read_plan, write_plan
from tampcli.htn.lifted_methods import MethodSchemas
from tampcli.htn.planners import plan_loaded
from tampcli.lang.errors import UnsupportedError
from tampcli.search.result import Status
from tampcli.validate.htn import verify_htn_plan

TRANSPORT = (DATA / "transport" / "domain.hddl", DATA / "transport" / "p01.hddl")
TRANSPORT_PO = (DATA / "transport-po" / "domain.hddl", DATA / "transport-po" / "p01.hddl")
FEATURES = ["forall", "sortof", "synonymes", "constants", "abort-iteration", "empty-methods-empty-plan"]

# The coffee example with its methods totally ordered. The first shop is sold out (buy fails
# after go-to: the shop must be chosen again) and only the second cup meets the goal (the
# whole network is done before the goal rejects the first cup). The cup is named by one later
# subtask only: it is chosen where that subtask starts (a choice task), and chosen again.
COFFEE = """(define (domain coffee)
  (:requirements :typing :hierarchy :method-preconditions :negative-preconditions)
  (:types drink shop cup)
  (:constants coffee tea - drink)
  (:predicates (have-beans) (ground-beans) (hot-water) (brewed ?d - drink) (in-cup ?d - drink ?c - cup)
               (clean ?c - cup) (have-money) (sold-out ?s - shop) (at-home) (at ?s - shop))
  (:task prepare-drink :parameters (?d - drink))
  (:task get-beans :parameters ())
  (:task serve :parameters (?d - drink))
  (:method make-coffee :parameters () :task (prepare-drink coffee)
    :ordered-subtasks (and (get-beans) (grind) (boil) (brew coffee) (serve coffee)))
  (:method beans-in-cupboard :parameters () :task (get-beans) :precondition (have-beans) :ordered-subtasks ())
  (:method buy-beans :parameters (?s - shop) :task (get-beans) :precondition (and (not (have-beans)) (have-money))
    :ordered-subtasks (and (go-to ?s) (buy ?s) (go-home ?s)))
  (:method pour-into :parameters (?d - drink ?c - cup) :task (serve ?d)
    :ordered-subtasks (and (boil) (pour ?d ?c)))
  (:action go-to :parameters (?s - shop) :precondition (at-home) :effect (and (not (at-home)) (at ?s)))
  (:action buy :parameters (?s - shop) :precondition (and (at ?s) (not (sold-out ?s)) (have-money))
    :effect (and (have-beans) (not (have-money)) (sold-out ?s)))
  (:action go-home :parameters (?s - shop) :precondition (at ?s) :effect (and (not (at ?s)) (at-home)))
  (:action grind :parameters () :precondition (and (have-beans) (at-home))
    :effect (and (ground-beans) (not (have-beans))))
  (:action boil :parameters () :precondition (at-home) :effect (hot-water))
  (:action brew :parameters (?d - drink) :precondition (and (ground-beans) (hot-water)) :effect (brewed ?d))
  (:action pour :parameters (?d - drink ?c - cup) :precondition (and (brewed ?d) (clean ?c))
    :effect (and (in-cup ?d ?c) (not (clean ?c)))))"""
MORNING = """(define (problem morning) (:domain coffee)
  (:objects corner-shop market - shop chipped-mug blue-mug - cup)
  (:htn :subtasks (prepare-drink coffee))
  (:init (at-home) (have-money) (sold-out corner-shop) (clean chipped-mug) (clean blue-mug))
  (:goal (in-cup coffee blue-mug)))"""


def assert_valid(domain, problem, outcome):
    assert outcome.status is Status.SOLVED, outcome.status
    report = verify_htn_plan(domain, problem, read_plan(write_plan(outcome.decomposition), "plan"))
    assert report.valid, report.render()
    assert [(s.action, s.args) for s in outcome.plan.steps] == [(s.action, s.args) for s in outcome.decomposition.steps]
    return outcome


@pytest.mark.parametrize("planner", ["htn-lifted", "htn-lifted-reverse"])
@pytest.mark.parametrize("files", [TRANSPORT, *(feature(name) for name in FEATURES)], ids=lambda f: f[1].stem)
def test_lifted_plans_are_valid_where_htn_dfs_finds_one(files, planner):
    domain, problem, _ = load_htn(*files)
    grounded = plan_loaded(domain, problem, planner="htn-dfs", time_limit=10)
    lifted = plan_loaded(domain, problem, planner=planner, time_limit=10)
    assert lifted.status is grounded.status is Status.SOLVED
    assert_valid(domain, problem, lifted)
    assert lifted.planner == planner and "ground_s" not in lifted.statistics


def test_reverse_order_tries_the_last_method_first():
    domain = parse("""(define (domain d) (:requirements :hierarchy) (:predicates (p)) (:task t)
      (:method first :parameters () :task (t) :ordered-subtasks (and (a)))
      (:method last :parameters () :task (t) :ordered-subtasks (and (b)))
      (:action a :parameters () :precondition (p) :effect (p))
      (:action b :parameters () :precondition (p) :effect (p)))""")
    problem = parse("(define (problem x) (:domain d) (:htn :tasks (t)) (:init (p)))")
    for planner, action in (("htn-lifted", "a"), ("htn-lifted-reverse", "b")):
        outcome = assert_valid(domain, problem, plan_loaded(domain, problem, planner=planner))
        assert [s.action for s in outcome.plan.steps] == [action]


def test_bindings_are_backtracked_over():
    domain, problem = parse(COFFEE), parse(MORNING)
    outcome = assert_valid(domain, problem, plan_loaded(domain, problem, planner="htn-lifted"))
    labels = [s.label for s in outcome.plan.steps]
    assert labels[:3] == ["(go-to market)", "(buy market)", "(go-home market)"]
    assert labels[-1] == "(pour coffee blue-mug)"
    assert ("pour", ("?d", "?c")) in [c[:2] for c in MethodSchemas(domain, problem).choices.values()]
    assert "@choose" not in write_plan(outcome.decomposition)
    nodes = len(outcome.decomposition.steps) + len(outcome.decomposition.nodes) + 1
    assert outcome.statistics["expanded"] > nodes      # the corner shop and the chipped mug were tried


def test_no_plan_is_no_plan(tmp_path, capsys):
    from cli_support import tamp

    from tampcli import exitcodes

    files = tmp_path / "domain.hddl", tmp_path / "broke.hddl"
    files[0].write_text(COFFEE)
    files[1].write_text(MORNING.replace("(have-money) ", ""))    # no money, no beans: get-beans has no method
    code, out, err = tamp(capsys, "plan", *files, "-p", "htn-lifted")
    # the lifted search runs out of networks, which proves nothing
    assert (code, out) == (exitcodes.UNSOLVED_INCOMPLETE, "")
    assert "status       incomplete\n" in err and err.endswith("no plan: the search gave up without a proof "
                                                               "(the HTN planners are incomplete)\n")
    for planner in ("htn-dfs", "auto"):            # auto: the lifted planners give up, grounding proves it
        code, out, err = tamp(capsys, "plan", *files, "-p", planner)
        assert (code, out) == (exitcodes.UNSOLVABLE, ""), planner
        assert "status       unsolvable\n" in err
        assert err.endswith("no plan: grounding proved that the initial task network cannot be decomposed\n")


EFFECTS = """(define (domain lights) (:requirements :typing :hierarchy :universal-preconditions
    :conditional-effects :negative-preconditions :equality :existential-preconditions)
  (:types room lamp)
  (:predicates (in ?l - lamp ?r - room) (on ?l - lamp) (dark ?r - room) (wired ?a - lamp ?b - lamp))
  (:task light :parameters (?r - room))
  (:method all-on :parameters (?r - room ?l - lamp) :task (light ?r)
    :precondition (and (in ?l ?r) (exists (?m - lamp) (and (wired ?l ?m) (not (= ?l ?m)))))
    :ordered-subtasks (and (switch ?l) (check ?r)))
  (:action switch :parameters (?l - lamp) :precondition (not (on ?l))
    :effect (and (on ?l) (forall (?m - lamp) (when (wired ?l ?m) (on ?m)))))
  (:action check :parameters (?r - room) :precondition (forall (?l - lamp) (imply (in ?l ?r) (on ?l)))
    :effect (not (dark ?r))))"""
ROOMS = """(define (problem p) (:domain lights) (:objects hall - room a b c - lamp)
  (:htn :ordered-subtasks (light hall))
  (:init (in a hall) (in b hall) (in c hall) (dark hall) (wired a a) (wired b c) (wired b a))
  (:goal (not (dark hall))))"""


def test_forall_exists_and_conditional_effects():
    domain, problem = parse(EFFECTS), parse(ROOMS)
    outcome = assert_valid(domain, problem, plan_loaded(domain, problem, planner="htn-lifted"))
    # a is wired only to itself (the method's inequality), c to nothing; b switches a and c on too
    assert [s.label for s in outcome.plan.steps] == ["(switch b)", "(check hall)"]


def test_partial_order_is_refused_and_auto_grounds_it():
    with pytest.raises(UnsupportedError, match="totally ordered"):
        plan(*TRANSPORT_PO, planner="htn-lifted")
    outcome = plan(*TRANSPORT_PO, planner="auto", time_limit=30)
    assert outcome.status is Status.SOLVED and outcome.planner != "htn-lifted"


def test_auto_tries_lifted_first_and_grounds_when_it_fails():
    assert plan(*TRANSPORT, planner="auto").planner == "htn-lifted"
    # nothing adds (p): htn-lifted gives up without a proof, grounding then proves it
    domain = parse("""(define (domain d) (:requirements :hierarchy) (:predicates (p) (q)) (:task t)
      (:method m :parameters () :task (t) :ordered-subtasks (and (a)))
      (:action a :parameters () :precondition (p) :effect (q)))""")
    hopeless = parse("(define (problem x) (:domain d) (:htn :tasks (t)) (:init))")
    assert plan_loaded(domain, hopeless, planner="htn-lifted").status is Status.INCOMPLETE
    outcome = plan_loaded(domain, hopeless, planner="auto", time_limit=10)
    assert outcome.status is Status.UNSOLVABLE and "lifted_s" in outcome.statistics


def test_the_statistics_say_what_a_lifted_plan_ground(capsys):
    """A lifted plan grounds nothing: `tamp plan`'s table counts the atoms its search met, not 0
    tasks and 0 methods; a grounded planner's table keeps its tasks and methods."""
    from cli_support import tamp

    from tampcli import exitcodes

    files = [str(f) for f in TRANSPORT]
    code, out, err = tamp(capsys, "plan", *files, "-p", "htn-lifted")
    assert code == exitcodes.SUCCESS, out + err
    assert "met in the search" in out + err and "methods" not in out + err and "ground time" not in out + err
    code, out, err = tamp(capsys, "plan", *files, "-p", "htn-dfs")
    assert code == exitcodes.SUCCESS, out + err
    assert "methods" in out + err and "met in the search" not in out + err


# Two methods that make the same network in the same state: the second is not searched again
# (unlock, in no method, only makes (open) a fluent: static, it would make (top) infeasible).
TWINS = """(define (domain twins)
  (:requirements :hierarchy)
  (:predicates (started) (open) (done))
  (:task top :parameters ())
  (:method by-hand :parameters () :task (top) :ordered-subtasks (and (start) (finish)))
  (:method by-tool :parameters () :task (top) :ordered-subtasks (and (start) (finish)))
  (:action start :parameters () :effect (started))
  (:action finish :parameters () :precondition (open) :effect (done))
  (:action unlock :parameters () :effect (open)))"""
SHUT = """(define (problem shut) (:domain twins)
  (:htn :ordered-subtasks (top))
  (:init))"""


def test_a_network_met_again_in_the_same_state_is_not_searched_again():
    outcome = plan_loaded(parse(TWINS), parse(SHUT), planner="htn-lifted")
    assert outcome.status is Status.INCOMPLETE
    # the initial network, (top), (start) and (finish) once: by-tool's network is by-hand's
    assert outcome.statistics["expanded"] == 4


def test_lifted_search_does_not_depend_on_the_hash_seed():
    # Transport p01 under hash seeds 1-3 expanded 29, 47 and 56 networks while the facts an
    # effect can add were a set: the same files must give the same search and plan every run
    import json

    from cli_support import outputs_under_hash_seeds

    outputs = outputs_under_hash_seeds("-m", "tampcli", "plan", *TRANSPORT, "-p", "htn-lifted", "--json")
    runs = [json.loads(out) for out in outputs]
    assert len({(json.dumps(run["plan"]), run["statistics"]["expanded"]) for run in runs}) == 1


def test_the_collector_is_off_while_the_lifted_search_runs(monkeypatch):
    # a long dive keeps every network on its path open; collections only read them again
    import gc

    import tampcli.htn.lifted as lifted

    enabled = []
    search = lifted._search

    def watched(*args, **kwargs):
        enabled.append(gc.isenabled())
        return search(*args, **kwargs)
    monkeypatch.setattr(lifted, "_search", watched)
    assert plan(*TRANSPORT, planner="htn-lifted-deepening").status is Status.SOLVED
    assert enabled and not any(enabled) and gc.isenabled()
