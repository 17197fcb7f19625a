"""Validating a stream plan: replay it, then check every certified fact it relies on again.

The plan's step values say where each value came from (stream, inputs, output). From them
the facts their streams certified are rebuilt; every fact a test stream (or a fluent
stream, in the state it is needed in) could certify about the plan's objects is assumed
for the replay, and each one the replay shows the plan relying on is then decided by
calling the test again. A fact from a sampler cannot be re-derived by sampling; it is
checked by the module's `check_<stream>(*inputs, *outputs)` when there is one, and
reported as taken from the run otherwise.
"""
from __future__ import annotations

import contextlib
from dataclasses import dataclass, field
from typing import Any

from ..plan import Plan
from .closure import apply_rules
from .engine import Run, StreamOptions
from .evaluate import Evaluator
from .facts import Fact, fact_of, fact_text, join
from .fluents import fluent_arguments, projection
from .preimage import trace_plan
from .protocol import Code, truth
from .values import Origin, Value, from_json

RETESTED, CHECKED, RECORDED, SKIPPED = "re-tested", "checked", "recorded", "skipped"
HOW_TO_CHECK_ALL = ("they need the stream code, which tamp runs only when named: rerun with --streams PATH, "
                    "or with --trust-run-code to run the code attached to the run")


@dataclass(frozen=True)
class FactCheck:
    fact: Fact
    state: int                  # the state it is needed in (0: initial)
    stream: str
    how: str                    # re-tested | checked (by check_<stream>) | recorded (taken from the run)
                                # | skipped (a test, and its code was not loaded)
    ok: bool

    def render(self) -> str:
        verdict = "ok" if self.ok else "FALSE"
        return f"{fact_text(self.fact)} in state {self.state}: {self.how} by '{self.stream}': {verdict}"


@dataclass
class StreamValidation:
    valid: bool
    failure: str | None = None                      # the replay's first failure, in words
    checks: list[FactCheck] = field(default_factory=list)
    trace: Any = field(default=None, repr=False)    # the plan applied (preimage.Trace): states, steps

    @property
    def skipped(self) -> list[FactCheck]:
        return [c for c in self.checks if c.how == SKIPPED]

    @property
    def failed_checks(self) -> list[FactCheck]:
        return [c for c in self.checks if not c.ok]

    def render(self) -> str:
        lines = ["plan valid" if self.valid else "plan INVALID"]
        if self.failure:
            lines.append(f"  {self.failure}")
        lines.append("  " + self.counts())
        lines.extend("  " + c.render() for c in self.failed_checks)
        if self.skipped:
            lines.append("  " + self.skipped_note())
        return "\n".join(lines)

    def counts(self) -> str:
        counts = {how: sum(1 for c in self.checks if c.how == how) for how in (RETESTED, CHECKED, RECORDED, SKIPPED)}
        skipped = f", {counts[SKIPPED]} skipped" if counts[SKIPPED] else ""
        return (f"{len(self.checks)} certified facts relied on: {counts[RETESTED]} re-tested, "
                f"{counts[CHECKED]} checked, {counts[RECORDED]} taken from the run{skipped}")

    def skipped_note(self) -> str:
        streams = sorted({c.stream for c in self.skipped})
        return (f"note: {len(self.skipped)} test{'s' * (len(self.skipped) != 1)} not re-run "
                f"({', '.join(streams)}): {HOW_TO_CHECK_ALL}")

    def to_json(self) -> dict:
        return {"valid": self.valid, "failure": self.failure,
                "checks": [{"fact": fact_text(c.fact), "state": c.state, "stream": c.stream, "how": c.how,
                            "ok": c.ok} for c in self.checks]}


