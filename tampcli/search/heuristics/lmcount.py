"""The landmark-count heuristic of LAMA (Richter & Westphal 2010): the cost of the landmarks still to
be achieved plus those achieved but needed again.

Path-dependent: a landmark is accepted when one of its facts holds and all its parents are
accepted (before, or in the same state); the accepted set (a bitset of landmark ids) is carried along the search's
transitions, per state, from the path that reached it. An accepted landmark is needed again when
none of its facts holds and it is a goal or greedy-necessarily ordered before a landmark not yet
accepted. Not admissible.
"""
from __future__ import annotations

from . import Heuristic
from .landmarks import LandmarkGraph
from .relaxed import relaxed_task, state_facts


BYTE_TABLE_LANDMARKS = 2048         # larger graphs read states by nibbles (see below)


class LandmarkCount(Heuristic):
    path_dependent = True

    def __init__(self, task, cost_type="normal", factory: str = "zg"):
        """`factory`: which landmarks (landmarks.py's FACTORIES: "zg" or "rhw")."""
        super().__init__(task, cost_type)
        rt = relaxed_task(task, cost_type)
        graph = self.graph = LandmarkGraph(rt, task.init, factory)
        negative, offset = rt.neg_mask, rt.n_task_facts
        masks = graph.masks
        # reasonable orderings gate acceptance as the others do: a landmark reached before what
        # should come first has to be reached again
        parents = [p | r for p, r in zip(graph.parents, graph.reasonable)]
        gn_children = graph.gn_children
        costs = graph.cost
        goal = graph.goal
        every = (1 << len(masks)) - 1
        counted = sum(1 << i for i, c in enumerate(costs) if c)
        unit = all(c == 1 for c in costs if c)
        # landmark ids touched by each fact, so only landmarks whose facts hold are looked at
        touching: dict[int, int] = {}
        for i, m in enumerate(masks):
            for f in state_facts(m):
                touching[f] = touching.get(f, 0) | 1 << i
        # and by each value of each chunk of a relaxed state's bytes that has landmark facts, so a
        # state is read a chunk at a time, not a fact at a time: whole bytes, or nibbles where
        # byte tables of a large graph would take much memory (one big int an entry)
        chunk = 8 if len(masks) <= BYTE_TABLE_LANDMARKS else 4
        width, low = (rt.n_facts + 7) // 8, (1 << chunk) - 1
        tables = []                     # (byte, shift within it, landmark ids by the chunk's value)
        for start in sorted({f - f % chunk for f in touching}):
            row = [0] * (1 << chunk)
            for b in range(1, 1 << chunk):
                fact = start + (b & -b).bit_length() - 1
                row[b] = row[b & (b - 1)] | touching[fact] if fact in touching else row[b & (b - 1)]
            tables.append((start >> 3, start & 7, row))
        accepted_by_state: dict[int, int] = {}
        self.accepted = accepted_by_state
        last = [None, 0]                # the state notified last and the landmarks holding in it

        def holding(state):
            if state == last[0]:
                return last[1]
            relaxed = state | (negative & ~state) << offset if negative else state
            data = relaxed.to_bytes(width, "little")
            ids = 0
            for byte, shift, row in tables:
                ids |= row[data[byte] >> shift & low]
            last[0], last[1] = state, ids
            return ids

        def progress(accepted, state):
            # parents accepted in this same state count: axioms derive a fact and its parents at once
            candidates = holding(state) & ~accepted
            while candidates:
                ready = 0
                for i in state_facts(candidates):
                    if not parents[i] & ~accepted:
                        ready |= 1 << i
                if not ready:
                    break
                accepted |= ready
                candidates &= ~ready
            return accepted

        def notify_initial(state):
            accepted_by_state.clear()
            accepted_by_state[state] = progress(0, state)

        def notify_transition(parent, action_id, state):
            before = accepted_by_state.get(parent)
            if before is None:
                before = progress(0, parent)
            accepted_by_state[state] = progress(before, state)

        def evaluate(state):
            accepted = accepted_by_state.get(state)
            if accepted is None:
                accepted = progress(0, state)
            missing = every & ~accepted
            lost = accepted & ~holding(state)
            again = lost & goal
            for i in state_facts(lost & ~again):
                if gn_children[i] & missing:
                    again |= 1 << i
            if unit:
                return (missing & counted).bit_count() + (again & counted).bit_count()
            return sum(costs[i] for i in state_facts((missing | again) & counted))

        self.holding = holding          # the ids of the landmarks one of whose facts holds in a state
        self.notify_initial = notify_initial
        self.notify_transition = notify_transition
        self.evaluate = evaluate
