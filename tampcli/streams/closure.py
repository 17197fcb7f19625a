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
from .facts import Fact, FactIndex, fact_of, join, join_using
from .instances import Evaluations, StreamInstance
from .joins import joined_streams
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


@dataclass(frozen=True, eq=False, slots=True)
class Certifier:
    """An instance of the optimistic closure: a stream (or rule) applied to objects, real or not."""
    stream: StreamDef | None                     # None: a rule
    inputs: tuple[Value, ...]
    outputs: tuple[Value, ...]
    domain_facts: tuple[Fact, ...]               # what it needs true first
    real: StreamInstance | None = None           # the instance itself, when every input is real
    complexity: int = 0
    certified: tuple[Fact, ...] = ()             # what it certifies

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
    cut: bool = False                                  # the limit left some instance out

    def is_optimistic(self, fact: Fact) -> bool:
        return fact in self.certifier


def optimistic_closure(ev: Evaluations, limit: float, usable: Callable[[StreamInstance], bool],
                       optimistic_streams: Callable[[StreamDef], bool] = lambda s: True,
                       kept: IncrementalClosure | None = None) -> Optimistic:
    """Real facts plus what usable instances (complexity <= limit) could certify, to a fixpoint.

    `optimistic_streams(s)` says whether stream s takes part at all (the incremental algorithm
    lets only fluent streams be optimistic). `kept`, the closure of the run's previous
    iterations, is brought up to date instead of built again."""
    kept = kept if kept is not None else IncrementalClosure()
    return kept.closure(ev, limit, usable, optimistic_streams)


