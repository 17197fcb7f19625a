"""Lark's syntax exceptions -> located diagnostics worded for a person.

Never shows lark's terminal names (`__ANON_3`, `RPAR`): every expected terminal is
said as the keyword itself or in words, with the construct and section the parser
was in ("in action 'stack', in :effect") and a did-you-mean for misspelt keywords.
"""
from __future__ import annotations

import difflib
import re

from .errors import Diagnostic, source_line
from .model import Loc

_COMMENT = re.compile(r";[^\n]*")
_PARENS = re.compile(r"[()]")


def loc_at(text: str, offset: int, name: str) -> Loc:
    line = text.count("\n", 0, offset) + 1
    col = offset - (text.rfind("\n", 0, offset) + 1) + 1
    return Loc(name, line, col)


def strip_comments(text: str) -> str:
    """The text with comments blanked out, offsets unchanged."""
    return _COMMENT.sub(lambda m: " " * len(m.group()), text)


# terminal name -> how to say it in a message
TERMINAL_WORDS = {
    "LPAR": "'('",
    "RPAR": "')'",
    "NAME": "a name",
    "VARIABLE": "a variable (?x)",
    "NUMBER": "a number",
    "REQUIREMENT": "a requirement (:strips, :typing, ...)",
    "COMPARATOR": "a comparison (<, <=, >, >=)",
    "ARITH_OP": "an arithmetic operator (+, -, *, /)",
    "$END": "end of file",
}
# terminals never worth naming: they are alternatives to '(' that exist for speed
SILENT_TERMINALS = {"GROUND_ATOM"}

SECTION_WORDS = {
    ":requirements": "in :requirements", ":types": "in :types", ":constants": "in :constants",
    ":predicates": "in :predicates", ":functions": "in :functions", ":parameters": "in :parameters",
    ":precondition": "in :precondition", ":effect": "in :effect", ":objects": "in :objects",
    ":init": "in :init", ":goal": "in :goal", ":metric": "in :metric", ":domain": "in :domain",
}



def _describe_token(token) -> str:
    kind = token.type
    if kind == "$END" or (not token.value and kind != "NAME"):
        return "end of file"
    value = str(token.value)
    if kind == "NAME":
        return f"name '{value}'"
    if kind == "VARIABLE":
        return f"variable '{value}'"
    if kind == "NUMBER":
        return f"number {value}"
    if kind == "GROUND_ATOM":
        return f"'{value.split()[0] if value.split() else value}'"
    if len(value) > 30:
        value = value[:27] + "..."
    return f"'{value}'"


def _expected_words(expected, words) -> list[str]:
    out = []
    for term in expected:
        if term in SILENT_TERMINALS:
            continue
        out.append(TERMINAL_WORDS.get(term) or words.get(term) or term.lower())
    # keywords first, then kinds of token, then parentheses
    def rank(w):
        return (w in ("'('", "')'", "end of file"), w.startswith("a ") or w.startswith("an "), w == "')'", w)
    return sorted(set(out), key=rank)


def _join_or(items: list[str]) -> str:
    if not items:
        return ""
    if len(items) == 1:
        return items[0]
    if len(items) > 8:
        items = items[:7] + [f"{len(items) - 7} other kinds of token"]
    return ", ".join(items[:-1]) + " or " + items[-1]


def _context(exc) -> tuple[str, ...]:
    """Where in the file the parser was, read from the open constructs on its stack."""
    try:
        stack = exc.interactive_parser.parser_state.value_stack
    except AttributeError:
        return ()
    ctx: list[str] = []
    prev = None
    for item in stack:
        value = getattr(item, "value", None)
        kind = getattr(item, "type", None)
        if prev in (":action", ":derived") and kind == "NAME":
            ctx.append(f"in {'action' if prev == ':action' else 'derived predicate'} '{value}'")
        elif prev == ":derived" and isinstance(item, tuple) and item and item[0] == "skeleton":
            ctx.append(f"in derived predicate '{item[1]}'")
        elif prev in ("domain", "problem") and kind == "NAME":
            ctx.append(f"in {prev} '{value}'")
        if isinstance(value, str) and value in SECTION_WORDS:
            ctx.append(SECTION_WORDS[value])
        prev = value if isinstance(value, str) else prev
    # keep the innermost construct and the innermost section
    out = []
    named = [c for c in ctx if not c.startswith("in :")]
    sections = [c for c in ctx if c.startswith("in :")]
    if named:
        out.append(named[-1])
    if sections:
        out.append(sections[-1])
    return tuple(out)


def _open_paren_at_eof(lowered: str, name: str, text: str) -> Loc | None:
    stripped = strip_comments(lowered)
    stack = []
    for m in _PARENS.finditer(stripped):
        if m.group() == "(":
            stack.append(m.start())
        elif stack:
            stack.pop()
    return loc_at(text, stack[0], name) if stack else None


def syntax_diagnostic(exc, text: str, lowered: str, name: str, words) -> Diagnostic:
    import lark.exceptions as lx

    if isinstance(exc, lx.UnexpectedCharacters):
        loc = Loc(name, exc.line, exc.column)
        char = text[exc.pos_in_stream] if exc.pos_in_stream < len(text) else ""
        expected = _expected_words(exc.allowed or (), words)
        if char == ":" or (char.isalpha() and exc.allowed):
            word = re.match(r"[^\s()]+", text[exc.pos_in_stream:]).group()
            message = f"unexpected '{word}'"
        else:
            message = f"unexpected character {char!r}"
        diag = Diagnostic(loc, message, expected=_join_or(expected) or None, context=_context(exc),
                          source_line=source_line(text, loc.line))
        _did_you_mean(diag, text[exc.pos_in_stream:], expected)
        return diag

    token = getattr(exc, "token", None)
    at_end = isinstance(exc, lx.UnexpectedEOF) or (token is not None and token.type == "$END")
    expected = _expected_words(getattr(exc, "expected", ()) or (), words)
    if at_end:
        open_at = _open_paren_at_eof(lowered, name, text)
        lines = text.split("\n")
        last = len(lines)
        while last > 1 and not lines[last - 1].strip():
            last -= 1
        loc = Loc(name, last, len(lines[last - 1]) + 1)
        if open_at is not None and "')'" in expected:
            message = f"unexpected end of file: the '(' at line {open_at.line}, column {open_at.col} is never closed"
        elif not text.strip():
            loc = Loc(name, 1, 1)
            message = "the file is empty: expected a domain or problem definition"
        else:
            message = "unexpected end of file"
        return Diagnostic(loc, message, expected=_join_or(expected) or None, context=_context(exc),
                          source_line=source_line(text, loc.line))

    loc = Loc(name, token.line, token.column)
    message = f"unexpected {_describe_token(token)}"
    if token.type == "RPAR" and "')'" not in expected and len(expected) <= 3:
        message = "unexpected ')': this expression is closed too early"
    diag = Diagnostic(loc, message, expected=_join_or(expected) or None, context=_context(exc),
                      source_line=source_line(text, loc.line))
    _did_you_mean(diag, str(token.value), expected)
    return diag


def _did_you_mean(diag: Diagnostic, rest: str, expected: list[str]):
    m = re.match(r"[^\s()]+", rest or "")
    if not m:
        return
    word = m.group().lower()
    keywords = [e.strip("'") for e in expected if e.startswith("'") and len(e) > 3]
    close = difflib.get_close_matches(word, keywords, n=1, cutoff=0.7)
    if close:
        diag.hint = f"did you mean '{close[0]}'?"
