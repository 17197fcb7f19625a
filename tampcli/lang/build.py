"""The lark transformer that builds the model while the LALR parser reduces.

Each method receives the children of one reduced rule: the named tokens (LPAR/RPAR are
kept so every expression is located by its opening parenthesis) and the values already
built for sub-rules. Anonymous keywords (`and`, `:effect`) are filtered out by lark.
"""
from __future__ import annotations

import re

from .lalr import Token

from .errors import Diagnostic, SourceError
from .model import (
    OBJECT, Action, And, AndEffect, Arithmetic, Atom, Comparison, DerivedPredicate, Domain, Exists,
    Forall, ForallEffect, FunctionDef, FunctionTerm, Imply, Loc, Metric, Not, Number, NumericEffect,
    NumericInit, Or, PredicateDef, Problem, TypeDef, TypedName, WhenEffect, TRUE,
)

EMPTY_EFFECT = AndEffect(())


def _number(text: str) -> int | float:
    try:
        return int(text)
    except ValueError:
        value = float(text)
        return int(value) if value.is_integer() and "e" not in text.lower() and "." not in text else value


_WORD = re.compile(r"[^ \t\r\n()]+")
_GROUND_ATOM = re.compile(r"\(([^()]*)\)")


def _located_matches(pattern, tok: Token, file: str) -> list:
    """Each match of `pattern` in a multi-item token, with its Loc; no match may span lines."""
    out = []
    append = out.append
    line = tok.line
    base = tok.column
    for segment in str(tok).split("\n"):
        for m in pattern.finditer(segment):
            append((m, Loc(file, line, base + m.start())))
        line += 1
        base = 1
    return out


class _Either(tuple):
    """`(either a b)`: (types, loc)."""


class _Annotation(tuple):
    """`- type` inside a typed list: (types, loc)."""


class _Section(tuple):
    """(keyword, loc, payload) for a domain or problem section."""


