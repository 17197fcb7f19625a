"""Successor generation: which actions apply in a state, and the state each one leads to.

`applicable(state)` lists action ids in ascending order (the grounder's order, so tie-breaking
does not depend on how the actions are filed; shuffled with a seeded generator instead) but does not
test every action: each action is filed under one of its precondition facts, the one least likely
to hold (guessed from the initial state: a fact of a predicate of which few groundings hold, such as
`(at truck1 depot3)`, is a selective key), and only the files of facts that hold are tested.
`successor(state, action_id)` applies deletes, adds, conditional effects and then the axioms: a
layer that reads none of its own heads in one sweep of the axioms filed (the same way) under body
facts that hold, a recursive one with counters instead of fixpoint rounds. The closure and the
test of the files are compiled (_axioms.c, every layer by counters; _filed.c, the same files in the
same order) where the extensions were built and TAMP_PURE_PYTHON is not set; the Python code is
their reference (tests/search/test_compiled_axioms.py, test_compiled_successors.py).
"""
from __future__ import annotations

import os
from collections import Counter, defaultdict

from .heuristics.relaxed import state_facts

try:
    from ._axioms import AxiomClosure
    from ._filed import Filed
except ImportError:                 # built without a compiler: the Python code serves
    AxiomClosure = Filed = None


class SuccessorGenerator:
    def __init__(self, task, rng=None):
        """`rng` (a random.Random): shuffle the applicable actions instead of sorting them."""
        self._filed = FiledMasks(((a.pre, a.pre_mask, a.pre_neg_mask, i) for i, a in enumerate(task.actions)),
                                 holding_likelihood(task), len(task.facts))
        self._order = list.sort if rng is None else rng.shuffle
        self.successor = successor_function(task)

    def applicable(self, state: int) -> list[int]:
        out = self._filed.matching(state)
        self._order(out)
        return out


class FiledMasks:
    """Entries (positive facts, mask, negative mask, value) filed under their positive fact least
    likely to hold, so that `matching(state)` tests only the files of facts that hold."""

    def __init__(self, entries, likelihood, n_facts):
        files = defaultdict(list)       # key fact -> [(mask, negative mask, value)]
        unkeyed = []                    # the same, of the entries without positive facts
        entries = list(entries)
        filed_ids = defaultdict(list)   # key fact -> entry ids, for the compiled test
        for e, (facts, mask, neg_mask, value) in enumerate(entries):
            if facts:
                key = min(facts, key=likelihood)
                files[key].append((mask, neg_mask, value))
                filed_ids[key].append(e)
            else:
                unkeyed.append((mask, neg_mask, value))
        self._unkeyed = tuple(unkeyed)
        self._files = tuple(tuple(files.get(f, ())) for f in range(n_facts))
        self._key_mask = sum(1 << f for f in files)
        if Filed is not None and not os.environ.get("TAMP_PURE_PYTHON"):
            pos_off, pos, neg_off, negs, file_off, filed = [0], [], [0], [], [0], []
            for facts, _, neg_mask, _ in entries:
                pos.extend(sorted(set(facts)))
                pos_off.append(len(pos))
                negs.extend(state_facts(neg_mask))
                neg_off.append(len(negs))
            for f in range(n_facts):
                filed.extend(filed_ids.get(f, ()))
                file_off.append(len(filed))
            self.matching = Filed(n_facts, tuple(value for *_, value in entries), pos_off, pos, neg_off, negs,
                                  file_off, filed, [e for e, entry in enumerate(entries) if not entry[0]]).matching

    def matching(self, state: int) -> list:
        """The values of the entries whose mask holds in `state` and negative mask does not, unkeyed
        ones first, then by key fact."""
        out = [value for _, neg, value in self._unkeyed if not state & neg]
        for f in state_facts(state & self._key_mask):
            for mask, neg, value in self._files[f]:
                if state & mask == mask and not state & neg:
                    out.append(value)
        return out


def holding_likelihood(task):
    """fact -> a sort key, low for a fact unlikely to hold (guessed from the initial state: a fact of
    a predicate of which few groundings hold is selective), ties broken by id."""
    total = Counter(pred for pred, _ in task.facts)
    holding = Counter(task.facts[f][0] for f in state_facts(task.init))

    def likelihood(f):
        pred = task.facts[f][0]
        return (holding[pred] + 0.5) / total[pred], f

    return likelihood


