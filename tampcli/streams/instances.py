"""Stream instances (a stream applied to input objects) and the facts their calls have certified.

`Evaluations` is the one store of what is known for real in a run: the problem's facts, the
certified facts of every successful call (each with the instance that certified it first),
the values of cost functions, the answers of external predicates. Every algorithm draws
samples through `Evaluations.call`, so the sample count, the per-stream statistics and the
time spent in stream code are counted in one place.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

from ..lang.stream_model import StreamDef
from .facts import Fact, FactIndex, fact_of
from .fluents import fluent_arguments
from .protocol import Code, Sampler, number, truth
from .values import Origin, Value, ValueTable


# A sampler that has made nothing new in this many calls in a row (only failures, or values it
# made before) is taken as exhausted: a deterministic IK solver, say, that keeps finding the
# same solution would otherwise be asked forever.
MAX_IDLE_CALLS = 25


@dataclass
class StreamStats:
    calls: int = 0          # samples drawn (a test's evaluation is one)
    successes: int = 0      # calls that certified something
    outputs: int = 0        # new output tuples
    time: float = 0.0


@dataclass(eq=False)
class StreamInstance:
    stream: StreamDef
    inputs: tuple[Value, ...]
    fluent_facts: frozenset = frozenset()        # the state a fluent stream was called in
    calls: int = 0
    failures: int = 0                            # calls that certified nothing
    idle: int = 0                                # calls in a row that made nothing new
    outputs: list[tuple[Value, ...]] = field(default_factory=list)
    exhausted: bool = False
    test_result: bool | None = None
    sampler: Sampler | None = field(default=None, repr=False)

    @property
    def key(self) -> tuple:
        return instance_key(self.stream.name, self.inputs, self.fluent_facts)

    @property
    def level(self) -> int:
        """How deep in stream calls its inputs are: 1 + the deepest input's level."""
        return 1 + max((v.level for v in self.inputs), default=0)

    @property
    def complexity(self) -> int:
        """Its level plus the calls made already: what the algorithms' limits bound. The values
        a call makes are of the instance's level, whichever call made them."""
        return self.level + self.calls

    def binding(self) -> dict[str, str]:
        return dict(zip(self.stream.input_names, (v.name for v in self.inputs)))

    def certified_facts(self, outputs: tuple[Value, ...] = ()) -> list[Fact]:
        b = self.binding()
        b.update(zip(self.stream.output_names, (v.name for v in outputs)))
        return [fact_of(a, b) for a in self.stream.certified]

    def label(self) -> str:
        return f"{self.stream.name}({', '.join(v.name for v in self.inputs)})"


def instance_key(stream: str, inputs, fluent_facts: frozenset = frozenset()) -> tuple:
    return (stream, tuple(v.name if isinstance(v, Value) else v for v in inputs), fluent_facts)


