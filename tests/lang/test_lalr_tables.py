"""The parsers tamp starts with: tables generated ahead of time from grammars/*.lark."""
from __future__ import annotations

from pathlib import Path

import pytest

from tampcli.lang import parser
from tampcli.lang import lalr
from tampcli.lang.lalr import generate

ROOT = Path(__file__).resolve().parents[2]
FILES = {
    "pddl": [ROOT / "tests/data/blocks/domain.pddl", ROOT / "tests/data/blocks/p01.pddl",
             ROOT / "tests/data/elevators/domain.pddl", ROOT / "examples/blocked/domain.pddl"],
    "hddl": [ROOT / "examples/htn-coffee/domain.hddl", ROOT / "examples/htn-coffee/problem.hddl"],
    "stream": [ROOT / "examples/blocked/stream.pddl"],
}


def test_committed_tables_match_the_grammars():
    assert generate.main(["--check"]) == 0, "a grammar changed: run `make parsers` and commit the tables"


@pytest.mark.parametrize("grammar", sorted(FILES))
def test_stale_tables_are_never_used(grammar, monkeypatch):
    """After a grammar edit (before `make parsers`) lark compiles the grammar on the spot; the
    parser it gives builds the same models as the committed tables."""
    with_tables = [parser.parse_file(path, grammar) for path in FILES[grammar]]
    compiled = []
    real_tables = generate.tables

    def spy(name):
        compiled.append(name)
        return real_tables(name)

    monkeypatch.setattr(generate, "tables", spy)
    monkeypatch.setattr(lalr, "grammar_checksum", lambda: -1)
    parser._lark.cache_clear()
    parser._parser.cache_clear()
    parser._terminal_words.cache_clear()
    try:
        recompiled = [parser.parse_file(path, grammar) for path in FILES[grammar]]
    finally:
        parser._lark.cache_clear()
        parser._parser.cache_clear()
        parser._terminal_words.cache_clear()
    assert compiled == [grammar]
    assert recompiled == with_tables


def test_syntax_errors_read_the_same_with_recompiled_tables(monkeypatch):
    text = "(define (domain d) (:predicates (p ?x)) (:action a :parameters (?x) :precondition (and (p ?x) :effect (not (p ?x))))"

    def message():
        with pytest.raises(parser.SourceError) as info:
            parser.parse_text(text, "d.pddl")
        return str(info.value)

    expected = message()
    monkeypatch.setattr(lalr, "grammar_checksum", lambda: -1)
    parser._lark.cache_clear()
    parser._parser.cache_clear()
    parser._terminal_words.cache_clear()
    try:
        assert message() == expected
    finally:
        parser._lark.cache_clear()
        parser._parser.cache_clear()
        parser._terminal_words.cache_clear()
    assert "d.pddl:1:" in expected


@pytest.mark.parametrize("grammar", sorted(FILES))
def test_tables_name_terminals_with_plain_strings(grammar):
    # a Token-named terminal (lark names imported ones so) keys the parse table with a Python __eq__
    import importlib

    from tampcli.lang.lalr.runtime import Token

    tables = importlib.import_module(f"tampcli.lang.lalr.{grammar}_tables")

    def tokens(value):
        if isinstance(value, Token):
            yield value
        elif isinstance(value, dict):
            for k, v in value.items():
                yield from tokens(k)
                yield from tokens(v)
        elif isinstance(value, (list, tuple)):
            for v in value:
                yield from tokens(v)

    assert list(tokens(tables.DATA)) == [] and list(tokens(tables.MEMO)) == []
    assert list(tokens(generate._plain({"a": [generate._plain(Token("TERMINAL", "LPAR"))]}))) == []
    loaded = parser._lark(grammar)
    assert all(type(name) is str for state in loaded.parser.parser.parser.parse_table.states.values()
               for name in state)
