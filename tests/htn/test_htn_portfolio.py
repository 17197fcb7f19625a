"""auto's grounded portfolios (tampcli/htn/planners.py), and what makes the partial-order one's
first planner quick: htn-dfs-linear cuts a sequence none of whose tasks can add a fact the goal needs
(heuristics.NeededFacts), as in Monroe's plan-recognition encoding, where the goal is the last
observation's fact."""
from __future__ import annotations

import pytest

from tampcli.htn import dfs, planners, progression
from tampcli.htn.ground import ground_htn
from tampcli.htn.load import load_htn
from tampcli.htn.planners import plan
from tampcli.search.result import Status

# seen-2 is the only action that adds step-2 and needs step-1, which only seen-1 adds; the method
# that grows busy work comes first, its subtasks unordered (so the domain is partially ordered)
OBSERVED = """(define (domain observed)
  (:requirements :hierarchy)
  (:predicates (step-1) (step-2) (busy-1) (busy-2) (busy-3))
  (:task top :parameters ())
  (:task grow :parameters ())
  (:method m-grow :parameters () :task (top) :ordered-subtasks (and (grow)))
  (:method m-observed :parameters () :task (top) :ordered-subtasks (and (seen-1) (seen-2)))
  (:method m-grow-more :parameters () :task (grow) :subtasks (and (busy-a) (grow) (busy-b)))
  (:method m-grow-stop :parameters () :task (grow) :subtasks (and (busy-c)))
  (:action seen-1 :parameters () :precondition () :effect (step-1))
  (:action seen-2 :parameters () :precondition (step-1) :effect (step-2))
  (:action busy-a :parameters () :precondition () :effect (and (busy-1) (not (busy-2))))
  (:action busy-b :parameters () :precondition () :effect (and (busy-2) (not (busy-3))))
  (:action busy-c :parameters () :precondition () :effect (and (busy-3) (not (busy-1)))))
"""


def _observed(tmp_path):
    (tmp_path / "d.hddl").write_text(OBSERVED)
    (tmp_path / "p.hddl").write_text("(define (problem o) (:domain observed) (:htn :parameters () "
                                     ":subtasks (top)) (:init) (:goal (step-2)))")
    return tmp_path / "d.hddl", tmp_path / "p.hddl"


def _total_order(tmp_path):
    """OBSERVED with every method's subtasks ordered."""
    d, p = _observed(tmp_path)
    d.write_text(OBSERVED.replace(":subtasks (and (busy-a) (grow) (busy-b))",
                                  ":ordered-subtasks (and (busy-a) (grow) (busy-b))"))
    return d, p


def _grounded(tmp_path):
    htn = ground_htn(*load_htn(*_observed(tmp_path))[:2])
    assert not htn.total_order
    return htn


def _actions(htn, trace):
    names = []
    while trace is not None:
        event, trace = trace
        if event[0] == dfs.APPLY:
            names.append(htn.classical.actions[event[2]].name)
    return names[::-1]


def test_linear_dfs_cuts_sequences_that_cannot_add_the_goal(tmp_path):
    htn = _grounded(tmp_path)
    status, trace, _, cut_stats = dfs.solve(htn, 30, linearize=True)
    status_all, trace_all, _, all_stats = dfs.solve(htn, 30, linearize=True, needed_facts=False)
    assert status == status_all == "solved"
    assert cut_stats["cut"] > 0 and all_stats["cut"] == 0
    assert cut_stats["expanded"] < all_stats["expanded"]
    # sound: depth first over what is left finds the very plan it finds without the cut
    assert _actions(htn, trace) == _actions(htn, trace_all) == ["seen-1", "seen-2"]


def test_linear_dfs_gives_up_at_once_where_the_root_cannot_add_the_goal(tmp_path):
    d, p = _observed(tmp_path)
    p.write_text(p.read_text().replace("(:goal (step-2))", "(:goal (and (step-2) (busy-9)))"))
    d.write_text(d.read_text().replace("(busy-3))\n", "(busy-3) (busy-9))\n", 1))   # no action adds busy-9
    htn = ground_htn(*load_htn(d, p)[:2])
    status, _, _, stats = dfs.solve(htn, 30, linearize=True)
    assert (status, stats["expanded"]) == ("exhausted", 0)


def test_auto_finds_the_observed_plan_with_linear_dfs(tmp_path):
    outcome = plan(*_observed(tmp_path), time_limit=30)
    assert outcome.status is Status.SOLVED
    assert outcome.planner == "htn-dfs-linear"
    assert [s.action for s in outcome.plan.steps] == ["seen-1", "seen-2"]
    assert outcome.statistics["cut"] > 0


def _slices(monkeypatch, htn, time_limit):
    """(auto's outcome, the time each of its planners was given), every planner out of time at once."""
    given = []

    def out_of_time(htn, time_limit=None, **options):
        given.append(time_limit)
        return "timeout", None, 0, {}

    monkeypatch.setattr(dfs, "solve", out_of_time)
    monkeypatch.setattr(progression, "solve", out_of_time)
    outcome = planners.plan_task(htn, "auto", time_limit)
    return outcome, [b if b is None else round(b, 2) for b in given]