def validate_plan(task, plan: Plan, decode=None) -> StreamValidation:
    """Check `plan` (steps with the values `solve` records) against a loaded StreamTask."""
    module = task.code.module           # None: validating without the stream code
    decode = decode or getattr(module, "from_json", None) or from_json
    run = Run(task, StreamOptions(algorithm="validate"))
    ev = run.ev
    made = _plan_values(ev, plan, decode)
    recorded = _recorded_facts(ev, made)
    apply_rules(ev)
    candidates = _test_candidates(ev)
    static = ev.facts.copy()
    for fact in candidates:
        static.add(fact)
    names = list(ev.values.by_name)
    world = run._world(static, names, real=False)
    evaluator = Evaluator(task.domain, world)
    steps = [(s.action, tuple(s.args)) for s in plan.steps]
    trace = trace_plan(evaluator, task.domain, steps, run.initial_basic, task.problem.goal)
    result = StreamValidation(trace.valid, trace.failure, trace=trace)
    for fact, k in trace.needed():
        check = _check(ev, fact, k, trace, candidates, recorded, module)
        if check is not None:
            result.checks.append(check)
    if result.failed_checks:
        result.valid = False
        first = min(result.failed_checks, key=lambda c: c.state)
        where = f"step {first.state + 1}" if first.state < len(steps) else "the goal"
        result.failure = result.failure or (f"{where} relies on {fact_text(first.fact)}, which "
                                            f"'{first.stream}' does not certify now")
    return result


def _plan_values(ev, plan: Plan, decode) -> dict[tuple, dict[int, Value]]:
    """Give the plan's objects their recorded values; (stream, inputs, call) -> {output index: object}."""
    groups: dict[tuple, dict[int, Value]] = {}
    for number, step in enumerate(plan.steps, 1):
        for name, entry in (step.values or {}).items():
            if not isinstance(entry, dict) or "value" not in entry:
                continue
            origins = _origins(name, number, entry)
            for origin in origins:
                stream = ev.task.streams.stream(origin.stream)
                if stream is None or not 0 <= origin.output < len(stream.outputs):
                    from ..lang.errors import TampError

                    has = "is not declared" if stream is None else f"has {len(stream.outputs)} outputs"
                    raise TampError(f"the run's value {name!r} of step {number} says it is output {origin.output} "
                                    f"of stream {origin.stream!r}, which {has}")
            known = ev.values.get(name)
            if known is not None and known.origin is None:
                obj = known                      # a problem object: the module's value stands
            else:
                obj = Value(name, decode(entry["value"]), origins[0] if origins else None, 1 if origins else 0)
                ev.values.by_name[name] = obj
            for origin in origins:
                groups.setdefault((origin.stream, origin.inputs, origin.call), {})[origin.output] = obj
    return groups


def _origins(name: str, step: int, entry: dict) -> list[Origin]:
    """Where the run says value `name` came from; a located error when the record is malformed."""
    from ..lang.errors import TampError

    also = entry.get("also", [])
    records = [entry, *also] if isinstance(also, list) else None
    origins = []
    for o in records or ():
        if not isinstance(o, dict) or "stream" not in o:
            continue
        stream, inputs, output, call = o["stream"], o.get("inputs", []), o.get("output", 0), o.get("call", 0)
        if not (isinstance(stream, str) and isinstance(inputs, list) and all(isinstance(i, str) for i in inputs)
                and all(isinstance(n, int) and not isinstance(n, bool) for n in (output, call))):
            records = None
            break
        origins.append(Origin(stream, tuple(inputs), output, call))
    if records is None:
        raise TampError(f"the run's value {name!r} of step {step} is malformed: 'stream' must be a name, "
                        "'inputs' a list of names, 'output' and 'call' whole numbers, 'also' a list")
    return origins


def _recorded_facts(ev, groups) -> dict[Fact, tuple[str, tuple, tuple]]:
    """The certified facts of every recorded stream call: fact -> (stream, inputs, outputs)."""
    out = {}
    for (stream_name, inputs, _), outputs in groups.items():
        stream = ev.task.streams.stream(stream_name)
        if stream is None or len(outputs) != len(stream.outputs):
            continue
        values = tuple(outputs[i] for i in range(len(stream.outputs)))
        b = dict(zip(stream.input_names, inputs))
        b.update(zip(stream.output_names, (v.name for v in values)))
        for atom in stream.certified:
            fact = fact_of(atom, b)
            out[fact] = (stream_name, inputs, tuple(v.name for v in values))
            ev.add_fact(fact, None)
    return out


