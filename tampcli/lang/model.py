"""The typed, immutable model of PDDL domains and problems.

It knows nothing of lark or of files: the parser builds it, the checker, writer,
grounder, planners and validator read it. Every node may carry a source location
(`loc`) that is ignored by equality and hashing, so two models parsed from
differently formatted files compare equal when they mean the same thing.

Names are stored lower-case (PDDL is case-insensitive). Terms are plain strings:
a variable starts with '?', anything else is an object or constant name.
"""
from __future__ import annotations

from collections import namedtuple
from collections.abc import Iterator
from dataclasses import dataclass, field, fields, is_dataclass

OBJECT = "object"
NUMBER = "number"


class Loc(namedtuple("Loc", ("file", "line", "col"), module=__name__)):   # str, int, int
    """Where something stands in a source file (1-based line and column)."""
    __slots__ = ()

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}"


def loc_field():
    """A source location: carried along, ignored by ==, hash and repr."""
    return field(default=None, compare=False, hash=False, repr=False)


def is_variable(term: str) -> bool:
    return term.startswith("?")


# --------------------------------------------------------------------------- types, objects, signatures

@dataclass(frozen=True, slots=True)
class TypeDef:
    """A declared type. `parents` has more than one entry under multiple inheritance."""
    name: str
    parents: tuple[str, ...] = (OBJECT,)
    loc: Loc | None = loc_field()


@dataclass(frozen=True, slots=True)
class TypedName:
    """A parameter, object or constant with its type; `types` has several entries for `(either ...)`."""
    name: str
    types: tuple[str, ...] = (OBJECT,)
    loc: Loc | None = loc_field()


@dataclass(frozen=True, slots=True)
class PredicateDef:
    """`(p ?x - t ...)` in :predicates."""
    name: str
    params: tuple[TypedName, ...]
    loc: Loc | None = loc_field()

    @property
    def arity(self) -> int:
        return len(self.params)


@dataclass(frozen=True, slots=True)
class FunctionDef:
    """`(f ?x - t ...)` in :functions; `type` is what `- number` (or an object type) declares."""
    name: str
    params: tuple[TypedName, ...]
    type: str = NUMBER
    loc: Loc | None = loc_field()

    @property
    def arity(self) -> int:
        return len(self.params)


# --------------------------------------------------------------------------- numeric expressions

@dataclass(frozen=True, slots=True)
class Number:
    """A numeric constant in an expression."""
    value: int | float
    loc: Loc | None = loc_field()


@dataclass(frozen=True, slots=True)
class FunctionTerm:
    """`(f t1 ... tn)` in a numeric context."""
    name: str
    args: tuple[str, ...]
    loc: Loc | None = loc_field()


@dataclass(frozen=True, slots=True)
class Arithmetic:
    """`(op e1 e2)`, or `(- e)` for negation (one operand). op is one of + - * /."""
    op: str
    operands: tuple["NumExpr", ...]
    loc: Loc | None = loc_field()


NumExpr = Number | FunctionTerm | Arithmetic


def function_terms(node) -> Iterator[FunctionTerm]:
    """Every FunctionTerm in a formula, an effect or an expression (any nesting), in the order of the source."""
    if isinstance(node, FunctionTerm):
        yield node
    elif isinstance(node, (tuple, list)):
        for item in node:
            yield from function_terms(item)
    elif is_dataclass(node) and not isinstance(node, type):
        for fld in fields(node):
            if fld.name != "loc":
                yield from function_terms(getattr(node, fld.name))


# --------------------------------------------------------------------------- formulas

@dataclass(frozen=True, slots=True)
class Atom:
    """`(p t1 ... tn)`; the predicate '=' is equality."""
    predicate: str
    args: tuple[str, ...]
    loc: Loc | None = loc_field()

    def __str__(self) -> str:
        return f"({' '.join((self.predicate, *self.args))})"


@dataclass(frozen=True, slots=True)
class Not:
    """`(not f)`; around an Atom in an effect, a delete."""
    formula: "Formula"
    loc: Loc | None = loc_field()


@dataclass(frozen=True, slots=True)
class And:
    """`(and f ...)`; with no parts, the empty (true) condition."""
    parts: tuple["Formula", ...]
    loc: Loc | None = loc_field()


def conjuncts(f) -> list:
    """The parts of nested `and`s, flattened, in order; any other formula is its own one part."""
    if isinstance(f, And):
        return [c for part in f.parts for c in conjuncts(part)]
    return [f]


@dataclass(frozen=True, slots=True)
class Or:
    """`(or f ...)`; with no parts, false."""
    parts: tuple["Formula", ...]
    loc: Loc | None = loc_field()


@dataclass(frozen=True, slots=True)
class Imply:
    """`(imply condition consequence)`."""
    condition: "Formula"
    consequence: "Formula"
    loc: Loc | None = loc_field()