@pytest.mark.parametrize("time_limit, budgets", [
    (80.0, [20.0, 26.67, 40.0, 80.0]),    # a quarter, a third and half of what is left (none was used), the rest
    (None, [15.0, 20.0, 30.0, None]),     # shares of what is left of HORIZON_S; the last is not bounded
])
def test_total_order_slices(tmp_path, monkeypatch, time_limit, budgets):
    # depth first, then the two heuristic searches, then depth first in a random order
    htn = ground_htn(*load_htn(*_total_order(tmp_path))[:2])
    assert htn.total_order
    outcome, given = _slices(monkeypatch, htn, time_limit)
    assert outcome.planner == "htn-dfs-random" and outcome.plan is None
    assert given == [b if b is None else pytest.approx(b, abs=0.05) for b in budgets]
    assert [info.name for info, _ in planners.choose(htn, "auto")] == ["htn-dfs", "htn-gbfs", "htn-gbfs-tdg",
                                                                      "htn-dfs-random"]


@pytest.mark.parametrize("time_limit, budgets", [
    (80.0, [10.0, 40.0, 80.0]),       # an eighth, half of what is left (none was used), the rest
    (None, [7.5, 30.0, None]),        # shares of what is left of HORIZON_S; the last is not bounded
])
def test_partial_order_slices(tmp_path, monkeypatch, time_limit, budgets):
    outcome, given = _slices(monkeypatch, _grounded(tmp_path), time_limit)
    assert outcome.planner == "htn-gbfs" and outcome.plan is None
    assert given == [b if b is None else pytest.approx(b, abs=0.05) for b in budgets]


def test_no_grounded_planner_starts_past_the_deadline(tmp_path, monkeypatch):
    # a planner's setup has no clock: once one has run out the whole time, the next is not begun
    import time

    htn = ground_htn(*load_htn(*_total_order(tmp_path))[:2])
    ran = []

    def runs_out(htn, time_limit=None, **options):
        ran.append(time_limit)
        time.sleep(0.3)             # past the whole limit (a search freeing its tables, a setup)
        return "timeout", None, 0, {"expanded": 7}

    monkeypatch.setattr(dfs, "solve", runs_out)
    monkeypatch.setattr(progression, "solve", runs_out)
    outcome = planners.plan_task(htn, "auto", 0.2)
    assert outcome.status is Status.OUT_OF_TIME and outcome.statistics["expanded"] == 7
    assert len(ran) == 1 and outcome.planner == "htn-dfs"     # htn-gbfs and the rest were not begun


def _slow_grounding(monkeypatch, seconds: float):
    """ground_htn that first sleeps `seconds` (a grounding as slow as a large problem's)."""
    from tampcli.htn import ground

    real = ground.ground_htn

    def slow(*args, **kwargs):
        import time
        time.sleep(seconds)
        return real(*args, **kwargs)

    monkeypatch.setattr(ground, "ground_htn", slow)


def test_the_time_limit_bounds_grounding_in_the_library(tmp_path, monkeypatch):
    # the grounding has no clock of its own: plan() sets an alarm for it when its caller set none
    _slow_grounding(monkeypatch, 3.0)
    outcome = plan(*_observed(tmp_path), planner="htn-gbfs", time_limit=0.3)
    assert outcome.status is Status.OUT_OF_TIME and outcome.plan is None
    _slow_grounding(monkeypatch, 0.0)
    assert plan(*_observed(tmp_path), planner="htn-gbfs", time_limit=5).status is Status.SOLVED


def test_a_callers_own_alarm_is_left_to_the_caller(tmp_path, monkeypatch):
    from tampcli.search.limits import OutOfTime, limits

    _slow_grounding(monkeypatch, 3.0)
    with pytest.raises(OutOfTime):
        with limits(0.3):
            plan(*_observed(tmp_path), planner="htn-gbfs", time_limit=10)


def test_the_time_limit_bounds_a_planners_setup(tmp_path, monkeypatch):
    # a grounded planner whose setup outlasts the limit (the h^2 tables of a large task) is stopped
    import time

    def slow_setup(htn, time_limit, **options):
        time.sleep(3.0)
        return "exhausted", None, None, {}

    monkeypatch.setattr(planners, "_solver", lambda info: slow_setup)
    outcome = plan(*_observed(tmp_path), planner="htn-gbfs", time_limit=0.3)
    assert outcome.status is Status.OUT_OF_TIME and outcome.plan is None


def test_the_ground_probe_tries_best_first_after_depth_first(tmp_path, monkeypatch):
    # Multiarm Blocksworld: depth first lost in dead ends a heuristic sees on a small grounded task
    import time

    tried = []

    def out_of_time(htn, time_limit=None, **options):
        tried.append(time_limit)
        return "timeout", None, 0, {}
    monkeypatch.setattr(dfs, "solve", out_of_time)
    domain, problem, _ = load_htn(*_total_order(tmp_path))
    _, outcome = planners._ground_probe(domain, problem, time.perf_counter() + 20, True, True, {})
    assert tried == [pytest.approx(2.0, abs=0.05)]      # htn-dfs had its 2 s first
    assert outcome is not None and outcome.status is Status.SOLVED and outcome.planner == "htn-gbfs"
    assert [s.action for s in outcome.plan.steps] == ["seen-1", "seen-2"]
