"""The delete relaxation as integer arrays, shared by h_max, h_add, h_FF, LM-cut and the landmarks.

Each relaxed operator has a set of precondition facts, a set of add effects and a cost: one per
action (its unconditional effects), one per conditional effect (the action's precondition plus the
effect's condition), one per axiom (its body, cost 0). Deletes are dropped, so every real plan is a
relaxed plan: relaxed estimates that are admissible stay admissible and relaxed unreachability
proves a dead end.

Negative conditions are not ignored (ADL goals compiled into axioms would then hold at once):
a fact x used negatively anywhere gets a companion fact "not x" with id x + n_task_facts. It holds
in a state where x does not, actions that delete x add it, and for a derived x it is derived by
negated axioms, Fast Downward's way: "not x" <- one falsified literal of every axiom for x, the
products multiplied out. Where that would be too large, or x is recursive within its layer (where
the negation of a least fixpoint is not a relaxed fixpoint), "not x" is over-approximated as
always reachable, which keeps the relaxation sound.

Two artificial elements keep the hot loops free of special cases: fact TRUE (the last id: n_task_facts,
or 2 n_task_facts when "not x" facts exist) holds in
every state and is the precondition of operators that have none, and operator GOAL (the last one)
has the goal facts as precondition and no effect, so "the goal is reached" is "GOAL fired".
"""
from __future__ import annotations

from collections import defaultdict

from . import adapt_cost

INFINITY = 1 << 60   # an int, so comparisons in the hot loops stay int-with-int; a relaxed cost this
#                      high counts as unreachable (h_add doubling for 60 layers; no real task comes near)
MAX_NEGATED_TERMS = 64


class RelaxedTask:
    def __init__(self, task, cost_type: str = "normal", unconditional: bool = False):
        """`unconditional`: one operator per action adding all its conditional effects as if their
        conditions held (a coarser relaxation, still admissible: LM-cut needs one operator per action)."""
        n = len(task.facts)
        self.task = task
        self.cost_type = cost_type
        self.n_task_facts = n
        negated_axioms, needed = _negations(task)
        neg_mask = 0
        for x in needed:
            neg_mask |= 1 << x
        self.neg_mask = neg_mask
        # the "not x" ids exist only in tasks that need them, so STRIPS tasks keep short arrays
        self.true_fact = true_fact = 2 * n if needed else n
        self.n_facts = true_fact + 1
        pre, eff, cost, action = [], [], [], []

        def add_operator(precondition, adds, c, action_id):
            p = sorted(set(precondition)) or [true_fact]
            e = sorted(set(adds) - set(p))
            if e:
                pre.append(tuple(p))
                eff.append(tuple(e))
                cost.append(c)
                action.append(action_id)

        def negated(facts):
            return [f + n for f in facts]

        def lost(deleted, added):
            return [f + n for f in set(deleted) - set(added) if f in needed]

        for i, a in enumerate(task.actions):
            c = adapt_cost(a.cost, cost_type)
            if unconditional and a.conditional:
                adds = [*a.add, *(f for ce in a.conditional for f in ce.add)]
                deletes = [*a.delete, *(f for ce in a.conditional for f in ce.delete)]
                add_operator((*a.pre, *negated(a.pre_neg)), (*adds, *lost(deletes, a.add)), c, i)
                continue
            add_operator((*a.pre, *negated(a.pre_neg)), (*a.add, *lost(a.delete, a.add)), c, i)
            for ce in a.conditional:
                add_operator((*a.pre, *negated(a.pre_neg), *ce.condition, *negated(ce.condition_neg)),
                             (*ce.add, *lost(ce.delete, ce.add)), c, i)
        for ax in task.axioms:
            add_operator((*ax.body, *negated(ax.body_neg)), (ax.head,), 0, -1)
        for head, body in negated_axioms:
            add_operator(body, (head,), 0, -1)
        goal = tuple(sorted({*task.goal, *negated(task.goal_neg)}))
        pre.append(goal or (true_fact,))
        eff.append(())
        cost.append(0)
        action.append(-1)

        self.goal = goal
        self.goal_op = len(pre) - 1
        self.op_pre: tuple[tuple[int, ...], ...] = tuple(pre)
        self.op_eff: tuple[tuple[int, ...], ...] = tuple(eff)
        self.op_cost: tuple[int, ...] = tuple(cost)
        self.op_action: tuple[int, ...] = tuple(action)
        self.pre_count: tuple[int, ...] = tuple(len(p) for p in pre)
        fact_ops = [[] for _ in range(self.n_facts)]
        for op, p in enumerate(pre):
            for f in p:
                fact_ops[f].append(op)
        self.fact_ops: tuple[tuple[int, ...], ...] = tuple(tuple(ops) for ops in fact_ops)
        achievers = [[] for _ in range(self.n_facts)]
        for op, e in enumerate(eff):
            for f in e:
                achievers[f].append(op)
        self.achievers: tuple[tuple[int, ...], ...] = tuple(tuple(ops) for ops in achievers)

    @property
    def n_ops(self) -> int:
        return len(self.op_pre)

    def relaxed_state(self, state: int) -> int:
        """The state's facts plus "not x" for every negatively used x that does not hold in it."""
        return state | (self.neg_mask & ~state) << self.n_task_facts

    def on_states(self, of_relaxed):
        """`of_relaxed` (a function of a relaxed state) as a function of a task state: itself when
        no fact is used negatively, where a state is its own relaxed state."""
        if not self.neg_mask:
            return of_relaxed
        relaxed = self.relaxed_state
        return lambda state: of_relaxed(relaxed(state))

    def predicate(self, fact: int) -> str:
        n = self.n_task_facts
        if fact == self.true_fact:
            return "TRUE"
        return self.task.facts[fact][0] if fact < n else "not " + self.task.facts[fact - n][0]

    def fact_name(self, fact: int) -> str:
        n = self.n_task_facts
        if fact == self.true_fact:
            return "TRUE"
        return self.task.fact_name(fact) if fact < n else f"(not {self.task.fact_name(fact - n)})"


