"""Lark's syntax exceptions -> located diagnostics worded for a person.

Never shows lark's terminal names (`__ANON_3`, `RPAR`): every expected terminal is said
as the keyword itself or in words. The context ("in action 'stack', in :effect") is read
from the source text up to the error, not from the parser's stack, so that a section
counts as open only while the parser is still inside it. Misspelt keywords get a
did-you-mean; PDDL features tamp does not support get a message that names them.
"""
from __future__ import annotations

import difflib
import re
from dataclasses import dataclass, field

from .errors import Diagnostic, source_line
from .model import Loc

_COMMENT = re.compile(r";[^\n]*")
_TOKEN = re.compile(r"[()]|[^\s();]+")
_WORD = re.compile(r"[^\s();]+")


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
    "PROBLEM_NAME": "a name",
    "VARIABLE": "a variable (?x)",
    "NUMBER": "a number",
    "REQUIREMENT": "a requirement (:strips, :typing, ...)",
    "COMPARATOR": "a comparison (<, <=, >, >=)",
    "ARITH_OP": "an arithmetic operator (+, -, *, /)",
    "$END": "end of file",
}
# terminals never worth naming: they are alternatives to '(' or a name that exist for speed
SILENT_TERMINALS = {"GROUND_ATOMS", "GROUND_ATOM", "NAME_RUN"}

# keywords that open a parenthesised section, and the sections of an action (keyword + one element)
SECTIONS = (":requirements", ":types", ":constants", ":predicates", ":functions", ":objects", ":init",
            ":goal", ":metric", ":domain")
ACTION_SECTIONS = (":parameters", ":precondition", ":effect")
# HDDL: the sections of a method and of the problem's (:htn ...) (keyword + one element), and
# the spellings the IPC parsers also accept, which an "expected" list need not repeat
HTN_SECTIONS = (":task", ":subtasks", ":tasks", ":ordered-subtasks", ":ordered-tasks", ":ordering", ":order",
                ":constraints", ":constraint")
HTN_ALIASES = {":tasks": ":subtasks", ":ordered-tasks": ":ordered-subtasks", ":order": ":ordering",
               ":constraint": ":constraints"}
HTN_ITEMS = (":task", ":method", ":htn")      # what opens a task declaration, a method, the initial network
KEYWORDS = SECTIONS + ACTION_SECTIONS + (":action", ":derived")
FORMULA_WORDS = ("and", "or", "not", "imply", "exists", "forall", "when", "either", "define", "domain", "problem",
                 "increase", "decrease", "assign", "scale-up", "scale-down", "minimize", "maximize")

# PDDL that tamp does not support, said by name instead of as a bare syntax error
UNSUPPORTED = {
    ":durative-action": "durative actions (PDDL 2.1 temporal planning) are not supported",
    ":duration": "durative actions (PDDL 2.1 temporal planning) are not supported",
    ":condition": "durative actions (PDDL 2.1 temporal planning) are not supported",
    ":constraints": "state-trajectory constraints (PDDL 3 ':constraints') are not supported",
    ":process": "processes (PDDL+) are not supported",
    ":event": "events (PDDL+) are not supported",
    ":task": "HTN tasks belong to HDDL, which this PDDL reader does not read",
    ":method": "HTN methods belong to HDDL, which this PDDL reader does not read",
    ":htn": "HTN task networks belong to HDDL, which this PDDL reader does not read",
    ":length": "the PDDL 1 ':length' section is not supported",
    ":situation": "the PDDL 1 ':situation' section is not supported",
    "preference": "preferences (PDDL 3) are not supported",
    "at": "timed initial literals and 'at start'/'at end' conditions (temporal PDDL) are not supported",
    "over": "'over all' conditions (temporal PDDL) are not supported",
}
# an HDDL file read with the HDDL grammar: the HTN words are not unsupported, but may be misplaced
HTN_MISPLACED = {
    ":htn": "the initial task network (:htn ...) belongs in a problem file, not in a domain",
    ":method": "methods belong in a domain file, not in a problem",
    ":task": "compound tasks are declared in a domain file, not in a problem",
}
HTN_OUTSIDE = ("belongs in a (:method ...) or in the problem's (:htn ...): a task network is its :subtasks or "
               ":ordered-subtasks, :ordering and :constraints")
