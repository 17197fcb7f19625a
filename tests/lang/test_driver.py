"""tamp's LALR driver (tampcli/lang/lalr/driver.py) parses exactly as lark does.

The reference is lark itself, compiling grammars/*.lark and building its own trees; the driver,
given no builder, builds its Trees by the same rules, so a whole parse compares as one value:
every rule reduced (under its callback name), every child kept, every token with its type and
position (so the driver's scanners are compared with lark's contextual lexer too). Texts either
parse the same or both fail, at the same place.
"""
from __future__ import annotations

import importlib
import random
import re
from pathlib import Path

import lark
import pytest

from tampcli.lang import parser
from tampcli.lang.lalr import NotParsed, Parser, Token, Tree, load_lark, tables_of

ROOT = Path(__file__).resolve().parents[2]
FILES = sorted(p for folder in ("tests/data", "tests/lang/corpus", "examples") for p in (ROOT / folder).rglob("*")
               if p.suffix in (".pddl", ".hddl"))
GRAMMARS = ("pddl", "hddl", "stream")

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


def _automaton(grammar: str):
    return importlib.import_module(f"tampcli.lang.lalr.{grammar}_automaton")


_LARKS = {grammar: load_lark(grammar) for grammar in GRAMMARS}


def _shape(value):
    if isinstance(value, (Tree, lark.Tree)):
        return (value.data, [_shape(child) for child in value.children])
    if isinstance(value, (Token, lark.Token)):
        return (str(value.type), str(value), value.line, value.column, value.start_pos)
    raise AssertionError(f"unexpected value in a parse: {value!r}")


def _outcome(parse, text: str):
    """('parsed', shape) or ('failed', position of the first token or character refused)."""
    try:
        return "parsed", _shape(parse(text))
    except NotParsed as exc:
        return "failed", exc.pos
    except lark.UnexpectedInput as exc:
        token = getattr(exc, "token", None)
        if token is not None and token.type == "$END":
            return "failed", len(text)
        return "failed", exc.pos_in_stream


def _both(grammar: str, text: str):
    ours = _outcome(Parser(_automaton(grammar)).parse, text)
    lark = _outcome(_LARKS[grammar].parse, text)
    return ours, lark


@pytest.mark.parametrize("path", FILES, ids=[str(p.relative_to(ROOT)) for p in FILES])
def test_files_parse_as_with_lark(path):
    grammar = _grammar(path)
    text = parser._lower(path.read_text(encoding="utf-8", errors="replace"))
    ours, lark = _both(grammar, text)
    assert ours == lark


def test_the_comparison_sees_tokens_and_rules():
    text = "(define (domain d) (:predicates (p ?x)) (:action a :parameters (?x) :precondition (p ?x) :effect (not (p ?x))))"
    kind, shape = _both("pddl", text)[0]
    assert kind == "parsed"
    flat = repr(shape)
    assert "'domain'" in flat and "core__gd_not" not in flat and "core__eff_not" in flat
    assert "('core__VARIABLE', '?x', 1, 36, 35)" in flat      # the predicate's parameter, 1-based column


@pytest.mark.parametrize("grammar", GRAMMARS)
@pytest.mark.parametrize("text", BROKEN)
def test_broken_inputs_fail_where_lark_fails(grammar, text):
    ours, lark = _both(grammar, text)
    assert ours == lark


def _mutations(text: str, count: int, seed: int):
    """`count` copies of `text`, each with one token deleted, duplicated or swapped with the next."""
    spans = [m.span() for m in re.finditer(r"[()]|[^\s()]+", text)]
    rng = random.Random(seed)
    for _ in range(count):
        i = rng.randrange(len(spans) - 1)
        (a, b), (c, d) = spans[i], spans[i + 1]
        how = rng.randrange(3)
        if how == 0:
            yield text[:a] + text[b:]
        elif how == 1:
            yield text[:b] + " " + text[a:b] + text[b:]
        else:
            yield text[:a] + text[c:d] + text[b:c] + text[a:b] + text[d:]


@pytest.mark.parametrize("path", [ROOT / "tests/data/blocks/domain.pddl", ROOT / "tests/data/elevators/domain.pddl",
                                  ROOT / "tests/data/blocks/p01.pddl", ROOT / "examples/htn-coffee/domain.hddl",
                                  ROOT / "examples/blocked/stream.pddl"],
                         ids=lambda p: str(p.relative_to(ROOT)))
def test_mutated_files_parse_or_fail_as_with_lark(path):
    grammar = _grammar(path)
    text = parser._lower(path.read_text())
    outcomes = set()
    for mutated in _mutations(text, 150, seed=len(text)):
        ours, lark = _both(grammar, mutated)
        assert ours == lark, mutated
        outcomes.add(ours[0])
    assert outcomes == {"parsed", "failed"}     # both kinds were compared


def test_builder_methods_receive_what_lark_would_hand_them():
    calls = []

    class Recorder:
        def __getattr__(self, name):
            if name.startswith("__"):
                raise AttributeError(name)

            def method(children):
                calls.append((name, [_shape(c) if isinstance(c, Token) else c for c in children]))
                return name
            return method

    text = parser._lower((ROOT / "tests/data/blocks/domain.pddl").read_text())
    assert Parser(_automaton("pddl"), Recorder()).parse(text) == "start"
    names = [name for name, _ in calls]
    assert "domain" in names and "action" in names and names[-1] == "start"
    # anonymous keywords are filtered out: the action's children start at its '('
    action = next(children for name, children in calls if name == "action")
    assert action[0][0] == "LPAR" and all(not (isinstance(c, tuple) and c[1] == ":action") for c in action)


def test_keywords_spelled_as_names_are_names_where_a_name_is_expected():
    domain = parser.parse_text("(define (domain d) (:constants and - t) (:predicates (p ?x)) "
                               "(:action a :precondition (and (p and)) :effect (p and)))", "d.pddl")
    assert [c.name for c in domain.constants] == ["and"]


def test_keywords_are_retyped_only_where_the_state_accepts_them():
    # `and` is a name where a name is expected and the keyword inside a formula
    text = ("(define (domain d) (:constants and - t) (:predicates (p ?x)) "
            "(:action a :precondition (and (p and)) :effect (p and)))")
    kind, shape = _both("pddl", text)[0]
    assert kind == "parsed"
    # the keyword of (and ...) is filtered out of the parse, the names are kept
    assert [token[0] for token in _tokens(shape) if token[1] == "and"] == ["NAME", "NAME"]


def _tokens(shape):
    if len(shape) == 2:
        for child in shape[1]:
            yield from _tokens(child)
    else:
        yield shape


def test_keywords_with_flags_are_refused_when_tables_are_made():
    grammar = r'''
        start: item+
        item: "and"i NAME | NAME
        NAME: /[a-zA-Z]+/
        %ignore " "
    '''
    with pytest.raises(SystemExit, match="keywords with flags"):
        tables_of(lark.Lark(grammar, parser="lalr", lexer="contextual"))


def test_a_text_both_parsers_refuse_is_reported_by_lark():
    with pytest.raises(parser.SourceError) as info:
        parser.parse_text("(define (domain d) (:predicates (p ?x)) (:action a :effect (p ?x) extra))", "d.pddl")
    message = str(info.value)
    assert "d.pddl:1:" in message and "extra" in message
