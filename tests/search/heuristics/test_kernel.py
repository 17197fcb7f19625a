"""The compiled heuristics (tampcli/search/heuristics/_exploration.c, _lmcut.c) give what the Python
reference gives (hadd.explore, hff.relaxed_plan, hmax.py, lmcut.py): the same cost and supporter of every fact, the same h_max, h_add, h_FF and LM-cut, the same
preferred operators in the same order, the same LM-cut of a successor from its parent's cuts, on
states sampled from every tests/data domain (action costs, conditional effects, negative
conditions, axioms and free operators among them), under two cost types."""
from __future__ import annotations

import pytest
from compiled_marks import compiled_only
from test_hff_reference import DOMAINS, ground_data, sampled_states

from tampcli.search.heuristics import kernel
from tampcli.search.heuristics.hadd import HAdd, explore
from tampcli.search.heuristics.hff import HFF, relaxed_plan
from tampcli.search.heuristics.hmax import HMax
from tampcli.search.heuristics.lmcut import LMCut
from tampcli.search.heuristics.relaxed import RelaxedTask

pytestmark = compiled_only(kernel.Exploration is None or kernel.LMCut is None, "heuristics",
                           "the heuristics run their Python code, which the other tests check")


def _python_heuristic(cls, task, cost_type, monkeypatch):
    with monkeypatch.context() as m:
        m.setenv("TAMP_PURE_PYTHON", "1")
        return cls(task, cost_type)


@pytest.mark.parametrize("fires_first", [False, True])
@pytest.mark.parametrize("cost_type", ["normal", "one"])
@pytest.mark.parametrize("domain", DOMAINS)
def test_the_compiled_exploration_reaches_every_fact_as_the_python_one(domain, cost_type, fires_first):
    task = ground_data(domain)
    rt = RelaxedTask(task, cost_type)
    compiled = kernel.compiled_exploration(rt, fires_first)
    assert compiled is not None
    for state in sampled_states(task):
        relaxed = rt.relaxed_state(state)
        assert compiled.explore(relaxed) == explore(rt, relaxed, fires_first), f"{domain}: state {state:#x}"
        preferred, expected = [], []
        assert compiled.hff_preferred(relaxed, preferred) == relaxed_plan(rt, relaxed, expected, fires_first)
        assert preferred == expected


@pytest.mark.parametrize("seed", range(60))
def test_both_supporter_rules_agree_with_the_python_ones_on_random_tasks(seed):
    import planning_tasks as pt

    task = pt.random_task(seed, n_facts=9, n_actions=18, costs=seed % 2 == 0, negative=seed % 3 == 0,
                          conditional=seed % 4 == 1)
    rt = RelaxedTask(task)
    for fires_first in (False, True):
        compiled = kernel.compiled_exploration(rt, fires_first)
        for state in pt.reachable_states(task):
            relaxed = rt.relaxed_state(state)
            assert compiled.explore(relaxed) == explore(rt, relaxed, fires_first), f"state {state:#x}"


@pytest.mark.parametrize("cost_type", ["normal", "one"])
@pytest.mark.parametrize("domain", DOMAINS)
def test_compiled_and_python_heuristics_agree(domain, cost_type, monkeypatch):
    task = ground_data(domain)
    fast_ff, slow_ff = HFF(task, cost_type), _python_heuristic(HFF, task, cost_type, monkeypatch)
    fast_add, slow_add = HAdd(task, cost_type), _python_heuristic(HAdd, task, cost_type, monkeypatch)
    fast_max, slow_max = HMax(task, cost_type), _python_heuristic(HMax, task, cost_type, monkeypatch)
    assert fast_ff.evaluate is not slow_ff.evaluate and fast_max.evaluate is not slow_max.evaluate
    for state in sampled_states(task):
        assert fast_max.evaluate(state) == slow_max.evaluate(state)
        assert fast_add.evaluate(state) == slow_add.evaluate(state)
        assert fast_ff.evaluate(state) == slow_ff.evaluate(state)
        assert fast_ff.evaluate_preferred(state) == slow_ff.evaluate_preferred(state)
        assert fast_ff.preferred == slow_ff.preferred, f"{domain}: state {state:#x}"


@pytest.mark.parametrize("cost_type", ["normal", "one"])
@pytest.mark.parametrize("domain", DOMAINS)
def test_compiled_and_python_lmcut_agree(domain, cost_type, monkeypatch):
    task = ground_data(domain)
    fast, slow = LMCut(task, cost_type), _python_heuristic(LMCut, task, cost_type, monkeypatch)
    assert fast.evaluate is not slow.evaluate
    for state in sampled_states(task):
        assert fast.evaluate(state) == slow.evaluate(state), f"{domain}: state {state:#x}"
        # a successor from the parent's cuts, as A* asks: every applicable action, then another parent
        for i in [i for i, a in enumerate(task.actions) if a.applicable(state)][:6]:
            child = task.successor(state, task.actions[i])
            assert fast.evaluate_successor(state, i, child) == slow.evaluate_successor(state, i, child)