# a section standing in the wrong kind of file
MISPLACED = {
    ":objects": "':objects' belongs in a problem file; a domain declares its objects in :constants",
    ":init": "':init' belongs in a problem file, not in a domain",
    ":goal": "':goal' belongs in a problem file, not in a domain",
    ":metric": "':metric' belongs in a problem file, not in a domain",
    ":action": "actions belong in a domain file, not in a problem",
    ":predicates": "':predicates' belongs in a domain file, not in a problem",
    ":types": "':types' belongs in a domain file, not in a problem",
    ":constants": "':constants' belongs in a domain file; a problem declares its objects in :objects",
    ":functions": "':functions' belongs in a domain file, not in a problem",
    ":derived": "derived predicates belong in a domain file, not in a problem",
}


# --------------------------------------------------------------------------- where the parser was


@dataclass
class _Open:
    """An expression whose '(' is still open at the error."""
    offset: int
    head_offset: int | None = None                     # where its first word stands
    words: list[str] = field(default_factory=list)   # its first two words (head and name)
    last: str | None = None                            # the last word directly inside it
    sections: set[str] = field(default_factory=set)    # the action sections seen directly inside it
    child_first: bool = False                          # a '(' came before any word
    name: str | None = None                            # of a define (domain/problem) or a :derived
    keyword: str | None = None                         # the last :keyword directly inside it
    after_keyword: int = 0                             # complete elements since that keyword

    @property
    def head(self) -> str | None:
        return None if self.child_first or not self.words else self.words[0]

    def describe(self) -> str:
        if self.head is None:
            return "(("
        named = self.head.startswith(":") and self.head not in SECTIONS and self.head != ":htn"
        shown = self.words[:2] if named else self.words[:1]
        if self.head == "define" and self.name:
            return f"(define ({self.name})"
        return "(" + " ".join(shown)

    def element(self):
        if self.keyword is not None:
            self.after_keyword += 1


def _open_expressions(stripped: str, end: int) -> list[_Open]:
    """The expressions still open at offset `end`, outermost first."""
    stack: list[_Open] = []
    for m in _TOKEN.finditer(stripped, 0, end):
        tok = m.group()
        if tok == "(":
            if stack and not stack[-1].words:
                stack[-1].child_first = True
            stack.append(_Open(m.start()))
        elif tok == ")":
            if not stack:
                continue
            closed = stack.pop()
            if stack:
                parent = stack[-1]
                if parent.head in ("define",) and closed.head in ("domain", "problem") and len(closed.words) > 1:
                    parent.name = f"{closed.head} {closed.words[1]}"
                elif parent.head == ":derived" and parent.name is None and closed.head:
                    parent.name = closed.head
                parent.element()
        elif stack:
            top = stack[-1]
            if top.words and (tok in ACTION_SECTIONS or tok in HTN_SECTIONS):
                top.keyword, top.after_keyword = tok, 0
                top.sections.add(tok)
            else:
                top.element()
            if not top.words:
                top.head_offset = m.start()
            if len(top.words) < 2:  # a huge section is one frame: keep it small
                top.words.append(tok)
            top.last = tok
    return stack


def _context(stack: list[_Open]) -> tuple[str, ...]:
    """("in action 'stack'", "in :effect"): the innermost named construct and the innermost open section."""
    named, section = None, None
    for frame in stack:
        head = frame.head
        if head == "define" and frame.name:
            kind, _, name = frame.name.partition(" ")
            named = f"in {kind} '{name}'"
        elif head == ":action" and len(frame.words) > 1:
            named = f"in action '{frame.words[1]}'"
        elif head == ":derived" and frame.name:
            named = f"in derived predicate '{frame.name}'"
        elif head == ":method" and len(frame.words) > 1:
            named = f"in method '{frame.words[1]}'"
        elif head == ":task" and len(frame.words) > 1:
            named = f"in task '{frame.words[1]}'"
        elif head == ":htn":
            named = "in the initial task network (:htn)"
        if head in SECTIONS:
            section = f"in {head}"
        elif frame.keyword is not None and frame.after_keyword == 0:
            section = f"in {frame.keyword}"
    return tuple(c for c in (named, section) if c)