def _negations(task):
    """(negated axioms as (head, body) in relaxed ids, the set of task facts used negatively)."""
    n = len(task.facts)
    true_fact = 2 * n                       # the layout with "not x" facts, the only one that has these
    axioms_of = defaultdict(list)
    for ax in task.axioms:
        axioms_of[ax.head].append(ax)
    layer = {ax.head: ax.layer for ax in task.axioms}
    derived = set(task.derived)
    needed = set(task.goal_neg)
    for a in task.actions:
        needed.update(a.pre_neg)
        for ce in a.conditional:
            needed.update(ce.condition_neg)
    for ax in task.axioms:
        needed.update(ax.body_neg)
    negated_axioms = []
    todo = [x for x in needed if x in derived]
    done = set()
    while todo:
        d = todo.pop()
        if d in done:
            continue
        done.add(d)
        axioms = axioms_of.get(d, [])
        if any(not ax.body and not ax.body_neg for ax in axioms):
            continue                                    # d always holds: "not d" never does
        recursive = any(f in derived and layer.get(f) == layer[d] for ax in axioms for f in ax.body)
        terms = {()}
        for ax in axioms:
            if recursive:
                break
            literals = [f + n for f in ax.body] + list(ax.body_neg)
            terms = {tuple(sorted({*t, lit})) for t in terms for lit in literals}
            if len(terms) > MAX_NEGATED_TERMS:
                break
        else:
            for ax in axioms:
                for f in ax.body:
                    if f not in needed:
                        needed.add(f)
                        if f in derived:
                            todo.append(f)
            negated_axioms += [(d + n, t) for t in terms]
            continue
        negated_axioms.append((d + n, (true_fact,)))    # over-approximated: always reachable
    return negated_axioms, needed


_cache: dict[tuple[int, str, bool], RelaxedTask] = {}


def relaxed_task(task, cost_type: str = "normal", unconditional: bool = False) -> RelaxedTask:
    """One RelaxedTask per task and cost type, so h_FF and the landmarks of one search share it."""
    key = (id(task), cost_type, unconditional and task.has_conditional_effects)
    rt = _cache.get(key)
    if rt is None or rt.task is not task:
        if len(_cache) >= 8:
            _cache.clear()
        rt = _cache[key] = RelaxedTask(task, cost_type, key[2])
    return rt


# _BYTE_FACTS[i][b]: the facts that byte value b stands for at byte i of a bitset (256 tuples a row,
# each row the first one shifted), built as states that long turn up; reading a state byte by byte
# through them is faster than scanning its binary string for ones (docs/performance.md).
_FIRST_BYTE = tuple(tuple(j for j in range(8) if b >> j & 1) for b in range(256))
_BYTE_FACTS: list[tuple[tuple[int, ...], ...]] = []


def _grow_byte_facts(n_bytes: int) -> None:
    for i in range(len(_BYTE_FACTS), n_bytes):
        base = 8 * i
        _BYTE_FACTS.append(tuple([tuple([base + j for j in facts]) for facts in _FIRST_BYTE]))


def state_facts(state: int) -> list[int]:
    """The facts of a bitset in ascending order (also a valid heap of cost-0 keys)."""
    data = state.to_bytes((state.bit_length() + 7) >> 3, "little")
    if len(data) > len(_BYTE_FACTS):
        _grow_byte_facts(len(data))
    rows = _BYTE_FACTS
    out: list[int] = []
    for i, b in enumerate(data):
        if b:
            out += rows[i][b]
    return out