@dataclass(frozen=True, slots=True)
class Exists:
    """`(exists (?x - t ...) body)`."""
    params: tuple[TypedName, ...]
    body: "Formula"
    loc: Loc | None = loc_field()


@dataclass(frozen=True, slots=True)
class Forall:
    """`(forall (?x - t ...) body)` in a condition."""
    params: tuple[TypedName, ...]
    body: "Formula"
    loc: Loc | None = loc_field()


@dataclass(frozen=True, slots=True)
class Comparison:
    """Numeric comparison `(op e1 e2)`, op one of < <= = >= >."""
    op: str
    left: NumExpr
    right: NumExpr
    loc: Loc | None = loc_field()


Formula = Atom | Not | And | Or | Imply | Exists | Forall | Comparison

TRUE = And(())


# --------------------------------------------------------------------------- effects

@dataclass(frozen=True, slots=True)
class AndEffect:
    """`(and e ...)` in an effect; with no parts, no change."""
    parts: tuple["Effect", ...]
    loc: Loc | None = loc_field()


@dataclass(frozen=True, slots=True)
class ForallEffect:
    """`(forall (?x - t ...) body)` in an effect: the body for every binding."""
    params: tuple[TypedName, ...]
    body: "Effect"
    loc: Loc | None = loc_field()


@dataclass(frozen=True, slots=True)
class WhenEffect:
    """`(when condition body)`: a conditional effect."""
    condition: Formula
    body: "Effect"
    loc: Loc | None = loc_field()


@dataclass(frozen=True, slots=True)
class NumericEffect:
    """`(op fluent value)`, op one of assign increase decrease scale-up scale-down."""
    op: str
    fluent: FunctionTerm
    value: NumExpr
    loc: Loc | None = loc_field()


# A literal effect is an Atom (add) or Not(Atom) (delete).
Effect = Atom | Not | AndEffect | ForallEffect | WhenEffect | NumericEffect


# --------------------------------------------------------------------------- domain

@dataclass(frozen=True, slots=True)
class Action:
    """`(:action name :parameters (...) :precondition ... :effect ...)`."""
    name: str
    params: tuple[TypedName, ...]
    precondition: Formula = TRUE
    effect: Effect = AndEffect(())
    loc: Loc | None = loc_field()


@dataclass(frozen=True, slots=True)
class DerivedPredicate:
    """`(:derived (p ?x - t ...) body)`: an axiom."""
    predicate: str
    params: tuple[TypedName, ...]
    body: Formula
    loc: Loc | None = loc_field()


@dataclass(frozen=True, slots=True)
class Domain:
    """`(define (domain name) ...)`: every section in the order of the file."""
    name: str
    requirements: tuple[str, ...] = ()
    types: tuple[TypeDef, ...] = ()
    constants: tuple[TypedName, ...] = ()
    predicates: tuple[PredicateDef, ...] = ()
    functions: tuple[FunctionDef, ...] = ()
    actions: tuple[Action, ...] = ()
    axioms: tuple[DerivedPredicate, ...] = ()
    loc: Loc | None = loc_field()
    # where each section's keyword stands, for messages about missing requirements
    section_locs: tuple[tuple[str, Loc], ...] = field(default=(), compare=False, hash=False, repr=False)

    def predicate(self, name: str) -> PredicateDef | None:
        for p in self.predicates:
            if p.name == name:
                return p
        return None

    def action(self, name: str) -> Action | None:
        for a in self.actions:
            if a.name == name:
                return a
        return None

    @property
    def uses_action_costs(self) -> bool:
        return any(f.name == "total-cost" for f in self.functions)


# --------------------------------------------------------------------------- problem

@dataclass(frozen=True, slots=True)
class NumericInit:
    """`(= (f o1 ... on) value)` in :init."""
    fluent: FunctionTerm
    value: int | float
    loc: Loc | None = loc_field()


@dataclass(frozen=True, slots=True)
class Metric:
    """`(:metric minimize|maximize expression)`."""
    direction: str  # "minimize" | "maximize"
    expression: NumExpr
    loc: Loc | None = loc_field()


@dataclass(frozen=True, slots=True)
class Problem:
    """`(define (problem name) (:domain d) ...)`; `init` holds the true atoms, `numeric_init` the fluents' values."""
    name: str
    domain_name: str
    requirements: tuple[str, ...] = ()
    objects: tuple[TypedName, ...] = ()
    init: tuple[Atom, ...] = ()
    numeric_init: tuple[NumericInit, ...] = ()
    goal: Formula = TRUE
    metric: Metric | None = None
    loc: Loc | None = loc_field()
    domain_name_loc: Loc | None = loc_field()


PddlFile = Domain | Problem
