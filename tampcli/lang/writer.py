"""The model -> canonical PDDL text (HDDL: hddl_writer.py, stream files: stream_writer.py, any of them:
canonical.py).

`write(parse_file(f))` prints a file back in one canonical form, and parsing that text
gives the same model again (`loc` aside). The form:

* lower case, 2-space indentation, a trailing newline;
* one block per section, in the standard order: requirements, types, constants,
  predicates, functions, actions, derived; for a problem: domain, requirements, objects,
  init, goal, metric;
* typed lists with runs of the same type grouped (`a b - t c - u`); the default type
  (`object`, `number` for functions) is left implicit on the last group only, since a
  bare name anywhere else would take the type of the next group;
* a formula or effect that fits in WIDTH columns on one line, otherwise broken with
  one conjunct (operand, body...) per line, each two columns deeper than its parent;
* `:init` one fact per line, the atoms first, then the numeric facts;
* numbers without a trailing `.0` when integral.

Nothing here recurses over formulas: documents are built and printed with explicit
stacks, so a formula nested as deep as the parser allows (MAX_NESTING) writes fine.
Comments are not in the model and so are not written.
"""
from __future__ import annotations

import math

from .model import (
    NUMBER, OBJECT, TRUE, Action, And, AndEffect, Arithmetic, Atom, Comparison, DerivedPredicate, Domain, Exists,
    Forall, ForallEffect, FunctionDef, FunctionTerm, Imply, Metric, Not, Number, NumericEffect, Or,
    PredicateDef, Problem, TypedName, WhenEffect,
)

__all__ = [
    "WIDTH", "write", "write_domain", "write_problem", "write_formula", "write_effect", "write_expression",
    "write_number", "write_typed",
]

WIDTH = 100  # a formula is kept on one line when it ends at or before this column


# --------------------------------------------------------------------------- leaves


def write_number(value: int | float) -> str:
    """`3`, `2.5`, `-1`, `1e+16`: integral values without `.0`; parses back to an equal number."""
    if isinstance(value, bool):
        raise TypeError(f"cannot write {value!r} as a PDDL number")
    if isinstance(value, int):
        return str(value)
    if math.isnan(value):
        raise ValueError("NaN has no PDDL spelling")
    if math.isinf(value):
        return "1e999" if value > 0 else "-1e999"  # what the parser reads as +-inf
    if value.is_integer() and abs(value) < 1e16:
        return str(int(value))
    return repr(value)


def _type_text(types: tuple[str, ...]) -> str:
    return types[0] if len(types) == 1 else f"(either {' '.join(types)})"


def _typed_groups(items, default: str) -> list[list[str]]:
    """[(name, types)] -> a typed list as runs of one type: [[`a`, `b - t`], [`c`]].

    The `- type` annotation is glued to the last name of its run, so a wrapped line never
    starts with it; the default type is left implicit on the last run only.
    """
    runs: list[tuple[list[str], tuple[str, ...]]] = []
    for name, types in items:
        types = tuple(types) or (default,)
        if runs and runs[-1][1] == types:
            runs[-1][0].append(name)
        else:
            runs.append(([name], types))
    for i, (names, types) in enumerate(runs):
        if not (i == len(runs) - 1 and types == (default,)):
            names[-1] += f" - {_type_text(types)}"
    return [names for names, _ in runs]


def _typed_words(items, default: str) -> list[str]:
    return [w for group in _typed_groups(items, default) for w in group]


def write_typed(names: tuple[TypedName, ...] | list[TypedName], default: str = OBJECT) -> str:
    """`?x ?y - block ?z`: a parameter, object or constant list."""
    return " ".join(_typed_words(((n.name, n.types) for n in names), default))


def _atom(predicate: str, args: tuple[str, ...]) -> str:
    return f"({predicate} {' '.join(args)})" if args else f"({predicate})"


def _skeleton(name: str, params: tuple[TypedName, ...]) -> str:
    """`(p ?x ?y - t)`: a predicate or function declaration, a derived predicate's head."""
    return f"({name} {write_typed(params)})" if params else f"({name})"


# --------------------------------------------------------------------------- documents
# A document is a str (printed as is, never broken) or a _Node: `(head child...)`, printed
# on one line when it fits, otherwise with each child on a line of its own.


class _Node:
    __slots__ = ("head", "children", "width")

    def __init__(self, head: str, children: list):
        self.head = head
        self.children = children
        width = len(head) + 2
        for c in children:
            width += 1 + (len(c) if type(c) is str else c.width)
        self.width = width  # the length of the one-line form


def _params_head(keyword: str, params) -> str:
    return f"{keyword} ({write_typed(params)})"


