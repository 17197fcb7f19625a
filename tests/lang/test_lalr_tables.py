"""The parsers tamp starts with: automata generated ahead of time from grammars/*.lark."""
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
    assert generate.main(["--check"]) == 0, "a grammar changed: run `make parsers` and commit the automata"


def test_an_edited_grammar_makes_the_committed_tables_stale(monkeypatch):
    real = lalr.grammar_checksum()
    monkeypatch.setattr(generate, "grammar_checksum", lambda: real + 1)
    assert [g for g in generate.GRAMMARS if not generate.is_fresh(g)] == list(generate.GRAMMARS)
    assert generate.main(["--check"]) == 1


@pytest.mark.parametrize("grammar", sorted(FILES))
def test_stale_tables_are_never_used(grammar, monkeypatch):
    """After a grammar edit (before `make parsers`) lark compiles the grammar on the spot; the
    automaton read off it builds the same models as the committed one."""
    with_tables = [parser.parse_file(path, grammar) for path in FILES[grammar]]
    compiled = []
    real_load_lark = lalr.load_lark

    def spy(name):
        compiled.append(name)
        return real_load_lark(name)

    monkeypatch.setattr(lalr, "load_lark", spy)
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

    import lark

    def strings(value):
        if isinstance(value, str):
            yield value
        elif isinstance(value, dict):
            for k, v in value.items():
                yield from strings(k)
                yield from strings(v)
        elif isinstance(value, (list, tuple, frozenset)):
            for v in value:
                yield from strings(v)

    committed = importlib.import_module(f"tampcli.lang.lalr.{grammar}_automaton")
    compiled = lalr.tables_of(lalr.load_lark(grammar))
    for tables in (compiled, {name: getattr(committed, name) for name in compiled}):
        found = list(strings(tables))
        assert len(found) > 1000 and all(type(s) is str for s in found)
    assert any(isinstance(t.name, lark.Token) for t in lalr.load_lark(grammar).terminals)   # what is converted