# --------------------------------------------------------------------------- what was expected


def _terminal_name(term: str) -> str:
    return term.rsplit("__", 1)[-1] if "__" in term and not term.startswith("__") else term


def _expected_words(expected, words) -> list[str]:
    out = set()
    for term in expected:
        short = _terminal_name(term)
        if short in SILENT_TERMINALS:
            continue
        said = TERMINAL_WORDS.get(short) or words.get(term) or words.get(short)
        if said is None:  # an anonymous pattern: never show its internal name
            continue
        out.add(said)
    out -= {f"'{alias}'" for alias, main in HTN_ALIASES.items() if f"'{main}'" in out}

    # keywords first, then kinds of token, then parentheses and the end
    def rank(w):
        return (w in ("'('", "')'", "end of file"), w.startswith(("a ", "an ")), w == "end of file", w == "')'", w)
    return sorted(out, key=rank)


def _join_or(items: list[str]) -> str:
    if not items:
        return ""
    if len(items) == 1:
        return items[0]
    if len(items) > 12:
        items = items[:11] + [f"{len(items) - 11} other kinds of token"]
    return ", ".join(items[:-1]) + " or " + items[-1]


def _acceptable(exc, fallback) -> set[str]:
    """The terminals the parser would really take here.

    LALR tables merge lookaheads, so `exc.expected` can list a token that would fail a
    step later (a '(' after a finished precondition). Running the automaton on a copy of
    the state stack for each candidate tells the truth; lark's own `accepts()` does the
    same but deep-copies every value built so far, which takes minutes on a large file.
    """
    parser = getattr(exc, "interactive_parser", None)
    try:
        conf = parser.parser_state.parse_conf
        stack = parser.parser_state.state_stack
    except AttributeError:
        return set(fallback or ())
    return {term for term in conf.states[stack[-1]] if _terminal_name(term).isupper() and _would_shift(conf, list(stack), term)}


def _would_shift(conf, stack: list, term: str) -> bool:
    """Whether the automaton, after every reduction `term` triggers, shifts it (or accepts, for the end)."""
    from lark.parsers.lalr_analysis import Shift

    while True:
        action, arg = conf.states[stack[-1]].get(term, (None, None))
        if action is None:
            return False
        if action is Shift:
            return True
        size = len(arg.expansion)
        if size:
            del stack[-size:]
        stack.append(conf.states[stack[-1]][arg.origin.name][1])
        if term == "$END" and stack[-1] == conf.end_state:
            return True


# --------------------------------------------------------------------------- the diagnostic


def _describe_token(token, word: str) -> str:
    kind = _terminal_name(token.type)
    if kind in ("NAME", "NAME_RUN", "PROBLEM_NAME"):
        return f"name '{word}'"
    if kind == "VARIABLE":
        return f"variable '{word}'"
    if kind == "NUMBER":
        return f"number {word}"
    if kind in ("LPAR", "GROUND_ATOMS", "GROUND_ATOM"):
        return "'('"
    if kind == "RPAR":
        return "')'"
    return f"'{word}'"


def _pos_of_end(text: str) -> int:
    return len(text.rstrip())


