"""The compiled heuristics: h_add and h_FF (_exploration.c), LM-cut and h_max (_lmcut.c)
evaluated in C, with the values, supporters and preferred operators of the Python code (hadd.explore,
hff.relaxed_plan, lmcut.py, hmax.py), which is the reference: tests/search/heuristics/test_kernel.py
compares the two state by state.

The extensions are built when tamp is installed with a C compiler at hand (setup in
pyproject.toml: optional, so an install without one still works). Without them, or with
TAMP_PURE_PYTHON=1 in the environment, the heuristics run their Python code; values, plans and
statistics do not change, only the speed (docs/performance.md has the figures).

The C code walks the relaxed task's lists (relaxed.py) in the same order as the Python code; this
module flattens them into offset/entry arrays (CSR) once per task.
"""
from __future__ import annotations

import os

from . import DEAD_END

try:
    from ._exploration import Exploration
except ImportError:                 # built without a compiler: the Python code serves
    Exploration = None
try:
    from ._lmcut import LMCut
except ImportError:
    LMCut = None

COST_LIMIT = 1 << 40                # the C code sums costs in 64 bits; INFINITY is 1 << 60


def available() -> bool:
    """Both extensions built, and not turned off."""
    return Exploration is not None and LMCut is not None and not os.environ.get("TAMP_PURE_PYTHON")


def _usable(kind, rt) -> bool:
    """The extension is there and may run this task: whole costs that 64-bit sums hold (a cost
    of 2.5 is PDDL too; the Python code takes it)."""
    return (kind is not None and not os.environ.get("TAMP_PURE_PYTHON")
            and all(type(c) is int and 0 <= c <= COST_LIMIT for c in rt.op_cost))


def _flatten(lists):
    """Offsets (one more than lists) and the entries of every list, in one list."""
    offsets, flat = [0], []
    for entries in lists:
        flat.extend(entries)
        offsets.append(len(flat))
    return offsets, flat


def compiled_exploration(rt, fires_first: bool = False):
    """An Exploration for this relaxed task (methods hadd, hff, hff_preferred, explore, each
    taking a relaxed state: rt.relaxed_state(state)), its supporters chosen as hadd.explore's
    `fires_first` says, or None where the Python code must serve: no extension, TAMP_PURE_PYTHON
    set, fractional costs, or costs too large for 64-bit sums."""
    if not _usable(Exploration, rt):
        return None
    fact_op_off, fact_ops = _flatten(rt.fact_ops)
    eff_off, effs = _flatten(rt.op_eff)
    pre_off, pres = _flatten(rt.op_pre)
    return Exploration(rt.n_facts, rt.true_fact, (rt.n_facts + 7) // 8, list(rt.goal), fact_op_off, fact_ops,
                       list(rt.pre_count), list(rt.op_cost), eff_off, effs, list(rt.op_action), pre_off, pres,
                       DEAD_END, fires_first)


def compiled_lmcut(rt):
    """An LMCut for this relaxed task (lmcut.py's, built with unconditional=True, or hmax.py's),
    with methods evaluate(state), evaluate_successor(parent, action_id, state) and hmax(state) on
    relaxed states; or None where the Python code must serve."""
    if not _usable(LMCut, rt):
        return None
    goal_fact = rt.n_facts                      # lmcut.py's artificial effect of the goal operator
    pre_off, pres = _flatten(rt.op_pre)
    eff_off, effs = _flatten(rt.op_eff[:rt.goal_op] + ((goal_fact,),))
    fops_off, fops = _flatten(rt.fact_ops + ((),))
    ach_off, achs = _flatten(rt.achievers + ((rt.goal_op,),))
    return LMCut(rt.n_facts + 1, rt.true_fact, (rt.n_facts + 7) // 8, list(rt.goal), pre_off, pres,
                 eff_off, effs, fops_off, fops, ach_off, achs, list(rt.op_cost), list(rt.op_action),
                 len(rt.task.actions), DEAD_END)
