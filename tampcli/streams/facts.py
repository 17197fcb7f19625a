"""Ground facts as tuples `(predicate, arg, ...)`, indexed by predicate, and conjunctive queries on them.

`FactIndex` is the one index of facts: the streams' and the plan validator's (validate/ reads
its states' formulas through it). `join` finds every binding of the variables of a conjunction
of atoms, most bound atom first; the stream instantiation (which inputs satisfy a stream's
:domain) and the formula evaluator's quantifiers both use it.
"""
from __future__ import annotations

from collections.abc import Iterable, Iterator

from ..lang.model import Atom, is_variable

Fact = tuple  # (predicate, arg1, ..., argn)


def fact_of(atom: Atom, binding: dict[str, str]) -> Fact:
    return (atom.predicate, *[binding.get(a, a) for a in atom.args])


def fact_text(fact: Fact) -> str:
    return f"({' '.join(fact)})"


class FactIndex:
    """A set of facts with, once a lookup asks, the facts of each predicate at hand, and those
    with a given argument at a given position. An index made empty and filled by `add` keeps
    each predicate's facts in the order they came (the stream closure instantiates in it); one
    made from a state's facts is indexed on its first lookup by pattern, since most states of a
    plan being validated are only asked whether ground facts hold, and copying a set is far
    cheaper than indexing it. The stream closure and the plan validator both use it."""

    __slots__ = ("facts", "_by_predicate", "by_argument")

    def __init__(self, facts: Iterable[Fact] = ()):
        self.facts: set[Fact] = set(facts)
        self._by_predicate: dict[str, list[Fact]] | None = None if self.facts else {}
        self.by_argument: dict[tuple[str, int], dict[str, list[Fact]]] = {}

    @property
    def by_predicate(self) -> dict[str, list[Fact]]:
        if self._by_predicate is None:
            self._by_predicate = {}
            for f in self.facts:
                self._by_predicate.setdefault(f[0], []).append(f)
        return self._by_predicate

    def add(self, fact: Fact) -> bool:
        """Add a fact; False if it was there already."""
        if fact in self.facts:
            return False
        self.facts.add(fact)
        if self._by_predicate is not None:
            self._by_predicate.setdefault(fact[0], []).append(fact)
            if self.by_argument:
                for i in range(1, len(fact)):
                    index = self.by_argument.get((fact[0], i))
                    if index is not None:
                        index.setdefault(fact[i], []).append(fact)
        return True

    def matching(self, predicate: str, args) -> list[Fact]:
        """The facts of `predicate` that agree with the one argument of `args` (a non-variable)
        that fewest facts have; every fact of it when none is bound. The caller still unifies:
        only one position narrows."""
        by_predicate = self.by_predicate
        best = by_predicate.get(predicate, [])
        for i, a in enumerate(args, 1):
            if len(best) <= 1:
                break
            if is_variable(a):
                continue
            index = self.by_argument.get((predicate, i))
            if index is None:
                index = self.by_argument[predicate, i] = {}
                for f in by_predicate[predicate]:
                    if len(f) > i:
                        index.setdefault(f[i], []).append(f)
            found = index.get(a, ())
            if len(found) < len(best):
                best = found
        return best

    def copy(self) -> FactIndex:
        out = FactIndex(self.facts)
        if self._by_predicate is not None:
            out._by_predicate = {p: list(fs) for p, fs in self._by_predicate.items()}
        return out

    def __contains__(self, fact: Fact) -> bool:
        return fact in self.facts

    def __len__(self) -> int:
        return len(self.facts)

    def __iter__(self):
        return iter(self.facts)

    def of(self, predicate: str) -> list[Fact]:
        return self.by_predicate.get(predicate, [])


def _bound_count(atom: Atom, binding: dict) -> int:
    return sum(1 for a in atom.args if not is_variable(a) or a in binding)


def join(atoms: tuple[Atom, ...] | list[Atom], index: FactIndex, binding: dict[str, str] | None = None,
         contains=None) -> Iterator[dict[str, str]]:
    """Every extension of `binding` under which all `atoms` are facts of `index` (a FactIndex, or
    the evaluator's view of a state: anything with FactIndex's `matching`).

    `contains(fact)`, when given, decides ground atoms instead of the index (the evaluator
    passes its own, which also knows derived facts)."""
    binding = dict(binding or {})
    todo = [a for a in atoms if a.predicate != "="]
    equalities = [a for a in atoms if a.predicate == "="]
    yield from _join(todo, equalities, index, binding, contains or index.facts.__contains__)


def join_using(atoms, position: int, fact: Fact, index: FactIndex) -> Iterator[dict[str, str]]:
    """The bindings of `join(atoms, index)` in which atom `position` is `fact`: the new bindings
    a new fact brings (semi-naive evaluation)."""
    atom = atoms[position]
    if len(atom.args) + 1 != len(fact):
        return
    binding: dict[str, str] = {}
    for term, value in zip(atom.args, fact[1:]):
        if is_variable(term):
            if binding.setdefault(term, value) != value:
                return
        elif term != value:
            return
    yield from join([a for k, a in enumerate(atoms) if k != position], index, binding)


def _join(todo, equalities, index, binding, contains):
    if not todo:
        for eq in equalities:
            left, right = (binding.get(t, t) for t in eq.args)
            if is_variable(left) or is_variable(right) or left != right:
                return
        yield dict(binding)
        return
    atom = max(todo, key=lambda a: _bound_count(a, binding))
    rest = [a for a in todo if a is not atom]
    args = [binding.get(a, a) for a in atom.args]
    if not any(is_variable(a) for a in args):
        if contains((atom.predicate, *args)):
            yield from _join(rest, equalities, index, binding, contains)
        return
    for fact in index.matching(atom.predicate, args):
        if len(fact) != len(args) + 1:
            continue
        added = []
        ok = True
        for term, value in zip(args, fact[1:]):
            if is_variable(term):
                bound = binding.get(term)
                if bound is None:
                    binding[term] = value
                    added.append(term)
                elif bound != value:
                    ok = False
                    break
            elif term != value:
                ok = False
                break
        if ok:
            yield from _join(rest, equalities, index, binding, contains)
        for term in added:
            del binding[term]
