"""The compiled applicable-action finder (tampcli/search/_successors.c) lists what the Python walk
of successors.py lists, in the same order (so sorted and seeded-shuffled lists agree too), and
what a task's own `applicable` test admits."""
from __future__ import annotations

import random
import sys
from pathlib import Path

import pytest

import planning_tasks as pt
from tampcli.search import successors
from tampcli.search.successors import SuccessorGenerator

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "heuristics"))
from test_hff_reference import DOMAINS, ground_data, sampled_states  # noqa: E402

try:
    from tampcli.search._successors import Applicable  # noqa: F401
except ImportError:
    pytestmark = pytest.mark.skip(reason="tamp was installed without its compiled successor generator (no C "
                                         "compiler at install time); the Python walk runs, which the other tests check")


@pytest.fixture(autouse=True)
def compiled_allowed(monkeypatch):
    monkeypatch.delenv("TAMP_PURE_PYTHON", raising=False)


def _both(task, monkeypatch, seed=None):
    compiled = SuccessorGenerator(task, None if seed is None else random.Random(seed))
    with monkeypatch.context() as m:
        m.setenv("TAMP_PURE_PYTHON", "1")
        python = SuccessorGenerator(task, None if seed is None else random.Random(seed))
    return compiled, python


def _agree(task, states, monkeypatch):
    compiled, python = _both(task, monkeypatch)
    # two walks: the compiled one is the C finder's method, the Python one a function
    walks = [g.applicable.__closure__[g.applicable.__code__.co_freevars.index("walk")].cell_contents
             for g in (compiled, python)]
    assert type(walks[0]).__name__ == "builtin_function_or_method" and type(walks[1]).__name__ == "function"
    for state in states:
        expected = sorted(i for i, a in enumerate(task.actions) if a.applicable(state))
        assert compiled.applicable(state) == python.applicable(state) == expected
    shuffled_c, shuffled_py = _both(task, monkeypatch, seed=7)
    for state in states:                # the same list before the shuffle: the same shuffled order
        assert shuffled_c.applicable(state) == shuffled_py.applicable(state)


@pytest.mark.parametrize("domain", DOMAINS)
def test_the_test_domains(domain, monkeypatch):
    task = ground_data(domain)
    _agree(task, sampled_states(task), monkeypatch)


@pytest.mark.parametrize("seed", range(150))
def test_every_reachable_state_of_random_tasks(seed, monkeypatch):
    # negative preconditions (and actions with none positive) where seed % 2 == 0
    task = pt.random_task(seed, n_facts=7, n_actions=14, negative=seed % 2 == 0, conditional=seed % 3 == 0)
    _agree(task, pt.reachable_states(task), monkeypatch)


@pytest.mark.parametrize("name", ["gripper", "blocks", "roads", "briefcase", "lights", "one_token", "no_achiever",
                                  "trivial"])
def test_the_hand_built_tasks(name, monkeypatch):
    task = getattr(pt, name)()
    _agree(task, pt.reachable_states(task), monkeypatch)


def test_the_python_walk_can_be_asked_for(monkeypatch):
    task = pt.gripper()
    monkeypatch.setenv("TAMP_PURE_PYTHON", "1")
    assert successors._compiled_applicable(task, [], {}, {}) is None
    monkeypatch.delenv("TAMP_PURE_PYTHON")
    assert successors._compiled_applicable(task, [], {}, {}) is not None


def test_a_state_beyond_the_task_is_refused():
    task = pt.gripper()
    finder = successors._compiled_applicable(task, [], {}, {})
    with pytest.raises(ValueError):
        finder(1 << (len(task.facts) + 3))
    with pytest.raises(TypeError):
        finder("not a state")


def test_a_finder_never_given_its_files_refuses_to_work():
    with pytest.raises(RuntimeError, match="without its tables"):
        Applicable.__new__(Applicable).applicable(0)
