"""lark's contextual lexer, with each terminal's regular expression compiled once.

lark gives every parser state its own scanner: one regular expression, the alternation of the
terminals that state accepts, plus one more per name-like terminal to re-type keywords. Each is
compiled the first time a state is met, and `re` compiles in Python: parsing a small domain met
35 states and spent a third of its time in 52 such compilations, at every start.

`FirstMatchScanner` gives the same tokens from the terminals' own expressions, compiled once for
all states: an alternation returns its first alternative that matches, so trying the state's
terminals one by one in lark's order finds the same terminal and the same text. Keywords are
re-typed by looking the matched text up, as lark's second scanner would have found it. Passed
to lark as its ContextualLexer plugin (`load_lark`); the rest of lark's lexer is untouched. The
driver's scanners (driver.py) are read off this lexer when the tables are made (generate.py).
"""
from __future__ import annotations

from copy import copy

from .runtime import BasicLexer, CallChain, ContextualLexer, PatternRE, PatternStr, Scanner, UnlessCallback


class FirstMatchScanner:
    """What lark's lexer asks of a scanner (`match`, `allowed_types`), over precompiled terminals.

    `patterns` holds, for each terminal, its compiled expression or, for a literal string, the
    string itself: `startswith` finds those with no expression at all.
    """

    def __init__(self, terminals, patterns):
        self.allowed_types = {t.name for t in terminals}
        # plain strings, as lark's scanner reports them
        self._matchers = tuple((None, pattern, str(t.name)) if type(pattern) is str
                               else (pattern.match, None, str(t.name)) for t, pattern in zip(terminals, patterns))

    def match(self, text, pos):
        string, end = text.text, text.end
        for match, literal, name in self._matchers:
            if match is None:
                if string.startswith(literal, pos, end):
                    return literal, name
            else:
                found = match(string, pos, end)
                if found is not None:
                    return found.group(0), name
        return None


class KeywordRetyping:
    """A name-like token spelled as a keyword the state accepts takes the keyword's type."""

    def __init__(self, keywords: dict[str, str]):
        self.keywords = keywords

    def __call__(self, token):
        keyword = self.keywords.get(token.value)
        if keyword is not None:
            token.type = keyword
        return token


class SharedPatternLexer(BasicLexer):
    compiled: dict       # terminal name -> compiled expression or literal, shared by every state's lexer

    def _pattern(self, terminal):
        """The terminal's compiled expression, or its string where it is a literal one."""
        pattern = self.compiled.get(terminal.name)
        if pattern is None:
            if type(terminal.pattern) is PatternStr and not terminal.pattern.flags and not self.g_regex_flags:
                pattern = terminal.pattern.value
            else:
                pattern = self.re.compile(terminal.pattern.to_regexp(), self.g_regex_flags)
            self.compiled[terminal.name] = pattern
        return pattern

    def _build_scanner(self):
        strings = [t for t in self.terminals if type(t.pattern) is PatternStr]
        embedded = set()
        self.callback = {}
        for regexp in (t for t in self.terminals if type(t.pattern) is PatternRE):
            unless = []
            for string in strings:
                value = string.pattern.value
                found = self._pattern(regexp).match(value) if string.priority == regexp.priority else None
                if found is not None and found.group(0) == value:
                    unless.append(string)
                    if string.pattern.flags <= regexp.pattern.flags:
                        embedded.add(string.name)
            if any(string.pattern.flags for string in unless):     # `"and"i`: lark's own way
                self.callback[regexp.name] = UnlessCallback(Scanner(unless, self.g_regex_flags, self.re,
                                                                    self.use_bytes))
            elif unless:
                keywords = {}
                for string in unless:
                    keywords.setdefault(string.pattern.value, str(string.name))
                self.callback[regexp.name] = KeywordRetyping(keywords)
        for type_, f in self.user_callbacks.items():
            if type_ in self.callback:
                self.callback[type_] = CallChain(self.callback[type_], f, lambda t, type_=type_: t.type == type_)
            else:
                self.callback[type_] = f
        terminals = [t for t in self.terminals if t.name not in embedded]
        return FirstMatchScanner(terminals, [self._pattern(t) for t in terminals])


class SharedPatternContextualLexer(ContextualLexer):
    """lark's ContextualLexer, but a state's lexer is made when the parser first reaches the state
    (a small domain reaches 35 of the PDDL grammar's 264 states, which need 73 lexers)."""

    def __init__(self, conf, states, always_accept=()):
        class StateLexer(SharedPatternLexer):
            compiled = {}

        terminals_by_name = conf.terminals_by_name
        every_terminal = copy(conf)
        every_terminal.terminals = list(conf.terminals)
        also_accepted = set(conf.ignore) | set(always_accept)
        lexer_by_accepts = {}

        def lexer_of(state):
            accepts = frozenset(states[state])
            lexer = lexer_by_accepts.get(accepts)
            if lexer is None:
                lexer_conf = copy(every_terminal)
                lexer_conf.terminals = [terminals_by_name[n] for n in accepts | also_accepted if n in terminals_by_name]
                lexer = lexer_by_accepts[accepts] = StateLexer(lexer_conf)
            return lexer

        self.lexers = _MadeOnFirstUse(lexer_of)
        every_terminal.skip_validation = True
        self.root_lexer = StateLexer(every_terminal)        # lark's: it words errors


class _MadeOnFirstUse(dict):
    def __init__(self, make):
        super().__init__()
        self.make = make

    def __missing__(self, key):
        value = self[key] = self.make(key)
        return value


PLUGINS = {"ContextualLexer": SharedPatternContextualLexer}
