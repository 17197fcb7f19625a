"""Small grounded tasks built by hand, and brute-force references to check planners against.

Facts are named strings; `build` numbers them. The references (optimal cost by Dijkstra over the
whole reachable state space, replay of a plan) use Task.successor / Task.is_goal, the reference
semantics, never the search code under test.
"""
from __future__ import annotations

import heapq
import itertools
import random

from tampcli.ground.task import ConditionalEffect, GroundAction, GroundAxiom, Task


class Builder:
    def __init__(self, name: str):
        self.name = name
        self.ids: dict[str, int] = {}
        self.actions: list[GroundAction] = []
        self.axioms: list[GroundAxiom] = []

    def fact(self, name: str) -> int:
        if name not in self.ids:
            self.ids[name] = len(self.ids)
        return self.ids[name]

    def facts(self, names) -> tuple[int, ...]:
        return tuple(self.fact(n) for n in names)

    def action(self, name, pre=(), add=(), delete=(), pre_neg=(), cost=1, when=()):
        """`when`: (condition, add, delete) or (condition, condition_neg, add, delete) tuples."""
        conditional = []
        for w in when:
            cond, neg, cadd, cdel = w if len(w) == 4 else (w[0], (), w[1], w[2])
            conditional.append(ConditionalEffect(self.facts(cond), self.facts(neg), self.facts(cadd),
                                                 self.facts(cdel)))
        head, *args = name.split()
        self.actions.append(GroundAction(head, tuple(args), self.facts(pre), self.facts(pre_neg), self.facts(add),
                                         self.facts(delete), tuple(conditional), cost))

    def axiom(self, head, body=(), body_neg=(), layer=0):
        self.axioms.append(GroundAxiom(self.fact(head), self.facts(body), self.facts(body_neg), layer))

    def build(self, init, goal, goal_neg=(), uses_costs=None) -> Task:
        init_ids, goal_ids, goal_neg_ids = self.facts(init), self.facts(goal), self.facts(goal_neg)
        facts = tuple((n.split()[0], tuple(n.split()[1:])) for n in sorted(self.ids, key=self.ids.get))
        axioms = tuple(sorted(self.axioms, key=lambda a: a.layer))
        derived = tuple(sorted({a.head for a in axioms}))
        if uses_costs is None:
            uses_costs = any(a.cost != 1 for a in self.actions)
        task = Task(self.name, facts, 0, goal_ids, goal_neg_ids, tuple(self.actions), axioms, derived, uses_costs)
        init_state = 0
        for f in init_ids:
            init_state |= 1 << f
        return Task(self.name, facts, task.close(init_state), goal_ids, goal_neg_ids, tuple(self.actions),
                    axioms, derived, uses_costs)


# --------------------------------------------------------------------------- the tasks

def gripper(balls: int = 3) -> Task:
    b = Builder(f"gripper-{balls}")
    rooms, grippers = ("a", "b"), ("left", "right")
    for x, y in itertools.permutations(rooms, 2):
        b.action(f"move {x} {y}", [f"at-robby {x}"], [f"at-robby {y}"], [f"at-robby {x}"])
    for i in range(balls):
        for r in rooms:
            for g in grippers:
                b.action(f"pick ball{i} {r} {g}", [f"at ball{i} {r}", f"at-robby {r}", f"free {g}"],
                         [f"carry ball{i} {g}"], [f"at ball{i} {r}", f"free {g}"])
                b.action(f"drop ball{i} {r} {g}", [f"carry ball{i} {g}", f"at-robby {r}"],
                         [f"at ball{i} {r}", f"free {g}"], [f"carry ball{i} {g}"])
    init = ["at-robby a", "free left", "free right"] + [f"at ball{i} a" for i in range(balls)]
    return b.build(init, [f"at ball{i} b" for i in range(balls)])


