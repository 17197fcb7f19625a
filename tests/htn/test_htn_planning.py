"""Grounding and the HTN planners: the plans they find are valid, and their choices are the documented ones."""
import pytest
from htn_helpers import COFFEE, DATA, feature, parse

from tampcli.htn import PLANNERS, load_htn, plan, plan_task
from tampcli.htn.dfs import ordered_methods
from tampcli.htn.ground import ground_htn
from tampcli.htn.heuristics import tdg_costs
from tampcli.htn.ipc_format import read_plan, write_plan
from tampcli.lang.errors import UnsupportedError, UsageError
from tampcli.search.result import Status
from tampcli.validate.htn import verify_htn_plan

TRANSPORT = (DATA / "transport" / "domain.hddl", DATA / "transport" / "p01.hddl")
TRANSPORT_PO = (DATA / "transport-po" / "domain.hddl", DATA / "transport-po" / "p01.hddl")
PCP = (DATA / "pcp-po" / "domain-p04.hddl", DATA / "pcp-po" / "p04.hddl")


def assert_valid(files, outcome):
    assert outcome.status is Status.SOLVED, outcome.status
    domain, problem, _ = load_htn(*files)
    report = verify_htn_plan(domain, problem, read_plan(write_plan(outcome.decomposition), "plan"))
    assert report.valid, report.render()
    assert [s.action for s in outcome.plan.steps] == [s.action for s in outcome.decomposition.steps]
    return outcome


def test_grounding_keeps_only_what_the_hierarchy_can_use():
    htn = ground_htn(*load_htn(*TRANSPORT)[:2])
    names = {htn.task_name(t)[0] for t in range(htn.n_primitive)}
    assert names <= {"drive", "pick_up", "drop", "noop"}
    # every usable method's subtasks can be carried out, and the root has exactly one method
    task_cost, _ = tdg_costs(htn)
    assert all(task_cost[s] < float("inf") for ks in htn.methods_of for k in ks for s in htn.methods[k].subtasks)
    assert len(htn.methods_for(htn.root)) == 1 and htn.total_order


def test_grounding_prunes_methods_whose_subtasks_cannot_be_done():
    domain = parse("""(define (domain d) (:requirements :hierarchy)
      (:predicates (p) (q))
      (:task t)
      (:method works :parameters () :task (t) :ordered-subtasks (and (a)))
      (:method needs-q :parameters () :task (t) :ordered-subtasks (and (b)))
      (:action a :parameters () :precondition (p) :effect (q))
      (:action b :parameters () :precondition (and (q) (p)) :effect (not (p)))
      (:action c :parameters () :precondition (q) :effect (p)))""")
    problem = parse("(define (problem x) (:domain d) (:htn :tasks (t)) (:init (p)))")
    htn = ground_htn(domain, problem)
    # b needs q, only a adds it: relaxed reachability keeps b; c is in no method: dropped
    assert sorted(htn.task_name(t)[0] for t in range(htn.n_primitive)) == ["a", "b"]
    unreachable = parse("(define (problem x) (:domain d) (:htn :tasks (t)) (:init))")
    hopeless = ground_htn(domain, unreachable)
    assert not hopeless.methods_for(hopeless.root)
    assert plan_task(hopeless).status is Status.UNSOLVABLE


@pytest.mark.parametrize("planner", ["htn-dfs", "htn-dfs-short", "htn-gbfs", "htn-wastar", "auto"])
def test_total_order_planners_solve_transport(planner):
    outcome = assert_valid(TRANSPORT, plan(*TRANSPORT, planner=planner, time_limit=30))
    assert len(outcome.plan) == 8


@pytest.mark.parametrize("planner", ["htn-dfs-linear", "htn-gbfs", "auto"])
def test_partial_order_planners_solve_transport_po(planner):
    assert_valid(TRANSPORT_PO, plan(*TRANSPORT_PO, planner=planner, time_limit=30))


def test_interleaving_is_found_by_the_search_not_by_linearising():
    assert plan(*PCP, planner="htn-dfs-linear", time_limit=10).status is Status.INCOMPLETE
    assert_valid(PCP, plan(*PCP, planner="htn-gbfs", time_limit=30))
    assert_valid(PCP, plan(*PCP, planner="auto", time_limit=30))


def test_total_order_planner_refuses_partial_order_domains():
    with pytest.raises(UnsupportedError, match="totally ordered"):
        plan(*TRANSPORT_PO, planner="htn-dfs")
    with pytest.raises(UsageError, match="unknown HTN planner"):
        plan(*TRANSPORT, planner="nope")


