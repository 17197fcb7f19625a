"""Planners on IPC problems copied into tests/data: every plan passes the independent validator (on
the lifted model), and A* costs agree across admissible heuristics (blind is uniform-cost search,
so it is the reference where nothing else is known)."""
from functools import lru_cache
from pathlib import Path

import pytest

import planning_tasks as pt
from tampcli.ground import ground
from tampcli.lang import load_task
from tampcli.plan import Plan, PlanStep
from tampcli.search import Status, solve
from tampcli.validate import validate_plan

DATA = Path(__file__).resolve().parent.parent / "data"
DOMAINS = ["blocks", "briefcaseworld", "childsnack", "depots", "freecell", "gripper", "logistics00",
           "miconic-fulladl", "mprime", "parcprinter", "psr-middle", "rovers", "satellite", "schedule", "sokoban",
           "storage", "visitall", "elevators"]
# where an admissible heuristic needs seconds on p01, leave it out to keep the suite fast
TOO_SLOW = {"logistics00": {"blind", "hmax"}, "elevators": {"blind", "hmax", "lmcut"}, "freecell": {"lmcut"}}


def available(name):
    folder = DATA / name
    domain = folder / "domain.pddl"
    if not domain.exists():
        domain = folder / "domain-p01.pddl"
    return domain.exists() and (folder / "p01.pddl").exists()


PRESENT = [d for d in DOMAINS if available(d)]


@lru_cache(maxsize=None)
def load(name):
    folder = DATA / name
    domain_path = folder / "domain.pddl"
    if not domain_path.exists():
        domain_path = folder / "domain-p01.pddl"
    domain, problem, _ = load_task(domain_path, folder / "p01.pddl")
    return domain, problem, ground(domain, problem)


def check(name, result):
    domain, problem, task = load(name)
    assert result.status is Status.SOLVED
    cost = pt.replay(task, result.plan)
    actions = task.actions
    plan = Plan(tuple(PlanStep(actions[a].name, actions[a].args, actions[a].cost) for a in result.plan),
                unit_cost=not task.uses_costs)
    report = validate_plan(domain, problem, plan)
    assert report.valid, report.headline
    assert report.cost == cost == result.cost
    return cost


@pytest.mark.parametrize("planner, heuristics", [("lama-first", ()), ("gbfs", ("hff",)), ("ff", ()),
                                                 ("lazy-gbfs", ("hadd", "lmcount")), ("wastar", ("hff",))])
@pytest.mark.parametrize("name", PRESENT)
def test_satisficing_plans_are_valid(name, planner, heuristics):
    check(name, solve(load(name)[2], planner, heuristics))


# a domain on which every admissible heuristic takes seconds is left out of the optimal-cost test
OPTIMAL_CHECKED = [d for d in PRESENT if TOO_SLOW.get(d, set()) != {"blind", "hmax", "lmcut"}]


@pytest.mark.parametrize("name", OPTIMAL_CHECKED)
def test_optimal_costs_agree(name):
    task = load(name)[2]
    costs = {}
    wanted = [h for h in ("blind", "hmax", "lmcut") if h not in TOO_SLOW.get(name, ())]
    for heuristic in wanted:
        result = solve(task, "astar", (heuristic,))
        assert result.optimal
        costs[heuristic] = check(name, result)
    assert len(costs) >= 1 and len(set(costs.values())) == 1, costs


@pytest.mark.parametrize("planner", ["lama-first", "gbfs"])
def test_every_heuristic_orders_the_states_helpful_actions_lead_to(planner):
    """With preferred operators, the landmark count (which names no preferred operator itself) also
    orders a list of the states h_FF's helpful actions lead to, as in Fast Downward: on visitall p07
    lama-first expanded 313 states for a 56-step plan when only h_FF ordered that list (now 45 for
    28 steps), eager gbfs 150 for 51 (now 37 for 32)."""
    folder = DATA / "visitall"
    domain, problem, _ = load_task(folder / "domain.pddl", folder / "p07.pddl")
    task = ground(domain, problem)
    heuristics = () if planner == "lama-first" else ("hff", "lmcount")
    result = solve(task, planner, heuristics, preferred=True)
    assert pt.replay(task, result.plan) <= 40
    assert result.statistics.expanded < 100