def blocks(n: int = 4) -> Task:
    """Reverse a tower of n blocks."""
    b = Builder(f"blocks-{n}")
    names = [f"b{i}" for i in range(n)]
    for x in names:
        b.action(f"pick-up {x}", [f"clear {x}", f"ontable {x}", "handempty"], [f"holding {x}"],
                 [f"clear {x}", f"ontable {x}", "handempty"])
        b.action(f"put-down {x}", [f"holding {x}"], [f"clear {x}", f"ontable {x}", "handempty"], [f"holding {x}"])
        for y in names:
            if x != y:
                b.action(f"stack {x} {y}", [f"holding {x}", f"clear {y}"], [f"on {x} {y}", f"clear {x}", "handempty"],
                         [f"holding {x}", f"clear {y}"])
                b.action(f"unstack {x} {y}", [f"on {x} {y}", f"clear {x}", "handempty"],
                         [f"holding {x}", f"clear {y}"], [f"on {x} {y}", f"clear {x}", "handempty"])
    init = ["handempty", f"ontable {names[0]}", f"clear {names[-1]}"] + [
        f"on {names[i + 1]} {names[i]}" for i in range(n - 1)]
    goal = [f"on {names[i]} {names[i + 1]}" for i in range(n - 1)]
    return b.build(init, goal)


def roads() -> Task:
    """Action costs: the direct road costs 10, the detour through b and c costs 3 + 3 + 2."""
    b = Builder("roads")
    for x, y, c in (("a", "d", 10), ("a", "b", 3), ("b", "c", 3), ("c", "d", 2), ("b", "d", 9), ("a", "c", 7)):
        b.action(f"drive {x} {y}", [f"at {x}"], [f"at {y}"], [f"at {x}"], cost=c)
        b.action(f"drive {y} {x}", [f"at {y}"], [f"at {x}"], [f"at {y}"], cost=c)
    b.action("buy-ticket d", ["at d"], ["ticket"], cost=0)
    return b.build(["at a"], ["at d", "ticket"], uses_costs=True)


def briefcase() -> Task:
    """Conditional effects: moving the briefcase moves what is inside it."""
    b = Builder("briefcase")
    places, objects = ("home", "office", "shop"), ("paper", "key")
    for x, y in itertools.permutations(places, 2):
        b.action(f"move {x} {y}", [f"bc-at {x}"], [f"bc-at {y}"], [f"bc-at {x}"],
                 when=[((f"in {o}",), (f"at {o} {y}",), (f"at {o} {x}",)) for o in objects])
    for o in objects:
        for p in places:
            b.action(f"put-in {o} {p}", [f"at {o} {p}", f"bc-at {p}"], [f"in {o}"], pre_neg=[f"in {o}"])
            b.action(f"take-out {o} {p}", [f"in {o}", f"bc-at {p}"], [], [f"in {o}"])
    return b.build(["bc-at home", "at paper home", "at key shop"], ["at paper office", "at key office", "bc-at home"],
                   goal_neg=["in paper", "in key"])


def lights() -> Task:
    """Axioms in two layers: the room is lit when some lamp is on and powered; the goal is derived
    `ready`, which needs `lit` and no `alarm` (a negative body on a lower layer)."""
    b = Builder("lights")
    for lamp in ("l1", "l2"):
        b.action(f"switch-on {lamp}", [], [f"on {lamp}"], [], pre_neg=[f"on {lamp}"])
        b.action(f"switch-off {lamp}", [f"on {lamp}"], [], [f"on {lamp}"])
        b.axiom("lit", [f"on {lamp}", f"powered {lamp}"], layer=0)
    b.action("plug l2", ["cable"], ["powered l2"], ["cable"])
    b.action("fetch-cable", [], ["cable"], pre_neg=["cable", "powered l2"])
    b.action("trip", ["on l1", "on l2"], ["alarm"])
    b.action("reset", ["alarm"], [], ["alarm"], cost=1)
    b.axiom("ready", ["lit"], ["alarm"], layer=1)
    return b.build(["powered l1"], ["ready"], goal_neg=["on l1"])


