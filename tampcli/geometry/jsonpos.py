"""JSON that remembers where every value and key stood, so a scene error can name file:line:col.

The standard library's json module drops positions, so this is a small recursive-descent
reader of RFC 8259 JSON plus `//` line comments (scene files are written by hand). It returns
`Node`s; `Node.plain()` gives back ordinary Python values.
"""
from __future__ import annotations

import bisect
import re
from dataclasses import dataclass, field
from typing import Any

from ..lang.errors import Diagnostic, SourceError, source_line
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
