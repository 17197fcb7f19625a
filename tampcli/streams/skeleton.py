"""Skeletons: an optimistic plan and the stream plan that could make it real.

The stream plan is every closure instance (`Certifier`) behind an optimistic fact the plan
relies on, and, recursively, behind the optimistic facts those instances need first. It is
ordered so that an instance comes after the ones making its inputs, and, among those ready,
tests first (a failing test costs one call and ends the attempt before more sampling) and
then the cheapest. A fluent stream's instance is tied to the state it is needed in: one
needed in several states (the same carry twice, with another object moved in between) is one
entry per state, and its outputs are bound per state (`bound`), so that each step gets the
value made for the state it is taken in.
"""
from __future__ import annotations

from dataclasses import dataclass

from .closure import Certifier, Optimistic
from .facts import Fact, fact_text
from .preimage import Trace


@dataclass(frozen=True, eq=False)
class Entry:
    certifier: Certifier
    state: int | None = None       # fluent streams: the index of the state the facts are needed in

    @property
    def label(self) -> str:
        where = f" in state {self.state}" if self.state is not None else ""
        return self.certifier.label + where


@dataclass(eq=False)
class Skeleton:
    number: int                                   # 1, 2, ... in the order the planner found them
    steps: tuple[tuple[str, tuple[str, ...]], ...]
    entries: tuple[Entry, ...]
    needed: tuple[Fact, ...]                      # the optimistic facts the plan relies on
    actions: int = 0                              # ground actions of the task it was found in

    @property
    def signature(self) -> tuple:
        """Equal for two skeletons that are the same plan over the same placeholders."""
        return self.steps

    def describe(self) -> list[str]:
        lines = [f"skeleton {self.number}: " + " ".join(f"({a} {' '.join(args)})" for a, args in self.steps)]
        if self.entries:
            lines.append("  stream plan: " + ", ".join(e.label for e in self.entries))
        return lines


def stream_plan(trace: Trace, closure: Optimistic) -> tuple[list[Entry], list[Fact]]:
    """The ordered stream plan behind the optimistic facts that `trace` relies on, and those facts."""
    needed: list[Fact] = []
    fluent_states: dict[int, set[int]] = {}       # certifier id -> the states it is needed in
    wanted: list[Certifier] = []
    seen: dict[int, Certifier] = {}
    for fact, state in trace.needed():
        certifier = closure.certifier.get(fact)
        if certifier is None:
            continue
        needed.append(fact)
        if certifier.fluent:
            fluent_states.setdefault(id(certifier), set()).add(state)
        wanted.append(certifier)
    todo = list(wanted)
    while todo:
        c = todo.pop()
        if id(c) in seen:
            continue
        seen[id(c)] = c
        for f in c.domain_facts:
            parent = closure.certifier.get(f)
            if parent is not None and id(parent) not in seen:
                todo.append(parent)
    entries = [Entry(c, k) for c in _ordered(list(seen.values()), closure)
               for k in (sorted(fluent_states.get(id(c), ())) or (None,))]
    return order_fluent_entries(entries), needed


def bound(mapping: dict, name: str, state: int | None, default=None):
    """What `name` stands for in `state` under a stream plan's bindings: the value made for that
    state (a fluent stream's output, key (name, state)), else the one value bound to it."""
    if state is not None and (name, state) in mapping:
        return mapping[(name, state)]
    return mapping.get(name, default)


def order_fluent_entries(entries: list[Entry]) -> list[Entry]:
    """Fluent entries last, in the order of their states: a state is known once the values of
    the steps before it are (the non-fluent entries make those)."""
    fixed = [e for e in entries if not e.certifier.fluent]
    fluent = sorted((e for e in entries if e.certifier.fluent), key=lambda e: (e.state or 0, e.certifier.label))
    return fixed + fluent


def _ordered(certifiers: list[Certifier], closure: Optimistic) -> list[Certifier]:
    """Inputs' makers first; among the ready ones tests, then non-fluent, then low complexity."""
    deps: dict[int, set[int]] = {}
    ids = {id(c) for c in certifiers}
    for c in certifiers:
        parents = {id(p) for p in (closure.certifier.get(f) for f in c.domain_facts) if p is not None}
        deps[id(c)] = parents & ids
    # each key once: a stream plan of a few dozen entries would build every label once per pick
    rank = {id(c): (c.fluent, not _is_test(c), c.complexity, c.label) for c in certifiers}
    out: list[Certifier] = []
    done: set[int] = set()
    remaining = list(certifiers)
    while remaining:
        ready = [c for c in remaining if deps[id(c)] <= done]
        if not ready:          # a cycle cannot happen (outputs are new objects); keep going anyway
            ready = remaining
        best = min(ready, key=lambda c: rank[id(c)])
        out.append(best)
        done.add(id(best))
        remaining.remove(best)
    return out


def _is_test(c: Certifier) -> bool:
    return c.stream is None or c.stream.is_test


def describe_facts(facts) -> str:
    return ", ".join(fact_text(f) for f in facts)
