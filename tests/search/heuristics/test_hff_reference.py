"""The Python h_add and h_FF (hadd.explore, hff.relaxed_plan: the reference the compiled kernel is
compared with in test_kernel.py) against their definitions, on states sampled from the tests/data
domains and on every reachable state of small tasks.

h_add's values are the least fixpoint of its equations, found here by sweeping over every
operator until nothing changes. The supporters follow the documented rule: the first operator to
reach a fact at its cost, so one of those whose dearest precondition is cheapest (which of them,
the queue's order decides: the compiled kernel is held to the same order in test_kernel.py); where
free operators (axioms, actions of cost 0) reach a fact, only the bounds every h_FF obeys are
checked.
"""
from __future__ import annotations

import functools
import random
from pathlib import Path

import pytest

import planning_tasks as pt
from tampcli.search.heuristics import DEAD_END
from tampcli.search.heuristics.hadd import HAdd, explore
from tampcli.search.heuristics.hff import HFF, relaxed_plan
from tampcli.search.heuristics.hmax import HMax
from tampcli.search.heuristics.relaxed import INFINITY, RelaxedTask

DATA = Path(__file__).resolve().parents[2] / "data"
DOMAINS = ["gripper", "blocks", "logistics00", "satellite", "rovers", "depots", "storage", "freecell",
           "visitall", "childsnack", "elevators", "miconic-fulladl", "briefcaseworld", "psr-middle",
           "sokoban", "schedule", "mprime", "parcprinter"]


def ground_data(domain: str, problem: str = "p01"):
    from tampcli.ground import ground
    from tampcli.lang import load_task

    folder = DATA / domain
    own = folder / f"domain-{problem}.pddl"          # parcprinter has a domain per problem
    d, p, _ = load_task(own if own.exists() else folder / "domain.pddl", folder / f"{problem}.pddl")
    return ground(d, p)


def sampled_states(task, walks=12, length=12, seed=0):
    """The initial state and the states of a few random walks from it."""
    rng = random.Random(seed)
    out = {task.init}
    for _ in range(walks):
        state = task.init
        for _ in range(length):
            moves = [a for a in task.actions if a.applicable(state)]
            if not moves:
                break
            state = task.successor(state, rng.choice(moves))
            out.add(state)
    return sorted(out)


def fixpoint_hadd(rt: RelaxedTask, state: int) -> list[int]:
    relaxed = rt.relaxed_state(state)
    cost = [0 if relaxed >> f & 1 else INFINITY for f in range(rt.n_facts)]
    cost[rt.true_fact] = 0
    changed = True
    while changed:
        changed = False
        for op in range(rt.n_ops):
            v = rt.op_cost[op] + sum(cost[p] for p in rt.op_pre[op])
            for e in rt.op_eff[op]:
                if v < cost[e]:
                    cost[e] = v
                    changed = True
    return cost


def check_supporters(rt: RelaxedTask, state: int, fires_first: bool = False):
    """The documented supporter of every fact reached no dearer than the dearest goal (the
    exploration stops there), in a task without free operators; the h_FF value and preferred
    operators of the relaxed plan those supporters make. With `fires_first`: the one that fires
    first, then the lowest-numbered."""
    relaxed = rt.relaxed_state(state)
    result = explore(rt, relaxed, fires_first)
    if result is None:
        assert relaxed_plan(rt, relaxed, fires_first=fires_first) == DEAD_END
        return
    cost, supporter = result
    top = max((cost[g] for g in rt.goal), default=0)
    for f in range(rt.n_facts):
        if relaxed >> f & 1 or f == rt.true_fact or cost[f] > top:
            continue
        fires_at = {op: max(cost[p] for p in rt.op_pre[op]) for op in rt.achievers[f]
                    if rt.op_cost[op] + sum(cost[p] for p in rt.op_pre[op]) == cost[f]}
        assert supporter[f] in fires_at and fires_at[supporter[f]] == min(fires_at.values()), rt.fact_name(f)
        if fires_first:
            assert supporter[f] == min((at, op) for op, at in fires_at.items())[1], rt.fact_name(f)
    plan, stack = set(), list(rt.goal)
    while stack:
        f = stack.pop()
        if supporter[f] >= 0 and supporter[f] not in plan:
            plan.add(supporter[f])
            stack.extend(rt.op_pre[supporter[f]])
    holding = relaxed | 1 << rt.true_fact
    preferred = []
    assert relaxed_plan(rt, relaxed, preferred, fires_first) == sum({rt.op_action[op]: rt.op_cost[op] for op in plan}.values())
    assert set(preferred) == {rt.op_action[op] for op in plan
                              if all(holding >> p & 1 for p in rt.op_pre[op])}