def syntax_diagnostic(exc, text: str, lowered: str, name: str, words) -> Diagnostic:
    from lark.exceptions import UnexpectedCharacters, UnexpectedEOF

    stripped = strip_comments(lowered)
    token = getattr(exc, "token", None)
    at_end = isinstance(exc, UnexpectedEOF) or (token is not None and token.type == "$END")

    if at_end:
        pos = _pos_of_end(stripped)
    elif isinstance(exc, UnexpectedCharacters):
        pos = exc.pos_in_stream
    else:
        pos = token.start_pos if token.start_pos is not None else 0
    # ':ordered-subtask' lexes as the keyword ':order' and the name 'ed-subtask': speak of the whole word
    glued = None if at_end else _glued_start(stripped, pos)
    if glued is not None:
        pos = glued
    stack = _open_expressions(stripped, pos)
    fallback = getattr(exc, "allowed", None) or getattr(exc, "expected", None)
    expected = _expected_words(_acceptable(exc, fallback), words)
    context = _context(stack)

    if at_end:
        return _end_of_file(text, stripped, name, stack, expected, context)

    loc = loc_at(text, pos, name)
    m = _WORD.match(lowered, pos)
    word = m.group() if m else lowered[pos:pos + 1]
    if isinstance(exc, UnexpectedCharacters):
        char = text[pos] if pos < len(text) else ""
        if word.startswith(":") or (char.isalpha() and char.isascii()):
            message = f"unexpected '{word}'"
        else:
            message = f"unexpected character {char!r}"
    else:
        message = f"unexpected {_describe_token(token, word)}"
    if glued is not None:
        message = f"unexpected '{word}'"
    diag = Diagnostic(loc, message, expected=_join_or(expected) or None, context=context,
                      source_line=source_line(text, loc.line))
    if glued is not None:  # what the parser expected was after the keyword it took: not worth saying
        diag.expected = None
        _did_you_mean(diag, word, [])
        return diag
    if "':method'" in words.values():  # the HDDL grammar: its own words first, then what PDDL shares
        if _explain_htn(diag, word, _char_kind(text, pos), stack, stripped, pos, text, name):
            return diag
        word_is_htn = word in HTN_SECTIONS or word in HTN_ITEMS
        unsupported = {k: v for k, v in UNSUPPORTED.items() if not (word_is_htn and k == word)}
    else:
        unsupported = UNSUPPORTED
    _explain(diag, word, _char_kind(text, pos), stack, expected, text, name, unsupported)
    return diag


def _glued_start(stripped: str, pos: int) -> int | None:
    """Where the word around `pos` starts, if it is a ':keyword' that the lexer split after a keyword
    it knows (None if the token at `pos` starts a word of its own)."""
    start = pos
    while start > 0 and not stripped[start - 1].isspace() and stripped[start - 1] not in "()":
        start -= 1
    return start if start < pos and stripped[start] == ":" else None


def _explain_htn(diag: Diagnostic, word: str, kind: str, stack, stripped: str, pos: int, text: str,
                 name: str) -> bool:
    """What only HDDL has: misplaced HTN items, an item or a section after a ')' too few, a subtask
    left open. True when it said something (then the PDDL explanations are not tried)."""
    opened_by_word = bool(stack) and not stack[-1].words and not stack[-1].child_first
    in_file = stack[0].name.partition(" ")[0] if stack and stack[0].name else None   # 'domain' / 'problem'
    if kind == "(":  # the word a '(' opens tells what was meant
        m = _WORD.match(stripped, pos + 1)
        opened = m.group() if m else ""
    else:
        opened = None
    if word in HTN_MISPLACED and opened_by_word and len(stack) == 2:
        if (word == ":htn") == (in_file == "domain"):
            diag.message = f"unexpected '{word}': {HTN_MISPLACED[word]}"
            diag.expected = None
            return True
        return False
    items = SECTIONS + (":action", ":derived") + HTN_ITEMS
    if opened in items and len(stack) >= 2:
        # '(:task t :parameters (?x)' and then '(:method': the '(' ends nothing, the item before is open
        _still_open(diag, stack[1], text, name)
        return True
    if word in HTN_ITEMS and opened_by_word and len(stack) > 2:
        _still_open(diag, stack[1], text, name)
        return True
    owners = [i for i, f in enumerate(stack) if f.head in (":method", ":htn")]
    if word in HTN_SECTIONS + ACTION_SECTIONS and owners and owners[-1] < len(stack) - 1:
        # ':ordering' inside the '(and' of :subtasks: that '(and' lacks its ')'
        _still_open(diag, stack[owners[-1] + 1], text, name)
        return True
    if word in HTN_SECTIONS and word != ":task" and not owners:
        diag.message = f"unexpected '{word}': it {HTN_OUTSIDE}"
        diag.expected = None
        return True
    section = next((f.keyword for f in reversed(stack) if f.keyword in HTN_SECTIONS and f.after_keyword == 0), None)
    if kind == "(" and section and section != ":task" and stack and stack[-1].head not in (None, "and", "not"):
        what = ("an ordering is (< id1 id2)" if section in (":ordering", ":order")
                else "a subtask is (task arg ...) or (id (task arg ...))")
        _still_open(diag, stack[-1], text, name, f"{what}; ")
        return True
    return False


