"""Instantiation: the bindings found by relaxed reachability -> ground actions and axioms.

Every fluent or derived atom in the relaxed model gets a provisional fact id; a binding
of `@action-i` becomes a raw action whose static conditions are decided and dropped,
whose negative conditions on unreachable atoms are dropped (they always hold), whose
cost is evaluated (an undefined function value makes the instance inapplicable, as in
Fast Downward), and whose effects are instantiated for every reachable binding of their
own parameters. `build.py` then folds constant facts and numbers the rest compactly.

The loop over bindings of each schema is generated Python (see codegen.py): one function
per schema with every lookup precomputed, which is what makes instantiation fast.
"""
from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field

from ..lang import model as m
from .codegen import Source, execute, tuple_expr
from .normalize import EQUALITY, FALSE, ActionSchema, AxiomSchema, Literal, NormalTask
from .reachability import action_predicate, axiom_predicate, effect_predicate

ONCE = (None,)


@dataclass
class RawTask:
    """Ground actions and axioms over provisional fact ids (`facts[i]` = (predicate, args)).

    An action is (schema index, args, pre, pre_neg, add, delete, conditional, cost) with
    conditional effects as (condition, condition_neg, fact, is_add); an axiom is
    (head, body, body_neg, axiom schema index)."""
    facts: list[tuple[str, tuple[str, ...]]]
    derived: set[int]
    init: list[int]
    actions: list[tuple]
    axioms: list[tuple]
    goal: list[int] = field(default_factory=list)
    goal_neg: list[int] = field(default_factory=list)
    goal_false: bool = False     # some goal literal can never hold


class _Generator:
    def __init__(self, task: NormalTask, fact_preds: list[str]):
        self.task = task
        self.fact_slot = {p: f"F{i}" for i, p in enumerate(fact_preds)}
        self.static_slot: dict[str, str] = {}
        self.group_slot: dict[str, str] = {}
        self.src = Source()
        self.n_costs = 0

    def static(self, pred: str) -> str:
        slot = self.static_slot.get(pred)
        if slot is None:
            slot = self.static_slot[pred] = f"S{len(self.static_slot)}"
        return slot

    def group(self, pred: str) -> str:
        slot = self.group_slot.get(pred)
        if slot is None:
            slot = self.group_slot[pred] = f"E{len(self.group_slot)}"
        return slot

    # ------------------------------------------------------------------ pieces
    @staticmethod
    def term(names: dict, t: str) -> str:
        return names[t] if t.startswith("?") else repr(t)

    def key(self, names: dict, lit: Literal) -> str:
        return tuple_expr([self.term(names, a) for a in lit.args]) if lit.args else "()"

    def unpack(self, depth: int, names: dict, params: tuple[str, ...], source: str, loop: bool):
        for p in params:
            names[p] = f"v{len(names)}"
        target = ", ".join(names[p] for p in params)
        if loop:
            self.src.add(depth, f"for {target if params else '_'} in {source}:")
        elif params:
            self.src.add(depth, f"{target}{',' if len(params) == 1 else ''} = {source}")

    def conditions(self, depth: int, names: dict, literals, joined: bool, fail: str, prefix: str):
        """Code that fails on a static or impossible condition; returns (positive id expressions,
        name of the list of negative ids or None)."""
        src = self.src
        positive = []
        negative = None
        is_static = self.task.is_static
        for n, lit in enumerate(literals):
            key = self.key(names, lit)
            if lit.predicate == EQUALITY:
                if not joined:
                    a, b = (self.term(names, t) for t in lit.args)
                    src.add(depth, f"if {a} {'==' if lit.negated else '!='} {b}: {fail}")
            elif is_static(lit.predicate):
                if lit.negated:
                    src.add(depth, f"if {key} in {self.static(lit.predicate)}: {fail}")
                elif not joined:
                    src.add(depth, f"if {key} not in {self.static(lit.predicate)}: {fail}")
            elif lit.predicate not in self.fact_slot:
                if not lit.negated:   # a predicate without any reachable atom
                    src.add(depth, fail)
            elif lit.negated:
                if negative is None:
                    negative = f"{prefix}n"
                    src.add(depth, f"{negative} = []")
                src.add(depth, f"f = {self.fact_slot[lit.predicate]}.get({key})")
                src.add(depth, f"if f is not None: {negative}.append(f)")
            elif joined:
                positive.append(f"{self.fact_slot[lit.predicate]}[{key}]")
            else:
                var = f"{prefix}p{n}"
                src.add(depth, f"{var} = {self.fact_slot[lit.predicate]}.get({key})")
                src.add(depth, f"if {var} is None: {fail}")
                positive.append(var)
        return positive, negative

    def effect(self, depth: int, names: dict, effect, joined: bool, fail: str, j: int):
        src = self.src
        positive, negative = self.conditions(depth, names, effect.condition, joined, fail, f"e{j}")
        lit = effect.literal
        key = self.key(names, lit)
        slot = self.fact_slot.get(lit.predicate)
        if slot is None:   # no atom of the predicate is reachable: a delete does nothing, an add never fires
            return
        if lit.negated:
            src.add(depth, f"x = {slot}.get({key})")
            if not (positive or negative or effect.condition or effect.params):
                src.add(depth, "if x is not None: dl.append(x)")
                return
            src.add(depth, f"if x is None: {fail}")
            fact, target, flag = "x", "dl", "False"
        else:
            fact, target, flag = f"{slot}[{key}]", "ad", "True"
        neg = f"tuple({negative})" if negative else "()"
        conditional = f"ce.append(({tuple_expr(positive) if positive else '()'}, {neg}, {fact}, {flag}))"
        if positive:
            src.add(depth, conditional)
        elif negative:
            src.add(depth, f"if {negative}: {conditional}")
            src.add(depth, f"else: {target}.append({fact})")
        else:
            src.add(depth, f"{target}.append({fact})")

    def cost(self, depth: int, names: dict, expr) -> str:
        """Code computing a cost into local variables; returns the expression."""
        if isinstance(expr, m.Number):
            return repr(expr.value)
        if isinstance(expr, m.FunctionTerm):
            self.n_costs += 1
            var = f"c{self.n_costs}"
            key = tuple_expr([self.term(names, a) for a in expr.args]) if expr.args else "()"
            self.src.add(depth, f"{var} = N.get(({expr.name!r}, {key}))")
            self.src.add(depth, f"if {var} is None: continue")
            return var
        operands = [self.cost(depth, names, e) for e in expr.operands]
        if len(operands) == 1:
            return f"(-{operands[0]})"
        return "(" + f" {expr.op} ".join(operands) + ")"

    # ------------------------------------------------------------------ schemas
    def action(self, i: int, action: ActionSchema):
        src = self.src
        names: dict[str, str] = {}
        src.add(1, f"def A{i}(out):")
        src.add(2, f"for b in {self.group(action_predicate(i))}:")
        self.unpack(3, names, action.params, "b", loop=False)
        positive, negative = self.conditions(3, names, action.precondition, True, "continue", "")
        if self.task.uses_costs:
            cost = self.cost(3, names, action.cost) if action.cost is not None else "0"
        else:
            cost = "1"
        src.add(3, "ad = []; dl = []; ce = []")
        for j, effect in enumerate(action.effects):
            if effect.params:
                inner = dict(names)
                self.unpack(3, inner, effect.params, f"{self.group(effect_predicate(i, j))}.get(b, ())", loop=True)
                self.effect(4, inner, effect, True, "continue", j)
            elif effect.condition:
                src.add(3, "for _ in ONCE:")
                self.effect(4, names, effect, False, "break", j)
            else:
                self.effect(3, names, effect, False, "continue", j)
        args = tuple_expr([self.term(names, a) for a in action.args]) if action.args else "()"
        pre = tuple_expr(positive) if positive else "()"
        src.add(3, f"out(({i}, {args}, {pre}, {negative or '()'}, ad, dl, ce, {cost}))")

    def axiom(self, k: int, axiom: AxiomSchema):
        src = self.src
        names: dict[str, str] = {}
        src.add(1, f"def X{k}(out):")
        if axiom.predicate not in self.fact_slot:   # no instance is reachable
            src.add(2, "pass")
            return
        src.add(2, f"for b in {self.group(axiom_predicate(k))}:")
        self.unpack(3, names, axiom.params, "b", loop=False)
        positive, negative = self.conditions(3, names, axiom.body, True, "continue", "")
        head = self.key(names, Literal(axiom.predicate, axiom.args))
        src.add(3, f"out(({self.fact_slot[axiom.predicate]}[{head}], {tuple_expr(positive) if positive else '()'}, "
                   f"{negative or '()'}, {k}))")


