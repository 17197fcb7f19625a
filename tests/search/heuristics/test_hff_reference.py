"""h_add and h_FF against plain reference computations, on states sampled from the tests/data domains.

The fast exploration (tampcli/search/heuristics/hadd.py) shares partial sums of preconditions, skips the
moves of a group once a cheaper fact of the group has made them, and stops at the last goal; the
references below do none of that: h_add is the least fixpoint of its equations, found by sweeping
over every operator until nothing changes, and the relaxed plan follows, from the goals back, the
operator of positive cost that reaches each fact at its h_add cost and fires first (its last
precondition, or partial sum standing in for some, settles cheapest), then the lowest number: the
rule the fast one documents. Where free operators (axioms, actions of cost 0) reach a fact, the
first one found may stay, so there the values are compared only through the bounds every h_FF obeys.
"""
from __future__ import annotations

import functools
import random
from pathlib import Path

import pytest

import planning_tasks as pt
from tampcli.search.heuristics import DEAD_END
from tampcli.search.heuristics.hadd import HAdd, additive_exploration
from tampcli.search.heuristics.hff import HFF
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


def reference_hadd(rt: RelaxedTask, state: int) -> list[int]:
    relaxed = rt.relaxed_state(state)
    cost = [0 if relaxed >> f & 1 else INFINITY for f in range(rt.n_facts)]
    cost[rt.true_fact] = 0
    changed = True
    while changed:
        changed = False
        for op in range(rt.n_ops):
            if op == rt.goal_op:
                continue
            v = rt.op_cost[op] + sum(cost[p] for p in rt.op_pre[op])
            if v >= INFINITY:
                continue
            for e in rt.op_eff[op]:
                if v < cost[e]:
                    cost[e] = v
                    changed = True
    return cost


def reference_hff(rt: RelaxedTask, state: int, stand_ins=None):
    """(h_FF, preferred actions) by the documented rule; DEAD_END when a goal is unreachable.
    `stand_ins`: the exploration's operators' preconditions with partial sums (explore.stand_ins),
    for when an operator fires; without them, when its dearest precondition settles."""
    cost = reference_hadd(rt, state)
    if any(cost[g] >= INFINITY for g in rt.goal):
        return DEAD_END, set()
    relaxed = rt.relaxed_state(state) | 1 << rt.true_fact
    forms, parts = stand_ins if stand_ins is not None else (rt.op_pre, ())

    def settles(x):                         # a partial sum settles at the sum of its parts
        if x < rt.n_facts:
            return cost[x]
        p, q = parts[x - rt.n_facts]
        return settles(p) + settles(q)

    def supporter(f):
        cheapest = [(max(settles(x) for x in forms[op]), op) for op in rt.achievers[f]
                    if rt.op_cost[op] > 0 and rt.op_cost[op] + sum(cost[p] for p in rt.op_pre[op]) == cost[f]]
        assert cheapest, "a fact of positive cost without an operator of positive cost reaching it"
        return min(cheapest)[1]

    plan, seen, stack = set(), set(), list(rt.goal)
    while stack:
        f = stack.pop()
        if f in seen or relaxed >> f & 1:
            continue
        seen.add(f)
        op = supporter(f)
        plan.add(op)
        stack.extend(rt.op_pre[op])
    actions = {rt.op_action[op]: rt.op_cost[op] for op in plan}
    preferred = {rt.op_action[op] for op in plan if rt.op_action[op] >= 0
                 and all(relaxed >> p & 1 for p in rt.op_pre[op])}
    return sum(actions.values()), preferred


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
        cost = reference_hadd(rt, state)
        expected = DEAD_END if any(cost[g] >= INFINITY for g in rt.goal) else sum(cost[g] for g in rt.goal)
        assert hadd.evaluate(state) == expected, task.state_facts(state)


@pytest.mark.parametrize("name", DOMAINS)
@pytest.mark.parametrize("cost_type", ["normal", "one"])
def test_hff_follows_the_documented_cheapest_supporters(name, cost_type):
    task = data_task(name)
    rt = RelaxedTask(task, cost_type)
    hff, hmax, hadd = HFF(task, cost_type), HMax(task, cost_type), HAdd(task, cost_type)
    exact = not has_free_operators(rt)
    stand_ins = additive_exploration(rt).stand_ins
    states = sampled_states(task)
    for state in states:
        h = hff.evaluate(state)
        assert hff.evaluate_preferred(state) == h
        if exact:
            expected, preferred = reference_hff(rt, state, stand_ins)
            assert h == expected, task.state_facts(state)
            assert set(hff.preferred) == preferred
        elif h == DEAD_END:
            assert hadd.evaluate(state) == DEAD_END
        else:
            assert hmax.evaluate(state) <= h <= hadd.evaluate(state)
    if exact:
        assert len(states) > 5


@pytest.mark.parametrize("task", [pt.gripper(2), pt.blocks(3), pt.roads(), pt.briefcase(), pt.lights()]
                         + [pt.random_task(seed, costs=True, negative=seed % 2 == 0) for seed in range(30)],
                         ids=lambda t: t.name)
def test_hff_on_every_reachable_state_of_small_tasks(task):
    rt = RelaxedTask(task)
    hff = HFF(task)
    stand_ins = additive_exploration(rt).stand_ins
    for state in pt.reachable_states(task):
        if has_free_operators(rt):
            assert hff.evaluate(state) <= HAdd(task).evaluate(state)
            continue
        expected, preferred = reference_hff(rt, state, stand_ins)
        assert hff.evaluate_preferred(state) == expected
        assert set(hff.preferred) == preferred


def test_moves_are_skipped_only_when_nothing_can_get_cheaper():
    """x -> y for every pair of places makes a group of moves. Two places hold at once, so two
    facts of the group settle at cost 0 and both must look: the move from b, numbered first,
    ties with the one from a and wins; a later place of the group settles dearer and is skipped."""
    b = pt.Builder("moves")
    for x in "bac":
        for y in "abc":
            if x != y:
                b.action(f"drive {x} {y}", pre=[f"at {x}"], add=[f"at {y}"], delete=[f"at {x}"])
    b.action("load c", pre=["at c"], add=["loaded"])
    task = b.build(["at a", "at b"], ["loaded"])
    hff = HFF(task)
    assert hff.evaluate_preferred(task.init) == 2
    assert [task.actions[a].label for a in hff.preferred] == ["(drive b c)"]
    rt = RelaxedTask(task)
    for state in pt.reachable_states(task):
        assert hff.evaluate_preferred(state) == reference_hff(rt, state)[0]
        assert set(hff.preferred) == reference_hff(rt, state)[1]
