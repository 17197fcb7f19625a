"""Fuzzing the front end: no input may raise anything but a SourceError located inside the file.

Random text and bytes, soups of PDDL tokens, and small mutations of real IPC files go
through the parser and, when they parse, through the semantic checks.

The runs are derandomized so the suite gives the same verdict every time; set
TAMP_FUZZ_EXAMPLES=5000 (say) to search longer, with fresh randomness.
"""
from __future__ import annotations

import os
import re
from functools import lru_cache
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tampcli.lang import Reporter, SourceError, parse_text
from tampcli.lang.checks import check_domain, check_problem
from tampcli.lang.model import Domain, Problem
from tampcli.lang.parser import decode_source

DATA = Path(__file__).resolve().parent.parent / "data"
EXAMPLES = int(os.environ.get("TAMP_FUZZ_EXAMPLES", "0"))
FUZZ = settings(
    max_examples=EXAMPLES or 150,
    derandomize=not EXAMPLES,
    database=None,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
NAME = "fuzz.pddl"


def assert_located(error: SourceError, text: str):
    lines = text.split("\n")
    assert error.diagnostics
    for d in error.diagnostics:
        assert d.loc is not None, d.render()
        assert d.loc.file == NAME
        assert 1 <= d.loc.line <= len(lines), d.render()
        assert 1 <= d.loc.col <= len(lines[d.loc.line - 1]) + 1, d.render()
        d.render()


@lru_cache(maxsize=None)
def _domains() -> dict[str, Domain]:
    out = {}
    for path in sorted(DATA.glob("*/domain*.pddl")):
        model = parse_text(path.read_text(), str(path))
        out[model.name] = model
    return out


def front_end(text: str):
    """Parse and, if that works, check; only a located SourceError may come out."""
    try:
        model = parse_text(text, NAME)
        reporter = Reporter(sources={NAME: text})
        if isinstance(model, Domain):
            check_domain(model, reporter)
        elif isinstance(model, Problem) and model.domain_name in _domains():
            check_problem(_domains()[model.domain_name], model, reporter)
        reporter.raise_if_errors()
    except SourceError as exc:
        assert_located(exc, text)


# --------------------------------------------------------------------------- random input


@FUZZ
@given(st.text(max_size=400))
def test_random_text(text):
    front_end(text)


@FUZZ
@given(st.binary(max_size=400))
def test_random_bytes(data):
    try:
        text = decode_source(data, NAME)
    except SourceError as exc:
        assert_located(exc, data.decode("utf-8", "replace"))
        return
    front_end(text)


PDDL_TOKENS = [
    "(", ")", "(", ")", "define", "domain", "problem", ":domain", ":requirements", ":strips", ":typing", ":adl",
    ":types", ":constants", ":predicates", ":functions", ":action", ":parameters", ":precondition", ":effect",
    ":derived", ":objects", ":init", ":goal", ":metric", "minimize", "and", "or", "not", "imply", "exists",
    "forall", "when", "either", "=", "<", ">=", "-", "+", "*", "/", "increase", "decrease", "assign",
    "total-cost", "number", "object", "?x", "?y", "?z", "a", "b", "p", "q", "block", "1", "2.5", "-3", ";c\n",
    "\n", "\t", "é", "[", "'", "\"", "#", "\r\n", ":durative-action", "at", "preference",
]


@FUZZ
@given(st.lists(st.sampled_from(PDDL_TOKENS), max_size=120), st.sampled_from([" ", "", "\n"]))
def test_token_soup(tokens, separator):
    front_end(separator.join(tokens))


@FUZZ
@given(st.lists(st.sampled_from(PDDL_TOKENS[4:]), max_size=60))
def test_token_soup_inside_a_domain(tokens):
    # a soup that starts like a real domain reaches deeper into the grammar
    front_end("(define (domain d) (:predicates (p ?x) (q ?x ?y)) " + " ".join(tokens))


# --------------------------------------------------------------------------- mutations of real files

IPC_TEXTS = sorted((p.read_text(encoding="utf-8") for p in DATA.glob("*/*.pddl") if p.stat().st_size < 6000),
                   key=len)
TOKEN = re.compile(r"[()]|[^\s()]+")


@st.composite
def mutated(draw):
    text = draw(st.sampled_from(IPC_TEXTS))
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["delete-char", "insert-char", "swap-chars", "delete-token", "swap-tokens",
                                     "duplicate-token"]))
        if kind.endswith("char"):
            if not text:
                continue
            i = draw(st.integers(0, len(text) - 1))
            if kind == "delete-char":
                text = text[:i] + text[i + 1:]
            else:
                text = text[:i] + draw(st.sampled_from("()?-:; \n\tax1é\0")) + text[i:]
        elif kind == "swap-chars":
            if len(text) < 2:
                continue
            i = draw(st.integers(0, len(text) - 2))
            text = text[:i] + text[i + 1] + text[i] + text[i + 2:]
        else:
            spans = [m.span() for m in TOKEN.finditer(text)]
            if len(spans) < 2:
                continue
            i = draw(st.integers(0, len(spans) - 2))
            (a, b), (c, d) = spans[i], spans[i + 1]
            if kind == "delete-token":
                text = text[:a] + text[b:]
            elif kind == "duplicate-token":
                text = text[:b] + " " + text[a:b] + text[b:]
            else:
                text = text[:a] + text[c:d] + text[b:c] + text[a:b] + text[d:]
    return text


@FUZZ
@given(mutated())
def test_mutated_ipc_files(text):
    front_end(text)