def _still_open(diag: Diagnostic, frame: _Open, text: str, name: str, prefix: str = ""):
    where = loc_at(text, frame.offset, name)
    diag.hint = (f"{prefix}is a ')' missing before it? the '{frame.describe()}' at line {where.line}, "
                 f"column {where.col} is still open")


def _char_kind(text: str, pos: int) -> str:
    c = text[pos] if pos < len(text) else " "
    if c in "()":
        return c
    if not c.isascii():
        return "non-ascii"
    if c in "[]{}":
        return "bracket"
    return "word"


def _end_of_file(text, stripped, name, stack, expected, context) -> Diagnostic:
    end = _pos_of_end(stripped)
    if not stripped.strip():
        loc = Loc(name, 1, 1)
        what = "empty" if not text.strip() else "only comments and white space"
        return Diagnostic(loc, f"the file is {what}: expected a domain or problem definition",
                          expected="'(define (domain NAME) ...)' or '(define (problem NAME) ...)'",
                          source_line=source_line(text, 1))
    loc = loc_at(text, end, name)
    if stack and "')'" in expected:
        inner = stack[-1]
        where = loc_at(text, inner.offset, name)
        message = (f"unexpected end of file: the '(' at line {where.line}, column {where.col}, which opens "
                   f"'{inner.describe()}', is never closed")
        if len(stack) == 2:
            outer = loc_at(text, stack[0].offset, name)
            message += f", nor is the '{stack[0].describe()}' at line {outer.line}, column {outer.col}"
        elif len(stack) > 2:
            message += f", nor are {len(stack) - 1} '(' around it"
        hint = f"add {len(stack)} ')'" if len(stack) > 1 else "add ')'"
        return Diagnostic(loc, message, expected=_join_or(expected) or None, context=context,
                          source_line=source_line(text, loc.line), hint=hint + " where each expression ends")
    return Diagnostic(loc, "unexpected end of file", expected=_join_or(expected) or None, context=context,
                      source_line=source_line(text, loc.line))