def successor_function(task):
    """`successor(state, action_id)`: the resulting state, axioms closed."""
    actions = task.actions
    keep = tuple(~a.delete_mask for a in actions)
    adds = tuple(a.add_mask for a in actions)
    close = AxiomEvaluator(task).close if task.axioms else None
    if not task.has_conditional_effects:
        if close is None:
            def successor(state, a):
                return (state & keep[a]) | adds[a]
        else:
            def successor(state, a):
                return close((state & keep[a]) | adds[a])
        return successor

    deletes = tuple(a.delete_mask for a in actions)
    conditional = tuple(tuple((ce.condition_mask, ce.condition_neg_mask, ce.add_mask, ce.delete_mask)
                              for ce in a.conditional) for a in actions)

    def successor(state, a):
        effects = conditional[a]
        if not effects:
            s = (state & keep[a]) | adds[a]
        else:
            add, delete = adds[a], deletes[a]
            for cond, cond_neg, cadd, cdel in effects:
                if state & cond == cond and not state & cond_neg:
                    add |= cadd
                    delete |= cdel
            s = (state & ~(delete & ~add)) | add
        return close(s) if close is not None else s

    return successor


class AxiomEvaluator:
    """Derived facts by layer (Task.close is the reference semantics). A layer whose axiom bodies
    name none of its own heads needs one sweep, each body tested as a mask against the lower
    layers' result; a recursive layer keeps counters of unreached body facts per axiom, so it costs
    its size once instead of one pass per fixpoint round."""

    def __init__(self, task):
        self.basic_mask = ~task.derived_mask
        likelihood = holding_likelihood(task)
        by_layer = defaultdict(list)
        for ax in task.axioms:
            by_layer[ax.layer].append(ax)
        compiled = compiled_closure(task, [by_layer[layer] for layer in sorted(by_layer)])
        if compiled is not None:
            self.close = compiled.close
        self.layers = []                # (sweep, counters): one of them None
        for layer in sorted(by_layer):
            axioms = by_layer[layer]
            heads = {ax.head for ax in axioms}
            if not any(heads.intersection(ax.body) for ax in axioms):
                self.layers.append((FiledMasks(((ax.body, ax.body_mask, ax.body_neg_mask, 1 << ax.head)
                                                for ax in axioms), likelihood, len(task.facts)), None))
                continue
            fact_axioms = defaultdict(list)
            body_mask = 0
            for j, ax in enumerate(axioms):
                for f in set(ax.body):
                    fact_axioms[f].append(j)
                    body_mask |= 1 << f
            self.layers.append((None, (
                body_mask,
                {f: tuple(js) for f, js in fact_axioms.items()},
                [len(set(ax.body)) for ax in axioms],
                tuple(ax.body_neg_mask for ax in axioms),
                tuple(ax.head for ax in axioms),
                tuple(1 << ax.head for ax in axioms),
                tuple(j for j, ax in enumerate(axioms) if not ax.body),
            )))

    def close(self, state):
        state &= self.basic_mask
        for sweep, counters in self.layers:
            if sweep is not None:
                for head_bit in sweep.matching(state):
                    state |= head_bit
                continue
            body_mask, fact_axioms, counts, negs, heads, head_bits, bodiless = counters
            remaining = counts[:]
            queue = state_facts(state & body_mask)
            for j in bodiless:
                if not state & negs[j] and not state & head_bits[j]:
                    state |= head_bits[j]
                    queue.append(heads[j])
            get = fact_axioms.get
            while queue:
                for j in get(queue.pop(), ()):
                    r = remaining[j] - 1
                    remaining[j] = r
                    if not r and not state & negs[j] and not state & head_bits[j]:
                        state |= head_bits[j]
                        queue.append(heads[j])
        return state


def compiled_closure(task, layers):
    """An AxiomClosure (method close(state)) for the axioms of `layers` (lists of axioms, lowest
    layer first), or None where the Python code must serve: no extension, or TAMP_PURE_PYTHON set.
    Per layer: each distinct positive body fact gets a local id and the list of the layer's axioms
    that name it; per axiom its head's local id in its layer (-1 if no body of the layer names it)."""
    if AxiomClosure is None or os.environ.get("TAMP_PURE_PYTHON"):
        return None
    layer_off, local_off = [0], [0]
    head, head_local, count, neg_off, negs, local_fact, occ_off, occ = [], [], [], [0], [], [], [0], []
    for axioms in layers:
        first = len(head)
        local = {}                          # fact -> local id, ids from len(local_fact) on
        naming = defaultdict(list)          # fact -> the axioms of this layer that name it
        for j, ax in enumerate(axioms, first):
            body = sorted(set(ax.body))
            for f in body:
                naming[f].append(j)
            count.append(len(body))
            negs.extend(sorted(set(ax.body_neg)))
            neg_off.append(len(negs))
        for f in sorted(naming):
            local[f] = len(local_fact)
            local_fact.append(f)
            occ.extend(naming[f])
            occ_off.append(len(occ))
        for ax in axioms:
            head.append(ax.head)
            head_local.append(local.get(ax.head, -1))
        layer_off.append(len(head))
        local_off.append(len(local_fact))
    return AxiomClosure(len(task.facts), list(task.derived), layer_off, head, head_local, count, neg_off, negs,
                        local_off, local_fact, occ_off, occ)