def has_free_operators(rt: RelaxedTask) -> bool:
    return any(c == 0 for op, c in enumerate(rt.op_cost) if op != rt.goal_op)


@functools.lru_cache(maxsize=None)
def data_task(name: str):
    return ground_data(name)


@pytest.mark.parametrize("name", DOMAINS)
@pytest.mark.parametrize("cost_type", ["normal", "one"])
def test_hadd_equals_the_fixpoint(name, cost_type):
    task = data_task(name)
    rt = RelaxedTask(task, cost_type)
    hadd = HAdd(task, cost_type)
    for state in sampled_states(task):
        cost = fixpoint_hadd(rt, state)
        expected = DEAD_END if any(cost[g] >= INFINITY for g in rt.goal) else sum(cost[g] for g in rt.goal)
        assert hadd.evaluate(state) == expected, task.state_facts(state)


@pytest.mark.parametrize("name", DOMAINS)
@pytest.mark.parametrize("cost_type", ["normal", "one"])
def test_hff_follows_the_documented_cheapest_supporters(name, cost_type):
    task = data_task(name)
    rt = RelaxedTask(task, cost_type)
    hff, hmax, hadd = HFF(task, cost_type), HMax(task, cost_type), HAdd(task, cost_type)
    exact = not has_free_operators(rt)
    states = sampled_states(task)
    for state in states:
        h = hff.evaluate(state)
        assert hff.evaluate_preferred(state) == h
        if exact:
            check_supporters(rt, state)
        elif h == DEAD_END:
            assert hadd.evaluate(state) == DEAD_END
        else:
            assert hmax.evaluate(state) <= h <= hadd.evaluate(state)
    if exact:
        assert len(states) > 5


@pytest.mark.parametrize("task", [pt.gripper(2), pt.blocks(3), pt.roads(), pt.briefcase(), pt.lights()]
                         + [pt.random_task(seed, costs=True, negative=seed % 2 == 0) for seed in range(30)],
                         ids=lambda t: t.name)
@pytest.mark.parametrize("fires_first", [False, True])
def test_hff_on_every_reachable_state_of_small_tasks(task, fires_first):
    rt = RelaxedTask(task)
    for state in pt.reachable_states(task):
        if has_free_operators(rt):
            assert HFF(task, fires_first=fires_first).evaluate(state) <= HAdd(task).evaluate(state)
        else:
            check_supporters(rt, state, fires_first)


@pytest.mark.parametrize("fires_first", [False, True])
def test_ties_go_to_the_operator_that_fires_first(fires_first):
    """Two operators reach the goal at cost 3: `early` needs a and b (cost 1 each), `late` needs c
    (cost 2). `early` fires first and supports the goal, though numbered higher, under either rule."""
    b = pt.Builder("ties")
    b.action("late", pre=["c"], add=["goal"], cost=1)             # fires at 2
    b.action("early", pre=["a", "b"], add=["goal"], cost=1)       # fires at 1, the same sum 3
    b.action("get-a", add=["a"], cost=1)
    b.action("get-b", add=["b"], cost=1)
    b.action("get-c", pre=["a"], add=["c"], cost=1)
    task = b.build([], ["goal"])
    hff = HFF(task, fires_first=fires_first)
    assert hff.evaluate_preferred(task.init) == 3
    assert [task.actions[a].label for a in hff.preferred] == ["(get-b)", "(get-a)"]
