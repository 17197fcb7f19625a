"""The shared negation normal form: negations only on atoms, imply expanded, nested
connectives merged, and the truth of every formula kept (checked against the model's own
semantics on random formulas over a three-object world)."""
from __future__ import annotations

import itertools

from hypothesis import given, settings
from hypothesis import strategies as st

from tampcli.lang.model import (
    And, Arithmetic, Atom, Comparison, Exists, Forall, FunctionTerm, Imply, Not, Number, Or, TypedName,
)
from tampcli.lang.nnf import (
    FALSE, TRUE, Lit, NAnd, NCompare, NOr, NQuant, conjoin, disjoin, free_variables, literal_predicates, negate,
    nnf,
)

OBJECTS = ("a", "b", "c")
VARIABLES = ("?x", "?y", "?z")
SETTINGS = settings(max_examples=300, derandomize=True, database=None, deadline=None)


def p(*args):
    return Atom("p", args)


def q(*args):
    return Atom("q", args)


def x(name="?x"):
    return (TypedName(name),)


# --------------------------------------------------------------------------- the rewriting

def test_negation_is_pushed_down_to_the_atoms():
    f = Not(And((p("?x"), Or((q("?x"), Not(p("?y")))))))
    assert nnf(f) == NOr((Lit(p("?x"), False), NAnd((Lit(q("?x"), False), Lit(p("?y"), True)))))


def test_imply_becomes_a_disjunction_and_its_negation_a_conjunction():
    assert nnf(Imply(p("?x"), q("?x"))) == NOr((Lit(p("?x"), False), Lit(q("?x"))))
    assert nnf(Not(Imply(p("?x"), q("?x")))) == NAnd((Lit(p("?x")), Lit(q("?x"), False)))


def test_a_negated_quantifier_is_the_dual_one_over_the_same_parameters():
    assert nnf(Not(Forall(x(), p("?x")))) == NQuant(False, x(), Lit(p("?x"), False))
    assert nnf(Not(Exists(x(), p("?x")))) == NQuant(True, x(), Lit(p("?x"), False))


def test_nested_connectives_are_merged_and_a_single_part_stands_alone():
    f = And((p("a"), And((p("b"), And((p("c"),)))), Not(Or((q("a"), Or((q("b"),)))))))
    assert nnf(f) == NAnd((Lit(p("a")), Lit(p("b")), Lit(p("c")), Lit(q("a"), False), Lit(q("b"), False)))
    # the condition of an imply joins the disjunction: every atom of it can guard a forall
    assert nnf(Imply(And((p("?x"), q("?x"))), p("?y"))) == NOr(
        (Lit(p("?x"), False), Lit(q("?x"), False), Lit(p("?y"))))
    assert nnf(And((p("a"),))) == Lit(p("a"))


def test_empty_connectives_are_the_constants():
    assert nnf(And(())) == TRUE and nnf(Not(And(()))) == FALSE
    assert nnf(Or(())) == FALSE and nnf(Not(Or(()))) == TRUE


def test_comparisons_are_leaves_with_a_sign():
    c = Comparison("<", FunctionTerm("d", ("?x", "?y")), Arithmetic("+", (Number(1), FunctionTerm("e", ("?z",)))))
    assert nnf(Not(c)) == NCompare(c, False)
    assert negate(nnf(c)) == NCompare(c, False)
    assert free_variables(nnf(c)) == ["?x", "?y", "?z"]


def test_free_variables_in_order_of_first_occurrence():
    f = And((q("?y"), Forall(x(), Or((p("?x", "?z"), q("?y")))), Exists(x("?y"), p("?y", "?w"))))
    assert free_variables(nnf(f)) == ["?y", "?z", "?w"]


def test_literal_predicates_say_which_occur_under_negation():
    f = Imply(p("?x"), Forall(x("?y"), Not(q("?y"))))
    assert sorted(literal_predicates(nnf(f))) == [("p", True), ("q", True)]


def test_conjoin_and_disjoin_merge_their_own_kind_only():
    a, b, c = Lit(p("a")), Lit(p("b")), Lit(p("c"))
    assert conjoin([a, NAnd((b, c))]) == NAnd((a, b, c))
    assert conjoin([a, NOr((b, c))]) == NAnd((a, NOr((b, c))))
    assert disjoin([NOr((a,)), b]) == NOr((a, b))
    assert conjoin([a]) == a and conjoin([]) == TRUE and disjoin([]) == FALSE


