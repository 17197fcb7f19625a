"""The broken-input corpus: every file gives one located, worded error, asserted exactly.

tests/lang/corpus/syntax/   files that do not parse
tests/lang/corpus/domain/   domains that parse but fail the semantic checks
tests/lang/corpus/problem/  problems checked against corpus/problem/domain.pddl (which is correct)

Inputs that would be silly to keep as files (50 MB, nesting 10,000 deep, binary) are made here.
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from tampcli.lang import (
    SourceError,
    check,
    load_task,
    parse_domain,
    parse_file,
    parse_problem,
    parse_text,
)
from tampcli.lang.parser import MAX_NESTING

CORPUS = Path(__file__).resolve().parent / "corpus"
PROBLEM_DOMAIN = CORPUS / "problem" / "domain.pddl"
LARK_NAMES = re.compile(r"__ANON|\bRPAR\b|\bLPAR\b|\$END|NAME_RUN|GROUND_ATOM|Token\(|\bREQUIREMENT\b")


def assert_worded(error: SourceError, path, line: int, col: int, message: str):
    """The first diagnostic is at (line, col) with `message`, and the whole text is for a person."""
    first = error.first
    assert (first.loc.line, first.loc.col, first.message) == (line, col, message)
    rendered = error.render()
    assert rendered.startswith(f"{path}:{line}:{col}: error: {message}")
    assert not LARK_NAMES.search(rendered), rendered
    assert "Traceback" not in rendered
    if first.source_line is not None:
        caret = rendered.split("\n")[2]
        assert caret.strip() == "^"
        shown = first.source_line.expandtabs(1)
        if len(shown) <= 200:
            assert len(caret) - 4 == col  # the caret stands under the column


# --------------------------------------------------------------------------- syntax errors

SYNTAX = [
    # file, line, col, message, other fields of the diagnostic that must match
    ("missing-paren-at-eof.pddl", 6, 20,
     "unexpected end of file: the '(' at line 1, column 1, which opens '(define (domain missing-paren)', "
     "is never closed",
     dict(expected="'(' or ')'", context=("in domain 'missing-paren'",))),
    ("unclosed-action-at-eof.pddl", 5, 25,
     "unexpected end of file: the '(' at line 3, column 3, which opens '(:action a', is never closed, "
     "nor is the '(define (domain unclosed-action)' at line 1, column 1",
     dict(expected="':effect' or ')'", context=("in action 'a'",), hint="add 2 ')' where each expression ends")),
    ("misspelt-precondition.pddl", 5, 5, "unexpected ':precondtion'",
     dict(expected="':effect', ':precondition' or ')'", context=("in action 'a'",),
          hint="did you mean ':precondition'?")),
    ("misspelt-requirements.pddl", 2, 4, "unexpected ':requirments'",
     dict(hint="did you mean ':requirements'?", context=("in domain 'misspelt-requirements'",))),
    ("misspelt-define-kind.pddl", 1, 10, "unexpected name 'domian'",
     dict(expected="'domain' or 'problem'", hint="did you mean 'domain'?")),
    ("misspelt-and.pddl", 5, 18, "unexpected '('",
     dict(hint="did you mean 'and' instead of 'adn'?", context=("in action 'a'", "in :effect"))),
    ("misspelt-goal.pddl", 5, 4, "unexpected ':gaol'",
     dict(expected="':goal', ':init', ':metric', ':objects' or ':requirements'", hint="did you mean ':goal'?")),
    ("durative-action.pddl", 4, 4,
     "durative actions (PDDL 2.1 temporal planning) are not supported (':durative-action')", {}),
    ("constraints.pddl", 3, 4, "state-trajectory constraints (PDDL 3 ':constraints') are not supported", {}),
    ("timed-initial-literal.pddl", 5, 11,
     "timed initial literals and 'at start'/'at end' conditions (temporal PDDL) are not supported",
     dict(context=("in problem 'timed-initial-literal'", "in :init"))),
    ("preference.pddl", 5, 20, "preferences (PDDL 3) are not supported",
     dict(context=("in action 'a'", "in :precondition"))),
    ("hddl-task.pddl", 3, 4, "HTN tasks belong to HDDL, which this PDDL reader does not read (':task')", {}),
    ("stray-paren-at-end.pddl", 3, 47, "unexpected ')': every '(' before it is already closed",
     dict(expected="end of file")),
    ("definition-closed-early.pddl", 3, 3, "unexpected '(' after the end of the definition",
     dict(hint="the definition is closed by the ')' at line 2, column 23; is that ')' one too many?")),
    ("action-closed-early.pddl", 5, 5, "unexpected ':effect'",
     dict(hint="':effect' belongs inside (:action ...); was the action closed too early by a ')'?",
          context=("in domain 'action-closed-early'",))),
    ("unclosed-predicates.pddl", 3, 4, "unexpected ':action'",
     dict(hint="is a ')' missing before it? the '(:predicates' at line 2, column 3 is still open")),
    ("effect-after-close.pddl", 6, 5, "unexpected ':effect'",
     dict(expected="')'", hint="this action already has its :effect; each section may appear once")),
    ("precondition-after-effect.pddl", 6, 5, "unexpected ':precondition'",
     dict(hint="':precondition' must come before ':effect'")),
    ("dash-without-names.pddl", 2, 13, "a type ('- thing') with no name before it", {}),
    ("dash-without-variables.pddl", 3, 21, "a type ('- block') with no variable before it", {}),
    ("dash-without-type.pddl", 3, 24, "unexpected ')': a '-' must be followed by a type", {}),
    ("requirement-without-colon.pddl", 2, 26, "unexpected name 'typing'",
     dict(hint="did you mean ':typing'?", context=("in domain 'requirement-without-colon'", "in :requirements"))),
    ("number-as-domain-name.pddl", 1, 17, "unexpected number 42", dict(expected="a name")),
    ("number-as-action-name.pddl", 3, 12, "unexpected number 7",
     dict(expected="a name", context=("in domain 'number-as-action-name'",))),
    ("variable-as-object.pddl", 3, 13, "unexpected variable '?a'",
     dict(expected="'-', a name or ')'", context=("in problem 'variable-as-object'", "in :objects"))),
    ("empty.pddl", 1, 1, "the file is empty: expected a domain or problem definition", {}),
    ("comments-only.pddl", 1, 1,
     "the file is only comments and white space: expected a domain or problem definition", {}),
    ("text-garbage.pddl", 1, 1, "unexpected name 'this'", dict(expected="'('")),
    ("square-brackets.pddl", 2, 16, "unexpected character '['", dict(hint="PDDL groups with '(' and ')' only")),
    ("non-ascii-name.pddl", 1, 18, "unexpected character 'é'",
     dict(hint="names may use only ASCII letters, digits, '-' and '_'")),
    ("non-utf8.pddl", 2, 8, "bytes that are not UTF-8 text (0xe9)", {}),
    ("bom.pddl", 1, 42, "unexpected character ']'", dict(context=("in domain 'bom'", "in :predicates"))),
    ("objects-in-domain.pddl", 3, 4,
     "unexpected ':objects': ':objects' belongs in a problem file; a domain declares its objects in :constants", {}),
    ("problem-without-domain.pddl", 2, 4, "unexpected ':objects'",
     dict(expected="':domain'", hint="a problem names its domain first: (:domain NAME)")),
    ("parameters-without-parens.pddl", 4, 17, "unexpected variable '?x'",
     dict(expected="'('", context=("in action 'a'", "in :parameters"))),
    ("or-in-effect.pddl", 5, 14, "'or' cannot be an effect: effects are deterministic", {}),
    ("equality-effect.pddl", 6, 30, "equality '=' cannot be an effect: an effect adds or deletes atoms",
     dict(context=("in action 'a'", "in :effect"))),
]


def test_syntax_corpus_is_complete():
    on_disk = {p.name for p in (CORPUS / "syntax").glob("*.pddl")}
    assert on_disk == {case[0] for case in SYNTAX}


@pytest.mark.parametrize("name,line,col,message,fields", SYNTAX, ids=[c[0] for c in SYNTAX])
def test_syntax_error(name, line, col, message, fields):
    path = CORPUS / "syntax" / name
    with pytest.raises(SourceError) as info:
        parse_file(path)
    assert_worded(info.value, path, line, col, message)
    for key, value in fields.items():
        assert getattr(info.value.first, key) == value, key


def test_context_names_only_sections_still_open():
    text = "(define (domain d)\n  (:predicates (p ?x))\n  (:action a :parameters (?x) foo))\n"
    with pytest.raises(SourceError) as info:
        parse_text(text, "t.pddl")
    assert info.value.first.context == ("in action 'a'",)  # :parameters is closed by then
    text = "(define (domain d)\n  (:predicates (p ?x))\n  (:action a :parameters (?x ?y - ) :effect (p ?x)))\n"
    with pytest.raises(SourceError) as info:
        parse_text(text, "t.pddl")
    assert info.value.first.context == ("in action 'a'", "in :parameters")


def test_context_in_derived_predicate():
    text = "(define (domain d)\n  (:predicates (p ?x) (q ?x))\n  (:derived (q ?x) (and (p ?x) 3)))\n"
    with pytest.raises(SourceError) as info:
        parse_text(text, "t.pddl")
    assert info.value.first.context == ("in derived predicate 'q'",)


# --------------------------------------------------------------------------- inputs made here


def test_file_of_50_mb_is_refused_before_reading(file_of_50_mb):
    with pytest.raises(SourceError) as info:
        parse_file(file_of_50_mb)
    first = info.value.first
    assert (first.loc.line, first.loc.col) == (1, 1)
    assert re.fullmatch(r"file is [\d.]+ MiB, larger than the limit of \d+ MiB", first.message), first.message


def test_nesting_10000_deep_is_refused_before_parsing():
    prefix = "(define (domain deep) (:predicates (p)) (:action a :parameters () :precondition "
    text = prefix + "(and " * 10_000 + "(p)" + ")" * 10_000 + "))"
    with pytest.raises(SourceError) as info:
        parse_text(text, "deep.pddl")
    col = len(prefix) + len("(and ") * (MAX_NESTING - 2) + 1   # (define and (:action are open before it
    assert_worded(info.value, "deep.pddl", 1, col, f"expressions nested more than {MAX_NESTING} levels deep")


@pytest.mark.parametrize("data,line,col,message", [
    (bytes(range(256)), 1, 1, "binary data (a NUL byte): this is not a PDDL text file"),
    (b"(define (domain d)\n  \x00\x01", 2, 3, "binary data (a NUL byte): this is not a PDDL text file"),
    (b"\x89PNG\r\n\x1a\n\xff\xfe", 1, 1, "bytes that are not UTF-8 text (0x89)"),
], ids=["all-bytes", "nul-in-line-2", "png-header"])
def test_binary_garbage(tmp_path, data, line, col, message):
    path = tmp_path / "garbage.pddl"
    path.write_bytes(data)
    with pytest.raises(SourceError) as info:
        parse_file(path)
    assert_worded(info.value, path, line, col, message)


def test_bom_is_accepted():
    model = parse_text("\ufeff(define (domain bom) (:predicates (p ?x)))".removeprefix("\ufeff"), "b.pddl")
    assert model.name == "bom"


def test_domain_given_where_a_problem_is_expected():
    with pytest.raises(SourceError) as info:
        parse_problem(PROBLEM_DOMAIN)
    first = info.value.first
    assert (first.loc.line, first.loc.col) == (2, 1)
    assert first.message == "this is a domain file, but a problem file is expected here"


def test_problem_given_where_a_domain_is_expected():
    path = CORPUS / "problem" / "ok.pddl"
    with pytest.raises(SourceError) as info:
        parse_domain(path)
    first = info.value.first
    assert (first.loc.line, first.loc.col) == (1, 1)
    assert first.message == "this is a problem file, but a domain file is expected here"


def test_missing_file_and_directory(tmp_path):
    with pytest.raises(SourceError, match="no such file"):
        parse_file(tmp_path / "nope.pddl")
    with pytest.raises(SourceError, match="is a directory"):
        parse_file(tmp_path)


# --------------------------------------------------------------------------- semantic errors: domains

DOMAIN = [
    # file, line, col, message, number of errors in the file
    ("unknown-predicate.pddl", 6, 47, "undefined predicate 'arm-empty'", 1),
    ("unknown-predicate-effect.pddl", 7, 19, "undefined predicate 'holdin'", 1),
    ("arity-too-many.pddl", 6, 45, "predicate 'clear' takes 1 argument, but 2 arguments are given here", 1),
    ("arity-too-few.pddl", 7, 35, "predicate 'on' takes 2 arguments, but 1 argument is given here", 1),
    ("unbound-variable.pddl", 6, 31,
     "unbound variable '?y': it is neither a parameter of the action nor bound by an enclosing forall or exists", 2),
    ("unbound-outside-quantifier.pddl", 7, 31,
     "unbound variable '?y': it is neither a parameter of the action nor bound by an enclosing forall or exists", 1),
    ("type-error.pddl", 7, 26,
     "variable '?t' has type 'table', but argument 2 of predicate 'on' has type 'block'", 1),
    ("undefined-type.pddl", 6, 34, "undefined type 'blok'", 1),
    ("undefined-type-predicate.pddl", 4, 50, "undefined type 'tabel'", 1),
    ("undefined-constant.pddl", 8, 20, "undefined constant 'tabel'", 1),
    ("duplicate-action.pddl", 7, 12, "action 'flip' is defined twice (first at line 4, column 12)", 1),
    ("duplicate-predicate.pddl", 5, 17, "predicate 'p' is declared twice (first at line 3, column 17)", 1),
    ("duplicate-constant.pddl", 4, 33, "constant 'home' is declared twice (first at line 4, column 15)", 1),
    ("duplicate-parameter.pddl", 5, 24, "parameter '?x' is declared twice (first at line 5, column 18)", 1),
    ("derived-undeclared.pddl", 4, 14, "derived predicate 'above' is not declared in :predicates", 1),
    ("derived-in-effect.pddl", 5, 43, "derived predicate 'above' cannot be changed by an effect", 1),
    ("derived-arity.pddl", 4, 13, "derived predicate 'above' is declared with 2 parameters, but this rule has 1", 1),
    ("function-arity.pddl", 8, 64, "function 'distance' takes 2 arguments, but 1 argument is given here", 1),
    ("undefined-function.pddl", 8, 64, "undefined function 'dist'", 1),
    ("function-as-predicate.pddl", 7, 33, "'distance' is a function, not a predicate", 1),
    ("type-cycle.pddl", 3, 11, "types 'truck' and 'vehicle' are declared as subtypes of each other", 1),
]

HINTS = {
    "unknown-predicate-effect.pddl": "did you mean 'holding'?",
    "undefined-type.pddl": "did you mean 'block'?",
    "undefined-constant.pddl": "did you mean 'table'?",
    "undefined-function.pddl": "did you mean 'distance'?",
    "undefined-object-init.pddl": "declare it in :objects (or as a constant of the domain)",
    "unknown-predicate-init.pddl": "did you mean 'on-table'?",
    "undefined-type-objects.pddl": "did you mean 'block'?",
    "undefined-function-init.pddl": "did you mean 'total-cost'?",
}
CONTEXTS = {
    "unknown-predicate.pddl": ("in action 'unstack'", "in :precondition"),
    "unknown-predicate-effect.pddl": ("in action 'unstack'", "in :effect"),
    "undefined-type.pddl": ("in action 'stack'", "in :parameters"),
    "derived-arity.pddl": ("in derived predicate 'above'",),
    "undefined-object-goal.pddl": ("in problem 'undefined-object-goal'", "in :goal"),
    "wrong-type-init.pddl": ("in problem 'wrong-type-init'", "in :init"),
}


def test_domain_corpus_is_complete():
    assert {p.name for p in (CORPUS / "domain").glob("*.pddl")} == {case[0] for case in DOMAIN}


def _check_errors(domain_path, problem_path=None) -> SourceError:
    with pytest.raises(SourceError) as info:
        if problem_path is None:
            check(parse_domain(domain_path), sources={str(domain_path): Path(domain_path).read_text()})
        else:
            load_task(domain_path, problem_path)
    return info.value


def _assert_case(error: SourceError, path, name, line, col, message, count):
    assert_worded(error, path, line, col, message)
    assert sum(d.severity == "error" for d in error.diagnostics) == count
    if name in HINTS:
        assert error.first.hint == HINTS[name]
    if name in CONTEXTS:
        assert error.first.context == CONTEXTS[name]


@pytest.mark.parametrize("name,line,col,message,count", DOMAIN, ids=[c[0] for c in DOMAIN])
def test_domain_error(name, line, col, message, count):
    path = CORPUS / "domain" / name
    _assert_case(_check_errors(path), path, name, line, col, message, count)


# --------------------------------------------------------------------------- semantic errors: problems

PROBLEM = [
    ("undefined-object-init.pddl", 4, 35, "undefined object 'c'", 1),
    ("undefined-object-goal.pddl", 6, 21, "undefined object 'blok-c'", 1),
    ("wrong-type-init.pddl", 4, 41,
     "object 'a' has type 'block', but argument 2 of predicate 'on-table' has type 'table'", 1),
    ("wrong-type-goal.pddl", 5, 16,
     "object 'floor' has type 'table', but argument 2 of predicate 'on' has type 'block'", 1),
    ("arity-init.pddl", 4, 57, "predicate 'clear' takes 1 argument, but 2 arguments are given here", 1),
    ("unknown-predicate-init.pddl", 4, 30, "undefined predicate 'on-tabel'", 1),
    ("unknown-predicate-goal.pddl", 5, 16, "undefined predicate 'above'", 1),
    ("undefined-type-objects.pddl", 4, 17, "undefined type 'blocks'", 1),
    ("duplicate-object.pddl", 4, 13, "object 'a' is declared twice, with types 'block' and 'table'", 1),
    ("number-as-object.pddl", 4, 41, "a number, 3, where an object name is expected", 1),
    ("variable-in-init.pddl", 4, 36, "unbound variable '?x': initial facts must be ground (objects, no variables)", 1),
    ("unbound-goal-variable.pddl", 6, 19,
     "unbound variable '?x': nothing binds it here (only forall and exists do, in a problem)", 1),
    ("undefined-function-init.pddl", 5, 14, "undefined function 'total-costs'", 1),
]
PROBLEM_FILES_NOT_BROKEN = {"domain.pddl", "ok.pddl", "domain-name-mismatch.pddl"}


def test_problem_corpus_is_complete():
    on_disk = {p.name for p in (CORPUS / "problem").glob("*.pddl")} - PROBLEM_FILES_NOT_BROKEN
    assert on_disk == {case[0] for case in PROBLEM}


@pytest.mark.parametrize("name,line,col,message,count", PROBLEM, ids=[c[0] for c in PROBLEM])
def test_problem_error(name, line, col, message, count):
    path = CORPUS / "problem" / name
    _assert_case(_check_errors(PROBLEM_DOMAIN, path), path, name, line, col, message, count)


def test_corpus_has_at_least_40_broken_inputs():
    assert len(SYNTAX) + len(DOMAIN) + len(PROBLEM) >= 40


def test_problem_naming_another_domain_warns_and_is_an_error_under_strict():
    path = CORPUS / "problem" / "domain-name-mismatch.pddl"
    _, _, warnings = load_task(PROBLEM_DOMAIN, path)
    assert [(w.loc.line, w.loc.col, w.message) for w in warnings] == [
        (2, 12, "the problem is for domain 'blocksworld', but the domain is 'blocks'")]
    with pytest.raises(SourceError) as info:
        load_task(PROBLEM_DOMAIN, path, strict=True)
    assert info.value.first.message == "the problem is for domain 'blocksworld', but the domain is 'blocks'"


def test_correct_problem_has_no_diagnostics():
    _, _, warnings = load_task(PROBLEM_DOMAIN, CORPUS / "problem" / "ok.pddl")
    assert warnings == []


UNSUPPORTED_FEATURES = ["durative-action.pddl", "constraints.pddl", "timed-initial-literal.pddl", "preference.pddl"]


@pytest.mark.parametrize("name", UNSUPPORTED_FEATURES)
def test_a_feature_tamp_lacks_is_exit_34_not_31(name):
    """README's exit-code table: 34 is a feature the planner does not support; 31 a mistake in the file."""
    from tampcli import exitcodes

    with pytest.raises(SourceError) as info:
        parse_file(CORPUS / "syntax" / name)
    assert info.value.exit_code == exitcodes.UNSUPPORTED


def test_hddl_read_as_pddl_and_typos_stay_exit_31():
    from tampcli import exitcodes

    for name in ("hddl-task.pddl", "misspelt-precondition.pddl"):
        with pytest.raises(SourceError) as info:
            parse_file(CORPUS / "syntax" / name)
        assert info.value.exit_code == exitcodes.INPUT_ERROR, name
