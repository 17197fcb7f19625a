"""Semantic checks of a parsed domain and problem, with located, worded diagnostics.

One pass finds every error it can (up to the Reporter's limit): undefined names, wrong
arity, unbound variables, arguments whose types can never match, duplicate definitions,
features used without their requirement. Anything Fast Downward accepts in practice
(a missing requirement, a problem naming another domain, a constant redeclared as an
object) is a warning, and an error only under --strict.

The model keeps the location of each expression's '(' and of each declared name; where
a message is about one argument or one type name, its location is found in the source
text (`Reporter.sources`), falling back to the enclosing expression when the text is
not at hand.
"""
from __future__ import annotations

import re
from functools import lru_cache

from .errors import Reporter
from .model import (
    NUMBER,
    OBJECT,
    Action,
    And,
    AndEffect,
    Arithmetic,
    Atom,
    Comparison,
    DerivedPredicate,
    Domain,
    Exists,
    Forall,
    ForallEffect,
    FunctionTerm,
    Imply,
    Loc,
    Not,
    NumericEffect,
    Or,
    Problem,
    TypedName,
    WhenEffect,
    is_variable,
)

# --------------------------------------------------------------------------- requirements

TOTAL_TIME = "total-time"      # predefined by PDDL 2.1 (a plan's makespan)

REQUIREMENT_IMPLIES = {
    ":adl": (":strips", ":typing", ":disjunctive-preconditions", ":equality", ":quantified-preconditions",
             ":conditional-effects"),
    ":quantified-preconditions": (":existential-preconditions", ":universal-preconditions"),
    ":fluents": (":numeric-fluents", ":object-fluents"),
    ":timed-initial-literals": (":durative-actions",),
}
SUPPORTED_REQUIREMENTS = {
    ":strips", ":typing", ":negative-preconditions", ":disjunctive-preconditions", ":equality",
    ":existential-preconditions", ":universal-preconditions", ":quantified-preconditions",
    ":conditional-effects", ":adl", ":derived-predicates", ":action-costs", ":numeric-fluents", ":fluents",
}
# HDDL's own requirements (tampcli/lang/hddl_checks.py): known, but not PDDL's
HTN_REQUIREMENTS = frozenset({":hierarchy", ":method-preconditions"})
# PDDL requirements tamp knows by name but does not plan with
UNSUPPORTED_REQUIREMENTS = {
    ":object-fluents", ":durative-actions", ":duration-inequalities", ":continuous-effects",
    ":timed-initial-literals", ":preferences", ":constraints",
}


def expand_requirements(names) -> frozenset[str]:
    """The requirements named plus everything they imply."""
    out, todo = set(), list(names)
    while todo:
        r = todo.pop()
        if r not in out:
            out.add(r)
            todo.extend(REQUIREMENT_IMPLIES.get(r, ()))
    return frozenset(out)


def _did_you_mean(name: str, candidates) -> str | None:
    import difflib

    close = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    return f"did you mean '{close[0]}'?" if close else None


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" if n == 1 else f"{n} {word}s"


def _first_at(loc: Loc | None) -> str:
    return f" (first at line {loc.line}, column {loc.col})" if loc else ""


def _type_text(types: tuple[str, ...]) -> str:
    return f"'{types[0]}'" if len(types) == 1 else f"'(either {' '.join(types)})'"


# --------------------------------------------------------------------------- locations in the source text

# compiled when first needed (re keeps it): only a message about an argument or a type name looks
_SOURCE_TOKEN = r";[^\n]*|[()]|[^\s();]+"


def closure(start: str, step: dict[str, set[str]]) -> frozenset[str]:
    """`start` and every name `step` leads to from it, step after step (a cycle does not loop)."""
    seen, todo = {start}, [start]
    while todo:
        for nxt in step.get(todo.pop(), ()):
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    return frozenset(seen)