# --------------------------------------------------------------------------- meaning, on random formulas

def formulas(depth: int = 4):
    atoms = st.builds(lambda name, args: Atom(name, args), st.sampled_from(("p", "q")),
                      st.tuples(st.sampled_from(VARIABLES + OBJECTS[:1])))
    atoms |= st.builds(lambda s, t: Atom("=", (s, t)), st.sampled_from(VARIABLES), st.sampled_from(VARIABLES))
    params = st.lists(st.sampled_from(VARIABLES), min_size=1, max_size=2, unique=True).map(
        lambda names: tuple(TypedName(n) for n in names))

    def extend(children):
        parts = st.lists(children, max_size=3).map(tuple)
        return st.one_of(
            st.builds(Not, children), st.builds(And, parts), st.builds(Or, parts),
            st.builds(Imply, children, children), st.builds(Exists, params, children),
            st.builds(Forall, params, children))

    return st.recursive(atoms, extend, max_leaves=12)


def worlds():
    facts = [(name, o) for name in ("p", "q") for o in OBJECTS]
    return st.sets(st.sampled_from(facts)).map(frozenset)


def truth(f, world, b) -> bool:
    """The model's semantics, read straight off the formula."""
    if isinstance(f, Atom):
        args = tuple(b.get(a, a) for a in f.args)
        return args[0] == args[1] if f.predicate == "=" else (f.predicate, *args) in world
    if isinstance(f, Not):
        return not truth(f.formula, world, b)
    if isinstance(f, And):
        return all(truth(g, world, b) for g in f.parts)
    if isinstance(f, Or):
        return any(truth(g, world, b) for g in f.parts)
    if isinstance(f, Imply):
        return not truth(f.condition, world, b) or truth(f.consequence, world, b)
    combos = (dict(b, **dict(zip((p.name for p in f.params), c)))
              for c in itertools.product(OBJECTS, repeat=len(f.params)))
    test = all if isinstance(f, Forall) else any
    return test(truth(f.body, world, c) for c in combos)


def nnf_truth(node, world, b) -> bool:
    """The semantics of an NNF tree; it must not meet a Not or an Imply."""
    t = type(node)
    if t is Lit:
        return truth(node.atom, world, b) == node.positive
    if t is NAnd:
        return all(nnf_truth(g, world, b) for g in node.parts)
    if t is NOr:
        return any(nnf_truth(g, world, b) for g in node.parts)
    assert t is NQuant, node
    combos = (dict(b, **dict(zip((p.name for p in node.params), c)))
              for c in itertools.product(OBJECTS, repeat=len(node.params)))
    return (all if node.universal else any)(nnf_truth(node.body, world, c) for c in combos)


def assert_flat(node):
    t = type(node)
    if t is NAnd or t is NOr:
        assert len(node.parts) != 1
        for part in node.parts:
            assert type(part) is not t
            assert_flat(part)
    elif t is NQuant:
        assert_flat(node.body)
    else:
        assert t is Lit


BINDINGS = st.fixed_dictionaries({v: st.sampled_from(OBJECTS) for v in VARIABLES})


@SETTINGS
@given(formulas(), worlds(), BINDINGS)
def test_nnf_keeps_the_truth_of_every_formula(f, world, b):
    node = nnf(f)
    assert_flat(node)
    assert nnf_truth(node, world, b) == truth(f, world, b)
    assert nnf_truth(nnf(f, positive=False), world, b) == (not truth(f, world, b))


@SETTINGS
@given(formulas())
def test_negating_an_nnf_is_the_nnf_of_the_negation(f):
    assert negate(nnf(f)) == nnf(Not(f))
    assert negate(negate(nnf(f))) == nnf(f)


@SETTINGS
@given(formulas(), worlds(), BINDINGS)
def test_free_variables_are_all_the_truth_depends_on(f, world, b):
    free = free_variables(nnf(f))
    other = {v: ("b" if o != "b" else "c") for v, o in b.items() if v not in free}
    assert truth(f, world, b) == truth(f, world, {**b, **other})
