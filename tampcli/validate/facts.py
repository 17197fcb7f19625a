"""A set of ground facts, indexed so that formulas with unbound variables find their matches.

A fact is a tuple `(predicate, arg1, ..., argn)` of lower-case names. The index by
(predicate, position, object) lets the evaluator join atoms instead of trying every
object for every variable, which is what keeps recursive derived predicates (psr) fast.
"""
from __future__ import annotations

from collections.abc import Iterable

Fact = tuple[str, ...]


def fact_text(fact: Fact) -> str:
    return f"({' '.join(fact)})"


class FactIndex:
    """The index is built on the first lookup by pattern: most states are only asked whether
    fully bound facts hold, and copying a set is far cheaper than indexing it."""
    __slots__ = ("_by_arg", "_by_pred", "facts")

    def __init__(self, facts: Iterable[Fact] = ()):
        self.facts: set[Fact] = set(facts)
        self._by_pred: dict[str, list[Fact]] | None = None
        self._by_arg: dict[tuple[str, int, str], list[Fact]] = {}

    def _index(self, fact: Fact):
        pred = fact[0]
        self._by_pred.setdefault(pred, []).append(fact)
        for i in range(1, len(fact)):
            self._by_arg.setdefault((pred, i, fact[i]), []).append(fact)

    def add(self, fact: Fact) -> bool:
        """Add a fact; False if it was there already."""
        if fact in self.facts:
            return False
        self.facts.add(fact)
        if self._by_pred is not None:
            self._index(fact)
        return True

    def __contains__(self, fact: Fact) -> bool:
        return fact in self.facts

    def __len__(self) -> int:
        return len(self.facts)

    def matching(self, pred: str, pattern: tuple[str | None, ...]) -> list[Fact]:
        """Facts of `pred` that may match `pattern` (None = any object): the shortest list that
        covers them; the caller still unifies, since only one position is used to narrow."""
        if self._by_pred is None:
            self._by_pred = {}
            for fact in self.facts:
                self._index(fact)
        best = self._by_pred.get(pred, [])
        for i, value in enumerate(pattern, 1):
            if value is not None:
                found = self._by_arg.get((pred, i, value), [])
                if len(found) < len(best):
                    best = found
                    if not best:
                        break
        return best