class _Locator:
    """Finds the locations the model does not keep (arguments, type names) in the source text."""

    def __init__(self, sources: dict[str, str]):
        self._sources = sources
        self._texts: dict[str, tuple[str, list[int]]] = {}

    def _text(self, file: str):
        if file not in self._texts:
            text = self._sources.get(file)
            if text is None:
                self._texts[file] = None
            else:
                text = text.removeprefix("\ufeff")  # the parser's columns do not count a BOM
                starts = [0]
                pos = text.find("\n")
                while pos >= 0:
                    starts.append(pos + 1)
                    pos = text.find("\n", pos + 1)
                self._texts[file] = (text, starts)
        return self._texts[file]

    def _offset(self, loc: Loc):
        entry = self._text(loc.file)
        if entry is None or loc.line > len(entry[1]):
            return None, None
        text, starts = entry
        return text, starts[loc.line - 1] + loc.col - 1

    def _loc(self, file: str, offset: int) -> Loc:
        starts = self._text(file)[1]
        from bisect import bisect_right   # (a module of its own to load: only an error's location needs it)

        line = bisect_right(starts, offset)
        return Loc(file, line, offset - starts[line - 1] + 1)

    def _tokens_at(self, loc: Loc | None, opening: bool = False):
        """(token, offset) from `loc` on, '(' and ')' and words, comments skipped; None without the text.

        With `opening`, None also when no '(' stands at `loc` (the model's loc is then all there is).
        """
        if loc is None:
            return None
        text, offset = self._offset(loc)
        if text is None or offset >= len(text) or (opening and text[offset] != "("):
            return None
        return ((m.group(), m.start()) for m in re.compile(_SOURCE_TOKEN).finditer(text, offset) if m.group()[0] != ";")

    def element(self, loc: Loc | None, index: int) -> Loc | None:
        """Where the index-th element inside the expression opened at `loc` stands (0 = its head)."""
        tokens = self._tokens_at(loc, opening=True)
        if tokens is None:
            return loc
        depth, seen = 0, -1
        for tok, where in tokens:
            if tok == ")":
                depth -= 1
                if depth == 0:
                    break
                continue
            if tok == "(":
                depth += 1
            if (depth == 2) if tok == "(" else (depth == 1):  # a child expression or a word of its own
                seen += 1
                if seen == index:
                    return self._loc(loc.file, where)
        return loc

    def type_name(self, name_loc: Loc | None, type_name: str) -> Loc | None:
        """Where `type_name` stands in the '- type' annotation that follows the name at `name_loc`."""
        tokens = self._tokens_at(name_loc)
        if tokens is None:
            return name_loc
        for tok, _ in tokens:
            if tok in "()":
                return name_loc
            if tok == "-":
                break
        for tok, where in tokens:
            if tok.lower() == type_name:
                return self._loc(name_loc.file, where)
            if tok == ")":
                break
        return name_loc

    def word(self, within: Loc | None, word: str) -> Loc | None:
        """Where `word` first stands inside the expression opened at `within`."""
        tokens = self._tokens_at(within)
        if tokens is None:
            return within
        depth = 0
        for tok, where in tokens:
            if tok == "(":
                depth += 1
            elif tok == ")":
                depth -= 1
                if depth <= 0:
                    break
            elif tok.lower() == word:
                return self._loc(within.file, where)
        return within


# --------------------------------------------------------------------------- the type hierarchy


class _Types:
    """Declared types and their parents; subtype and overlap questions, cached."""

    def __init__(self, domain: Domain):
        self.parents: dict[str, set[str]] = {OBJECT: set()}
        for t in domain.types:
            if t.name == OBJECT:
                continue
            self.parents.setdefault(t.name, set()).update(t.parents)
        # a parent named but never declared is a type of its own (as Fast Downward takes it)
        for parents in list(self.parents.values()):
            for p in parents:
                self.parents.setdefault(p, {OBJECT})
        for name, parents in self.parents.items():
            if name != OBJECT and not parents:
                parents.add(OBJECT)
        self.children: dict[str, set[str]] = {t: set() for t in self.parents}
        for name, parents in self.parents.items():
            for p in parents:
                self.children[p].add(name)
        self._ancestors = lru_cache(maxsize=None)(self._closure_up)
        self._descendants = lru_cache(maxsize=None)(self._closure_down)

    def declared(self, name: str) -> bool:
        return name in self.parents or name == NUMBER

    def _closure_up(self, name: str) -> frozenset[str]:
        return closure(name, self.parents) | {OBJECT}

    def _closure_down(self, name: str) -> frozenset[str]:
        return closure(name, self.children)

    def is_subtype(self, types: tuple[str, ...], of: tuple[str, ...]) -> bool:
        """Every object of one of `types` is an object of one of `of`."""
        return all(any(o in self._ancestors(t) for o in of) for t in types)

    def overlap(self, types: tuple[str, ...], other: tuple[str, ...]) -> bool:
        """Some object could be of one of `types` and of one of `other` at once."""
        return any(self._descendants(a) & self._descendants(b) for a in types for b in other)

    def cycles(self) -> list[list[str]]:
        """Groups of types declared, through their parents, as subtypes of one another."""
        cyclic = [t for t, parents in self.parents.items() if any(t in closure(p, self.parents) for p in parents)]
        groups, grouped = [], set()
        for t in cyclic:
            if t not in grouped:
                group = [u for u in cyclic if u in closure(t, self.parents) and t in closure(u, self.parents)]
                grouped.update(group)
                groups.append(group)
        return groups