class ModelBuilder:
    file = "<string>"

    def _loc(self, tok: Token) -> Loc:
        return Loc(self.file, tok.line, tok.column)

    def _error(self, tok, message, hint=None):
        raise SourceError(Diagnostic(self._loc(tok), message, hint=hint))

    # ------------------------------------------------------------ typed lists
    def either_type(self, c):
        return _Either((tuple(str(t) for t in c[1:-1]), self._loc(c[0])))

    def type_annotation(self, c):
        t = c[0]
        if isinstance(t, Token):
            return _Annotation(((str(t),), self._loc(t)))
        return _Annotation(t)

    def _typed(self, c, what):
        out = []
        pending = []
        for item in c:
            if type(item) is Token and item.type.endswith("NAME_RUN"):
                # a run of names and `- type`, split here; names keep their own locations
                words = _located_matches(_WORD, item, self.file)
                i, n = 0, len(words)
                while i < n:
                    m, loc = words[i]
                    if m.group() == "-":
                        types = (words[i + 1][0].group(),)
                        out.extend(TypedName(name, types, nloc) for name, nloc in pending)
                        pending = []
                        i += 2
                    else:
                        pending.append((m.group(), loc))
                        i += 1
                continue
            if isinstance(item, _Annotation):
                if not pending:
                    types, loc = item
                    raise SourceError(Diagnostic(
                        loc, f"a type ('- {' '.join(types)}') with no {what} before it",
                        expected=f"{what}s before '-'"))
                types = item[0]
                out.extend(TypedName(name, types, nloc) for name, nloc in pending)
                pending = []
            else:
                pending.append((str(item), self._loc(item)))
        out.extend(TypedName(name, (OBJECT,), nloc) for name, nloc in pending)
        return tuple(out)

    def typed_names(self, c):
        return self._typed(c, "name")

    def typed_variables(self, c):
        return self._typed(c, "variable")

    # ------------------------------------------------------------ atoms and formulas
    def atom(self, c):
        return Atom(str(c[1]), tuple([str(t) for t in c[2:-1]]), self._loc(c[0]))

    def atom_skeleton(self, c):
        return ("skeleton", str(c[1]), c[2], self._loc(c[0]), self._loc(c[1]))

    def gd_and(self, c):
        return And(tuple(c[1:-1]), self._loc(c[0]))

    def gd_or(self, c):
        return Or(tuple(c[1:-1]), self._loc(c[0]))

    def gd_not(self, c):
        return Not(c[1], self._loc(c[0]))

    def gd_imply(self, c):
        return Imply(c[1], c[2], self._loc(c[0]))

    def gd_exists(self, c):
        return Exists(c[2], c[4], self._loc(c[0]))

    def gd_forall(self, c):
        return Forall(c[2], c[4], self._loc(c[0]))

    def gd_equal(self, c):
        left, right = c[1], c[2]
        if isinstance(left, Token) and isinstance(right, Token):
            return Atom("=", (str(left), str(right)), self._loc(c[0]))
        return Comparison("=", self._numeric(left), self._numeric(right), self._loc(c[0]))

    def gd_compare(self, c):
        return Comparison(str(c[1]), c[2], c[3], self._loc(c[0]))

    # ------------------------------------------------------------ numeric expressions
    def _numeric(self, item):
        if isinstance(item, Token):
            if item.type == "VARIABLE":
                self._error(item, f"variable '{item}' used as a number",
                            hint="numeric expressions take numbers and function terms such as (f ?x)")
            return FunctionTerm(str(item), (), self._loc(item))
        return item

    def fexp_bare_name(self, c):
        return self._numeric(c[0])

    def fexp_number(self, c):
        return Number(_number(c[0]), self._loc(c[0]))

    def fterm(self, c):
        return FunctionTerm(str(c[1]), tuple([str(t) for t in c[2:-1]]), self._loc(c[0]))

    def fexp_arith(self, c):
        return Arithmetic(str(c[1]), tuple(c[2:-1]), self._loc(c[0]))

    def fexp_minus(self, c):
        return Arithmetic("-", tuple(c[1:-1]), self._loc(c[0]))

    # ------------------------------------------------------------ effects
    def eff_and(self, c):
        return AndEffect(tuple(c[1:-1]), self._loc(c[0]))

    def eff_not(self, c):
        return Not(c[1], self._loc(c[0]))

    def eff_forall(self, c):
        return ForallEffect(c[2], c[4], self._loc(c[0]))

    def eff_when(self, c):
        return WhenEffect(c[1], c[2], self._loc(c[0]))

    def assign_op(self, c):
        return str(c[0])

    def eff_numeric(self, c):
        return NumericEffect(c[1], c[2], c[3], self._loc(c[0]))

    def empty(self, c):
        return ("empty", self._loc(c[0]))

    # ------------------------------------------------------------ domain
    def requirements(self, c):
        return _Section((":requirements", self._loc(c[0]), tuple(str(t) for t in c[1:-1])))

    def types(self, c):
        names = c[1]
        return _Section((":types", self._loc(c[0]), tuple(TypeDef(t.name, t.types, t.loc) for t in names)))

    def constants(self, c):
        return _Section((":constants", self._loc(c[0]), c[1]))

    def predicates(self, c):
        return _Section((":predicates", self._loc(c[0]),
                         tuple(PredicateDef(s[1], s[2], s[3]) for s in c[1:-1])))

    def functions(self, c):
        out, pending = [], []
        for item in c[1:-1]:
            if isinstance(item, _Annotation):
                types, loc = item
                if not pending:
                    raise SourceError(Diagnostic(loc, f"a type ('- {' '.join(types)}') with no function before it"))
                if len(types) != 1:
                    raise SourceError(Diagnostic(loc, "a function's value type cannot be an (either ...) type"))
                out.extend(FunctionDef(s[1], s[2], types[0], s[3]) for s in pending)
                pending = []
            else:
                pending.append(item)
        out.extend(FunctionDef(s[1], s[2], "number", s[3]) for s in pending)
        return _Section((":functions", self._loc(c[0]), tuple(out)))

    def action_parameters(self, c):
        return ("params", c[1])

    def action_precondition(self, c):
        item = c[0]
        return ("pre", TRUE if isinstance(item, tuple) and item and item[0] == "empty" else item)

    def action_effect(self, c):
        item = c[0]
        return ("eff", EMPTY_EFFECT if isinstance(item, tuple) and item and item[0] == "empty" else item)

    def action(self, c):
        parts = dict(c[2:-1])
        return Action(str(c[1]), parts.get("params", ()), parts.get("pre", TRUE), parts.get("eff", EMPTY_EFFECT),
                      self._loc(c[0]))

    def derived(self, c):
        skeleton = c[1]
        return DerivedPredicate(skeleton[1], skeleton[2], c[2], self._loc(c[0]))

    def domain(self, c):
        sections = {":requirements": [], ":types": [], ":constants": [], ":predicates": [], ":functions": []}
        actions, axioms, section_locs = [], [], []
        for item in c[4:-1]:
            if isinstance(item, Action):
                actions.append(item)
            elif isinstance(item, DerivedPredicate):
                axioms.append(item)
            else:
                keyword, loc, payload = item
                sections[keyword].extend(payload)
                section_locs.append((keyword, loc))
        return Domain(
            str(c[2]), tuple(sections[":requirements"]), tuple(sections[":types"]), tuple(sections[":constants"]),
            tuple(sections[":predicates"]), tuple(sections[":functions"]), tuple(actions), tuple(axioms),
            self._loc(c[0]), tuple(section_locs))

    # ------------------------------------------------------------ problem
    def problem_domain(self, c):
        return ("domain", str(c[1]), self._loc(c[1]))

    def objects(self, c):
        return _Section((":objects", self._loc(c[0]), c[1]))

    init_atom = atom

    def init_numeric(self, c):
        return NumericInit(c[1], _number(c[2]), self._loc(c[0]))

    def init_not(self, c):
        return ("not", c[1])

    def init(self, c):
        atoms, numeric = [], []
        file = self.file
        for item in c[1:-1]:
            if type(item) is Token:  # GROUND_ATOMS: a run of ground atoms
                for m, loc in _located_matches(_GROUND_ATOM, item, file):
                    names = m.group(1).split()
                    atoms.append(Atom(names[0], tuple(names[1:]), loc))
            elif type(item) is Atom:
                atoms.append(item)
            elif type(item) is NumericInit:
                numeric.append(item)
            # (not p) in :init says what the closed-world assumption says already
        return _Section((":init", self._loc(c[0]), (tuple(atoms), tuple(numeric))))

    def goal(self, c):
        item = c[1]
        return _Section((":goal", self._loc(c[0]), TRUE if isinstance(item, tuple) else item))

    def optimization(self, c):
        return str(c[0])

    def metric(self, c):
        return _Section((":metric", self._loc(c[0]), Metric(c[1], c[2], self._loc(c[0]))))

    def problem(self, c):
        _, domain_name, domain_loc = c[4]
        requirements, objects, atoms, numeric = [], [], [], []
        goal, metric = TRUE, None
        for keyword, loc, payload in c[5:-1]:
            if keyword == ":requirements":
                requirements.extend(payload)
            elif keyword == ":objects":
                objects.extend(payload)
            elif keyword == ":init":
                atoms.extend(payload[0])
                numeric.extend(payload[1])
            elif keyword == ":goal":
                goal = payload
            elif keyword == ":metric":
                metric = payload
        return Problem(str(c[2]), domain_name, tuple(requirements), tuple(objects), tuple(atoms), tuple(numeric),
                       goal, metric, loc=self._loc(c[0]), domain_name_loc=domain_loc)

    def start(self, c):
        return c[0]


def _alias_imported_rules(cls, namespaces=("core",)):
    """Lark prefixes the aliases of rules imported from another grammar (`core__gd_and`)."""
    for name, member in list(vars(cls).items()):
        if callable(member) and not name.startswith("_"):
            for ns in namespaces:
                setattr(cls, f"{ns}__{name}", member)


_alias_imported_rules(ModelBuilder)
