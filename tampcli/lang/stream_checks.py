"""Semantic checks of a stream file against its domain (and problem), with located diagnostics.

Errors: a stream output that is also an input, an output that no certified fact mentions,
a variable that is neither input nor output, an input that no :domain fact constrains (the
stream could never be instantiated), a fact of an unknown predicate or of the wrong arity,
a certified fact of a predicate that actions change, :fluents naming a predicate no action
changes, a function the domain uses that nothing declares.

Leniencies, as PDDLStream's users expect (see docs/streams.md): predicates that only the
stream file and the initial state use need no declaration in the domain (their arity is
taken from their first use), `total-cost` may be used without `:action-costs`, and `@name`
constants need no declaration (the stream code maps them to values).
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from .checks import _did_you_mean, _Locator
from .errors import Reporter
from .model import (
    AndEffect, Atom, Domain, ForallEffect, FunctionTerm, Not, NumericEffect, Problem, WhenEffect, function_terms,
    is_variable,
)

if TYPE_CHECKING:   # annotations only: HTN grounding imports this module for changed_predicates
    from .stream_model import StreamFile


def changed_predicates(domain: Domain) -> frozenset[str]:
    """Predicates some action effect adds or deletes."""
    out: set[str] = set()

    def visit(e):
        if isinstance(e, Atom):
            out.add(e.predicate)
        elif isinstance(e, Not):
            visit(e.formula)
        elif isinstance(e, AndEffect):
            for part in e.parts:
                visit(part)
        elif isinstance(e, (ForallEffect, WhenEffect)):
            visit(e.body)

    for action in domain.actions:
        visit(action.effect)
    return frozenset(out)


def function_uses(domain: Domain) -> list[FunctionTerm]:
    """Every numeric function term the domain's actions read (costs and comparisons)."""
    out: list[FunctionTerm] = []

    def effect(e):
        if isinstance(e, NumericEffect):
            out.extend(function_terms(e.value))
        elif isinstance(e, AndEffect):
            for part in e.parts:
                effect(part)
        elif isinstance(e, ForallEffect):
            effect(e.body)
        elif isinstance(e, WhenEffect):
            out.extend(function_terms(e.condition))
            effect(e.body)

    for action in domain.actions:
        out.extend(function_terms(action.precondition))      # only comparisons hold terms
        effect(action.effect)
    return out