def _test_candidates(ev) -> dict[Fact, tuple[str, dict]]:
    """Every fact a test or fluent stream could certify about known objects: fact -> (stream, binding)."""
    out = {}
    for s in ev.task.streams.streams:
        if not (s.is_test or s.fluents):
            continue
        for b in list(join(s.domain, ev.facts)):
            for atom in s.certified:
                if s.is_test:
                    out.setdefault(fact_of(atom, b), (s.name, b))
    return out


def _check(ev, fact: Fact, k: int, trace, candidates, recorded, module) -> FactCheck | None:
    task = ev.task
    values = ev.values
    if fact in candidates:
        name, b = candidates[fact]
        stream = task.streams.stream(name)
        if task.code.module is None:
            return FactCheck(fact, k, name, SKIPPED, True)
        args = tuple(values[b[v]].value for v in stream.input_names)
        fluents = None
        if stream.fluents:
            facts = projection(stream, trace.states[min(k, len(trace.states) - 1)].basic)
            fluents = fluent_arguments(facts, values)
        ok = truth(task.code.streams[name], args, fluents, ev.rng)
        return FactCheck(fact, k, name, RETESTED, ok)
    if fact in recorded:
        name, inputs, outputs = recorded[fact]
        hook = _hook(module, name)
        if hook is None:
            return FactCheck(fact, k, name, RECORDED, True)
        args = tuple(values[n].value for n in (*inputs, *outputs))
        return FactCheck(fact, k, name, CHECKED, truth(hook, args))
    if fact in task.init:
        return None
    certifier = ev.certifier.get(fact)
    return FactCheck(fact, k, "a rule" if certifier is None else certifier.stream.name, RECORDED, True)


def _hook(module, stream_name: str) -> Code | None:
    attr = "check_" + stream_name.lower().replace("-", "_")
    target = getattr(module, attr, None)
    return Code.of(stream_name, target, attr) if callable(target) else None



def validate_run_file(run, streams=None, trust_run_code: bool = False) -> StreamValidation:
    """`validate_plan` for a run file read with `tampcli.record.read_run` (see streams.validate_run).

    A run file never decides what code runs: `streams` is code the caller names; `trust_run_code`
    runs what the run attaches (or the module it names); without either, the tests that need code
    are reported as skipped."""
    import contextlib

    from ..lang.errors import TampError
    from .loading import load_texts
    from .stream_code import load_module

    for role in ("domain", "stream"):
        if role not in run.inputs:
            raise TampError(f"{run.path}: the run file has no {role} attachment: it is not a stream run")
    texts = attached_texts(run)
    with contextlib.ExitStack() as stack:
        module = None
        if streams is not None:
            module = load_module(streams)
        elif trust_run_code:
            module = load_module(stack.enter_context(_attached_code(run)))
        task = load_texts(texts, module)
        return validate_plan(task, run.plan)


def attached_texts(run) -> dict[str, tuple[str, str]]:
    """A stream run's attached domain, problem and stream file as `load_texts` takes them: role ->
    (the name messages give it, `run.mcap[domain.pddl]`; its text), for the roles the run attaches."""
    return {role: (f"{run.path}[{run.inputs[role].name}]", run.inputs[role].text)
            for role in ("domain", "problem", "stream") if role in run.inputs}


@contextlib.contextmanager
def _attached_code(run):
    """The run's own code, to import: the attached file in a private folder (with the attached
    scene beside it, where robot stream code looks), removed afterwards; or the module it names."""
    import tempfile
    from pathlib import Path

    from ..lang.errors import TampError

    if "code" not in run.inputs:
        named = run.metadata.get("tamp.run", {}).get("stream_module")
        if not isinstance(named, str) or not named:
            raise TampError(f"{run.path}: --trust-run-code: the run attaches no stream code and names no module")
        yield named
        return
    with tempfile.TemporaryDirectory(prefix="tamp-run-code-") as folder:
        path = Path(folder) / "streams.py"          # names of tamp's choosing: attachment names are never paths
        path.write_text(run.inputs["code"].text, encoding="utf-8")
        if "scene" in run.inputs:
            from ..geometry.streams import SCENE_FILE_NAMES

            (Path(folder) / SCENE_FILE_NAMES[0]).write_text(run.inputs["scene"].text, encoding="utf-8")
        yield str(path)
