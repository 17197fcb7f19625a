"""Heuristics for HTN progression search.

* `tdg`: the fewest actions each task of the network decomposes into, read off the task
  decomposition graph once (Bercher et al. 2017), plus the facts the rest of the plan must add
  (`NeededFacts`): blind to the state but for those, O(1) per node.
* `rc-ff` / `rc-add`: the relaxed composition heuristic (Höller et al., ICAPS 2018): the HTN
  problem as a classical one in which a fact `reached(t)` stands for "task t can be done":
  every action also adds `reached` of its primitive task, every method is an action of cost 0
  from its precondition and its subtasks' `reached` facts to its task's. The goal is `reached`
  of every task and the problem's goal; a node's state sets `reached` of every task that is not
  in its network, so what remains to be shown reachable is exactly the network. h_FF / h_add of
  tampcli.search.heuristics then estimate the actions still needed, from the current state. A task
  that cannot be reached in this relaxation cannot be done at all: the node is a dead end.
"""
from __future__ import annotations

from typing import NamedTuple

from ..ground.task import Task, facts_of
from .mutexes import may_add
from .read_facts import common_precondition, needed_facts, up_the_hierarchy
from .task import HtnTask

HEURISTICS = ("rc-ff", "rc-add", "tdg")
_INFINITY = float("inf")


class NeededFacts:
    """`needed(state)`: facts that some later action must add: the goal facts the state lacks and,
    backwards, what every action that adds such a fact needs and the state lacks (read_facts.py:
    whichever achiever adds it, that fact must hold first; where one adds it only conditionally,
    the chain stops). `producible[task]`: every fact some
    decomposition of the task may add. A network none of whose tasks can add a needed fact is a
    dead end: the cheap half of the relaxed composition's test, for the TDG estimate and for
    htn-dfs-linear (dfs.py)."""

    def __init__(self, htn: HtnTask):
        cl = htn.classical
        P = htn.n_primitive
        adds = [may_add(a) for a in cl.actions]
        producible = [0] * (P + len(htn.compound))
        for t, variants in enumerate(htn.primitive_actions):
            for i in variants:
                producible[t] |= adds[i]
        producible = up_the_hierarchy(htn, producible)
        self.producible = producible
        achievers: dict[int, list] = {}
        for a, add in zip(cl.actions, adds):
            for f in facts_of(add):
                achievers.setdefault(1 << f, []).append(a)
        # fact bit -> what every achiever's precondition has (0 where one adds it only conditionally)
        self.before = {f: common_precondition(acts, f) for f, acts in achievers.items()}
        self.goal = cl.goal_mask
        self.cache: dict[int, int] = {}

    def needed(self, state: int) -> int:
        return needed_facts(self.goal, state, self.before, self.cache)


def tdg_costs(htn: HtnTask) -> tuple[list[float], list[float]]:
    """(per task, per method) the fewest actions it decomposes into (inf if it cannot be)."""
    P = htn.n_primitive
    n = P + len(htn.compound)
    task_cost = [1.0 if htn.primitive_actions[t] else _INFINITY for t in range(P)] + [_INFINITY] * (n - P)
    usable = [k for ks in htn.methods_of for k in ks]
    method_cost = [_INFINITY] * len(htn.methods)
    changed = True
    while changed:  # Bellman-Ford style; the graph is small next to the search
        changed = False
        for k in usable:
            m = htn.methods[k]
            c = sum(task_cost[s] for s in m.subtasks)
            if c < method_cost[k]:
                method_cost[k] = c
            if c < task_cost[m.task]:
                task_cost[m.task] = c
                changed = True
    return task_cost, method_cost


class _RelaxedAction(NamedTuple):
    """What the delete relaxation (search/heuristics/relaxed.py) reads of an action. A GroundAction
    would also compute its bitsets, which nothing reads here and which are long ints (the facts
    number the tasks too): on a large hierarchy, most of the setup."""
    name: str
    args: tuple
    pre: tuple
    pre_neg: tuple
    add: tuple
    delete: tuple
    conditional: tuple
    cost: int


class RelaxedComposition:
    """`evaluate(state, network_mask)`: the network mask has bit `task` set for each task in it."""

    def __init__(self, htn: HtnTask, kind: str = "rc-ff"):
        from ..search.heuristics.hadd import HAdd
        from ..search.heuristics.hff import HFF

        cl = htn.classical
        n = len(cl.facts)
        P = htn.n_primitive
        n_tasks = P + len(htn.compound)
        facts = cl.facts + tuple(("@reached", (htn.task_label(t),)) for t in range(n_tasks))
        actions = []
        for p, variants in enumerate(htn.primitive_actions):
            for i in variants:
                a = cl.actions[i]
                actions.append(_RelaxedAction(a.name, a.args, a.pre, (), a.add + (n + p,), (), a.conditional, 1))
        for ks in htn.methods_of:
            for k in ks:
                m = htn.methods[k]
                pre = m.pre + tuple(sorted({n + s for s in m.subtasks}))
                actions.append(_RelaxedAction("@method", (m.name,), pre, (), (n + m.task,), (), (), 0))
        goal = tuple(cl.goal) + tuple(range(n, n + n_tasks))
        relaxed = Task(cl.name, facts, 0, goal, (), tuple(actions), cl.axioms, cl.derived, True)
        # h_FF's supporters by the rule that fires first: on relaxed compositions it guides htn-gbfs
        # better than Fast Downward's order, which classical search takes (docs/performance.md)
        heuristic = HFF(relaxed, cost_type="normal", fires_first=True) if kind == "rc-ff" else HAdd(relaxed, "normal")
        every_task = ((1 << n_tasks) - 1) << n
        inner = heuristic.evaluate

        def evaluate(state: int, network_mask: int):
            return inner(state | (every_task & ~(network_mask << n)))

        self.evaluate = evaluate

