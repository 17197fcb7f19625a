"""Every configuration's plans replay to the goal; optimal ones cost h*; unsolvable tasks are proved so."""
import pytest

import planning_tasks as pt
from tampcli import exitcodes
from tampcli.lang.errors import UnsupportedError, UsageError
from tampcli.search import Status, solve

HAND = [pt.gripper(3), pt.blocks(4), pt.roads(), pt.briefcase(), pt.lights(), pt.trivial()]
RANDOM = [pt.random_task(seed, costs=seed % 2 == 0, negative=seed % 3 == 0, conditional=seed % 5 == 0)
          for seed in range(30)]
UNSOLVABLE = [pt.one_token(), pt.no_achiever()]

SATISFICING = [
    ("lama-first", ()), ("lama", ()), ("seq-sat-ff", ()), ("ff", ()),
    ("gbfs", ("hff",)), ("gbfs", ("hadd",)), ("gbfs", ("goalcount",)), ("gbfs", ("hff", "lmcount")),
    ("lazy-gbfs", ("hff",)), ("lazy-gbfs", ("lmcount",)), ("wastar", ("hff",)), ("lazy-wastar", ("hff",)),
    ("ehc", ("hadd",)), ("bfs", ()), ("astar", ("hadd",)),
]
OPTIMAL = [("astar", ("blind",)), ("astar", ("hmax",)), ("astar", ("lmcut",)), ("seq-opt-blind", ()),
           ("seq-opt-hmax", ()), ("seq-opt-lmcut", ())]
COMPLETE = [c for c in SATISFICING + OPTIMAL if c[0] not in ("ff", "ehc")]


def run(task, planner, heuristics=(), **options):
    return solve(task, planner, heuristics, **options)


def label(config):
    planner, heuristics = config
    return f"{planner}({','.join(heuristics)})"


@pytest.mark.parametrize("config", SATISFICING + OPTIMAL, ids=label)
@pytest.mark.parametrize("task", HAND + RANDOM, ids=lambda t: t.name)
def test_every_plan_replays_and_optimal_ones_cost_h_star(task, config):
    planner, heuristics = config
    result = run(task, planner, heuristics)
    h_star = pt.optimal_costs(task)[task.init]
    if result.plan is None:
        assert h_star == float("inf") or planner in ("ff", "ehc")
        assert result.status in (Status.UNSOLVABLE, Status.INCOMPLETE)
        return
    assert result.status is Status.SOLVED
    assert pt.replay(task, result.plan) == result.cost
    assert result.cost >= h_star
    if config in OPTIMAL:
        assert result.cost == h_star
        assert result.optimal
    if planner == "bfs":
        assert len(result.plan) == pt.shortest_length(task)


@pytest.mark.parametrize("config", COMPLETE, ids=label)
@pytest.mark.parametrize("task", UNSOLVABLE, ids=lambda t: t.name)
def test_complete_searches_prove_unsolvability(task, config):
    result = run(task, *config)
    assert result.status is Status.UNSOLVABLE
    assert result.plan is None
    assert result.exit_code == exitcodes.UNSOLVABLE


def test_incomplete_search_does_not_claim_a_proof():
    result = solve(pt.one_token(), "ehc", ("hff",))
    assert result.status is Status.INCOMPLETE
    assert result.exit_code == exitcodes.UNSOLVED_INCOMPLETE


def test_lama_improves_until_optimal():
    task = pt.roads()                      # action costs: LAMA searches with cost + 1, proving nothing
    result = solve(task, "lama")
    assert result.cost == pt.optimal_costs(task)[task.init]
    task = pt.gripper(3)                   # unit costs: the last weighted A* ran out of states under the bound
    result = solve(task, "lama")
    assert result.cost == pt.optimal_costs(task)[task.init]
    assert result.optimal


def test_anytime_plans_get_strictly_cheaper():
    from tampcli.search.context import SearchContext, SearchOptions
    from tampcli.search.lama import iterated
    from tampcli.search.heuristics.hff import HFF
    from tampcli.search.heuristics.lmcount import LandmarkCount

    for task in [pt.roads(), *RANDOM]:
        if task.has_conditional_effects:
            continue
        ctx = SearchContext(task, [HFF, LandmarkCount], SearchOptions(preferred=True))
        result = iterated(ctx)
        costs = [cost for cost, _ in ctx.plans]
        assert costs == sorted(set(costs), reverse=True)
        for cost, plan in ctx.plans:
            assert pt.replay(task, plan) == cost
        if result.plan is not None:
            assert result.cost == costs[-1] == pt.optimal_costs(task)[task.init]


@pytest.mark.parametrize("planner, heuristics", [("gbfs", ("hff",)), ("lazy-gbfs", ("hff",)), ("astar", ("hmax",)),
                                                 ("lama-first", ())])
def test_seed_shuffles_tie_breaking_but_plans_stay_valid(planner, heuristics):
    task = pt.gripper(4)
    plans = set()
    for seed in range(6):
        result = solve(task, planner, heuristics, seed=seed)
        assert pt.replay(task, result.plan) == result.cost
        plans.add(tuple(result.plan))
        assert solve(task, planner, heuristics, seed=seed).plan == result.plan     # deterministic per seed
    assert len(plans) > 1


def test_options_reach_the_search():
    task = pt.gripper(4)
    greedy = solve(task, "gbfs", ("hff",), lazy=True, preferred=True)
    eager = solve(task, "gbfs", ("hff",))
    assert greedy.statistics.evaluated != eager.statistics.evaluated
    heavy = solve(task, "wastar", ("hadd",), weight=10)
    light = solve(task, "wastar", ("hadd",), weight=1)
    assert light.cost == pt.optimal_costs(task)[task.init] or light.cost <= heavy.cost


def test_a_part_that_cannot_handle_a_feature_is_refused(monkeypatch):
    from tampcli.search.registry import Capabilities, Entry, registry

    reg = registry()
    monkeypatch.setitem(reg.entries, "test-strips-only", Entry(
        "heuristic", "test-strips-only", "no conditional effects, no axioms", "tampcli.search.heuristics.hmax:HMax",
        Capabilities(admissible=True, conditional_effects=False, axioms=False)))
    for task, words in ((pt.briefcase(), "conditional effects"), (pt.lights(), "derived predicates")):
        with pytest.raises(UnsupportedError) as info:
            solve(task, "astar", ("test-strips-only",))
        assert info.value.exit_code == exitcodes.UNSUPPORTED
        assert words in str(info.value) and "hmax" in str(info.value)   # names the alternatives
    assert solve(pt.gripper(2), "astar", ("test-strips-only",)).solved


def test_bad_combinations_are_usage_errors():
    task = pt.gripper(2)
    with pytest.raises(UsageError, match="did you mean"):
        solve(task, "astra")
    with pytest.raises(UsageError, match="fixes its heuristics"):
        solve(task, "lama-first", ("hadd",))
    with pytest.raises(UsageError, match="exactly 1"):
        solve(task, "astar", ("hmax", "lmcut"))
    with pytest.raises(UsageError, match="unknown heuristic"):
        solve(task, "gbfs", ("hf",))