# --------------------------------------------------------------------------- the checker


class _Scope:
    """What a formula may refer to: variables bound so far, and where the formula stands.

    (Plain classes, these two: making a dataclass costs every process that checks a file more
    than the checks of a small task.)
    """
    __slots__ = ("variables", "context", "binder")

    def __init__(self, variables: dict[str, tuple[str, ...]], context: tuple[str, ...], binder: str):
        self.variables = variables
        self.context = context
        self.binder = binder                 # who binds variables here, for the unbound-variable message

    def bind(self, params: tuple[TypedName, ...]) -> _Scope:
        return _Scope({**self.variables, **{p.name: p.types for p in params}}, self.context, self.binder)

    def within(self, *context: str) -> _Scope:
        return _Scope(self.variables, self.context + context, self.binder)


class _Checker:
    """One run of the semantic checks over a domain (and problem), reporting to `reporter`."""

    def __init__(self, domain: Domain, reporter: Reporter, problem: Problem | None = None,
                 requirements: frozenset[str] = frozenset(), extra_predicates: dict[str, int] | None = None):
        self.domain = d = domain
        self.reporter = reporter
        self.problem = problem
        self.requirements = requirements
        self.names: dict[str, tuple[str, ...]] = {}            # constants (and objects)
        self.extra_predicates = extra_predicates if extra_predicates is not None else {}
        self.types = _Types(d)
        self.predicates = {}
        for p in d.predicates:
            self.predicates.setdefault(p.name, p)
        self.functions = {}
        for f in d.functions:
            self.functions.setdefault(f.name, f)
        self.derived = {a.predicate for a in d.axioms}
        self.locate = _Locator(self.reporter.sources)
        self._seen: set[tuple] = set()
        self._warned_requirements: set[str] = set()
        self._match_cache: dict[tuple, bool] = {}
        self._admitted_arguments: dict[str, tuple] = {}     # predicate -> the names each argument admits
        self._admitted_names: dict[tuple, frozenset] = {}    # parameter types -> the names they admit
        self._names_by_types: dict[tuple, list] | None = None   # made once :objects are all read
        self._effective: dict[tuple, tuple] = {}
        self._pddl12_type_predicates: set[str] = set()
        for c in d.constants:
            self.names.setdefault(c.name, c.types)

    # ------------------------------------------------------------ reporting
    @property
    def full(self) -> bool:
        return self.reporter.error_count >= self.reporter.limit

    def error(self, loc, message, context=(), hint=None):
        key = (loc, message)
        if key in self._seen:
            return
        self._seen.add(key)
        self.reporter.error(loc, message, context=context, hint=hint)

    def warn(self, loc, message, context=(), hint=None, strict_error=True):
        key = (loc, message)
        if key in self._seen:
            return
        self._seen.add(key)
        self.reporter.warn(loc, message, context=context, hint=hint, strict_error=strict_error)

    def need(self, alternatives: tuple[str, ...], feature: str, loc, context=()):
        """Warn (once per requirement and file) that a feature is used without its requirement."""
        for r in alternatives:
            if r in self.requirements:
                return
        first = alternatives[0]
        if first in self._warned_requirements:
            return
        self._warned_requirements.add(first)
        either = " or ".join(alternatives)
        self.warn(loc, f"{feature} used without the requirement {either}", context,
                  hint=f"add {first} to :requirements (Fast Downward accepts the file without it)")

    # ------------------------------------------------------------ declarations
    def check_requirements(self, requirements, section_loc, context):
        for r in requirements:
            if r in SUPPORTED_REQUIREMENTS:
                continue
            loc = self.locate.word(section_loc, r)     # (looked for in the text only for a warning)
            if r in UNSUPPORTED_REQUIREMENTS:
                self.warn(loc, f"requirement '{r}' is not supported by tamp", context)
            elif r in HTN_REQUIREMENTS:  # HDDL files drop them before these checks: this one is read as PDDL
                self.warn(loc, f"requirement '{r}' is HDDL's (hierarchical planning), but this file is read as "
                               "PDDL", context, hint="an HDDL file ends in .hddl or declares tasks or methods")
            else:
                known = SUPPORTED_REQUIREMENTS | UNSUPPORTED_REQUIREMENTS | HTN_REQUIREMENTS
                self.warn(loc, f"unknown requirement '{r}'", context, hint=_did_you_mean(r, known))

    def check_type_names(self, typed: TypedName, context):
        for t in typed.types:
            if self.types.declared(t):
                continue
            loc = self.locate.type_name(typed.loc, t)
            pred = self.predicates.get(t)
            if pred is not None and pred.arity == 1:
                # PDDL 1.2 lets a unary predicate stand for a type (miconic-fulladl's IPC-2000 original)
                if t not in self._pddl12_type_predicates:
                    self._pddl12_type_predicates.add(t)
                    self.warn(loc, f"the unary predicate '{t}' is used as a type (PDDL 1.2 style)", context,
                              hint=f"declare '{t}' in :types, or add ({t} {typed.name}) to the formula")
                continue
            self.error(loc, f"undefined type '{t}'", context,
                       hint=_did_you_mean(t, self.types.parents) or "declare it in :types")
        if typed.types != (OBJECT,):
            self.need((":typing",), "a typed name", typed.loc, context)

    def effective_types(self, types: tuple[str, ...]) -> tuple[str, ...]:
        """The types for matching: undeclared ones (already reported) and predicate-types count as 'object'."""
        known = self._effective.get(types)
        if known is None:
            known = self._effective[types] = types if all(t in self.types.parents for t in types) else (OBJECT,)
        return known

    def check_unique(self, kind: str, named, name_loc, context, verb="declared"):
        """An error for each name defined again; `name_loc(item)` is where its name stands,
        `context` a tuple or a function of the item."""
        first = {}
        for item in named:
            if item.name in first:      # (the names are looked for in the text only then)
                where = context(item) if callable(context) else context
                self.error(name_loc(item), f"{kind} '{item.name}' is {verb} twice"
                                           f"{_first_at(name_loc(first[item.name]))}", where)
            else:
                first[item.name] = item

    def check_declarations(self):
        d = self.domain
        ctx = (f"in domain '{d.name}'",)
        sections = dict(d.section_locs)
        self.check_requirements(d.requirements, sections.get(":requirements"), ctx + ("in :requirements",))
        if d.types:
            self.need((":typing",), "a :types section", sections.get(":types"), ctx)

        type_ctx = ctx + ("in :types",)
        declared: dict[tuple, TypedName] = {}
        for t in d.types:
            key = (t.name, t.parents)
            if key in declared:
                self.warn(t.loc, f"type '{t.name}' is declared twice with the same parent"
                                 f"{_first_at(declared[key].loc)}", type_ctx,
                          strict_error=False)
            declared.setdefault(key, t)
        for cycle in self.types.cycles():
            loc = next((x.loc for x in d.types if x.name in cycle), None)
            if len(cycle) == 1:
                self.error(loc, f"type '{cycle[0]}' is declared as a subtype of itself", type_ctx)
            else:
                names = ", ".join(f"'{t}'" for t in cycle[:-1]) + f" and '{cycle[-1]}'"
                self.error(loc, f"types {names} are declared as subtypes of each other", type_ctx)

        for c in d.constants:
            self.check_type_names(c, ctx + ("in :constants",))
        self.check_unique("constant", d.constants, lambda c: c.loc, ctx + ("in :constants",))

        pctx = ctx + ("in :predicates",)
        self.check_unique("predicate", d.predicates, lambda p: self.locate.element(p.loc, 0), pctx)
        for p in d.predicates:
            for param in p.params:  # the same variable twice is positional (logistics00): no error
                self.check_type_names(param, pctx + (f"in predicate '{p.name}'",))

        fctx = ctx + ("in :functions",)
        self.check_unique("function", d.functions, lambda f: self.locate.element(f.loc, 0), fctx)
        for f in d.functions:
            name_loc = self.locate.element(f.loc, 0)
            if f.name in self.predicates:
                self.error(name_loc, f"'{f.name}' is declared both as a predicate and as a function", fctx)
            if f.type != NUMBER and not self.types.declared(f.type):
                self.error(f.loc, f"undefined type '{f.type}' for the value of function '{f.name}'", fctx,
                           hint=_did_you_mean(f.type, self.types.parents))
            for param in f.params:
                self.check_type_names(param, fctx + (f"in function '{f.name}'",))
            if f.name != "total-cost":
                self.need((":numeric-fluents", ":action-costs"), "a numeric function", name_loc, fctx)

    # ------------------------------------------------------------ terms and atoms
    def term_types(self, term: str, scope: _Scope, loc, index: int) -> tuple[str, ...] | None:
        """The types of a term, or None (after reporting) if it names nothing; the term is the
        index-th element of the expression opened at `loc` (looked for in the text for a message)."""
        if is_variable(term):
            types = scope.variables.get(term)
            if types is None:
                self.error(self.locate.element(loc, index), f"unbound variable '{term}': {scope.binder}", scope.context,
                           hint=_did_you_mean(term, scope.variables))
            return types
        types = self.names.get(term)
        if types is None:
            if self.problem is not None:
                what, where = "object", "declare it in :objects (or as a constant of the domain)"
            else:
                what, where = "constant", "declare it in :constants"
            if _is_number(term):
                message = f"a number, {term}, where an {what} name is expected"
                self.error(self.locate.element(loc, index), message, scope.context)
            else:
                self.error(self.locate.element(loc, index), f"undefined {what} '{term}'", scope.context,
                           hint=_did_you_mean(term, self.names) or where)
        return types

    def check_arguments(self, kind: str, name: str, args, params, loc, scope: _Scope, offset: int = 1):
        """Arity and types of `args` against a signature; `offset` = elements before the first argument."""
        if len(args) != len(params):
            self.error(self.locate.element(loc, 0) if len(args) < len(params) else
                       self.locate.element(loc, len(params) + offset),
                       f"{kind} '{name}' takes {_plural(len(params), 'argument')}, but "
                       f"{_plural(len(args), 'argument')} {'is' if len(args) == 1 else 'are'} given here",
                       scope.context)
            self.check_terms(args, loc, scope, offset)
            return
        for i, (term, param) in enumerate(zip(args, params)):
            types = self.term_types(term, scope, loc, i + offset)
            if types is None:
                continue
            expected = self.effective_types(param.types)
            if expected == (OBJECT,):
                continue
            types = self.effective_types(types)
            variable = is_variable(term)
            if not self._fits(types, expected, variable):
                what = "variable" if variable else ("object" if self.problem is not None else "constant")
                self.error(self.locate.element(loc, i + offset), f"{what} '{term}' has type {_type_text(types)}, but argument {i + 1} of "
                                      f"{kind} '{name}' has type {_type_text(param.types)}",
                           scope.context)

    def _fits(self, types: tuple[str, ...], expected: tuple[str, ...], variable: bool) -> bool:
        """Whether a term of (effective) `types` may stand for a parameter of (effective) `expected`
        types: a variable may take any object of its type, so it only has to be able to match; a
        constant or object has its type fixed, so it has to be one."""
        key = (variable, types, expected)
        ok = self._match_cache.get(key)
        if ok is None:
            ok = self._match_cache[key] = (self.types.overlap(types, expected) if variable
                                           else self.types.is_subtype(types, expected))
        return ok

    def check_terms(self, args, loc, scope: _Scope, offset: int = 1):
        """That each term names something, when there is no signature to hold it against."""
        for i, term in enumerate(args):
            self.term_types(term, scope, loc, i + offset)

    def check_atom(self, atom: Atom, scope: _Scope):
        if atom.predicate == "=":
            self.need((":equality",), "equality '='", atom.loc, scope.context)
            self.check_terms(atom.args, atom.loc, scope)
            return
        pred = self.predicates.get(atom.predicate)
        if pred is None:
            if atom.predicate in self.extra_predicates:
                arity = self.extra_predicates[atom.predicate]
                params = (TypedName("?x"),) * arity
                self.check_arguments("predicate", atom.predicate, atom.args, params, atom.loc, scope)
                return
            name_loc = self.locate.element(atom.loc, 0)
            if atom.predicate in self.functions:
                self.error(name_loc, f"'{atom.predicate}' is a function, not a predicate", scope.context,
                           hint="compare it with a number: (= (f ...) 3), (< (f ...) 3)")
            else:
                self.error(name_loc, f"undefined predicate '{atom.predicate}'", scope.context,
                           hint=_did_you_mean(atom.predicate, self.predicates) or "declare it in :predicates")
            self.check_terms(atom.args, atom.loc, scope)
            return
        self.check_arguments("predicate", pred.name, atom.args, pred.params, atom.loc, scope)

    def check_function_term(self, term: FunctionTerm, scope: _Scope):
        func = self.functions.get(term.name)
        if func is None:
            name_loc = self.locate.element(term.loc, 0)  # a bare name's loc is the name already
            if term.name == "total-cost" and not term.args:
                if "total-cost" not in self._warned_requirements:  # once a file, like a requirement
                    self._warned_requirements.add("total-cost")
                    self.warn(name_loc, "'total-cost' is used but not declared in :functions", scope.context,
                              hint="declare it: (:functions (total-cost) - number)")
                return
            if term.name == TOTAL_TIME and not term.args:      # PDDL 2.1 defines it
                if TOTAL_TIME not in self._warned_requirements:
                    self._warned_requirements.add(TOTAL_TIME)
                    self.warn(name_loc, "'total-time' of a plan without durative actions is its number of steps: "
                                        "tamp minimises the plan's length", scope.context, strict_error=False)
                return
            if term.name in self.predicates:
                self.error(name_loc, f"'{term.name}' is a predicate, not a function", scope.context)
            else:
                self.error(name_loc, f"undefined function '{term.name}'", scope.context,
                           hint=_did_you_mean(term.name, self.functions) or "declare it in :functions")
            return
        self.check_arguments("function", func.name, term.args, func.params, term.loc, scope)

    def check_numeric(self, expr, scope: _Scope):
        if isinstance(expr, FunctionTerm):
            self.check_function_term(expr, scope)
        elif isinstance(expr, Arithmetic):
            for operand in expr.operands:
                self.check_numeric(operand, scope)

    # ------------------------------------------------------------ formulas and effects
    def check_formula(self, f, scope: _Scope):
        if self.full:
            return
        if isinstance(f, Atom):
            self.check_atom(f, scope)
        elif isinstance(f, And):
            for part in f.parts:
                self.check_formula(part, scope)
        elif isinstance(f, Not):
            if isinstance(f.formula, Atom):
                if f.formula.predicate != "=":
                    self.need((":negative-preconditions", ":disjunctive-preconditions"),
                              "a negative condition '(not ...)'", f.loc, scope.context)
            else:
                self.need((":disjunctive-preconditions",), "'not' around a compound formula", f.loc, scope.context)
            self.check_formula(f.formula, scope)
        elif isinstance(f, Or):
            self.need((":disjunctive-preconditions",), "a disjunction 'or'", f.loc, scope.context)
            for part in f.parts:
                self.check_formula(part, scope)
        elif isinstance(f, Imply):
            self.need((":disjunctive-preconditions",), "an implication 'imply'", f.loc, scope.context)
            self.check_formula(f.condition, scope)
            self.check_formula(f.consequence, scope)
        elif isinstance(f, (Exists, Forall)):
            if isinstance(f, Exists):
                self.need((":existential-preconditions",), "an existential quantifier 'exists'", f.loc,
                          scope.context)
            else:
                self.need((":universal-preconditions",), "a universal quantifier 'forall'", f.loc, scope.context)
            self.check_parameters(f.params, scope.context)
            self.check_formula(f.body, scope.bind(f.params))
        elif isinstance(f, Comparison):
            self.need((":numeric-fluents",), "a numeric comparison", f.loc, scope.context)
            self.check_numeric(f.left, scope)
            self.check_numeric(f.right, scope)

    def check_parameters(self, params, context, kind="variable"):
        for p in params:
            self.check_type_names(p, context)
        self.check_unique(kind, params, lambda p: p.loc, context)

    def check_effect(self, e, scope: _Scope):
        if self.full:
            return
        if isinstance(e, Atom):
            self.check_changed(e, scope)
        elif isinstance(e, Not):
            self.check_changed(e.formula, scope)
        elif isinstance(e, AndEffect):
            for part in e.parts:
                self.check_effect(part, scope)
        elif isinstance(e, ForallEffect):
            self.need((":conditional-effects",), "a universal effect 'forall'", e.loc, scope.context)
            self.check_parameters(e.params, scope.context)
            self.check_effect(e.body, scope.bind(e.params))
        elif isinstance(e, WhenEffect):
            self.need((":conditional-effects",), "a conditional effect 'when'", e.loc, scope.context)
            self.check_formula(e.condition, scope.within("in the condition of 'when'"))
            self.check_effect(e.body, scope)
        elif isinstance(e, NumericEffect):
            if e.fluent.name == "total-cost" and e.op == "increase":
                self.need((":action-costs", ":numeric-fluents"), "an action cost '(increase (total-cost) ...)'",
                          e.loc, scope.context)
            else:
                self.need((":numeric-fluents",), f"a numeric effect '{e.op}'", e.loc, scope.context)
            self.check_function_term(e.fluent, scope)
            self.check_numeric(e.value, scope)

    def check_changed(self, atom: Atom, scope: _Scope):
        self.check_atom(atom, scope)
        if atom.predicate in self.derived:
            self.error(self.locate.element(atom.loc, 0),
                       f"derived predicate '{atom.predicate}' cannot be changed by an effect", scope.context,
                       hint="derived predicates are computed by their :derived rules")
        elif atom.predicate == "=":
            self.error(atom.loc, "equality '=' cannot be an effect", scope.context)

    # ------------------------------------------------------------ actions and axioms
    def check_actions(self):
        self.check_unique("action", self.domain.actions, lambda a: self.locate.element(a.loc, 1),
                          lambda a: (f"in action '{a.name}'",), verb="defined")
        for action in self.domain.actions:
            if self.full:
                return
            self.check_action(action, (f"in action '{action.name}'",))

    def check_action(self, action: Action, ctx):
        self.check_parameters(action.params, ctx + ("in :parameters",), kind="parameter")
        binder = "it is neither a parameter of the action nor bound by an enclosing forall or exists"
        scope = _Scope({p.name: p.types for p in action.params}, ctx, binder)
        self.check_formula(action.precondition, scope.within("in :precondition"))
        self.check_effect(action.effect, scope.within("in :effect"))

    def check_axioms(self):
        for axiom in self.domain.axioms:
            if self.full:
                return
            self.check_axiom(axiom)

    def check_axiom(self, axiom: DerivedPredicate):
        ctx = (f"in derived predicate '{axiom.predicate}'",)
        self.need((":derived-predicates",), "a derived predicate ':derived'", axiom.loc, ctx)
        skeleton = self.locate.element(axiom.loc, 1)
        pred = self.predicates.get(axiom.predicate)
        if pred is None:
            self.error(self.locate.element(skeleton, 0) if skeleton != axiom.loc else axiom.loc,
                       f"derived predicate '{axiom.predicate}' is not declared in :predicates", ctx,
                       hint=_did_you_mean(axiom.predicate, self.predicates))
        elif pred.arity != len(axiom.params):
            self.error(skeleton, f"derived predicate '{axiom.predicate}' is declared with "
                                 f"{_plural(pred.arity, 'parameter')}, but this rule has {len(axiom.params)}", ctx)
        else:
            for i, (mine, declared) in enumerate(zip(axiom.params, pred.params)):
                mine_t, declared_t = self.effective_types(mine.types), self.effective_types(declared.types)
                if not self.types.overlap(mine_t, declared_t):
                    self.error(mine.loc, f"parameter '{mine.name}' has type {_type_text(mine.types)}, but "
                                         f"argument {i + 1} of '{pred.name}' has type {_type_text(declared.types)}",
                               ctx)
        self.check_parameters(axiom.params, ctx, kind="parameter")
        binder = "it is neither a parameter of the derived predicate nor bound by an enclosing forall or exists"
        scope = _Scope({p.name: p.types for p in axiom.params}, ctx, binder)
        self.check_formula(axiom.body, scope)

    # ------------------------------------------------------------ problem
    def check_problem_parts(self, objects_from_init: bool):
        p = self.problem
        ctx = (f"in problem '{p.name}'",)
        if p.name[:1].isdigit():
            self.warn(p.loc, f"the problem's name '{p.name}' starts with a digit, which PDDL's names may not", ctx,
                      hint="planners accept this (generated files do it); --strict makes it an error")
        if p.domain_name != self.domain.name:
            self.warn(p.domain_name_loc or p.loc,
                      f"the problem is for domain '{p.domain_name}', but the domain is '{self.domain.name}'", ctx,
                      hint="planners accept this (IPC files do it); --strict makes it an error")
        self.check_requirements(p.requirements, self._problem_requirements_loc(), ctx + ("in :requirements",))

        octx = ctx + ("in :objects",)
        seen: dict[str, TypedName] = {}
        constants = {c.name: c for c in self.domain.constants}
        for obj in p.objects:
            self.check_type_names(obj, octx)
            if obj.name in constants:
                const = constants[obj.name]
                same = "" if const.types == obj.types else f" (there of type {_type_text(const.types)})"
                self.warn(obj.loc, f"object '{obj.name}' is already a constant of the domain{same}", octx,
                          strict_error=False)
                continue
            if obj.name in seen:
                first = seen[obj.name]
                if first.types == obj.types:
                    self.warn(obj.loc, f"object '{obj.name}' is declared twice", octx, strict_error=False)
                else:
                    self.error(obj.loc, f"object '{obj.name}' is declared twice, with types "
                                        f"{_type_text(first.types)} and {_type_text(obj.types)}", octx)
                continue
            seen[obj.name] = obj
            self.names[obj.name] = obj.types
        if objects_from_init:
            # PDDLStream problems name their objects only in :init (numbers among them)
            for atom in p.init:
                for arg in atom.args:
                    self.names.setdefault(arg, (OBJECT,))

        binder = "nothing binds it here (only forall and exists do, in a problem)"
        init_scope = _Scope({}, ctx + ("in :init",), "initial facts must be ground (objects, no variables)")
        fits = self._ground_atom_fits
        for atom in p.init:
            if not fits(atom):
                if self.full:
                    return
                self.check_atom(atom, init_scope)     # says what is wrong
            if atom.predicate in self.derived:
                self.error(self.locate.element(atom.loc, 0),
                           f"derived predicate '{atom.predicate}' cannot be given in :init", init_scope.context,
                           hint="derived predicates are computed by their :derived rules")
        for fact in p.numeric_init:
            self.need((":numeric-fluents", ":action-costs"), "a numeric value in :init", fact.loc, init_scope.context)
            self.check_function_term(fact.fluent, init_scope)
        self.check_formula(p.goal, _Scope({}, ctx + ("in :goal",), binder))
        if p.metric is not None:
            mscope = _Scope({}, ctx + ("in :metric",), binder)
            self.need((":numeric-fluents", ":action-costs"), "a :metric", p.metric.loc, mscope.context)
            self.check_numeric(p.metric.expression, mscope)

    def _ground_atom_fits(self, atom: Atom) -> bool:
        """Whether an atom of :init passes check_atom as it is: a declared predicate with as many
        arguments as it takes, each an object (or constant) of its parameter's type. By the set of
        the names each parameter admits, made once a type: a large :init (Minecraft's 56,000 atoms)
        is checked by set lookups, and check_atom, dearer, says what is wrong with the others."""
        admitted = self._admitted_arguments.get(atom.predicate)
        if admitted is None:
            pred = self.predicates.get(atom.predicate)
            if pred is None:
                return False
            admitted = self._admitted_arguments[atom.predicate] = tuple(self._admitting(p.types) for p in pred.params)
        if len(admitted) != len(atom.args):
            return False
        for arg, names in zip(atom.args, admitted):
            if arg not in names:
                return False
        return True

    def _admitting(self, types: tuple[str, ...]) -> frozenset:
        """The objects and constants check_arguments accepts for a parameter of `types`."""
        expected = self.effective_types(types)
        found = self._admitted_names.get(expected)
        if found is None:
            if self._names_by_types is None:
                self._names_by_types = {}
                for name, own in self.names.items():
                    self._names_by_types.setdefault(own, []).append(name)
            found = self._admitted_names[expected] = frozenset(
                name for own, names in self._names_by_types.items()
                if expected == (OBJECT,) or self._fits(self.effective_types(own), expected, False)
                for name in names)
        return found

    def _problem_requirements_loc(self) -> Loc | None:
        p = self.problem
        if not p.requirements or p.loc is None:
            return None
        locs = dict(getattr(p, "section_locs", ()) or ())
        return locs.get(":requirements") or self.locate.word(p.loc, ":requirements")


def _is_number(term: str) -> bool:
    try:
        float(term)
    except ValueError:
        return False
    return True


# --------------------------------------------------------------------------- entry points


def check_domain(domain: Domain, reporter: Reporter) -> None:
    """Report every problem found in a domain."""
    checker = _Checker(domain, reporter, requirements=expand_requirements(domain.requirements))
    checker.check_declarations()
    checker.check_axioms()
    checker.check_actions()


def check_problem(domain: Domain, problem: Problem, reporter: Reporter, *,
                  extra_predicates: dict[str, int] | None = None, objects_from_init: bool = False) -> None:
    """Report every problem found in a problem file, read against its (checked) domain.

    `extra_predicates` (name -> arity) are predicates declared elsewhere, such as the facts
    PDDLStream streams certify; `objects_from_init` takes every name in :init as an object,
    as PDDLStream problems do.
    """
    checker = _Checker(domain, reporter, problem=problem,
                       requirements=expand_requirements(domain.requirements + problem.requirements),
                       extra_predicates=dict(extra_predicates or {}))
    checker.check_problem_parts(objects_from_init)
