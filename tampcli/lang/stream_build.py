"""The lark transformer for stream files: the PDDL builder's atoms and formulas, plus streams.

The grammar lets the keyword items of a stream come in any order; this builder says, at the
stream, which one is missing or given twice, and that a :domain or :certified is not a
conjunction of atoms (the only formulas PDDLStream gives a meaning there).
"""
from __future__ import annotations

from .build import ModelBuilder, _alias_imported_rules
from .errors import Diagnostic, SourceError
from .model import And, Atom, Loc
from .stream_model import (
    ExternalPredicate, OptimizerDef, OptimizerPart, StreamDef, StreamFile, StreamFunction, StreamRule,
)

# keyword -> may a stream leave it out?
_STREAM_KEYS = {":inputs": True, ":domain": True, ":fluents": True, ":outputs": True, ":certified": False}
_RULE_KEYS = {":inputs": True, ":domain": False, ":certified": False}


def _is_empty(item) -> bool:
    """The builder's `()` placeholder (a plain tuple; model nodes are dataclasses)."""
    return type(item) is tuple and len(item) == 2 and item[0] == "empty"


class _Part(tuple):
    """(keyword, loc, payload) for one keyword item of a stream, rule or optimizer part."""


class StreamBuilder(ModelBuilder):
    # ------------------------------------------------------------ keyword items
    def _conjunction(self, item, keyword: str, loc: Loc) -> tuple[Atom, ...]:
        """The atoms of `(and a b ...)`, `a` or `()`; a located error for anything else."""
        if _is_empty(item):
            return ()
        parts = item.parts if isinstance(item, And) else (item,)
        out = []
        for part in parts:
            if isinstance(part, And):
                out.extend(self._conjunction(part, keyword, loc))
            elif isinstance(part, Atom):
                out.append(part)
            else:
                where = getattr(part, "loc", None) or loc
                raise SourceError(Diagnostic(
                    where, f"{keyword} must be a conjunction of atoms, not a {type(part).__name__.lower()} formula",
                    hint="PDDLStream facts about stream inputs and outputs are plain atoms: (and (p ?x) (q ?x ?y))"))
        return tuple(out)

    def _keyword_part(self, keyword: str, c):
        item = c[0] if c else ("empty", None)
        loc = getattr(item, "loc", None)
        if _is_empty(item):
            loc = item[1]
        return _Part((keyword, loc, self._conjunction(item, keyword, loc)))

    def inputs(self, c):
        return _Part((":inputs", self._loc(c[0]), c[1]))

    def outputs(self, c):
        return _Part((":outputs", self._loc(c[0]), c[1]))

    def fluents(self, c):
        return _Part((":fluents", self._loc(c[0]), tuple(str(t) for t in c[1:-1])))

    def stream_domain(self, c):
        return self._keyword_part(":domain", c)

    def certified(self, c):
        return self._keyword_part(":certified", c)

    def graph(self, c):
        return self._keyword_part(":graph", c)

    def necessary(self, c):
        return self._keyword_part(":necessary", c)

    def _parts(self, parts, allowed: dict[str, bool], what: str, loc: Loc) -> dict:
        seen: dict[str, tuple] = {}
        for keyword, ploc, payload in parts:
            if keyword not in allowed:
                raise SourceError(Diagnostic(ploc or loc, f"{keyword} is not an item of {what}",
                                             expected=" ".join(allowed)))
            if keyword in seen:
                raise SourceError(Diagnostic(ploc or loc, f"{keyword} is given twice in {what}"))
            seen[keyword] = payload
        for keyword, optional in allowed.items():
            if not optional and keyword not in seen:
                raise SourceError(Diagnostic(loc, f"{what} has no {keyword}", expected=keyword))
        return seen

    # ------------------------------------------------------------ items
    def stream(self, c):
        name, loc = str(c[1]), self._loc(c[0])
        parts = self._parts(c[2:-1], _STREAM_KEYS, f"stream '{name}'", loc)
        return StreamDef(name, parts.get(":inputs", ()), parts.get(":domain", ()), parts.get(":outputs", ()),
                         parts[":certified"], parts.get(":fluents", ()), loc)

    def rule(self, c):
        loc = self._loc(c[0])
        parts = self._parts(c[1:-1], _RULE_KEYS, "a rule", loc)
        return StreamRule(parts.get(":inputs", ()), parts[":domain"], parts[":certified"], loc)

    def _external(self, c, cls, keyword):
        skeleton = c[1]
        loc = self._loc(c[0])
        domain = self._conjunction(c[2], keyword, loc) if len(c) > 3 else ()
        return cls(skeleton[1], skeleton[2], domain, loc)

    def function(self, c):
        return self._external(c, StreamFunction, "the domain of a :function")

    def predicate(self, c):
        return self._external(c, ExternalPredicate, "the domain of a :predicate")

    # ------------------------------------------------------------ optimizers (parsed, not planned with)
    def variables(self, c):
        items = tuple((k, p) for k, _, p in c[4:-1])
        return OptimizerPart("variables", tuple(v.name for v in c[2]), items, self._loc(c[0]))

    def constraint(self, c):
        items = tuple((k, p) for k, _, p in c[2:-1])
        return OptimizerPart("constraint", c[1], items, self._loc(c[0]))

    def objective(self, c):
        return ("objective", str(c[1]))

    def optimizer(self, c):
        parts = [p for p in c[2:-1] if isinstance(p, OptimizerPart)]
        objectives = [p[1] for p in c[2:-1] if isinstance(p, tuple) and not isinstance(p, OptimizerPart)]
        return OptimizerDef(str(c[1]), tuple(parts), objectives[-1] if objectives else None, self._loc(c[0]))

    # ------------------------------------------------------------ the file
    def stream_file(self, c):
        streams, functions, predicates, rules, optimizers = [], [], [], [], []
        kinds = {StreamDef: streams, StreamFunction: functions, ExternalPredicate: predicates, StreamRule: rules,
                 OptimizerDef: optimizers}
        for item in c[4:-1]:
            kinds[type(item)].append(item)
        return StreamFile(str(c[2]), tuple(streams), tuple(functions), tuple(predicates), tuple(rules),
                          tuple(optimizers), self._loc(c[0]))

    def start(self, c):
        return c[0]


_alias_imported_rules(StreamBuilder)
