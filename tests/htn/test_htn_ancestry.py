"""The loop check's ancestry (tampcli/htn/ancestry.py): a persistent set whose versions along a
decomposition path share their pairs, so that a recursion n levels deep costs O(n log n), not
the O(n^2) of a set copied at every level."""
import math
import random

from tampcli.htn import ancestry as anc


def test_every_version_holds_what_was_added_on_its_path_and_nothing_else():
    rng = random.Random(7)
    versions = [(anc.EMPTY, frozenset())]       # (ancestry, the set it stands for)
    for k in range(3000):
        ancestry, model = rng.choice(versions[-50:])    # branch off a recent version, as a search does
        pair = (("task", (rng.randrange(40),)), rng.randrange(1 << 70))
        if pair in model:
            continue
        versions.append((anc.add(ancestry, pair), model | {pair}))
    probes = [pair for _, model in versions[-200:] for pair in model][:2000] + [(("task", (99,)), 1)]
    for ancestry, model in versions[::37]:
        assert anc.depth(ancestry) == len(model)
        assert all(anc.holds(ancestry, pair) == (pair in model) for pair in probes)
    sizes = [len(pairs) for pairs in versions[-1][0]]
    assert sizes == sorted(sizes) and len(sizes) <= math.log2(len(versions[-1][1])) + 1


def test_the_versions_along_a_deep_path_share_their_pairs():
    n, versions, ancestry = 4096, [], anc.EMPTY
    for level in range(n):
        ancestry = anc.add(ancestry, (("walk", (level,)), level))
        versions.append(ancestry)       # a search keeps every level's (its tasks hold them)
    stored = {id(pairs): len(pairs) for version in versions for pairs in version}
    # a copy per level would store n (n + 1) / 2 = 8.4 M pairs
    assert sum(stored.values()) <= n * (math.log2(n) + 1)
    assert anc.depth(versions[-1]) == n and anc.holds(versions[-1], (("walk", (0,)), 0))
    assert not anc.holds(versions[10], (("walk", (11,)), 11))
