"""The LALR automaton tamp parses with: lark's tables, run by one loop that calls the builder.

lark's parser is general (any lexer, tree shaping by wrapper chains, interactive parsing,
error recovery) and pays for it on every token, and importing lark is a good part of a small
task's start (docs/performance.md). This module runs the same automaton from plain tables
(`<grammar>_automaton.py`, written by generate.py from lark's parser) in one function: the
same tokens (the contextual lexer's scanners, in lark's order), the same reductions and the
same children handed to the same builder methods, as lark's inline transformer would.

`tables_of` reads the tables off lark's parser (generate.py writes them as modules). The driver
only parses correct input. At the first token it cannot take it raises `NotParsed`, and the
caller parses the text again with lark, whose exceptions carry what the syntax error report
needs (expected terminals, the state stack); a wrong file costs a second parse.
"""
from __future__ import annotations

import re


class Token(str):
    """A terminal as the builder receives it: its text, terminal name and 1-based position."""

    __slots__ = ("type", "line", "column", "start_pos")

    def __repr__(self):
        return f"Token({self.type!r}, {str(self)!r})"


class Tree:
    """A reduced rule the builder has no method for (lark's default: name and children)."""

    __slots__ = ("data", "children")

    def __init__(self, data, children):
        self.data = data
        self.children = children

    def __repr__(self):
        return f"Tree({self.data!r}, {self.children!r})"


class NotParsed(Exception):
    """The automaton met a character or token it cannot take at `pos`: the text is not in the grammar."""

    def __init__(self, pos: int):
        super().__init__(pos)
        self.pos = pos


_END = Token("")
_END.type = "$END"


class Parser:
    """One grammar's automaton bound to one builder (whose methods make the values of reductions).

    `tables` is an `<grammar>_automaton` module or an object with the same attributes:
    ACTIONS (per state: symbol -> code, >= 0 a shift or goto to that state, < 0 a reduction by
    rule ~code), RULES (origin, length, callback name, expand a single child, children kept or
    None for all), START, END, SCANNERS (terminals tried in order: name, literal or None),
    PATTERNS (terminal -> expression, flags), RETYPE (per scanner: terminal -> {text: keyword}),
    STATE_SCANNER (state -> scanner), IGNORE.
    """

    def __init__(self, tables, builder=None):
        self.actions = tables.ACTIONS
        self.start = tables.START
        self.end = tables.END
        self._tables = tables
        self._compiled: dict[str, object] = {}
        # a scanner is made the first time a state needs it: a small domain meets a fraction of them
        self._scanner_of_state = [None] * len(tables.ACTIONS)
        self._scanners: dict[int, tuple] = {}
        self.rules = tuple(self._bind(rule, builder) for rule in tables.RULES)

    @staticmethod
    def _bind(rule, builder):
        origin, size, name, expand1, keep = rule
        method = getattr(builder, name, None) if builder is not None else None
        if method is None:
            def method(children, name=name):
                return Tree(name, children)
        return origin, size, method, expand1, keep

    def _scanner(self, state: int) -> tuple:
        index = self._tables.STATE_SCANNER[state]
        scanner = self._scanners.get(index)
        if scanner is None:
            ignore = self._tables.IGNORE
            retype = self._tables.RETYPE[index]
            scanner = self._scanners[index] = tuple(
                (None if literal is not None else self._pattern(name), literal, name, name in ignore,
                 retype.get(name))
                for name, literal in self._tables.SCANNERS[index])
        self._scanner_of_state[state] = scanner
        return scanner

    def _pattern(self, name: str):
        match = self._compiled.get(name)
        if match is None:
            source, flags = self._tables.PATTERNS[name]
            match = self._compiled[name] = re.compile(source, flags).match
        return match

    def parse(self, text: str):
        """The builder's value for the whole text (the start rule's), or NotParsed."""
        actions = self.actions
        rules = self.rules
        scanner_of_state = self._scanner_of_state
        end_state = self.end
        new_token = str.__new__
        token_class = Token
        state_stack = [self.start]
        values = []
        push_state = state_stack.append
        push_value = values.append
        pos = 0
        line = 1
        line_start = 0
        length = len(text)
        token = None
        while token is not _END:
            state = state_stack[-1]
            scanner = scanner_of_state[state] or self._scanner(state)
            token = _END
            while pos < length:
                for match, literal, name, ignored, retype in scanner:
                    if literal is None:
                        found = match(text, pos)
                        if found is None:
                            continue
                        value = found.group()
                    elif text.startswith(literal, pos):
                        value = literal
                    else:
                        continue
                    break
                else:
                    raise NotParsed(pos)
                start = pos
                pos += len(value)
                newlines = value.count("\n")
                if ignored:
                    if newlines:
                        line += newlines
                        line_start = start + value.rindex("\n") + 1
                    continue
                token = new_token(token_class, value)
                token.type = name if retype is None else retype.get(value, name)
                token.line = line
                token.column = start - line_start + 1
                token.start_pos = start
                if newlines:
                    line += newlines
                    line_start = start + value.rindex("\n") + 1
                break
            kind = token.type
            while True:
                code = actions[state_stack[-1]].get(kind)
                if code is None:
                    raise NotParsed(token.start_pos if token is not _END else length)
                if code >= 0:
                    push_state(code)
                    push_value(token)
                    break
                origin, size, method, expand1, keep = rules[~code]
                if size:
                    children = values[-size:]
                    del values[-size:]
                    del state_stack[-size:]
                else:
                    children = []
                if keep is not None:
                    kept = []
                    for index, inline in keep:
                        if not inline:
                            kept.append(children[index])
                        elif kept:
                            kept += children[index].children
                        else:
                            kept = children[index].children
                    children = kept
                value = children[0] if expand1 and len(children) == 1 else method(children)
                push_state(actions[state_stack[-1]][origin])
                push_value(value)
                if token is _END and state_stack[-1] == end_state:
                    return value
        raise NotParsed(length)


