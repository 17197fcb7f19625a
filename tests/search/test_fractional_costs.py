"""Action costs written with decimals (PDDL allows `(increase (total-cost) 2.5)`): every search
and heuristic counts in whole numbers, so `solve` scales the costs by one factor, which keeps the
cheapest plans cheapest, and reports costs in the task's own units. Fast Downward refuses such
tasks ("Fractional numbers are not supported")."""
from __future__ import annotations

import pytest

from tampcli import exitcodes
from tampcli.cli import main
from tampcli.ground import ground
from tampcli.lang import load_task
from tampcli.lang.errors import UnsupportedError
from tampcli.search import solve
from tampcli.search.run import whole_costs

DOMAIN = """(define (domain roads) (:requirements :typing :action-costs)
  (:types place)
  (:predicates (at ?p - place) (road ?a ?b - place))
  (:functions (total-cost) - number (length ?a ?b - place) - number)
  (:action drive :parameters (?a ?b - place)
    :precondition (and (at ?a) (road ?a ?b))
    :effect (and (not (at ?a)) (at ?b) (increase (total-cost) (length ?a ?b)))))
"""

# three short roads (0.3 + 0.3 + 0.35 = 0.95) beat the one long road (1.0) to d
PROBLEM = """(define (problem p) (:domain roads)
  (:objects a b c d - place)
  (:init (at a) (road a b) (road b c) (road c d) (road a d)
         (= (length a b) 0.3) (= (length b c) 0.3) (= (length c d) {last}) (= (length a d) 1.0)
         (= (total-cost) 0))
  (:goal (at d)) (:metric minimize (total-cost)))
"""


def _task(tmp_path, last="0.35"):
    (tmp_path / "domain.pddl").write_text(DOMAIN)
    (tmp_path / "p.pddl").write_text(PROBLEM.format(last=last))
    d, p, _ = load_task(tmp_path / "domain.pddl", tmp_path / "p.pddl")
    return ground(d, p)


@pytest.mark.parametrize("planner, heuristics", [("astar", ("lmcut",)), ("astar", ("hmax",)), ("astar", ("blind",)),
                                                 ("seq-opt-lmcut", ())])
def test_optimal_searches_find_the_cheapest_plan_in_decimal_costs(tmp_path, planner, heuristics):
    task = _task(tmp_path)
    result = solve(task, planner, heuristics)
    assert result.optimal and len(result.plan) == 3
    assert result.cost == pytest.approx(0.95)


@pytest.mark.parametrize("planner, heuristics", [("gbfs", ("hff",)), ("gbfs", ("hadd",)), ("lama-first", ()),
                                                 ("lama", ())])
def test_satisficing_searches_plan_with_decimal_costs(tmp_path, planner, heuristics):
    task = _task(tmp_path)
    heard = []
    result = solve(task, planner, heuristics, on_plan=lambda cost, plan: heard.append(cost))
    assert result.cost == pytest.approx(sum(task.actions[a].cost for a in result.plan))
    assert heard and heard[-1] == pytest.approx(result.cost)     # the plan-file keeper hears real costs


def test_the_scale_is_the_least_common_denominator(tmp_path):
    task = _task(tmp_path, last="0.25")
    scaled, scale = whole_costs(task)
    assert scale == 20
    assert sorted(a.cost for a in scaled.actions) == [5, 6, 6, 20]
    assert whole_costs(scaled) == (scaled, 1)


def test_costs_that_need_too_large_a_scale_are_refused(tmp_path, capsys):
    task = _task(tmp_path, last="0.1234567")
    with pytest.raises(UnsupportedError, match="at most 6 decimals"):
        solve(task, "astar", ("lmcut",))
    with pytest.raises(SystemExit) as info:
        main(["plan", str(tmp_path / "domain.pddl"), str(tmp_path / "p.pddl"), "-p", "astar", "-H", "lmcut"])
    assert info.value.code == exitcodes.UNSUPPORTED
    assert "at most 6 decimals" in capsys.readouterr().err


def test_tamp_plan_reports_the_plan_in_the_task_s_own_costs(tmp_path, capsys):
    _task(tmp_path)
    with pytest.raises(SystemExit) as info:
        main(["plan", str(tmp_path / "domain.pddl"), str(tmp_path / "p.pddl"), "-p", "astar", "-H", "lmcut",
              "--plan-file", str(tmp_path / "plan")])
    assert info.value.code == exitcodes.SUCCESS
    assert (tmp_path / "plan").read_text().endswith("; cost = 0.95 (general cost)\n")
