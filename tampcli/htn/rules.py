"""The Datalog vocabulary of HTN grounding, shared by the bottom-up program (ground.py) and the
top-down one (topdown.py): predicate names, rule bodies from literals, and the rules both
programs have in common (an action's delete-relaxed effects, the axioms)."""
from __future__ import annotations

from ..ground.datalog import Rule
from ..ground.normalize import EQUALITY, ActionSchema

ACTION = "@action:"     # Datalog predicate: one ground instance of an action variant
PRIM = "@prim:"         # Datalog predicate: a primitive task is reachable
TASK = "@task:"         # Datalog predicate: a compound task can be decomposed
METHOD_ATOM = "@meth:"  # Datalog predicate: one ground instance of a method variant
AXIOM = "@axiom:"       # Datalog predicate: one ground instance of an axiom rule


def split_literals(literals):
    """Positive body atoms and equality constraints for a Datalog rule (negative literals relaxed away)."""
    body, constraints = [], []
    for lit in literals:
        if lit.predicate == EQUALITY:
            constraints.append((lit.args[0], lit.args[1], not lit.negated))
        elif not lit.negated:
            body.append((lit.predicate, lit.args))
    return body, constraints


def effect_rules(head: str, a: ActionSchema) -> list[Rule]:
    """fact <- action `head`: the delete-relaxed effects of one action variant."""
    rules = []
    for e in a.effects:
        if not e.literal.negated:
            cbody, cconstraints = split_literals(e.condition)
            rules.append(Rule(e.literal.predicate, e.literal.args, ((head, a.params), *cbody), tuple(cconstraints)))
    return rules


def axiom_rules(axioms) -> list[Rule]:
    """derived atom <- axiom instance <- its body."""
    rules = []
    for k, ax in enumerate(axioms):
        body, constraints = split_literals(ax.body)
        head = f"{AXIOM}{k}"
        rules.append(Rule(head, ax.params, tuple(body), tuple(constraints)))
        rules.append(Rule(ax.predicate, ax.args, ((head, ax.params),)))
    return rules
