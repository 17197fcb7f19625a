"""tamp's contextual lexer (tampcli/lang/lalr/lexer.py) gives exactly the tokens, and the errors,
of lark's own, which compiles one expression per parser state."""
from __future__ import annotations

import importlib
from pathlib import Path

import pytest

from tampcli.lang import parser
from tampcli.lang.lalr import lexer, runtime

ROOT = Path(__file__).resolve().parents[2]
FILES = sorted(p for folder in ("tests/data", "tests/lang/corpus", "examples") for p in (ROOT / folder).rglob("*")
               if p.suffix in (".pddl", ".hddl"))

# inputs that stop in the lexer or the parser, in every section and around the long-token terminals
BROKEN = [
    "(define (domain d) (:action a :parameters (?x) :precondition (and (p ?x) & )))",
    "(define (domain d) (:predicates (p ?x) (q)) (:action a :effect (and (p c) (not (q)) (increase (f) 1.5e3))))",
    "(define (problem p) (:domain d) (:objects a b c - t d) (:init (p a) (p b)\n(q a b) ; note\n(= (f a) 2)) (:goal (and)))",
    "(define (problem p) (:domain d) (:objects a b - (either t u)) (:init (p a) (p b) ?x) (:goal (p a)))",
    "(define (domain d) (:types a b - c) (:constants and or - a) (:predicates (and ?x)))",
    "(define (domain d) (:requirements :strips :typing) (:action and :parameters () :effect ()))",
    "(define (domain d) (:derived (p ?x) (exists (?y) (and (q ?x ?y) (not (= ?x ?y))))) $",
    "(define (problem p) (:domain d) (:init) (:goal (< (f) 3)) (:metric minimize (total-cost)) extra)",
    "(define (domain d) (:functions (f ?x) - number (total-cost)) (:action a :effect (assign (f c) (- 1))))",
    "(define",
    ")",
    "",
    "(define (domain d) (:action a :parameters (?x - t ?y) :precondition (forall (?z) (imply (p ?z) (q ?z)))))",
]


def _grammar(path: Path) -> str:
    text = path.read_text(encoding="utf-8", errors="replace").lower()
    if path.suffix == ".hddl":
        return "hddl"
    return "stream" if "(define (stream" in " ".join(text.split()) else "pddl"


def _run(grammar: str, text: str, plugins: dict | None):
    """Every token the lexer gives while `text` is parsed, and the error that stops it (if any)."""
    tables = importlib.import_module(f"tampcli.lang.lalr.{grammar}_tables")
    return _recorded(tables.DATA, tables.MEMO, text, plugins)


def _recorded(data, memo, text: str, plugins: dict | None, **options):
    """The tokens (and the error, if any) of parsing `text` with the parser serialised in `data`."""
    if plugins:
        options["_plugins"] = plugins
    lark = runtime.Lark._load_from_dict(data, memo, **options)
    seen = []
    lex = lark.parser.lexer.lex

    def recording(lexer_state, parser_state):
        for token in lex(lexer_state, parser_state):
            seen.append((token.type, str(token), type(token.type).__name__, token.start_pos, token.line,
                         token.column, token.end_line, token.end_column, token.end_pos))
            yield token

    lark.parser.lexer.lex = recording
    try:
        lark.parse(text)
        error = None
    except Exception as exc:        # noqa: BLE001 (the very exception is what is compared)
        error = (type(exc).__name__, str(exc), getattr(exc, "allowed", None), getattr(exc, "expected", None))
    return seen, error


def test_lark_itself_is_compared():
    # the comparison means something only if the reference run is lark's own lexer
    tables = importlib.import_module("tampcli.lang.lalr.pddl_tables")
    plain = runtime.Lark._load_from_dict(tables.DATA, tables.MEMO)
    ours = runtime.Lark._load_from_dict(tables.DATA, tables.MEMO, _plugins=lexer.PLUGINS)
    assert type(plain.parser.lexer) is runtime.ContextualLexer
    assert isinstance(ours.parser.lexer, lexer.SharedPatternContextualLexer)
    assert type(parser._lark("pddl").parser.lexer) is lexer.SharedPatternContextualLexer


@pytest.mark.parametrize("path", FILES, ids=[str(p.relative_to(ROOT)) for p in FILES])
def test_files_lex_as_with_lark(path):
    grammar = _grammar(path)
    text = parser._lower(path.read_text(encoding="utf-8", errors="replace"))
    expected = _run(grammar, text, None)
    assert expected[0] or expected[1], "nothing was lexed: the comparison would be empty"
    assert _run(grammar, text, lexer.PLUGINS) == expected


@pytest.mark.parametrize("grammar", ["pddl", "hddl", "stream"])
@pytest.mark.parametrize("text", BROKEN)
def test_broken_inputs_lex_and_fail_as_with_lark(grammar, text):
    assert _run(grammar, text, lexer.PLUGINS) == _run(grammar, text, None)


def test_keywords_are_retyped_only_where_the_state_accepts_them():
    # `and` is a name where a name is expected and the keyword inside a formula
    tokens, error = _run("pddl", "(define (domain d) (:constants and - t) (:predicates (p ?x)) "
                                 "(:action a :precondition (and (p and)) :effect (p and)))", lexer.PLUGINS)
    assert error is None
    spelled_and = [kind for kind, value, *_ in tokens if value == "and"]
    assert "AND" in spelled_and and "NAME" in {k.rpartition("__")[2] for k in spelled_and}


def test_keywords_with_flags_are_retyped_as_lark_does():
    # tamp's grammars have none (the text is lower-cased first), but a grammar may: `"and"i`
    lark = pytest.importorskip("lark", reason="lark (the dev extra) compiles the test grammar")
    from lark.grammar import Rule
    from lark.lexer import TerminalDef

    grammar = r'''
        start: item+
        item: "and"i NAME | "or" NAME | NAME
        NAME: /[a-zA-Z]+/
        %ignore " "
    '''
    data, memo = lark.Lark(grammar, parser="lalr", lexer="contextual").memo_serialize([TerminalDef, Rule])

    def tokens(plugins, text):
        return _recorded(data, memo, text, plugins)

    for text in ("AND x or y z", "And Or x", "or and", "x and"):
        assert tokens(lexer.PLUGINS, text) == tokens(None, text)
    assert ("AND", "AND") in [kind_and_text[:2] for kind_and_text in tokens(lexer.PLUGINS, "AND x or y z")[0]]
