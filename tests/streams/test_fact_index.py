"""FactIndex, the one index of facts of the streams and the validator."""
from tampcli.streams.facts import FactIndex


def test_an_index_filled_by_add_keeps_the_order_facts_came_in():
    index = FactIndex()
    for k in (5, 3, 9, 1):
        index.add(("at", f"o{k}", "p"))
    assert index.of("at") == [("at", "o5", "p"), ("at", "o3", "p"), ("at", "o9", "p"), ("at", "o1", "p")]
    assert not index.add(("at", "o3", "p")) and len(index) == 4


def test_matching_narrows_by_the_rarest_bound_argument():
    facts = [("on", f"b{k}", "table") for k in range(6)] + [("on", "b9", "b0")]
    filled = FactIndex()
    for f in facts:
        filled.add(f)
    for index in (FactIndex(facts), filled):
        assert index.matching("on", ("?x", "table")) == [f for f in index.of("on") if f[2] == "table"]
        assert index.matching("on", ("b9", "?y")) == [("on", "b9", "b0")]
        assert index.matching("on", ("?x", "?y")) == index.of("on")
        assert index.matching("clear", ("b1",)) == []


def test_an_index_made_from_facts_takes_facts_added_before_and_after_its_first_lookup():
    index = FactIndex({("at", "a", "p"), ("at", "b", "q")})
    index.add(("at", "c", "p"))                    # before the index by argument exists
    assert sorted(index.matching("at", ("?o", "p"))) == [("at", "a", "p"), ("at", "c", "p")]
    index.add(("at", "d", "p"))                    # after: it is kept up to date
    assert sorted(index.matching("at", ("?o", "p"))) == [("at", "a", "p"), ("at", "c", "p"), ("at", "d", "p")]
    copy = index.copy()
    copy.add(("at", "e", "p"))
    assert ("at", "e", "p") not in index and len(copy.matching("at", ("?o", "p"))) == 4
