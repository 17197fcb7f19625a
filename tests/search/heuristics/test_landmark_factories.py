"""The landmark factories: every fact of the goals' labels ("zg") or only what backchaining from
the goals finds ("rhw"), and lmcount(factory=...) on the command line."""
from __future__ import annotations

from pathlib import Path

import pytest

import planning_tasks as pt
from tampcli.lang.errors import UsageError
from tampcli.search.heuristics.landmarks import LandmarkGraph
from tampcli.search.heuristics.relaxed import RelaxedTask


def two_doors():
    """The goal is reached through an open door or a lit hatch, and either needs the key: the key
    is in every relaxed plan (in the goal's label), but the goal's two achievers share no
    precondition (nor a predicate, for a disjunctive landmark), so backchaining stops there."""
    b = pt.Builder("doors")
    b.action("take-key", add=["key"])
    b.action("open door", pre=["key"], add=["open door"])
    b.action("light hatch", pre=["key"], add=["lit hatch"])
    b.action("enter door", pre=["open door"], add=["inside"])
    b.action("enter hatch", pre=["lit hatch"], add=["inside"])
    return b.build([], ["inside"])


def landmarks(task, factory):
    rt = RelaxedTask(task)
    graph = LandmarkGraph(rt, task.init, factory)
    name = {i: rt.fact_name(m.bit_length() - 1) for i, m in enumerate(graph.masks) if m.bit_count() == 1}
    orderings = {(name[j], name[i]) for i, p in enumerate(graph.parents) for j in name if p >> j & 1}
    return set(name.values()), orderings


def test_the_labels_find_the_key_and_backchaining_does_not():
    zg, zg_orderings = landmarks(two_doors(), "zg")
    rhw, rhw_orderings = landmarks(two_doors(), "rhw")
    assert zg == {"(key)", "(inside)"} and zg_orderings == {("(key)", "(inside)")}
    assert rhw == {"(inside)"} and rhw_orderings == set()


def test_backchained_landmarks_are_ordered_by_the_labels_too():
    # one door: the key and the open door are shared preconditions, found by both factories,
    # and the key's natural ordering before the goal comes from the labels
    b = pt.Builder("door")
    b.action("take-key", add=["key"])
    b.action("open a", pre=["key"], add=["open a"])
    b.action("enter a", pre=["open a"], add=["inside"])
    task = b.build([], ["inside"])
    for factory in ("zg", "rhw"):
        found, orderings = landmarks(task, factory)
        assert found == {"(key)", "(open a)", "(inside)"}
        assert {("(key)", "(open a)"), ("(open a)", "(inside)"), ("(key)", "(inside)")} <= orderings


def test_an_unknown_factory_is_a_usage_error():
    with pytest.raises(UsageError, match="one of zg, rhw"):
        LandmarkGraph(RelaxedTask(two_doors()), two_doors().init, "hm")


def test_the_command_line_takes_the_factory(capsys):
    import json

    from cli_support import tamp

    from tampcli import exitcodes

    data = Path(__file__).resolve().parents[2] / "data" / "gripper"
    files = (data / "domain.pddl", data / "p01.pddl")
    code, out, _ = tamp(capsys, "plan", *files, "-p", "lazy-gbfs(hff, lmcount(factory=rhw), preferred=true)", "--json")
    assert code == exitcodes.SUCCESS and json.loads(out)["status"] == "solved"
    code, _, err = tamp(capsys, "plan", *files, "-p", "gbfs", "-H", "lmcount(factory=hm)")
    assert code == exitcodes.USAGE_ERROR and "one of zg, rhw" in err