@pytest.mark.parametrize("name", ["forall", "sortof", "synonymes", "constants", "abort-iteration",
                                  "empty-methods-empty-plan"])
def test_feature_tests(name):
    files = feature(name)
    outcome = assert_valid(files, plan(*files, planner="auto", time_limit=10))
    if name == "abort-iteration":  # the left-recursive method first: loop detection cuts it
        assert [s.label for s in outcome.plan.steps] == ["(noop a)"]


def test_coffee_needs_backtracking_and_finds_market_and_blue_mug():
    files = (COFFEE / "domain.hddl", COFFEE / "problem.hddl")
    outcome = assert_valid(files, plan(*files, planner="htn-dfs-linear"))
    labels = [s.label for s in outcome.plan.steps]
    assert "(buy market)" in labels and labels[-1] == "(pour coffee blue-mug)"
    nodes = len(outcome.decomposition.steps) + len(outcome.decomposition.nodes) + 1
    assert outcome.statistics["expanded"] > nodes   # dead ends were expanded and left
    assert_valid(files, plan(*files, planner="htn-gbfs"))


def test_method_order_is_configurable():
    htn = ground_htn(*load_htn(*TRANSPORT)[:2])
    domain_order = ordered_methods(htn, "domain")
    reverse = ordered_methods(htn, "reverse")
    shortest = ordered_methods(htn, "fewest-subtasks")
    assert all(list(r) == list(reversed(d)) for d, r in zip(domain_order, reverse))
    for ks in shortest:
        sizes = [len(htn.methods[k].subtasks) for k in ks]
        assert sizes == sorted(sizes)
    with pytest.raises(ValueError):
        ordered_methods(htn, "alphabetical")
    assert_valid(TRANSPORT, plan(*TRANSPORT, planner="htn-dfs", method_order="reverse"))


def test_goal_is_enforced_after_the_network():
    files = (COFFEE / "domain.hddl", COFFEE / "problem.hddl")
    domain, problem, _ = load_htn(*files)
    from dataclasses import replace

    from tampcli.lang.model import Atom

    impossible = replace(problem, goal=Atom("in-cup", ("tea", "blue-mug")))
    assert plan_task(ground_htn(domain, impossible), "htn-dfs-linear").status is Status.INCOMPLETE


def test_time_limit_is_reported():
    outcome = plan(*PCP, planner="htn-gbfs", time_limit=1e-9)
    assert outcome.status in (Status.OUT_OF_TIME, Status.SOLVED)


def test_registry_information():
    names = [p.name for p in PLANNERS]
    assert {"htn-dfs", "htn-gbfs", "htn-dfs-linear"} <= set(names)
    assert all(p.description for p in PLANNERS)
    assert any(p.partial_order for p in PLANNERS) and not all(p.partial_order for p in PLANNERS)


def test_the_relaxed_composition_takes_the_supporter_that_fires_first(monkeypatch):
    # htn-gbfs's h_FF keeps hadd.explore's fires_first rule where classical search takes Fast
    # Downward's order (docs/performance.md, session 23: Multiarm Blocksworld 4-6x the networks)
    from tampcli.htn import heuristics
    from tampcli.search.heuristics import hff

    made = []
    real = hff.HFF

    def recording(*args, **kwargs):
        made.append(kwargs.get("fires_first"))
        return real(*args, **kwargs)

    monkeypatch.setattr(hff, "HFF", recording)
    htn = ground_htn(*load_htn(*TRANSPORT)[:2])
    heuristics.RelaxedComposition(htn, "rc-ff")
    assert made == [True]


@pytest.mark.parametrize("module, planner", [("dfs", "htn-dfs"), ("lifted", "htn-lifted")])
def test_the_closed_set_tells_networks_apart_exactly(monkeypatch, module, planner):
    # a network was once known by a hash of its tasks: two networks whose hashes were equal were
    # pruned as one. Every hash made equal must leave the search as it was
    import importlib

    before = plan(*TRANSPORT, planner=planner, time_limit=30)
    monkeypatch.setattr(importlib.import_module(f"tampcli.htn.{module}"), "hash", lambda value: 0, raising=False)
    after = plan(*TRANSPORT, planner=planner, time_limit=30)
    assert_valid(TRANSPORT, after)
    assert after.statistics["expanded"] == before.statistics["expanded"]