# model node type -> its sub-nodes (formulas, effects, numeric expressions)
_CHILDREN = {
    Not: lambda n: (n.formula,),
    And: lambda n: n.parts,
    Or: lambda n: n.parts,
    Imply: lambda n: (n.condition, n.consequence),
    Exists: lambda n: (n.body,),
    Forall: lambda n: (n.body,),
    Comparison: lambda n: (n.left, n.right),
    Arithmetic: lambda n: n.operands,
    AndEffect: lambda n: n.parts,
    ForallEffect: lambda n: (n.body,),
    WhenEffect: lambda n: (n.condition, n.body),
    NumericEffect: lambda n: (n.fluent, n.value),
}

# model node type -> its head text, given the node
_HEAD = {
    Not: lambda n: "not",
    And: lambda n: "and",
    Or: lambda n: "or",
    Imply: lambda n: "imply",
    Exists: lambda n: _params_head("exists", n.params),
    Forall: lambda n: _params_head("forall", n.params),
    Comparison: lambda n: n.op,
    Arithmetic: lambda n: n.op,
    AndEffect: lambda n: "and",
    ForallEffect: lambda n: _params_head("forall", n.params),
    WhenEffect: lambda n: "when",
    NumericEffect: lambda n: n.op,
}


def _leaf(node) -> str:
    kind = type(node)
    if kind is Atom or kind is FunctionTerm:
        return _atom(node.predicate if kind is Atom else node.name, node.args)
    if kind is Number:
        return write_number(node.value)
    raise TypeError(f"cannot write a {kind.__name__} as PDDL")


def _document(root):
    """The document of a formula, effect or numeric expression (iterative post-order)."""
    if type(root) not in _CHILDREN:
        return _leaf(root)
    done: list = []
    stack = [(root, None)]
    while stack:
        node, kids = stack.pop()
        if kids is not None:  # every child is built: combine them
            if kids:
                args = done[-len(kids):]
                del done[-len(kids):]
            else:
                args = []
            head = _HEAD[type(node)](node)
            done.append(_Node(head, args) if args else f"({head})")
            continue
        children = _CHILDREN.get(type(node))
        if children is None:
            done.append(_leaf(node))
            continue
        kids = children(node)
        stack.append((node, kids))
        stack.extend((k, None) for k in reversed(kids))
    return done[0]


def _flat(doc, out: list[str]):
    stack = [doc]
    while stack:
        d = stack.pop()
        if type(d) is str:
            out.append(d)
            continue
        out.append("(" + d.head)
        stack.append(")")
        for c in reversed(d.children):
            stack.append(c)
            stack.append(" ")


def _layout(doc, col: int, indent: int, trail: int, width: int | None, out: list[str]):
    """Print `doc` starting at column `col`; broken children go at `indent` + 2; `trail`
    closing parentheses will follow the document's last line."""
    stack = [(doc, col, indent, trail)]
    while stack:
        task = stack.pop()
        if type(task) is str:
            out.append(task)
            continue
        d, col, indent, trail = task
        if type(d) is str:
            out.append(d)
        elif width is None or col + d.width + trail <= width:
            _flat(d, out)
        else:
            out.append("(" + d.head)
            inner = indent + 2
            pad = "\n" + " " * inner
            stack.append(")")
            last = len(d.children) - 1
            for i in range(last, -1, -1):
                stack.append((d.children[i], inner, inner, trail + 1 if i == last else 0))
                stack.append(pad)


def _render(node, col: int, indent: int, trail: int, width: int | None, doc=None) -> str:
    out: list[str] = []
    _layout(_document(node) if doc is None else doc, col, indent, trail, width, out)
    return "".join(out)


def write_formula(formula, width: int | None = WIDTH, indent: int = 0) -> str:
    """A condition in canonical form: one line when it fits in `width` columns (always, when
    `width` is None), otherwise one conjunct per line, lines after the first indented from
    `indent`."""
    return _render(formula, indent, indent, 0, width)


def write_effect(effect, width: int | None = WIDTH, indent: int = 0) -> str:
    """An effect (or a single fact) in canonical form; see write_formula."""
    return _render(effect, indent, indent, 0, width)


def write_expression(expression, width: int | None = None) -> str:
    """A numeric expression, `(+ (f ?x) 2)`; on one line unless a `width` is given."""
    return _render(expression, 0, 0, 0, width)


# --------------------------------------------------------------------------- sections


def _words_block(keyword: str, groups: list[list[str]], indent: int = 2) -> str:
    """`(:keyword w1 w2 ...)` on one line if it fits; otherwise each group on lines of its
    own under the keyword, a group too long for one line filled into several."""
    pad = " " * indent
    words = [w for g in groups for w in g]
    one = f"{pad}({keyword} {' '.join(words)})" if words else f"{pad}({keyword})"
    if len(one) <= WIDTH:
        return one
    inner = " " * (indent + 2)
    lines = [f"{pad}({keyword}"]
    for group in groups:
        line = ""
        for w in group:
            if line and len(inner) + len(line) + 1 + len(w) > WIDTH - 1:
                lines.append(inner + line)
                line = w
            else:
                line = f"{line} {w}" if line else w
        lines.append(inner + line)
    return "\n".join(lines) + ")"