def tables_of(parser) -> dict:
    """The tables `Parser` runs (its `tables` attributes), read off `parser`, a lark.Lark (LALR).

    Every name is a plain string: lark names the terminals a grammar imports with Tokens, whose
    `__eq__` is Python, where a string compares in C.
    """
    from lark.lexer import PatternStr
    from lark.parsers.lalr_analysis import Shift

    table = parser.parser.parser.parser.parse_table
    rule_index = {id(rule): i for i, rule in enumerate(parser.rules)}
    actions = [{str(symbol): (arg if action is Shift else ~rule_index[id(arg)])
                for symbol, (action, arg) in table.states[state].items()}
               for state in range(len(table.states))]
    rules = [(str(rule.origin.name), len(rule.expansion),
              str(rule.alias or rule.options.template_source or rule.origin.name),
              bool(rule.options.expand1 and not rule.alias), _kept_children(rule.expansion))
             for rule in parser.rules]
    scanners, retype, patterns, state_scanner, index_of_lexer = [], [], {}, [], {}
    for state in range(len(table.states)):
        state_lexer = parser.parser.lexer.lexers[state]
        if id(state_lexer) not in index_of_lexer:
            index_of_lexer[id(state_lexer)] = len(scanners)
            # lark's scanner tries its terminals as one alternation, which returns the first that
            # matches: the driver tries them one by one in the same order
            order = []
            for terminal in state_lexer.scanner.terminals:
                name = str(terminal.name)
                if type(terminal.pattern) is PatternStr and not terminal.pattern.flags and not state_lexer.g_regex_flags:
                    order.append((name, terminal.pattern.value))
                else:
                    order.append((name, None))
                    patterns[name] = (terminal.pattern.to_regexp(), state_lexer.g_regex_flags)
            keywords = {}
            for name, callback in state_lexer.callback.items():   # lark's UnlessCallback: a name spelled as a keyword
                spelled = callback.scanner.terminals
                if any(keyword.pattern.flags for keyword in spelled):
                    raise SystemExit(f"terminal {name}: keywords with flags (such as \"and\"i) are not supported by "
                                     "tamp's parser; the input is lower-cased, so write them in lower case")
                keywords[str(name)] = {}
                for keyword in spelled:       # lark retypes to the first that matches
                    keywords[str(name)].setdefault(keyword.pattern.value, str(keyword.name))
            scanners.append(tuple(order))
            retype.append(keywords)
        state_scanner.append(index_of_lexer[id(state_lexer)])
    return dict(ACTIONS=actions, RULES=rules, START=table.start_states["start"], END=table.end_states["start"],
                SCANNERS=scanners, PATTERNS=patterns, RETYPE=retype, STATE_SCANNER=state_scanner,
                IGNORE=frozenset(str(name) for name in parser.lexer_conf.ignore))


def _kept_children(expansion):
    """Which children a reduction hands on, as lark's child filter (no placeholders) decides:
    (index, inline) for each symbol that is not a filtered-out token, inline for `_rules`; None
    where all are handed on as they are."""
    kept = tuple((i, not symbol.is_term and symbol.name.startswith("_"))
                 for i, symbol in enumerate(expansion) if not (symbol.is_term and symbol.filter_out))
    if len(kept) == len(expansion) and not any(inline for _, inline in kept):
        return None
    return kept
