"""Negation normal form of the model's formulas: the one NNF layer that the grounder and the
stream evaluator share.

`nnf(formula)` pushes every negation down to an atom or a numeric comparison, expands
`(imply a b)` to `(or (not a) b)`, merges nested conjunctions (disjunctions) into their parent
and lets a one-part conjunction (disjunction) stand alone, the tree Fast Downward's translator
builds. Quantifiers keep their typed parameters; renaming them apart is the reader's business
(the grounder needs fresh names, the evaluator shadows outer bindings instead).

The leaves are `Lit` (an atom with a sign) and `NCompare`. The connectives do not look into
their leaves beyond `negate()`, `args` and `predicate`, so a reader may put leaves of its own
into these nodes (the grounder's `Literal`, with renamed variables) and still use `negate`,
`conjoin`, `disjoin` and `free_variables`.
"""
from __future__ import annotations

from dataclasses import dataclass

from .model import (
    And, Arithmetic, Atom, Comparison, Exists, Forall, FunctionTerm, Imply, Not, Or, TypedName, is_variable,
)


@dataclass(frozen=True, slots=True)
class Lit:
    """An atom or its negation: a leaf of a formula in negation normal form."""
    atom: Atom
    positive: bool = True

    @property
    def predicate(self) -> str:
        return self.atom.predicate

    @property
    def args(self) -> tuple[str, ...]:
        return self.atom.args

    def negate(self) -> "Lit":
        return Lit(self.atom, not self.positive)


@dataclass(frozen=True, slots=True)
class NCompare:
    """A numeric comparison or its negation: the other kind of leaf."""
    comparison: Comparison
    positive: bool = True

    @property
    def args(self) -> tuple[str, ...]:
        """The terms of the function terms on both sides, in order."""
        out: list[str] = []
        todo = [self.comparison.right, self.comparison.left]
        while todo:
            e = todo.pop()
            if isinstance(e, FunctionTerm):
                out.extend(e.args)
            elif isinstance(e, Arithmetic):
                todo.extend(reversed(e.operands))
        return tuple(out)

    def negate(self) -> "NCompare":
        return NCompare(self.comparison, not self.positive)


@dataclass(frozen=True, slots=True)
class NAnd:
    """A conjunction of NNF formulas."""
    parts: tuple


@dataclass(frozen=True, slots=True)
class NOr:
    """A disjunction of NNF formulas."""
    parts: tuple


@dataclass(frozen=True, slots=True)
class NQuant:
    """`forall` (universal) or `exists` over `params`."""
    universal: bool
    params: tuple[TypedName, ...]
    body: object


TRUE = NAnd(())
FALSE = NOr(())


def _flatten(kind, parts: list) -> object:
    for p in parts:
        if type(p) is kind:
            break
    else:   # nothing to merge, the usual case
        return parts[0] if len(parts) == 1 else kind(tuple(parts))
    flat = []
    for p in parts:
        if type(p) is kind:
            flat.extend(p.parts)
        else:
            flat.append(p)
    return flat[0] if len(flat) == 1 else kind(tuple(flat))


def conjoin(parts) -> object:
    """The conjunction of NNF `parts`, nested conjunctions merged in."""
    return _flatten(NAnd, parts)


def disjoin(parts) -> object:
    """The disjunction of NNF `parts`, nested disjunctions merged in."""
    return _flatten(NOr, parts)


def nnf(formula, positive: bool = True):
    """The NNF of `formula` (of `not formula` when `positive` is false)."""
    f = formula
    if isinstance(f, Atom):
        return Lit(f, positive)
    if isinstance(f, Not):
        return nnf(f.formula, not positive)
    if isinstance(f, And):
        parts = [nnf(p, positive) for p in f.parts]
        return conjoin(parts) if positive else disjoin(parts)
    if isinstance(f, Or):
        parts = [nnf(p, positive) for p in f.parts]
        return disjoin(parts) if positive else conjoin(parts)
    if isinstance(f, Imply):
        return nnf(Or((Not(f.condition), f.consequence)), positive)
    if isinstance(f, Exists):
        return NQuant(not positive, f.params, nnf(f.body, positive))
    if isinstance(f, Forall):
        return NQuant(positive, f.params, nnf(f.body, positive))
    if isinstance(f, Comparison):
        return NCompare(f, positive)
    raise TypeError(f"not a formula: {f!r}")


def negate(node):
    """The NNF of `not node`, for a node already in NNF."""
    t = type(node)
    if t is NAnd:
        return disjoin([negate(p) for p in node.parts])
    if t is NOr:
        return conjoin([negate(p) for p in node.parts])
    if t is NQuant:
        return NQuant(not node.universal, node.params, negate(node.body))
    return node.negate()


def free_variables(node, bound: frozenset = frozenset(), out: list | None = None) -> list[str]:
    """The free variables of an NNF node, in order of first occurrence."""
    if out is None:
        out = []
    t = type(node)
    if t is NAnd or t is NOr:
        for p in node.parts:
            free_variables(p, bound, out)
    elif t is NQuant:
        free_variables(node.body, bound | {p.name for p in node.params}, out)
    else:
        for a in node.args:
            if is_variable(a) and a not in bound and a not in out:
                out.append(a)
    return out


def literal_predicates(node):
    """(predicate, under negation) for every literal of an NNF node (comparisons have none)."""
    t = type(node)
    if t is Lit:
        yield node.atom.predicate, not node.positive
    elif t is NAnd or t is NOr:
        for p in node.parts:
            yield from literal_predicates(p)
    elif t is NQuant:
        # in NNF only a literal's own sign decides monotonicity, under either quantifier
        yield from literal_predicates(node.body)
