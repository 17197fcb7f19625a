"""h_FF (Hoffmann & Nebel): the cost of a relaxed plan read off the h_add supporters, each action
counted once; its preferred operators are the relaxed plan's actions applicable in the state.

The supporters are chosen by a fixed rule among the cheapest achievers (see
hadd.additive_exploration), so the value is a function of the state alone, whatever order the
exploration ran in."""
from __future__ import annotations

from . import DEAD_END, Heuristic
from .hadd import additive_exploration, exploration_tables
from .kernel import compiled_exploration
from .relaxed import relaxed_task


class HFF(Heuristic):
    provides_preferred = True

    def __init__(self, task, cost_type="normal"):
        super().__init__(task, cost_type)
        rt = relaxed_task(task, cost_type)
        tables = exploration_tables(rt)
        relaxed_state = rt.relaxed_state
        compiled = compiled_exploration(rt, tables)
        if compiled is not None:
            self._use_compiled(compiled, None if not rt.neg_mask else relaxed_state)
            return
        explore = additive_exploration(rt, tables)
        goal = list(rt.goal)
        true_bit = 1 << rt.true_fact
        # per operator what the walk back needs, in one look-up: its action (axioms all share -1,
        # cost 0, so counting them "once" is right too), that action's cost and its preconditions
        steps = tuple(zip(rt.op_action, rt.op_cost, rt.op_pre))
        pre_masks = []
        for pre in rt.op_pre:
            m = 0
            for f in pre:
                m |= 1 << f
            pre_masks.append(m & ~true_bit)

        def evaluate(state):
            result = explore(state)
            if result is None:
                return DEAD_END
            supporter = result[1]
            h = 0
            in_plan = set()
            stack = goal[:]
            pop = stack.pop
            extend = stack.extend
            while stack:
                f = pop()
                op = supporter[f]
                if op < 0:          # holds in the state, or already explained (marked below)
                    continue
                supporter[f] = -1
                a, c, pre = steps[op]
                if a not in in_plan:
                    in_plan.add(a)
                    h += c
                extend(pre)
            return h

        def relaxed_plan(state, preferred):
            result = explore(state)
            if result is None:
                return DEAD_END
            supporter = result[1]
            here = relaxed_state(state)
            h = 0
            in_plan = set()
            stack = goal[:]
            pop = stack.pop
            extend = stack.extend
            while stack:
                f = pop()
                op = supporter[f]
                if op < 0:
                    continue
                supporter[f] = -1
                a, c, pre = steps[op]
                if a not in in_plan:
                    in_plan.add(a)
                    h += c
                if a >= 0:
                    m = pre_masks[op]
                    if here & m == m:
                        preferred.append(a)
                extend(pre)
            return h

        def evaluate_preferred(state):
            preferred = self.preferred = []
            return relaxed_plan(state, preferred)

        self.evaluate = evaluate
        self.evaluate_preferred = evaluate_preferred

    def _use_compiled(self, compiled, relaxed_state) -> None:
        """The same values from kernel.py's Exploration; `relaxed_state`: None where the task has no
        negative conditions, so a state goes to the C code as it is."""
        hff, hff_preferred = compiled.hff, compiled.hff_preferred
        if relaxed_state is None:
            self.evaluate = hff

            def evaluate_preferred(state):
                preferred = self.preferred = []
                return hff_preferred(state, preferred)
        else:
            def evaluate(state):
                return hff(relaxed_state(state))

            def evaluate_preferred(state):
                preferred = self.preferred = []
                return hff_preferred(relaxed_state(state), preferred)

            self.evaluate = evaluate
        self.evaluate_preferred = evaluate_preferred
