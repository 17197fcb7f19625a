"""JSON that remembers where every value and key stood, so an error in a file can name file:line:col.

The standard library's json module drops positions, so this is a small recursive-descent
reader of RFC 8259 JSON plus `//` line comments (scene files are written by hand). It returns
`Node`s; `Node.plain()` gives back ordinary Python values. `Fields` reads one object's fields
with their types checked, reporting each mistake (a wrong type, a missing or unknown field, a
number out of range) as a located error, so that a file with three bad fields gets three errors.
"""
from __future__ import annotations

import bisect
import difflib
import math
import re
from dataclasses import dataclass, field
from typing import Any

from ..lang.errors import Diagnostic, Reporter, SourceError, source_line
from ..lang.model import Loc

KINDS = ("object", "array", "string", "number", "boolean", "null")


@dataclass(frozen=True, slots=True)
class Node:
    kind: str                       # one of KINDS
    value: Any                      # dict[str, Node] | list[Node] | str | int | float | bool | None
    loc: Loc
    key_locs: dict[str, Loc] = field(default_factory=dict, compare=False, repr=False)  # objects only

    def plain(self) -> Any:
        if self.kind == "object":
            return {k: v.plain() for k, v in self.value.items()}
        if self.kind == "array":
            return [v.plain() for v in self.value]
        return self.value


_NUMBER = re.compile(r"-?(?:0|[1-9]\d*)(?:\.\d+)?(?:[eE][+-]?\d+)?")
_ESCAPES = {'"': '"', "\\": "\\", "/": "/", "b": "\b", "f": "\f", "n": "\n", "r": "\r", "t": "\t"}
_WORDS = {"true": ("boolean", True), "false": ("boolean", False), "null": ("null", None)}


class _Reader:
    def __init__(self, text: str, file: str):
        self.text, self.file, self.i = text, file, 0
        self.line_starts = [0] + [m.end() for m in re.finditer("\n", text)]

    def loc(self, index: int | None = None) -> Loc:
        index = self.i if index is None else index
        line = bisect.bisect_right(self.line_starts, index)
        return Loc(self.file, line, index - self.line_starts[line - 1] + 1)

    def fail(self, message: str, expected: str | None = None, index: int | None = None):
        loc = self.loc(index)
        raise SourceError(Diagnostic(loc, message, expected=expected,
                                     source_line=source_line(self.text, loc.line)))

    def skip_space(self):
        text, n = self.text, len(self.text)
        while self.i < n:
            c = text[self.i]
            if c in " \t\r\n":
                self.i += 1
            elif text.startswith("//", self.i):
                end = text.find("\n", self.i)
                self.i = n if end < 0 else end
            else:
                return

    def peek(self) -> str:
        self.skip_space()
        return self.text[self.i] if self.i < len(self.text) else ""

    def value(self) -> Node:
        c = self.peek()
        start = self.loc()
        if c == "{":
            return self.object(start)
        if c == "[":
            return self.array(start)
        if c == '"':
            return Node("string", self.string(), start)
        if c == "-" or c.isdigit():
            m = _NUMBER.match(self.text, self.i)
            if not m:
                self.fail("malformed number", "digits, as in 1, -0.5 or 2e-3")
            self.i = m.end()
            s = m.group()
            return Node("number", float(s) if any(ch in s for ch in ".eE") else int(s), start)
        for word, (kind, val) in _WORDS.items():
            if self.text.startswith(word, self.i):
                self.i += len(word)
                return Node(kind, val, start)
        if not c:
            self.fail("unexpected end of file", "a value")
        self.fail(f"unexpected character {c!r}", "a value: object, array, string, number, true, false or null")

    def object(self, start: Loc) -> Node:
        self.i += 1
        members: dict[str, Node] = {}
        key_locs: dict[str, Loc] = {}
        if self.peek() == "}":
            self.i += 1
            return Node("object", members, start, key_locs)
        while True:
            if self.peek() != '"':
                self.fail("expected a member name in double quotes", '"name": value')
            key_at = self.i
            key = self.string()
            if key in members:
                self.fail(f"duplicate key {key!r}", index=key_at)
            if self.peek() != ":":
                self.fail(f"expected ':' after the key {key!r}")
            self.i += 1
            members[key] = self.value()
            key_locs[key] = self.loc(key_at)
            c = self.peek()
            self.i += 1
            if c == "}":
                return Node("object", members, start, key_locs)
            if c != ",":
                self.i -= 1
                self.fail("expected ',' or '}' after an object member")

    def array(self, start: Loc) -> Node:
        self.i += 1
        items: list[Node] = []
        if self.peek() == "]":
            self.i += 1
            return Node("array", items, start)
        while True:
            items.append(self.value())
            c = self.peek()
            self.i += 1
            if c == "]":
                return Node("array", items, start)
            if c != ",":
                self.i -= 1
                self.fail("expected ',' or ']' after an array element")

    def string(self) -> str:
        text, start = self.text, self.i
        self.i += 1
        out = []
        while True:
            end = self.i
            while end < len(text) and text[end] not in '"\\\n':
                end += 1
            out.append(text[self.i:end])
            self.i = end
            if end >= len(text) or text[end] == "\n":
                self.fail("unterminated string", index=start)
            if text[end] == '"':
                self.i += 1
                return "".join(out)
            esc = text[end + 1:end + 2]
            if esc in _ESCAPES:
                out.append(_ESCAPES[esc])
                self.i = end + 2
            elif esc == "u" and re.fullmatch(r"[0-9a-fA-F]{4}", text[end + 2:end + 6]):
                out.append(chr(int(text[end + 2:end + 6], 16)))
                self.i = end + 6
            else:
                self.fail("invalid escape in a string", r'one of \" \\ \/ \b \f \n \r \t \uXXXX', index=end)