def test_pure_python_can_be_asked_for(monkeypatch):
    task = ground_data("gripper")
    rt = RelaxedTask(task)
    monkeypatch.setenv("TAMP_PURE_PYTHON", "1")
    assert kernel.compiled_exploration(rt) is None
    assert kernel.compiled_lmcut(rt) is None


@pytest.mark.parametrize("kind", ["exploration", "lmcut"])
def test_a_state_beyond_the_task_is_refused(kind, monkeypatch):
    # a fact id at TRUE's or above would index past the C arrays: an error, not a crash
    task = ground_data("gripper")
    rt = RelaxedTask(task, unconditional=kind == "lmcut")
    if kind == "exploration":
        evaluate, reference = kernel.compiled_exploration(rt).hff, relaxed_plan(rt, rt.relaxed_state(task.init))
    else:
        evaluate, reference = kernel.compiled_lmcut(rt).evaluate, _python_heuristic(
            LMCut, task, "normal", monkeypatch).evaluate(task.init)
    assert evaluate(task.init) == reference == 9
    for bad in (1 << rt.true_fact, 1 << (rt.true_fact + 5), 1 << 200):
        with pytest.raises(ValueError, match="beyond"):
            evaluate(bad)
    with pytest.raises(OverflowError):
        evaluate(-1)
    with pytest.raises(TypeError):
        evaluate("state")


def _agree_on_every_reachable_state(task, monkeypatch):
    import planning_tasks as pt

    states = pt.reachable_states(task)
    for cls in (HMax, HAdd, HFF, LMCut):
        fast, slow = cls(task, "normal"), _python_heuristic(cls, task, "normal", monkeypatch)
        for state in states:
            assert fast.evaluate(state) == slow.evaluate(state), f"{cls.__name__}, state {state:#x}"
            if cls is HFF:
                assert fast.evaluate_preferred(state) == slow.evaluate_preferred(state)
                assert fast.preferred == slow.preferred
            if cls is LMCut:
                for i, a in enumerate(task.actions):
                    if a.applicable(state):
                        child = task.successor(state, a)
                        assert fast.evaluate_successor(state, i, child) == slow.evaluate_successor(state, i, child)


@pytest.mark.parametrize("seed", range(120))
def test_compiled_and_python_agree_on_random_tasks(seed, monkeypatch):
    # small random tasks reach what the benchmark domains may not: cost-0 actions tied with others,
    # operators without preconditions, unreachable goals, negative and conditional conditions
    import planning_tasks as pt

    task = pt.random_task(seed, n_facts=9, n_actions=18, costs=seed % 2 == 0, negative=seed % 3 == 0,
                          conditional=seed % 4 == 1)
    _agree_on_every_reachable_state(task, monkeypatch)


@pytest.mark.parametrize("name", ["gripper", "blocks", "roads", "briefcase", "lights", "one_token", "no_achiever",
                                  "trivial"])
def test_compiled_and_python_agree_on_the_hand_built_tasks(name, monkeypatch):
    # layered axioms with negation (lights), a goal nothing achieves, a goal that holds already
    import planning_tasks as pt

    _agree_on_every_reachable_state(getattr(pt, name)(), monkeypatch)


@pytest.mark.parametrize("kind, call", [("exploration", lambda o: o.hff(0)), ("exploration", lambda o: o.hadd(0)),
                                        ("lmcut", lambda o: o.evaluate(0)), ("lmcut", lambda o: o.hmax(0)),
                                        ("lmcut", lambda o: o.evaluate_successor(0, 0, 0))])
def test_an_object_never_given_its_tables_refuses_to_work(kind, call):
    cls = kernel.Exploration if kind == "exploration" else kernel.LMCut
    with pytest.raises(RuntimeError, match="without its tables"):
        call(cls.__new__(cls))              # (it read through null arrays before)


@pytest.mark.parametrize("scale", [1 << 29, 1 << 31, 1 << 36])
@pytest.mark.parametrize("seed", range(0, 40, 2))
def test_dear_actions_are_explored_in_64_bits(seed, scale, monkeypatch):
    """The exploration counts in 32 bits where no value can pass them and again in 64 where one
    might: costs of 2^29 pass 32 bits within a few layers (the count-down starts narrow and gives
    up), 2^31 and 2^36 from the start; the costs, supporters and h values stay the Python code's."""
    from dataclasses import replace

    import planning_tasks as pt

    task = pt.random_task(seed, n_facts=9, n_actions=18, costs=True, negative=seed % 3 == 0)
    task = replace(task, actions=tuple(replace(a, cost=a.cost * scale + seed) for a in task.actions))
    rt = RelaxedTask(task)
    compiled = kernel.compiled_exploration(rt)
    for state in pt.reachable_states(task):
        relaxed = rt.relaxed_state(state)
        assert compiled.explore(relaxed) == explore(rt, relaxed), f"state {state:#x}"
        preferred, reference = [], []
        assert compiled.hff_preferred(relaxed, preferred) == relaxed_plan(rt, relaxed, reference)
        assert preferred == reference
    _agree_on_every_reachable_state(task, monkeypatch)
