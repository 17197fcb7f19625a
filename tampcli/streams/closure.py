"""Which stream instances exist, and the optimistic closure: what every stream *could* certify.

A stream instance exists for every binding of its inputs that makes its :domain facts true.
A test whose code is marked `eager = True` (cheap, like a collision check) is called as soon
as its inputs are real, instead of standing in the closure as an optimistic fact.
`real_instances` finds them among real facts (after applying the rules and the external
predicates, which need no sampling). `optimistic_closure` adds, for every instance that the
algorithm lets take part, one placeholder object per output (`#p1`) and the facts it would
certify, and goes on over the placeholders, up to a complexity limit. Each optimistic fact
remembers the instance that would certify it: a plan over these facts is a skeleton, and
those instances are the stream plan that could make it real.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

from ..lang.stream_model import StreamDef
from .facts import Fact, FactIndex, fact_of, join
from .instances import Evaluations, StreamInstance, instance_key
from .values import Origin, Value


def apply_rules(ev: Evaluations) -> None:
    """Rules' certified facts for every binding of their domains (to a fixpoint), and code predicates."""
    rules = ev.task.streams.rules
    changed = bool(rules)
    while changed:
        changed = False
        for rule in rules:
            for b in list(join(rule.domain, ev.facts)):
                for atom in rule.certified:
                    if ev.add_fact(fact_of(atom, b), None):
                        changed = True
    for pred in ev.task.streams.predicates:
        for b in list(join(pred.domain, ev.facts)):
            args = tuple(ev.values[b[p]] for p in pred.input_names)
            if ev.predicate_answer(pred.name, args):
                ev.add_fact((pred.name, *(v.name for v in args)), None)


def real_instances(ev: Evaluations, streams=None) -> list[StreamInstance]:
    """Every instance over real objects of the (non-fluent) streams, created as needed."""
    apply_rules(ev)
    out = []
    for s in streams if streams is not None else ev.task.streams.streams:
        if s.fluents:
            continue
        for b in list(join(s.domain, ev.facts)):
            out.append(ev.instance(s, tuple(ev.values[b[v]] for v in s.input_names)))
    return out


@dataclass(frozen=True, eq=False)
class Certifier:
    """An instance of the optimistic closure: a stream (or rule) applied to objects, real or not."""
    stream: StreamDef | None                     # None: a rule
    inputs: tuple[Value, ...]
    outputs: tuple[Value, ...]
    domain_facts: tuple[Fact, ...]               # what it needs true first
    real: StreamInstance | None = None           # the instance itself, when every input is real
    complexity: int = 0

    @property
    def label(self) -> str:
        name = self.stream.name if self.stream is not None else "rule"
        out = f"{name}({', '.join(v.name for v in self.inputs)})"
        return out + (f" -> {', '.join(v.name for v in self.outputs)}" if self.outputs else "")

    @property
    def fluent(self) -> bool:
        return self.stream is not None and bool(self.stream.fluents)


@dataclass
class Optimistic:
    facts: FactIndex                                   # real and optimistic facts
    certifier: dict[Fact, Certifier] = field(default_factory=dict)   # optimistic facts only
    objects: dict[str, Value] = field(default_factory=dict)        # the placeholders, by name
    cut: bool = False                                  # the limit left some instance out

    def is_optimistic(self, fact: Fact) -> bool:
        return fact in self.certifier


def optimistic_closure(ev: Evaluations, limit: float, usable: Callable[[StreamInstance], bool],
                       optimistic_streams: Callable[[StreamDef], bool] = lambda s: True) -> Optimistic:
    """Real facts plus what usable instances (complexity <= limit) could certify, to a fixpoint.

    `optimistic_streams(s)` says whether stream s takes part at all (the incremental algorithm
    lets only fluent streams be optimistic)."""
    real_instances(ev)
    out = Optimistic(ev.facts.copy())
    facts = out.facts
    seen: set[tuple] = set()
    streams = [s for s in ev.task.streams.streams if optimistic_streams(s)]
    rules = ev.task.streams.rules
    changed = True
    while changed:
        changed = False
        for s in streams:
            for b in list(join(s.domain, facts)):
                inputs = tuple(ev.values[b[v]] for v in s.input_names)
                key = instance_key(s.name, inputs)
                if key in seen:
                    continue
                seen.add(key)
                real = None
                if all(not v.optimistic for v in inputs) and not s.fluents:
                    real = ev.instance(s, inputs)
                    if s.is_test and not real.exhausted and ev.task.code.streams[s.name].eager:
                        for outputs in ev.call(real):          # decided now: a real fact or none
                            for fact in real.certified_facts(outputs):
                                changed |= facts.add(fact)
                    if real.exhausted or not usable(real):
                        continue
                    complexity = real.complexity
                else:
                    complexity = 1 + max((v.level for v in inputs), default=0)
                if complexity > limit:
                    out.cut = True
                    continue
                outputs = tuple(ev.values.optimistic((key, i), var, Origin(s.name, key[1], i), complexity)
                                for i, var in enumerate(s.output_names))
                out.objects.update((o.name, o) for o in outputs)
                binding = dict(b)
                binding.update(zip(s.output_names, (o.name for o in outputs)))
                certifier = Certifier(s, inputs, outputs, tuple(fact_of(a, b) for a in s.domain), real, complexity)
                for atom in s.certified:
                    fact = fact_of(atom, binding)
                    if facts.add(fact):
                        out.certifier[fact] = certifier
                        changed = True
        for rule in rules:
            for b in list(join(rule.domain, facts)):
                domain_facts = tuple(fact_of(a, b) for a in rule.domain)
                if not any(out.is_optimistic(f) for f in domain_facts):
                    continue       # real facts: apply_rules has their consequences already
                certifier = Certifier(None, tuple(ev.values[b[v]] for v in rule.input_names), (),
                                      domain_facts)
                for atom in rule.certified:
                    fact = fact_of(atom, b)
                    if facts.add(fact):
                        out.certifier[fact] = certifier
                        changed = True
    return out