def one_token() -> Task:
    """Unsolvable, though its delete relaxation is solvable: two jobs, one token, each job uses it up."""
    b = Builder("one-token")
    for job in ("j1", "j2"):
        b.action(f"do {job}", ["token"], [f"done {job}"], ["token"])
    b.action("idle", ["token"], ["token"])
    return b.build(["token"], ["done j1", "done j2"])


def no_achiever() -> Task:
    """Unsolvable in the relaxation already: nothing adds the goal."""
    b = Builder("no-achiever")
    b.fact("treasure")
    b.action("walk", ["here"], ["there"], ["here"])
    b.action("walk-back", ["there"], ["here"], ["there"])
    return b.build(["here"], ["treasure"])


def trivial() -> Task:
    """The goal holds initially: the empty plan."""
    b = Builder("trivial")
    b.action("noop", ["p"], ["q"])
    return b.build(["p"], ["p"])


def random_task(seed: int, n_facts: int = 7, n_actions: int = 12, costs: bool = False, negative: bool = False,
                conditional: bool = False) -> Task:
    rng = random.Random(seed)
    b = Builder(f"random-{seed}")
    names = [f"f{i}" for i in range(n_facts)]
    for name in names:
        b.fact(name)
    for i in range(n_actions):
        pre = rng.sample(names, rng.randint(0, 3))
        rest = [n for n in names if n not in pre]
        add = rng.sample(rest, min(len(rest), rng.randint(1, 2)))
        delete = rng.sample(pre, min(len(pre), rng.randint(0, 2)))
        pre_neg = rng.sample([n for n in rest if n not in add], 1) if negative and rng.random() < 0.3 else []
        when = []
        if conditional and rng.random() < 0.4:
            when = [((rng.choice(names),), (rng.choice(names),), ())]
        b.action(f"a{i}", pre, add, delete, pre_neg=pre_neg, cost=rng.randint(0, 4) if costs else 1, when=when)
    init = rng.sample(names, rng.randint(1, 3))
    goal = rng.sample(names, rng.randint(1, 3))
    return b.build(init, goal, uses_costs=costs)


# --------------------------------------------------------------------------- references

def replay(task: Task, plan) -> int:
    """The cost of `plan` (action ids), asserting every step applies and the goal holds at the end."""
    state, cost = task.init, 0
    for step, a in enumerate(plan):
        action = task.actions[a]
        assert action.applicable(state), f"step {step + 1}: {action.label} does not apply"
        state = task.successor(state, action)
        cost += action.cost
    assert task.is_goal(state), "the plan does not reach the goal"
    return cost


def reachable_states(task: Task) -> list[int]:
    seen, stack = {task.init}, [task.init]
    while stack:
        s = stack.pop()
        for a in task.actions:
            if a.applicable(s):
                t = task.successor(s, a)
                if t not in seen:
                    seen.add(t)
                    stack.append(t)
    return sorted(seen)


def optimal_costs(task: Task, cost=lambda a: a.cost) -> dict[int, float]:
    """h* of every reachable state: Dijkstra backwards from the goal states over the reachable graph."""
    states = reachable_states(task)
    predecessors: dict[int, list[tuple[int, int]]] = {s: [] for s in states}
    for s in states:
        for a in task.actions:
            if a.applicable(s):
                predecessors[task.successor(s, a)].append((s, cost(a)))
    dist = {s: float("inf") for s in states}
    heap = []
    for s in states:
        if task.is_goal(s):
            dist[s] = 0
            heap.append((0, s))
    heapq.heapify(heap)
    while heap:
        d, s = heapq.heappop(heap)
        if d > dist[s]:
            continue
        for p, c in predecessors[s]:
            if d + c < dist[p]:
                dist[p] = d + c
                heapq.heappush(heap, (d + c, p))
    return dist


def shortest_length(task: Task) -> float:
    return optimal_costs(task, cost=lambda a: 1)[task.init]