def instantiate(task: NormalTask, model: dict[str, dict[tuple, None]]) -> RawTask:
    fact_preds = [p for p in dict.fromkeys([*task.predicate_order, *model])
                  if (p in task.fluents or p in task.derived) and model.get(p)]
    facts: list[tuple[str, tuple]] = []
    ids: dict[str, dict[tuple, int]] = {}
    derived: set[int] = set()
    for pred in fact_preds:
        table = ids[pred] = {}
        start = len(facts)
        for args in model[pred]:
            table[args] = len(facts)
            facts.append((pred, args))
        if pred in task.derived:
            derived.update(range(start, len(facts)))

    gen = _Generator(task, fact_preds)
    for i, action in enumerate(task.actions):
        gen.action(i, action)
    for k, axiom in enumerate(task.axioms):
        gen.axiom(k, axiom)
    gen.src.add(1, "RESULT = [" + ", ".join(f"A{i}" for i in range(len(task.actions))) + "], ["
                + ", ".join(f"X{k}" for k in range(len(task.axioms))) + "]")
    source = "\n".join(line[4:] for line in gen.src.lines) + "\n"   # generated one level deep

    namespace = {"N": task.numeric_init, "ONCE": ONCE}
    namespace.update((gen.fact_slot[p], ids[p]) for p in fact_preds)
    namespace.update((slot, set(task.static_facts.get(p, ()))) for p, slot in gen.static_slot.items())
    for pred, slot in gen.group_slot.items():
        if pred.startswith("@effect-"):
            _, i, j = pred.split("-")
            action = task.actions[int(i)]
            width = len(action.params)
            single = len(action.effects[int(j)].params) == 1
            grouped: dict = defaultdict(list)
            for t in model.get(pred, ()):
                grouped[t[:width]].append(t[width] if single else t[width:])
            namespace[slot] = grouped
        else:
            namespace[slot] = model.get(pred, {})
    action_fns, axiom_fns = execute(source, "<instantiate>", namespace)
    actions: list[tuple] = []
    for fn in action_fns:
        fn(actions.append)
    axioms: list[tuple] = []
    for fn in axiom_fns:
        fn(axioms.append)

    raw = RawTask(facts, derived, [ids[p][args] for p, rows in task.init.items() for args in rows], actions, axioms)
    for lit in task.goal:
        fact = ids.get(lit.predicate, {}).get(lit.args)
        if fact is None:
            if not lit.negated or lit.predicate == FALSE:
                raw.goal_false = True
        else:
            (raw.goal_neg if lit.negated else raw.goal).append(fact)
    return raw