def _explain(diag: Diagnostic, word: str, kind: str, stack, expected, text: str, name: str,
             unsupported=UNSUPPORTED):
    """Say more than 'unexpected': unsupported features, misplaced sections, missing or stray ')'."""
    # the word is the first thing inside the innermost '(': it names what that '(' opens
    opened_by_word = bool(stack) and not stack[-1].words and not stack[-1].child_first
    if kind == "non-ascii":
        diag.hint = "names may use only ASCII letters, digits, '-' and '_'"
    elif kind == "bracket":
        diag.hint = "PDDL groups with '(' and ')' only"
    elif kind == ")" and not stack:
        diag.message = "unexpected ')': every '(' before it is already closed"
        diag.hint = "remove it, or look for a ')' too many earlier in the file"
    elif kind == ")" and "')'" not in expected:
        diag.message = "unexpected ')': this expression is closed too early"
        if stack and stack[-1].last == "-":
            diag.message = "unexpected ')': a '-' must be followed by a type"
    elif not stack:
        closed = _definition_end(text)
        if closed is not None and closed < len(text) and loc_at(text, closed, name) < diag.loc:
            where = loc_at(text, closed, name)
            diag.message += " after the end of the definition"
            diag.hint = (f"the definition is closed by the ')' at line {where.line}, column {where.col}; "
                         "is that ')' one too many?")
        else:
            diag.hint = "a PDDL file is one '(define (domain NAME) ...)' or '(define (problem NAME) ...)'"
    elif kind == "(" and stack and stack[-1].head in ("or", "imply", "exists") and "in :effect" in diag.context:
        _at_head(diag, stack[-1], text, name)
        diag.message = f"'{stack[-1].head}' cannot be an effect: effects are deterministic"
        diag.hint = "disjunctions and existentials belong in preconditions, goals and 'when' conditions"
    elif word in ACTION_SECTIONS and stack and stack[-1].head == ":action" and word in stack[-1].sections:
        diag.hint = f"this action already has its {word}; each section may appear once"
    elif word == ":precondition" and stack and stack[-1].head == ":action" and ":effect" in stack[-1].sections:
        diag.hint = "':precondition' must come before ':effect'"
    elif kind == "(" and stack and stack[-1].head in unsupported and not stack[-1].head.startswith(":"):
        # '(at 10 (p a))', '(preference p (q))': a name that would be a predicate, until the '('
        _at_head(diag, stack[-1], text, name)
        diag.message = unsupported[stack[-1].head]
        diag.unsupported = True
    elif word in unsupported and (opened_by_word or word.startswith(":")):
        diag.message = unsupported[word] + ("" if f"'{word}'" in unsupported[word] else f" ('{word}')")
        diag.expected = None
        diag.unsupported = word not in HTN_ITEMS   # HDDL read as PDDL is the wrong reader, not a missing feature
    elif f"'{word}'" in expected:
        pass
    elif word == "=" and "in :effect" in diag.context:
        diag.message = "equality '=' cannot be an effect: an effect adds or deletes atoms"
        diag.expected = None
    elif expected == ["':domain'"]:
        diag.hint = "a problem names its domain first: (:domain NAME)"
    elif word in MISPLACED and opened_by_word and len(stack) == 2:
        diag.message = f"unexpected '{word}': {MISPLACED[word]}"
    elif (word in SECTIONS or word in (":action", ":derived")) and opened_by_word and len(stack) > 2:
        left_open = stack[1]
        where = loc_at(text, left_open.offset, name)
        diag.hint = (f"is a ')' missing before it? the '{left_open.describe()}' at line {where.line}, "
                     f"column {where.col} is still open")
    elif word in ACTION_SECTIONS and not any(f.head == ":action" for f in stack):
        diag.hint = f"'{word}' belongs inside (:action ...); was the action closed too early by a ')'?"
    elif kind == "(" and stack and stack[-1].head not in FORMULA_WORDS and len(stack[-1].words) >= 1:
        # '(adn (p ?x))' reads as an atom of predicate 'adn' until its first '('
        close = difflib.get_close_matches(stack[-1].head, FORMULA_WORDS, n=1, cutoff=0.6)
        if close:
            diag.hint = f"did you mean '{close[0]}' instead of '{stack[-1].head}'?"
    else:
        _did_you_mean(diag, word, expected)


def _definition_end(text: str) -> int | None:
    """The offset of the ')' that closes the file's first '('."""
    depth = 0
    for m in _TOKEN.finditer(strip_comments(text)):
        tok = m.group()
        if tok == "(":
            depth += 1
        elif tok == ")":
            depth -= 1
            if depth == 0:
                return m.start()
    return None


def _at_head(diag: Diagnostic, frame: _Open, text: str, name: str):
    """Point at the word that opens `frame`: the error is about what it opens, not about a '(' inside."""
    diag.loc = loc_at(text, frame.head_offset, name)
    diag.source_line = source_line(text, diag.loc.line)
    diag.expected = None


def _did_you_mean(diag: Diagnostic, word: str, expected: list[str]):
    keywords = [e.strip("'") for e in expected if e.startswith("'") and len(e) > 3]
    if word.startswith(":"):
        keywords += [k for k in KEYWORDS + tuple(UNSUPPORTED) + HTN_SECTIONS + HTN_ITEMS if k.startswith(":")]
    written = word
    if TERMINAL_WORDS["REQUIREMENT"] in expected and not word.startswith(":"):
        from .checks import (
            HTN_REQUIREMENTS,
            SUPPORTED_REQUIREMENTS,
            UNSUPPORTED_REQUIREMENTS,
        )

        keywords += sorted(SUPPORTED_REQUIREMENTS | UNSUPPORTED_REQUIREMENTS | HTN_REQUIREMENTS)
        word = ":" + word  # requirements are written with a colon
    close = difflib.get_close_matches(word, keywords, n=1, cutoff=0.7)
    if close and close[0] != written:
        diag.hint = f"did you mean '{close[0]}'?"