def parse_json(text: str, file: str = "<string>") -> Node:
    """Parse JSON (with `//` comments) into located Nodes; a syntax error is a SourceError."""
    reader = _Reader(text, file)
    node = reader.value()
    if reader.peek():
        reader.fail("unexpected content after the top-level value")
    return node


# --------------------------------------------------------------------------- reading fields

KIND_WORDS = {"object": "an object", "array": "an array", "string": "a string", "number": "a number",
              "boolean": "true or false", "null": "null"}


class Fields:
    """One JSON object's fields, read with their types checked; unknown fields are reported."""

    def __init__(self, node: Node, what: str, rep: Reporter, known: tuple[str, ...]):
        self.node, self.what, self.rep = node, what, rep
        for key, loc in node.key_locs.items():
            if key not in known:
                close = difflib.get_close_matches(key, known, n=1)
                rep.error(loc, f"unknown field {key!r} in {what}", context=(),
                          hint=f"did you mean {close[0]!r}?" if close else f"known fields: {', '.join(known)}")

    def __contains__(self, key: str) -> bool:
        return key in self.node.value

    def loc(self, key: str) -> Loc:
        value = self.node.value.get(key)
        return value.loc if value is not None else self.node.loc

    def key_loc(self, key: str) -> Loc:
        return self.node.key_locs.get(key, self.node.loc)

    def get(self, key: str, kinds: tuple[str, ...], expected: str, required: bool = False) -> Node | None:
        value = self.node.value.get(key)
        if value is None:
            if required:
                self.rep.error(self.node.loc, f"{self.what} has no {key!r} field", expected=expected)
            return None
        if value.kind not in kinds:
            self.wrong(value, key, expected)
            return None
        return value

    def wrong(self, value: Node, key: str, expected: str):
        self.rep.error(value.loc, f"field {key!r} of {self.what} must be {expected}, "
                                  f"not {KIND_WORDS[value.kind]}")

    def string(self, key: str, default: str | None = None, required: bool = False) -> str | None:
        value = self.get(key, ("string",), "a string", required)
        return default if value is None else value.value

    def number(self, key: str, default: float | None = None, *, required: bool = False,
               minimum: float | None = None, positive: bool = False) -> float | None:
        value = self.get(key, ("number",), "a number", required)
        if value is None:
            return default
        return checked_number(self.rep, value, f"field {key!r} of {self.what}", minimum, positive)

    def boolean(self, key: str, default: bool) -> bool:
        value = self.get(key, ("boolean",), "true or false")
        return default if value is None else value.value

    def numbers(self, key: str, length: int | None = None, *, required: bool = False,
                positive: bool = False, minimum: float | None = None) -> tuple[float, ...] | None:
        expected = f"an array of {length} numbers" if length else "an array of numbers"
        value = self.get(key, ("array",), expected, required)
        if value is None:
            return None
        return checked_numbers(self.rep, value, f"field {key!r} of {self.what}", length, positive, minimum)


def checked_number(rep: Reporter, node: Node, what: str, minimum=None, positive=False) -> float | None:
    """The number, or None (reported) when it is out of range: nothing is built from a bad value."""
    x = float(node.value)
    if not math.isfinite(x):
        rep.error(node.loc, f"{what} must be finite")
    elif positive and x <= 0:
        rep.error(node.loc, f"{what} must be positive, not {node.value}")
    elif minimum is not None and x < minimum:
        rep.error(node.loc, f"{what} must be at least {minimum}, not {node.value}")
    else:
        return x
    return None


def checked_numbers(rep: Reporter, node: Node, what: str, length=None, positive=False, minimum=None):
    """The array's numbers, or None (reported) when one is not a number or out of range, or the
    length is not `length`."""
    if length is not None and len(node.value) != length:
        rep.error(node.loc, f"{what} must have {length} numbers, not {len(node.value)}")
        return None
    out = []
    for i, item in enumerate(node.value):
        if item.kind != "number":
            rep.error(item.loc, f"item {i + 1} of {what} must be a number, not {KIND_WORDS[item.kind]}")
            return None
        out.append(checked_number(rep, item, f"item {i + 1} of {what}", minimum, positive))
    return None if None in out else tuple(out)
