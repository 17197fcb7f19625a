"""Relaxed reachability: which atoms, action instances and axiom instances can ever occur.

As in Fast Downward's translator, the normalised task becomes a Datalog program whose
least model over-approximates what is reachable: delete effects and negative conditions
are ignored, so a fact reachable at all is in the model. Only instances in the model are
ever instantiated. The program has, for action variant i, effect j and axiom k:

    @action-i(params)             :- positive precondition atoms, equality constraints
    add(args)                     :- @action-i(params), positive condition atoms     (effect without parameters)
    @effect-i-j(params, eparams)  :- @action-i(params), positive condition atoms     (effect with parameters)
    add(args)                     :- @effect-i-j(params, eparams)
    @axiom-k(params)              :- positive body atoms, equality constraints
    head(args)                    :- @axiom-k(params)

Static predicates (types among them) are facts of the program, indexed once; the
`@action`, `@effect` and `@axiom` atoms are the bindings that `instantiate.py` turns into
ground actions and axioms.
"""
from __future__ import annotations

from .datalog import Rule, least_model
from .normalize import EQUALITY, Literal, NormalTask


def action_predicate(i: int) -> str:
    return f"@action-{i}"


def effect_predicate(i: int, j: int) -> str:
    return f"@effect-{i}-{j}"


def axiom_predicate(k: int) -> str:
    return f"@axiom-{k}"


def _positive(literals: tuple[Literal, ...]) -> tuple:
    return tuple((lit.predicate, lit.args) for lit in literals if not lit.negated and lit.predicate != EQUALITY)


def _constraints(literals: tuple[Literal, ...]) -> tuple:
    return tuple((lit.args[0], lit.args[1], not lit.negated) for lit in literals if lit.predicate == EQUALITY)


def program(task: NormalTask) -> list[Rule]:
    rules = []
    for i, action in enumerate(task.actions):
        head = action_predicate(i)
        rules.append(Rule(head, action.params, _positive(action.precondition), _constraints(action.precondition)))
        trigger = (head, action.params)
        for j, effect in enumerate(action.effects):
            body = (trigger,) + _positive(effect.condition)
            constraints = _constraints(effect.condition)
            literal = effect.literal
            if not effect.params:
                if not literal.negated:
                    rules.append(Rule(literal.predicate, literal.args, body, constraints))
                continue
            binding = action.params + effect.params
            rules.append(Rule(effect_predicate(i, j), binding, body, constraints))
            if not literal.negated:
                rules.append(Rule(literal.predicate, literal.args, ((effect_predicate(i, j), binding),)))
    for k, axiom in enumerate(task.axioms):
        head = axiom_predicate(k)
        rules.append(Rule(head, axiom.params, _positive(axiom.body), _constraints(axiom.body)))
        rules.append(Rule(axiom.predicate, axiom.args, ((head, axiom.params),)))
    return rules


def explore(task: NormalTask) -> dict[str, dict[tuple, None]]:
    """The relaxed-reachable atoms per predicate (static predicates included), in order of discovery."""
    rules = program(task)
    used = {p for r in rules for p, _ in r.body}
    static = {p: task.static_facts.get(p, []) for p in used if task.is_static(p)}
    return least_model(rules, static, task.init)