class _StreamChecker:
    def __init__(self, domain: Domain, streams: StreamFile, reporter: Reporter, problem: Problem | None,
                 alone: bool = False):
        self.domain, self.streams, self.reporter, self.problem = domain, streams, reporter, problem
        self.alone = alone        # no domain at hand: its predicates are unknown, not missing
        self.locate = _Locator(reporter.sources)
        self.declared = {p.name: p.arity for p in domain.predicates}
        self.changed = changed_predicates(domain)
        self.certified = streams.certified_predicates()
        self.initial = {a.predicate for a in problem.init} if problem is not None else None
        self.arity: dict[str, int] = dict(self.declared)
        self._seen: set = set()

    def error(self, loc, message, context=(), hint=None):
        if (loc, message) not in self._seen:
            self._seen.add((loc, message))
            self.reporter.error(loc, message, context=context, hint=hint)

    def warn(self, loc, message, context=(), hint=None):
        if (loc, message) not in self._seen:
            self._seen.add((loc, message))
            self.reporter.warn(loc, message, context=context, hint=hint)

    # ------------------------------------------------------------ atoms
    def check_atom(self, atom: Atom, variables: set[str], keyword: str, context, certified: bool = False):
        if atom.predicate == "=":
            return
        name_loc = self.locate.element(atom.loc, 0)
        arity = self.arity.get(atom.predicate)
        if arity is None:
            self.arity[atom.predicate] = len(atom.args)   # the first use declares it
        elif arity != len(atom.args):
            where = "the domain declares it" if atom.predicate in self.declared else "it is first used"
            self.error(name_loc, f"predicate '{atom.predicate}' takes {arity} argument(s) ({where} so), "
                                 f"but {len(atom.args)} are given here", context)
        if certified and atom.predicate in self.changed:
            self.error(name_loc, f"'{atom.predicate}' is certified here, but actions change it", context,
                       hint="streams certify static facts; give the state-dependent part to the action")
        if keyword == ":domain" and atom.predicate not in self.declared and atom.predicate not in self.certified:
            self.unknown(atom.predicate, name_loc, context)
        for i, term in enumerate(atom.args):
            if is_variable(term) and term not in variables:
                self.error(self.locate.element(atom.loc, i + 1),
                           f"variable '{term}' in {keyword} is neither an input nor an output", context,
                           hint=_did_you_mean(term, variables))

    def unknown(self, predicate: str, loc, context):
        """A :domain fact that neither the domain nor a stream declares: an error when the initial
        state has none either, a warning without a problem at hand (its :init may have them)."""
        if self.alone or (self.initial is not None and predicate in self.initial):
            return
        candidates = set(self.declared) | set(self.certified) | set(self.initial or ())
        hint = _did_you_mean(predicate, candidates)
        if self.initial is None:
            self.warn(loc, f"predicate '{predicate}' is declared neither by the domain nor by a stream: only "
                           "the initial state can make it true", context, hint=hint)
            return
        self.error(loc, f"unknown predicate '{predicate}': the domain does not declare it, no stream certifies it "
                        "and the initial state has none", context, hint=hint)

    def check_unique(self, kind: str, items, context):
        first: dict[str, object] = {}
        for item in items:
            if item.name in first:
                self.error(item.loc, f"{kind} '{item.name}' is declared twice", context)
            first.setdefault(item.name, item)

    # ------------------------------------------------------------ items
    def check_streams(self):
        ctx_file = (f"in stream file '{self.streams.name}'",)
        self.check_unique("stream", self.streams.streams, ctx_file)
        for s in self.streams.streams:
            ctx = (f"in stream '{s.name}'",)
            inputs = set(s.input_names)
            self.check_unique("input", s.inputs, ctx)
            self.check_unique("output", s.outputs, ctx)
            for out in s.outputs:
                if out.name in inputs:
                    self.error(out.loc, f"output '{out.name}' is also an input", ctx,
                               hint="an output is a new value the stream makes; rename it")
            for a in s.domain:
                self.check_atom(a, inputs, ":domain", ctx)
            variables = inputs | set(s.output_names)
            for a in s.certified:
                self.check_atom(a, variables, ":certified", ctx, certified=True)
            mentioned = {t for a in s.certified for t in a.args}
            for out in s.outputs:
                if out.name not in mentioned and out.name not in inputs:
                    self.error(out.loc, f"output '{out.name}' is in no :certified fact", ctx,
                               hint="nothing could use the value: certify a fact about it")
            constrained = {t for a in s.domain for t in a.args}
            for inp in s.inputs:
                if inp.name not in constrained:
                    self.error(inp.loc, f"input '{inp.name}' is in no :domain fact, so the stream cannot be "
                                        "instantiated", ctx, hint=f"add a fact such as (conf {inp.name})")
            for fluent in () if self.alone else s.fluents:
                if fluent not in self.declared:
                    self.error(s.loc, f"fluent '{fluent}' is not a predicate of the domain", ctx,
                               hint=_did_you_mean(fluent, self.declared))
                elif fluent not in self.changed:
                    self.warn(s.loc, f"fluent '{fluent}' is a predicate no action changes", ctx,
                              hint="static facts need not be :fluents; use :domain")

    def check_rules(self):
        for i, r in enumerate(self.streams.rules, 1):
            ctx = (f"in rule {i}",)
            variables = set(r.input_names) | {t for a in r.domain for t in a.args}
            for a in r.domain:
                self.check_atom(a, variables, ":domain", ctx)
            for a in r.certified:
                self.check_atom(a, variables, ":certified", ctx, certified=True)

    def check_externals(self):
        domain_functions = {f.name: f for f in self.domain.functions}
        for kind, items in (("function", self.streams.functions), ("predicate", self.streams.predicates)):
            self.check_unique(kind, items, (f"in stream file '{self.streams.name}'",))
            for f in items:
                ctx = (f"in {kind} '{f.name}'",)
                params = set(f.input_names)
                for a in f.domain:
                    self.check_atom(a, params, ":domain", ctx)
                declared = domain_functions.get(f.name) if kind == "function" else None
                if declared is not None and declared.arity != len(f.params):
                    self.error(f.loc, f"function '{f.name}' takes {declared.arity} argument(s) in the domain, "
                                      f"but {len(f.params)} here", ctx)
                if kind == "predicate" and f.name in self.changed:
                    self.error(f.loc, f"'{f.name}' is decided by code, but actions change it", ctx)
        stream_functions = {f.name for f in self.streams.functions}
        values = {n.fluent.name for n in self.problem.numeric_init} if self.problem is not None else set()
        for term in function_uses(self.domain):
            if term.name == "total-cost":
                continue
            if term.name not in domain_functions and term.name not in stream_functions:
                self.error(self.locate.element(term.loc, 0),
                           f"function '{term.name}' is used in the domain but declared neither there nor "
                           "in the stream file", (f"in domain '{self.domain.name}'",),
                           hint=_did_you_mean(term.name, set(domain_functions) | stream_functions)
                           or f"add (:function ({term.name} ...) DOMAIN) to the stream file")
            elif self.problem is not None and term.name not in stream_functions and term.name not in values:
                self.warn(self.locate.element(term.loc, 0),
                          f"function '{term.name}' has no value: no stream function computes it and the "
                          "problem's :init gives none", (f"in domain '{self.domain.name}'",),
                          hint="actions that use it are never applicable")

    def check_optimizers(self):
        for o in self.streams.optimizers:
            self.warn(o.loc, f"optimizer '{o.name}' is parsed but tamp does not plan with optimizers",
                      (f"in stream file '{self.streams.name}'",),
                      hint="write its variables as streams to plan with them")


def check_streams(domain: Domain | None, streams: StreamFile, reporter: Reporter,
                  problem: Problem | None = None) -> None:
    """Report every problem found in a stream file, read against its (checked) domain and problem;
    without a domain (None), only what the file says of itself."""
    checker = _StreamChecker(domain or Domain(streams.name), streams, reporter, problem, alone=domain is None)
    checker.check_streams()
    checker.check_rules()
    checker.check_externals()
    checker.check_optimizers()


def stream_problem_options(streams: StreamFile) -> dict:
    """The options of `check_problem` for a PDDLStream problem: its stream predicates, objects from :init."""
    return {"extra_predicates": streams.predicate_arities(), "objects_from_init": True}
