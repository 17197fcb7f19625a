"""The compiled applicability test (tampcli/search/_filed.c) gives the Python FiledMasks' lists
(TAMP_PURE_PYTHON=1), in the same order, so a seeded shuffle of them is the same too: on states of
the test domains, on every reachable state of random tasks (negative preconditions, actions without
positive ones), and on random sets of facts. Bad tables and states are refused with Python errors."""
from __future__ import annotations

import random
import sys
from pathlib import Path

import pytest

import planning_tasks as pt
from compiled_marks import compiled_only
from tampcli.search import successors
from tampcli.search.successors import SuccessorGenerator

sys.path.insert(0, str(Path(__file__).resolve().parent / "heuristics"))
from test_hff_reference import DOMAINS, ground_data, sampled_states  # noqa: E402

pytestmark = compiled_only(successors.Filed is None, "successor test",
                           "the Python code serves, which test_successors.py checks")


def _agree(task, states, monkeypatch):
    compiled, shuffled = SuccessorGenerator(task), SuccessorGenerator(task, random.Random(3))
    with monkeypatch.context() as m:
        m.setenv("TAMP_PURE_PYTHON", "1")
        python, python_shuffled = SuccessorGenerator(task), SuccessorGenerator(task, random.Random(3))
    assert isinstance(compiled._filed.matching.__self__, successors.Filed)
    assert python._filed.matching.__self__ is python._filed
    for state in states:
        assert compiled._filed.matching(state) == python._filed.matching(state), f"state {state:#x}"
        assert shuffled.applicable(state) == python_shuffled.applicable(state)


def _random_states(task, n, seed):
    rng = random.Random(seed)
    return [rng.getrandbits(len(task.facts)) for _ in range(n)]


@pytest.mark.parametrize("domain", DOMAINS)
def test_the_test_domains(domain, monkeypatch):
    task = ground_data(domain)
    _agree(task, sampled_states(task) + _random_states(task, 100, 0), monkeypatch)


@pytest.mark.parametrize("seed", range(80))
def test_every_reachable_state_of_random_tasks(seed, monkeypatch):
    task = pt.random_task(seed, n_facts=7, n_actions=14, negative=seed % 2 == 0, conditional=seed % 3 == 0)
    _agree(task, pt.reachable_states(task) + list(range(1 << 7)), monkeypatch)


def _tables(**changes):
    """Two entries over 3 facts: "a" needs fact 0 and not fact 2 (filed under 0), "b" needs nothing."""
    tables = dict(n_facts=3, values=("a", "b"), pos_off=[0, 1, 1], pos=[0], neg_off=[0, 1, 1], negs=[2],
                  file_off=[0, 1, 1, 1], files=[0], unkeyed=[1])
    tables.update(changes)
    return list(tables.values())


def test_the_tables_by_hand():
    filed = successors.Filed(*_tables())
    assert [filed.matching(s) for s in range(8)] == [["b"], ["b", "a"], ["b"], ["b", "a"], ["b"], ["b"], ["b"], ["b"]]


@pytest.mark.parametrize("changes", [dict(pos=[3]), dict(negs=[-1]), dict(files=[2]), dict(unkeyed=[5]),
                                     dict(pos_off=[0, 1]), dict(file_off=[0, 1, 1]), dict(neg_off=[0, 2, 1]),
                                     dict(n_facts=-1), dict(values=["a", "b"])])
def test_tables_that_do_not_fit_are_refused(changes):
    with pytest.raises((ValueError, TypeError)):
        successors.Filed(*_tables(**changes))


def test_bad_states_are_refused():
    filed = successors.Filed(*_tables())
    with pytest.raises(ValueError):
        filed.matching(1 << 3)
    with pytest.raises(TypeError):
        filed.matching(1.0)
    with pytest.raises(RuntimeError):
        successors.Filed.__new__(successors.Filed).matching(1)
    with pytest.raises(RuntimeError):
        filed.__init__(*_tables())


def _with_a_dearer_action_that_never_applies(task):
    """The task with one more fact, which never holds, and an action of cost 2 that needs it: its
    actions no longer share one cost, so lazy search queues one entry per successor instead of runs."""
    from dataclasses import replace

    from tampcli.ground.task import GroundAction

    never = len(task.facts)
    dummy = GroundAction("never", (), (never,), (), (), (), (), 2)
    return replace(task, facts=(*task.facts, ("never-holds", ())), actions=(*task.actions, dummy))


@pytest.mark.parametrize("domain", ["gripper", "blocks", "logistics00", "depots", "satellite", "psr-middle"])
def test_lazy_search_in_runs_takes_successors_in_the_order_of_one_entry_each(domain):
    from tampcli.search.run import solve

    task = ground_data(domain)
    assert len({a.cost for a in task.actions}) == 1
    results = [solve(t, "lazy-wastar", ("hff", "goalcount"), preferred=True, weight=3)
               for t in (task, _with_a_dearer_action_that_never_applies(task))]
    (runs, single) = results
    assert runs.plan == single.plan
    for counter in ("expanded", "generated", "evaluated"):
        assert getattr(runs.statistics, counter) == getattr(single.statistics, counter)
