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
from .codegen import Function, define, tuple_expr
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
        self.functions: list[Function] = []
        self.fn = Function("")     # the function being generated
        self.n_costs = 0

    def start(self, name: str):
        """A new function `name(out, i)`: i is the schema's index, a parameter so that schemas
        instantiated alike share their code (see codegen)."""
        self.fn = Function(name, "out, i")
        self.functions.append(self.fn)
        self.n_costs = 0

    def fact(self, pred: str) -> str:
        return self.fn.use(self.fact_slot[pred])

    def static(self, pred: str) -> str:
        slot = self.static_slot.get(pred)
        if slot is None:
            slot = self.static_slot[pred] = f"S{len(self.static_slot)}"
        return self.fn.use(slot)

    def group(self, pred: str) -> str:
        slot = self.group_slot.get(pred)
        if slot is None:
            slot = self.group_slot[pred] = f"E{len(self.group_slot)}"
        return self.fn.use(slot)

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
            self.fn.add(depth, f"for {target if params else '_'} in {source}:")
        elif params:
            self.fn.add(depth, f"{target}{',' if len(params) == 1 else ''} = {source}")

    def conditions(self, depth: int, names: dict, literals, joined: bool, fail: str, prefix: str):
        """Code that fails on a static or impossible condition; returns (positive id expressions,
        name of the list of negative ids or None)."""
        src = self.fn
        positive = []
        negative = []    # lookups of the negated atoms: None where an atom is unreachable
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
                negative.append(f"{self.fact(lit.predicate)}.get({key})")
            elif joined:
                positive.append(f"{self.fact(lit.predicate)}[{key}]")
            else:
                var = f"{prefix}p{n}"
                src.add(depth, f"{var} = {self.fact(lit.predicate)}.get({key})")
                src.add(depth, f"if {var} is None: {fail}")
                positive.append(var)
        if not negative:
            return positive, None
        src.add(depth, f"{prefix}n = known({', '.join(negative)})")
        return positive, f"{prefix}n"

    def effect(self, depth: int, names: dict, effect, joined: bool, fail: str, j: int):
        src = self.fn
        positive, negative = self.conditions(depth, names, effect.condition, joined, fail, f"e{j}")
        lit = effect.literal
        key = self.key(names, lit)
        if lit.predicate not in self.fact_slot:   # no atom of it is reachable: a delete does nothing, an add never fires
            return
        slot = self.fact(lit.predicate)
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
            self.fn.add(depth, f"{var} = N.get(({expr.name!r}, {key}))")
            self.fn.add(depth, f"if {var} is None: continue")
            return var
        operands = [self.cost(depth, names, e) for e in expr.operands]
        if len(operands) == 1:
            return f"(-{operands[0]})"
        return "(" + f" {expr.op} ".join(operands) + ")"

    # ------------------------------------------------------------------ schemas
    def action(self, i: int, action: ActionSchema):
        self.start(f"A{i}")
        src = self.fn
        names: dict[str, str] = {}
        src.add(1, f"for b in {self.group(action_predicate(i))}:")
        self.unpack(2, names, action.params, "b", loop=False)
        positive, negative = self.conditions(2, names, action.precondition, True, "continue", "")
        if self.task.uses_costs:
            cost = self.cost(2, names, action.cost) if action.cost is not None else "0"
        else:
            cost = "1"
        others = [(j, e) for j, e in enumerate(action.effects) if e.params or e.condition]
        adds, deletes = self.plain_effects(names, action, mutable=bool(others))
        if others:
            src.add(2, f"ad = {adds}; dl = {deletes}; ce = []")
            adds, deletes, conditional = "ad", "dl", "ce"
        else:
            conditional = "()"
        for j, effect in others:
            if effect.params:
                inner = dict(names)
                self.unpack(2, inner, effect.params, f"{self.group(effect_predicate(i, j))}.get(b, ())", loop=True)
                self.effect(3, inner, effect, True, "continue", j)
            else:
                src.add(2, "for _ in ONCE:")
                self.effect(3, names, effect, False, "break", j)
        if action.args and action.args == action.params:
            args = "b"   # the binding is the arguments' tuple
        else:
            args = tuple_expr([self.term(names, a) for a in action.args]) if action.args else "()"
        pre = tuple_expr(positive) if positive else "()"
        src.add(2, f"out((i, {args}, {pre}, {negative or '()'}, {adds}, {deletes}, {conditional}, {cost}))")

    def plain_effects(self, names: dict, action: ActionSchema, mutable: bool) -> tuple[str, str]:
        """Displays of the ids that the effects without condition or parameters add and delete
        (one expression each, where a statement per effect would compile slower): lists when
        the other effects append to them (`mutable`), else tuples, which, holding ints only,
        the cyclic collector stops tracking (a task has thousands of actions, each kept until
        the task is built). The order of the ids does not matter: build.py sorts them."""
        required = {(lit.predicate, lit.args) for lit in action.precondition if not lit.negated}
        adds, deletes, maybe = [], [], []
        for effect in action.effects:
            lit = effect.literal
            if effect.params or effect.condition or lit.predicate not in self.fact_slot:
                continue   # (no atom of the predicate is reachable: a delete does nothing, an add never fires)
            slot = self.fact(lit.predicate)
            if not lit.negated:
                adds.append(f"{slot}[{self.key(names, lit)}]")
            elif (lit.predicate, lit.args) in required:
                deletes.append(f"{slot}[{self.key(names, lit)}]")   # the precondition has it: reachable
            else:
                maybe.append(f"{slot}.get({self.key(names, lit)})")
        display = (lambda items: f"[{', '.join(items)}]") if mutable else tuple_expr
        if maybe:
            known = f"known({', '.join(deletes + maybe)})"
            return display(adds), f"[*{known}]" if mutable else known
        return display(adds), display(deletes)

    def axiom(self, k: int, axiom: AxiomSchema):
        self.start(f"X{k}")
        src = self.fn
        names: dict[str, str] = {}
        if axiom.predicate not in self.fact_slot:   # no instance is reachable
            return
        src.add(1, f"for b in {self.group(axiom_predicate(k))}:")
        self.unpack(2, names, axiom.params, "b", loop=False)
        positive, negative = self.conditions(2, names, axiom.body, True, "continue", "")
        head = self.key(names, Literal(axiom.predicate, axiom.args))
        src.add(2, f"out(({self.fact(axiom.predicate)}[{head}], {tuple_expr(positive) if positive else '()'}, "
                   f"{negative or '()'}, i))")


def _known(*facts) -> tuple[int, ...]:
    """The ids among `facts`, without the Nones of atoms that are not reachable."""
    return tuple([f for f in facts if f is not None])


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

    namespace = {"N": task.numeric_init, "ONCE": ONCE, "known": _known}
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
    define(gen.functions, "<instantiate>", namespace)
    actions: list[tuple] = []
    for i in range(len(task.actions)):
        namespace[f"A{i}"](actions.append, i)
    axioms: list[tuple] = []
    for k in range(len(task.axioms)):
        namespace[f"X{k}"](axioms.append, k)

    raw = RawTask(facts, derived, [ids[p][args] for p, rows in task.init.items() for args in rows], actions, axioms)
    for lit in task.goal:
        fact = ids.get(lit.predicate, {}).get(lit.args)
        if fact is None:
            if not lit.negated or lit.predicate == FALSE:
                raw.goal_false = True
        else:
            (raw.goal_neg if lit.negated else raw.goal).append(fact)
    return raw