class IncrementalClosure:
    """Every certifier any iteration could use at one complexity limit, kept between iterations.

    Between two iterations of an algorithm only three things change: new real facts (samples),
    the instances the algorithm lets take part (`usable`), and, rarely, the limit. So the
    certifiers of every instance not exhausted, usable or not, are kept with the facts they
    certify (the *universe*); new facts are joined only against what is there already
    (semi-naive evaluation: every binding is found once, when its last fact arrives). An
    iteration's closure is then one pass over the certifiers in the order they were made
    (every certifier after those of its domain facts): a certifier takes part when its instance
    is usable and its domain facts are real or certified by one taking part. A new limit, or
    other streams taking part, starts the universe again."""

    def __init__(self):
        self.key: tuple | None = None
        self.joined: dict[str, StreamDef] | None = None     # the streams with joins.py's :domain facts

    def _start(self, ev: Evaluations, key: tuple, streams: list[StreamDef]) -> None:
        self.key = key
        self.facts = FactIndex()
        self.certifiers: list[Certifier] = []
        # (stream, input names) of the instances made, ("rule", id, facts) of the rules applied:
        # tuples of strings alone, which the cyclic collector stops tracking (the closure's
        # instances have no fluent facts, so no frozenset is needed as in `instance_key`)
        self.seen: set[tuple] = set()
        self.cut = False
        self.real_seen: dict[str, int] = {}          # real facts merged so far, per predicate
        self.consumers: dict[str, list[tuple[object, int]]] = {}    # predicate -> (stream or rule, atom index)
        self.names = {s.name: (s.input_names, s.output_names) for s in streams}
        for consumer in [*streams, *ev.task.streams.rules]:
            for i, atom in enumerate(consumer.domain):
                self.consumers.setdefault(atom.predicate, []).append((consumer, i))

    def closure(self, ev: Evaluations, limit: float, usable, optimistic_streams) -> Optimistic:
        apply_rules(ev)
        if self.joined is None:
            self.joined = {s.name: s for s in joined_streams(ev.task, list(ev.task.streams.streams))}
        streams = [self.joined[s.name] for s in ev.task.streams.streams if optimistic_streams(s)]
        key = (limit, tuple(s.name for s in streams))
        if key != self.key:
            self._start(ev, key, streams)
        self._grow(ev, limit)
        return self._select(ev, limit, usable)

    def absorb(self, ev: Evaluations) -> None:
        """Join the samples made since the last iteration now, at the universe's limit, as the
        next iteration would (nothing to do before the first)."""
        if self.key is not None:
            self._grow(ev, self.key[0])

    def _grow(self, ev: Evaluations, limit: float) -> None:
        """Bring the universe up to date with the real facts, to a fixpoint."""
        todo: list[Fact] = []
        for predicate, facts in ev.facts.by_predicate.items():
            start = self.real_seen.get(predicate, 0)
            todo.extend(f for f in facts[start:] if self.facts.add(f))
            self.real_seen[predicate] = len(facts)
        while todo:
            fact = todo.pop()
            for consumer, i in self.consumers.get(fact[0], ()):
                for b in list(join_using(consumer.domain, i, fact, self.facts)):
                    if isinstance(consumer, StreamDef):
                        todo.extend(self._instance(ev, consumer, b, limit))
                    else:
                        todo.extend(self._rule(ev, consumer, b))

    def _instance(self, ev: Evaluations, s: StreamDef, b: dict, limit: float) -> list[Fact]:
        """The certifier of stream s under binding b (if new and within the limit); the new facts."""
        input_names, output_names = self.names[s.name]
        key = (s.name, tuple([b[v] for v in input_names]))    # names: most bindings are seen already
        if key in self.seen:
            return []
        self.seen.add(key)
        inputs = tuple([ev.values[name] for name in key[1]])
        new: list[Fact] = []
        real = None
        if not s.fluents and not any(v.optimistic for v in inputs):
            real = ev.instance(s, inputs)
            if s.is_test and not real.exhausted and ev.task.code.streams[s.name].eager:
                for outputs in ev.call(real):          # decided now: a real fact or none
                    new.extend(f for f in real.certified_facts(outputs) if self.facts.add(f))
            if real.exhausted:
                return new
            complexity = real.complexity
        elif s.is_test and not ev.task.code.streams[s.name].optimistic_test:
            return new                   # decided for real values only: no placeholder fact
        else:
            complexity = 1 + max((v.level for v in inputs), default=0)
        if complexity > limit:           # real instances only get more complex: out at this limit
            self.cut = True
            return new
        outputs = tuple(ev.values.optimistic((key, i), var, Origin(s.name, key[1], i), complexity)
                        for i, var in enumerate(output_names))
        binding = dict(b)
        binding.update(zip(output_names, (o.name for o in outputs)))
        certified = tuple(fact_of(a, binding) for a in s.certified)
        self.certifiers.append(Certifier(s, inputs, outputs, tuple(fact_of(a, b) for a in s.domain), real,
                                         complexity, certified))
        new.extend(f for f in certified if self.facts.add(f))
        return new

    def _rule(self, ev: Evaluations, rule, b: dict) -> list[Fact]:
        domain_facts = tuple(fact_of(a, b) for a in rule.domain)
        key = ("rule", id(rule), domain_facts)
        if key in self.seen or all(f in ev.facts for f in domain_facts):
            return []           # real facts: apply_rules has their consequences already
        self.seen.add(key)
        certified = tuple(fact_of(a, b) for a in rule.certified)
        self.certifiers.append(Certifier(None, tuple(ev.values[b[v]] for v in rule.input_names), (), domain_facts,
                                         certified=certified))
        return [f for f in certified if self.facts.add(f)]

    def _select(self, ev: Evaluations, limit: float, usable) -> Optimistic:
        """This iteration's closure: the certifiers taking part, in the order they were made."""
        out = Optimistic(ev.facts.copy(), cut=self.cut)
        facts, known = out.facts, out.facts.facts
        for certifier in self.certifiers:
            real = certifier.real
            if real is not None:
                if real.exhausted or not usable(real):
                    continue
                if real.complexity > limit:
                    out.cut = True
                    continue
            if not known.issuperset(certifier.domain_facts):
                continue
            for fact in certifier.certified:
                if facts.add(fact):
                    out.certifier[fact] = certifier
        return out
