"""The stream-file model -> canonical PDDLStream text, in writer.py's style.

The form:

* the items by kind, each kind in the file's order: streams, functions, external
  predicates, rules, optimizers; a blank line between items;
* a stream's or rule's keywords one per line at 4 columns, in PDDLStream's order :inputs,
  :domain, :fluents, :outputs, :certified; :inputs and :certified always, the others when
  not empty (an empty :domain and a missing one mean the same);
* a conjunction of one atom written bare, of several as `(and ...)`, on one line when it
  fits, otherwise one atom per line;
* `(:function (f ?x ...) DOMAIN)` and `(:predicate ...)` on one line when they fit,
  otherwise the domain on the next line;
* an optimizer's parts one per line, each part's items in their order, its objective last.
"""
from __future__ import annotations

from .model import Atom
from .stream_model import (
    CodeDecided, OptimizerDef, OptimizerPart, StreamDef, StreamFile, StreamRule,
)
from .writer import WIDTH, _atom, _Node, _render, _skeleton, write_typed

__all__ = ["write_stream_file"]


def _atoms_doc(atoms: tuple[Atom, ...]):
    docs = [_atom(a.predicate, a.args) for a in atoms]
    if not docs:
        return "()"
    return docs[0] if len(docs) == 1 else _Node("and", docs)


def _conjunction_after(prefix: str, atoms: tuple[Atom, ...], indent: int, trail: int) -> str:
    return prefix + _render(None, len(prefix), indent, trail, WIDTH, _atoms_doc(atoms))


def _keyword_lines(items: list[tuple[str, object]], indent: int) -> list[str]:
    """One line per (keyword, payload): typed variables, predicate names or atoms; the last
    line's width counts the ')' that closes the item."""
    pad = " " * indent
    lines = []
    for i, (keyword, payload) in enumerate(items):
        trail = 1 if i == len(items) - 1 else 0
        if keyword in (":inputs", ":outputs"):
            lines.append(f"{pad}{keyword} ({write_typed(payload)})")
        elif keyword == ":fluents":
            lines.append(f"{pad}{keyword} ({' '.join(payload)})")
        else:
            lines.append(_conjunction_after(f"{pad}{keyword} ", payload, indent, trail))
    return lines


def _stream(s: StreamDef) -> str:
    items = [(":inputs", s.inputs)]
    items += [(k, v) for k, v in ((":domain", s.domain), (":fluents", s.fluents), (":outputs", s.outputs)) if v]
    items.append((":certified", s.certified))
    return "\n".join([f"  (:stream {s.name}", *_keyword_lines(items, 4)]) + ")"


def _rule(r: StreamRule) -> str:
    items = [(":inputs", r.inputs), (":domain", r.domain), (":certified", r.certified)]
    return "\n".join(["  (:rule", *_keyword_lines(items, 4)]) + ")"


def _code_decided(keyword: str, x: CodeDecided) -> str:
    head = f"  ({keyword} {_skeleton(x.name, x.params)}"
    if not x.domain:
        return head + ")"
    doc = _atoms_doc(x.domain)
    width = len(doc) if type(doc) is str else doc.width
    if len(head) + 1 + width + 1 <= WIDTH:
        return head + " " + _render(None, len(head) + 1, 2, 1, None, doc) + ")"
    return head + "\n" + _conjunction_after("    ", x.domain, 4, 1) + ")"


def _optimizer_part(p: OptimizerPart) -> str:
    if p.kind == "variables":
        head = f"    (:variables ({' '.join(p.head)})"
    else:
        head = f"    (:constraint {_atom(p.head.predicate, p.head.args)}"
    if not p.items:
        return head + ")"
    return "\n".join([head, *_keyword_lines(list(p.items), 6)]) + ")"


def _optimizer(o: OptimizerDef) -> str:
    lines = [f"  (:optimizer {o.name}", *(_optimizer_part(p) for p in o.parts)]
    if o.objective is not None:
        lines.append(f"    (:objective {o.objective})")
    return "\n".join(lines) + ")"


def write_stream_file(streams: StreamFile) -> str:
    items = [_stream(s) for s in streams.streams]
    items += [_code_decided(":function", f) for f in streams.functions]
    items += [_code_decided(":predicate", p) for p in streams.predicates]
    items += [_rule(r) for r in streams.rules]
    items += [_optimizer(o) for o in streams.optimizers]
    blocks = [f"(define (stream {streams.name})"]
    for item in items:
        blocks.append("")
        blocks.append(item)
    blocks[1:2] = []   # no blank line right after the header
    blocks.append(")")
    return "\n".join(blocks) + "\n"