class Evaluations:
    """What is known for real: facts, function values, predicate answers; and every stream call."""

    def __init__(self, task, rng=None):
        self.task = task
        self.values: ValueTable = task.values.copy()
        self.facts: FactIndex = task.init.copy()
        self.certifier: dict[Fact, StreamInstance | None] = {f: None for f in self.facts}
        self.instances: dict[tuple, StreamInstance] = {}
        self.function_values: dict[tuple, float] = {}
        self.predicate_answers: dict[tuple, bool] = {}
        self.stats: dict[str, StreamStats] = {s.name: StreamStats() for s in task.streams.streams}
        self.rng = rng
        # (instance, code, args, fluents, rng) -> a Sampler-like object or None (the default):
        # how a driver puts a learned sampler before the stream's own (tampcli.learn.sampling)
        self.sampler_source = None
        self.samples = 0
        self.sample_time = 0.0
        self.sample_cpu = 0.0                  # this process's CPU time in the calls (adaptive's balance)
        self.new_facts: list[Fact] = []        # since the last `take_new_facts`
        # fluent streams: fact -> the states (their fluent facts) it was certified in, and the
        # (stream, input names, state) of every call that certified nothing
        self.fluent_certified: dict[Fact, set[frozenset]] = {}
        self.fluent_failures: list[tuple[str, tuple[str, ...], frozenset]] = []
        # every call that produced an object (a value made again, or a problem object, has several)
        self.origins: dict[str, list[Origin]] = {}
        # calls per (stream, input names), whatever the state: an Origin's call number, which then
        # tells apart the calls of a fluent stream's instances in different states
        self.calls_on: dict[tuple[str, tuple[str, ...]], int] = {}

    # ------------------------------------------------------------------ instances
    def instance(self, stream: StreamDef, inputs: tuple[Value, ...], fluent_facts: frozenset = frozenset()):
        key = instance_key(stream.name, inputs, fluent_facts)
        inst = self.instances.get(key)
        if inst is None:
            inst = self.instances[key] = StreamInstance(stream, inputs, fluent_facts)
        return inst

    def add_fact(self, fact: Fact, certifier: StreamInstance | None) -> bool:
        if self.facts.add(fact):
            self.certifier[fact] = certifier
            self.new_facts.append(fact)
            return True
        return False

    def take_new_facts(self) -> list[Fact]:
        out, self.new_facts = self.new_facts, []
        return out

    # ------------------------------------------------------------------ calling code
    def call(self, inst: StreamInstance, batch: int = 1) -> list[tuple[Value, ...]]:
        """Draw one sample (a test: its answer) and record what it certified: the new output tuples."""
        if inst.exhausted:
            return []
        stats = self.stats[inst.stream.name]
        code: Code = self.task.code.streams[inst.stream.name]
        args = tuple(v.value for v in inst.inputs)
        fluents = fluent_arguments(inst.fluent_facts, self.values) if inst.stream.fluents else None
        start, cpu = time.perf_counter(), time.process_time()
        try:
            if inst.stream.is_test:
                inst.test_result = truth(code, args, fluents, self.rng)
                inst.exhausted = True
                made = [()] if inst.test_result else []
            else:
                if inst.sampler is None:
                    source = self.sampler_source
                    inst.sampler = ((source and source(inst, code, args, fluents, self.rng))
                                    or Sampler(code, args, len(inst.stream.outputs), fluents, self.rng))
                made = inst.sampler.draw_batch(batch) if batch > 1 else inst.sampler.draw()
                inst.exhausted = inst.sampler.exhausted
        finally:
            elapsed = time.perf_counter() - start
            stats.time += elapsed
            self.sample_time += elapsed
            self.sample_cpu += time.process_time() - cpu
        # the calls made already bound asking this instance again, not what its values feed: a
        # 5th pose of a box is no deeper than its 1st, and counting the calls in would put every
        # instance on a later value past the limit, which is then raised for every chain at once
        level = inst.level
        inst.calls += 1
        stats.calls += 1
        self.samples += 1
        input_names = tuple(v.name for v in inst.inputs)
        on = (inst.stream.name, input_names)
        call = self.calls_on[on] = self.calls_on.get(on, 0) + 1
        new = []
        for outputs in made:
            origins = [Origin(inst.stream.name, input_names, i, call) for i in range(len(outputs))]
            objects = tuple(self.values.made(value, var, origin, level)
                            for var, value, origin in zip(inst.stream.output_names, outputs, origins))
            for obj, origin in zip(objects, origins):
                self.origins.setdefault(obj.name, []).append(origin)
            if objects in inst.outputs:
                continue
            inst.outputs.append(objects)
            new.append(objects)
            for fact in inst.certified_facts(objects):
                if inst.stream.fluents:
                    self.fluent_certified.setdefault(fact, set()).add(inst.fluent_facts)
                else:
                    self.add_fact(fact, inst)
        inst.idle = 0 if new else inst.idle + 1
        if inst.idle >= MAX_IDLE_CALLS and not inst.stream.is_test:
            inst.exhausted = True
        if made:
            stats.successes += 1
        else:
            inst.failures += 1
            if inst.stream.fluents and (inst.exhausted or inst.stream.is_test):
                self.fluent_failures.append((inst.stream.name, tuple(v.name for v in inst.inputs),
                                             inst.fluent_facts))
        stats.outputs += len(new)
        return new

    def function_value(self, name: str, args: tuple[Value, ...]) -> float:
        key = (name, *(v.name for v in args))
        if key not in self.function_values:
            code = self.task.code.functions[name]
            self.function_values[key] = number(code, tuple(v.value for v in args), self.rng)
        return self.function_values[key]

    def predicate_answer(self, name: str, args: tuple[Value, ...]) -> bool:
        key = (name, *(v.name for v in args))
        if key not in self.predicate_answers:
            code = self.task.code.predicates[name]
            self.predicate_answers[key] = truth(code, tuple(v.value for v in args), None, self.rng)
        return self.predicate_answers[key]

    def value_of(self, name: str) -> Any:
        return self.values[name].value
