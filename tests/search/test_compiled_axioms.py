"""The compiled axiom closure (tampcli/search/_axioms.c) derives what the Python closure it mirrors
(successors.AxiomEvaluator, TAMP_PURE_PYTHON=1) and the task's own Task.close derive, on random
states of layered random tasks (swept and recursive layers, negated lower heads, bodiless axioms),
of the test domains with axioms, and of the hand-built task with two layers; stale derived bits in
the input are cleared. Bad tables and states are refused with Python errors, not read past."""
from __future__ import annotations

import random
import sys
from pathlib import Path

import pytest

import planning_tasks as pt
from compiled_marks import compiled_only
from tampcli.search import successors
from tampcli.search.successors import AxiomEvaluator

sys.path.insert(0, str(Path(__file__).resolve().parent / "heuristics"))
from test_hff_reference import ground_data  # noqa: E402
from test_successors import _layered_axioms  # noqa: E402

pytestmark = compiled_only(successors.AxiomClosure is None, "axiom closure",
                           "the Python closure serves, which test_successors.py checks")


def _both(task, monkeypatch):
    compiled = AxiomEvaluator(task)
    with monkeypatch.context() as m:
        m.setenv("TAMP_PURE_PYTHON", "1")
        python = AxiomEvaluator(task)
    assert isinstance(compiled.close.__self__, successors.AxiomClosure) and python.close.__self__ is python
    return compiled.close, python.close


def _agree(task, states, monkeypatch):
    compiled, python = _both(task, monkeypatch)
    for state in states:
        expected = task.close(state)
        assert python(state) == expected, f"python: state {state:#x}"
        assert compiled(state) == expected, f"compiled: state {state:#x}"


def _random_states(task, n, seed):
    """Random sets of the task's facts, derived ones included (stale bits the closure must clear)."""
    rng = random.Random(seed)
    return [task.init, *(rng.getrandbits(len(task.facts)) for _ in range(n))]


@pytest.mark.parametrize("seed", range(60))
def test_layered_random_tasks(seed, monkeypatch):
    task, n_basic = _layered_axioms(seed)
    states = list(range(1 << n_basic)) + _random_states(task, 100, seed)
    _agree(task, states, monkeypatch)


@pytest.mark.parametrize("domain", ["psr-middle", "miconic-fulladl"])
def test_the_test_domains_with_axioms(domain, monkeypatch):
    task = ground_data(domain)
    _agree(task, _random_states(task, 400, 1), monkeypatch)


def test_the_hand_built_task_with_two_layers(monkeypatch):
    task = pt.lights()
    assert len({ax.layer for ax in task.axioms}) == 2
    _agree(task, pt.reachable_states(task) + _random_states(task, 200, 2), monkeypatch)


def _tables(**changes):
    """The tables of one layer of one axiom, d (fact 1) <- b (fact 0), not c (fact 2), with `changes`."""
    tables = dict(n_facts=3, derived=[1], layer_off=[0, 1], head=[1], head_local=[-1], count=[1],
                  neg_off=[0, 1], negs=[2], local_off=[0, 1], local_fact=[0], occ_off=[0, 1], occ=[0])
    tables.update(changes)
    return list(tables.values())


def test_the_tables_by_hand():
    closure = successors.AxiomClosure(*_tables())
    assert [closure.close(s) for s in range(8)] == [0, 0b011, 0, 0b011, 0b100, 0b101, 0b100, 0b101]


@pytest.mark.parametrize("changes", [dict(head=[3]), dict(negs=[-1]), dict(occ=[1]), dict(local_fact=[5]),
                                     dict(occ_off=[0, 2]), dict(layer_off=[0, 2]), dict(head_local=[1]),
                                     dict(count=[]), dict(derived=[3]), dict(layer_off=[])])
def test_tables_out_of_range_are_refused(changes):
    with pytest.raises(ValueError):
        successors.AxiomClosure(*_tables(**changes))


def test_bad_states_are_refused():
    closure = successors.AxiomClosure(*_tables())
    with pytest.raises(ValueError):
        closure.close(1 << 3)
    with pytest.raises(TypeError):
        closure.close("1")
    with pytest.raises(RuntimeError):
        successors.AxiomClosure.__new__(successors.AxiomClosure).close(1)
    with pytest.raises(RuntimeError):
        closure.__init__(*_tables())
