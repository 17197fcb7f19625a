"""Task patterns whose unknown arguments carry the values they can take: for goal_reach.py.

goal_reach.py follows a ground task down its methods with the arguments the methods pass on
and the others unknown. An unknown argument is still confined by the method's unary static
literals (its types, mostly): `(ccall ?waterco)` under `?waterco - waterco` cannot become
`(ccall ebs)`, whose method gives the first observation of a Monroe plan-recognition problem.
A pattern holds per position a value, a frozenset of the values it can take, or None (any).

Sound: a method instance satisfies its precondition's static literals, so each of its variables
takes a value of every unary one's facts; a set is a superset of the values an argument can
have, and a method or action that no value fits could never be used by that task.
"""
from __future__ import annotations

from ..lang.model import is_variable


def meet(a, b):
    """The values both a and b allow (a value, a frozenset, or None: any); `()` where none."""
    if a is None:
        return b
    if b is None:
        return a
    if isinstance(a, frozenset):
        if isinstance(b, frozenset):
            return (a & b) or ()
        a, b = b, a
    if isinstance(b, frozenset):
        return a if a in b else ()
    return a if a == b else ()


def fits(terms: tuple, pattern: tuple) -> dict | None:
    """The binding of `terms` (schema variables or constants) to what `pattern` allows (no
    entry: any value), or None where a constant or a repeated variable allows nothing."""
    binding = {}
    for t, v in zip(terms, pattern):
        if v is None:
            continue
        if is_variable(t):
            v = meet(binding.get(t), v)
            if v == ():
                return None
            binding[t] = v
        elif meet(t, v) == ():
            return None
    return binding


def unary_domains(literals, static: dict, is_static) -> dict:
    """Each variable's values by the positive unary static literals over it (variable -> frozenset)."""
    domains = {}
    for lit in literals:
        if lit.negated or len(lit.args) != 1 or not is_variable(lit.args[0]) or not is_static(lit.predicate):
            continue
        values = frozenset(row[0] for row in static.get(lit.predicate, ()))
        x = lit.args[0]
        domains[x] = values if x not in domains else domains[x] & values
    return domains


def narrowed(terms: tuple, binding: dict, domains: dict) -> tuple | None:
    """The pattern of `terms` under `binding`, unknown variables confined to their domains; None
    where a variable's binding and domain share no value."""
    out = []
    for t in terms:
        if not is_variable(t):
            out.append(t)
            continue
        v = meet(binding.get(t), domains.get(t))
        if v == ():
            return None
        out.append(v)
    return tuple(out)