def _lines_block(keyword: str, items: list[str], indent: int = 2) -> str:
    """`(:keyword` then one item per line."""
    if not items:
        return f"{' ' * indent}({keyword})"
    inner = "\n" + " " * (indent + 2)
    return f"{' ' * indent}({keyword}{inner}{inner.join(items)})"


def _predicate(p: PredicateDef) -> str:
    return _skeleton(p.name, p.params)


def _functions(functions: tuple[FunctionDef, ...]) -> list[str]:
    """One function per line, `- type` after the last of each run of one type."""
    lines = [_skeleton(f.name, f.params)
             for f in functions]
    for i, f in enumerate(functions):
        last_of_run = i == len(functions) - 1 or functions[i + 1].type != f.type
        if last_of_run and not (i == len(functions) - 1 and f.type == NUMBER):
            lines[i] += f" - {f.type}"
    return lines


def _after(prefix: str, node, indent: int, trail: int) -> str:
    """`prefix` then `node`, which starts on the prefix's line; broken lines go at indent + 2."""
    return prefix + _render(node, len(prefix), indent, trail, WIDTH)


def _action(a: Action) -> str:
    return "\n".join((
        f"  (:action {a.name}",
        f"    :parameters ({write_typed(a.params)})",
        _after("    :precondition ", a.precondition, 4, 0),
        _after("    :effect ", a.effect, 4, 1) + ")",
    ))


def _derived(x: DerivedPredicate) -> str:
    """On one line when it fits, otherwise the body on lines of its own under the head."""
    head = f"  (:derived {_skeleton(x.predicate, x.params)}"
    body = _document(x.body)
    if type(body) is str or len(head) + 1 + body.width + 1 <= WIDTH:
        return head + " " + _render(x.body, len(head) + 1, 2, 1, None, body) + ")"
    return head + "\n    " + _render(x.body, 4, 4, 1, WIDTH, body) + ")"


def write_domain(domain: Domain, hierarchy: list[str] = ()) -> str:
    """`hierarchy`: blocks written between the declarations and the actions (HDDL's tasks and methods)."""
    d = domain
    blocks = [f"(define (domain {d.name})"]
    if d.requirements:
        blocks.append(_words_block(":requirements", [list(d.requirements)]))
    if d.types:
        blocks.append(_words_block(":types", _typed_groups(((t.name, t.parents) for t in d.types), OBJECT)))
    if d.constants:
        blocks.append(_words_block(":constants", _typed_groups(((c.name, c.types) for c in d.constants), OBJECT)))
    if d.predicates:
        blocks.append(_lines_block(":predicates", [_predicate(p) for p in d.predicates]))
    if d.functions:
        blocks.append(_lines_block(":functions", _functions(d.functions)))
    blocks.extend(hierarchy)
    for a in d.actions:
        blocks.append("")
        blocks.append(_action(a))
    for x in d.axioms:
        blocks.append("")
        blocks.append(_derived(x))
    blocks.append(")")
    return "\n".join(blocks) + "\n"


def _metric(m: Metric) -> str:
    return _after(f"  (:metric {m.direction} ", m.expression, 2, 1) + ")"


def write_problem(problem: Problem, network: str | None = None) -> str:
    """`network`: HDDL's (:htn ...) block, written after the objects; with it, a goal that is
    true (none given) is left out."""
    p = problem
    blocks = [f"(define (problem {p.name})", f"  (:domain {p.domain_name})"]
    if p.requirements:
        blocks.append(_words_block(":requirements", [list(p.requirements)]))
    if p.objects:
        blocks.append(_words_block(":objects", _typed_groups(((o.name, o.types) for o in p.objects), OBJECT)))
    facts = [_atom(a.predicate, a.args) for a in p.init]
    facts.extend(f"(= {_atom(n.fluent.name, n.fluent.args)} {write_number(n.value)})" for n in p.numeric_init)
    if network is not None:
        blocks.append(network)
    blocks.append(_lines_block(":init", facts))
    if network is None or p.goal != TRUE:
        blocks.append(_after("  (:goal ", p.goal, 2, 1) + ")")
    if p.metric is not None:
        blocks.append(_metric(p.metric))
    blocks.append(")")
    return "\n".join(blocks) + "\n"


def write(model) -> str:
    """Canonical PDDL for a Domain or a Problem; a formula, effect or expression writes as by write_formula.
    HDDL and stream-file models are canonical.write's (an HTN domain here would lose its tasks)."""
    if type(model) is Domain:
        return write_domain(model)
    if type(model) is Problem:
        return write_problem(model)
    return write_formula(model)
