"""The typed, immutable model of PDDLStream stream files.

A stream file declares how facts about values that no finite object list holds (poses,
configurations, trajectories) come into being:

* a *stream* maps input objects that satisfy its `domain` facts to new output objects
  and `certified` facts about inputs and outputs; with no outputs it is a *test*;
* a *function* `(F ?x ...)` is a cost that code evaluates, used by the domain as
  `(increase (total-cost) (F ...))`;
* an *external predicate* is a fact that code decides, on demand;
* a *rule* is a stream without code: its certified facts hold whenever its domain does;
* an *optimizer* (PDDLStream's solver interface) is kept only so that such files load.

As in `model.py`: names lower case, terms plain strings, locations ignored by equality.
Formulas are conjunctions of atoms here (PDDLStream allows nothing else), kept as tuples.
"""
from __future__ import annotations

from dataclasses import dataclass

from .model import Atom, Loc, TypedName, loc_field


def _variables(params: tuple[TypedName, ...]) -> tuple[str, ...]:
    return tuple(p.name for p in params)


@dataclass(frozen=True, slots=True)
class StreamDef:
    """`(:stream name :inputs (...) :domain (and ...) [:fluents (...)] :outputs (...) :certified (and ...))`."""
    name: str
    inputs: tuple[TypedName, ...]
    domain: tuple[Atom, ...]
    outputs: tuple[TypedName, ...]
    certified: tuple[Atom, ...]
    fluents: tuple[str, ...] = ()        # predicates of the current state the code also receives
    loc: Loc | None = loc_field()

    @property
    def is_test(self) -> bool:
        return not self.outputs

    @property
    def input_names(self) -> tuple[str, ...]:
        return _variables(self.inputs)

    @property
    def output_names(self) -> tuple[str, ...]:
        return _variables(self.outputs)


@dataclass(frozen=True, slots=True)
class CodeDecided:
    """`(:KIND (NAME ?x ...) DOMAIN)`: something code evaluates for inputs where DOMAIN holds."""
    name: str
    params: tuple[TypedName, ...]
    domain: tuple[Atom, ...]
    loc: Loc | None = loc_field()

    @property
    def input_names(self) -> tuple[str, ...]:
        return _variables(self.params)


@dataclass(frozen=True, slots=True)
class StreamFunction(CodeDecided):
    """`(:function (F ?x ...) DOMAIN)`: a numeric function (a cost)."""


@dataclass(frozen=True, slots=True)
class ExternalPredicate(CodeDecided):
    """`(:predicate (P ?x ...) DOMAIN)`: a fact decided by code, on demand."""


@dataclass(frozen=True, slots=True)
class StreamRule:
    """`(:rule :inputs (...) :domain ... :certified ...)`: certified facts follow from the domain facts."""
    inputs: tuple[TypedName, ...]
    domain: tuple[Atom, ...]
    certified: tuple[Atom, ...]
    loc: Loc | None = loc_field()

    @property
    def input_names(self) -> tuple[str, ...]:
        return _variables(self.inputs)


@dataclass(frozen=True, slots=True)
class OptimizerPart:
    """One `(:variables ...)` or `(:constraint ...)` of an optimizer, with its keyword items."""
    kind: str                                # "variables" | "constraint"
    head: tuple[str, ...] | Atom             # the variables, or the constraint's atom
    items: tuple[tuple[str, tuple], ...]     # (keyword, payload) as written
    loc: Loc | None = loc_field()


@dataclass(frozen=True, slots=True)
class OptimizerDef:
    name: str
    parts: tuple[OptimizerPart, ...]
    objective: str | None = None
    loc: Loc | None = loc_field()


@dataclass(frozen=True, slots=True)
class StreamFile:
    name: str
    streams: tuple[StreamDef, ...] = ()
    functions: tuple[StreamFunction, ...] = ()
    predicates: tuple[ExternalPredicate, ...] = ()
    rules: tuple[StreamRule, ...] = ()
    optimizers: tuple[OptimizerDef, ...] = ()
    loc: Loc | None = loc_field()

    def stream(self, name: str) -> StreamDef | None:
        for s in self.streams:
            if s.name == name:
                return s
        return None

    def predicate_arities(self) -> dict[str, int]:
        """Every predicate the file mentions, name -> arity (first use wins)."""
        out: dict[str, int] = {}
        for s in self.streams:
            for a in (*s.domain, *s.certified):
                out.setdefault(a.predicate, len(a.args))
        for r in self.rules:
            for a in (*r.domain, *r.certified):
                out.setdefault(a.predicate, len(a.args))
        for f in (*self.functions, *self.predicates):
            for a in f.domain:
                out.setdefault(a.predicate, len(a.args))
        for p in self.predicates:
            out.setdefault(p.name, len(p.params))
        out.pop("=", None)
        return out

    def certified_predicates(self) -> frozenset[str]:
        """Predicates that streams or rules make true (or that code decides)."""
        names = {a.predicate for s in self.streams for a in s.certified}
        names.update(a.predicate for r in self.rules for a in r.certified)
        names.update(p.name for p in self.predicates)
        return frozenset(names)
