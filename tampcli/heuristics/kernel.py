"""The compiled relaxed exploration: h_add and h_FF evaluated in C, with the values, supporters
and preferred operators of the Python code (hadd.py, hff.py), which stays the reference.

The extension `_exploration` is built when tamp is installed with a C compiler at hand (setup in
pyproject.toml: optional, so an install without one still works). Without it, or with
TAMP_PURE_PYTHON=1 in the environment, h_add and h_FF run the Python exploration; `tamp planners
--json` and the statistics do not change, only the speed (docs/performance.md has the figures).

The C code walks the trigger lists of hadd.exploration_tables in the same order as the Python
loop; this module flattens them into offset/entry arrays (CSR) once per task.
"""
from __future__ import annotations

import os

from . import DEAD_END

try:
    from ._exploration import Exploration
except ImportError:                 # built without a compiler: the Python exploration serves
    Exploration = None

COST_LIMIT = 1 << 40                # the C code sums costs in 64 bits; INFINITY is 1 << 60


def available() -> bool:
    return Exploration is not None and not os.environ.get("TAMP_PURE_PYTHON")


def compiled_exploration(rt, tables):
    """An Exploration for this relaxed task (methods hadd, hff, hff_preferred, explore, each
    taking a relaxed state: rt.relaxed_state(state)), or None where the Python code must serve:
    no extension, TAMP_PURE_PYTHON set, or costs too large for 64-bit sums."""
    if not available() or any(c < 0 or c > COST_LIMIT for c in rt.op_cost):
        return None
    size = tables.size

    def flatten(lists, width):
        offsets, flat = [0], []
        for entries in lists:
            for entry in entries:
                if width == 1:
                    flat.append(entry)
                else:
                    flat.extend(entry)
            offsets.append(len(flat) // width)
        return offsets, flat

    move_off, moves = flatten(tables.moves, 3)
    single_off, singles = flatten(tables.singles, 3)
    # the pairs with one effect, then those with several, per fact: the Python loop's order
    pair_off, pairs, pair_effects = [0], [], []
    for f in range(size):
        for other, effect, w, op, _ in tables.pairs[f]:
            pairs += (other, f, len(pair_effects), 1, w, op)
            pair_effects.append(effect)
        for other, effects, w, op, _ in tables.wide_pairs[f]:
            pairs += (other, f, len(pair_effects), len(effects), w, op)
            pair_effects += effects
        pair_off.append(len(pairs) // 6)
    multi_off, multis = flatten(tables.multis, 1)
    eff_off, effs = flatten(rt.op_eff, 1)
    pre_off, pres = flatten(rt.op_pre, 1)
    return Exploration(size, rt.true_fact, (rt.n_facts + 7) // 8, list(rt.goal), move_off, moves,
                       list(tables.group), tables.n_groups, single_off, singles, pair_off, pairs,
                       pair_effects, multi_off, multis, list(tables.counts), list(rt.op_cost), eff_off,
                       effs, list(rt.op_action), pre_off, pres, DEAD_END)
