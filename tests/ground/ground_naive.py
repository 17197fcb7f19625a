"""An independent reference semantics for the grounder's tests: slow, direct, obviously right.

It reads only the model: every action is tried with every tuple of objects of its
parameter types, formulas are evaluated on a state (a frozenset of (predicate, args)
atoms, static ones included) with quantifiers ranging over objects, and derived
predicates are recomputed by naive fixpoint, stratum after stratum. Nothing here comes
from tampcli.ground.
"""
from __future__ import annotations

from collections import deque
from itertools import product

from tampcli.lang import model as m


class Naive:
    def __init__(self, domain: m.Domain, problem: m.Problem):
        parents: dict[str, set[str]] = {}
        for t in domain.types:
            parents.setdefault(t.name, set()).update(t.parents)
        self.types_of: dict[str, set[str]] = {}
        for o in (*domain.constants, *problem.objects):
            todo, seen = list(o.types), {m.OBJECT}
            while todo:
                t = todo.pop()
                if t not in seen:
                    seen.add(t)
                    todo.extend(parents.get(t, ()))
            self.types_of.setdefault(o.name, set()).update(seen)
        self.domain, self.problem = domain, problem
        self._objects: dict[tuple, list[str]] = {}
        self.numeric = {(n.fluent.name, n.fluent.args): n.value for n in problem.numeric_init}
        metric = problem.metric
        self.uses_costs = (metric is not None and metric.direction == "minimize"
                           and getattr(metric.expression, "name", None) == "total-cost") or (
            metric is None and domain.uses_action_costs)
        self.axioms = {ax.predicate: ax for ax in domain.axioms}
        self.strata = self._strata()

    # ------------------------------------------------------------------ objects
    def objects(self, types: tuple[str, ...]) -> list[str]:
        cached = self._objects.get(types)
        if cached is None:
            cached = self._objects[types] = sorted(o for o, ts in self.types_of.items() if ts & set(types))
        return cached

    def bindings(self, params):
        for combo in product(*[self.objects(p.types) for p in params]):
            yield dict(zip([p.name for p in params], combo))

    # ------------------------------------------------------------------ formulas
    def holds(self, f, state, b) -> bool:
        if isinstance(f, m.Atom):
            args = tuple(b.get(a, a) for a in f.args)
            if f.predicate == "=":
                return args[0] == args[1]
            return (f.predicate, args) in state
        if isinstance(f, m.Not):
            return not self.holds(f.formula, state, b)
        if isinstance(f, m.And):
            return all(self.holds(p, state, b) for p in f.parts)
        if isinstance(f, m.Or):
            return any(self.holds(p, state, b) for p in f.parts)
        if isinstance(f, m.Imply):
            return not self.holds(f.condition, state, b) or self.holds(f.consequence, state, b)
        if isinstance(f, m.Exists):
            return any(self.holds(f.body, state, {**b, **e}) for e in self.bindings(f.params))
        if isinstance(f, m.Forall):
            return all(self.holds(f.body, state, {**b, **e}) for e in self.bindings(f.params))
        raise TypeError(f)

    # ------------------------------------------------------------------ derived predicates
    def _strata(self) -> list[list[str]]:
        """A derived predicate is strictly above anything it reads under not/imply/forall."""
        level = {p: 0 for p in self.axioms}

        def deps(f, strict, out):
            if isinstance(f, m.Atom):
                if f.predicate in self.axioms:
                    out.append((f.predicate, strict))
            elif isinstance(f, m.Not):
                deps(f.formula, True, out)
            elif isinstance(f, (m.And, m.Or)):
                for p in f.parts:
                    deps(p, strict, out)
            elif isinstance(f, m.Imply):
                deps(f.condition, True, out)
                deps(f.consequence, strict, out)
            elif isinstance(f, m.Forall):
                deps(f.body, True, out)
            elif isinstance(f, m.Exists):
                deps(f.body, strict, out)
            return out

        edges = {p: deps(ax.body, False, []) for p, ax in self.axioms.items()}
        for _ in range(len(level) + 1):
            changed = False
            for p, ds in edges.items():
                for q, strict in ds:
                    want = level[q] + (1 if strict else 0)
                    if level[p] < want:
                        level[p] = want
                        changed = True
            if not changed:
                break
        else:
            raise ValueError("not stratifiable")
        return [[p for p in level if level[p] == k] for k in range(max(level.values(), default=-1) + 1)]

    def close(self, state: frozenset) -> frozenset:
        atoms = {a for a in state if a[0] not in self.axioms}
        for stratum in self.strata:
            changed = True
            while changed:
                changed = False
                for p in stratum:
                    ax = self.axioms[p]
                    for b in self.bindings(ax.params):
                        atom = (p, tuple(b[q.name] for q in ax.params))
                        if atom not in atoms and self.holds(ax.body, atoms, b):
                            atoms.add(atom)
                            changed = True
        return frozenset(atoms)

    # ------------------------------------------------------------------ actions
    def cost_value(self, expr, b):
        if isinstance(expr, m.Number):
            return expr.value
        if isinstance(expr, m.FunctionTerm):
            return self.numeric.get((expr.name, tuple(b.get(a, a) for a in expr.args)))
        values = [self.cost_value(e, b) for e in expr.operands]
        if any(v is None for v in values):
            return None
        if len(values) == 1:
            return -values[0]
        a, c = values
        return {"+": a + c, "-": a - c, "*": a * c, "/": a / c}[expr.op]

    def _effects(self, e, state, b, adds, dels, costs):
        if isinstance(e, m.AndEffect):
            for p in e.parts:
                self._effects(p, state, b, adds, dels, costs)
        elif isinstance(e, m.ForallEffect):
            for extra in self.bindings(e.params):
                self._effects(e.body, state, {**b, **extra}, adds, dels, costs)
        elif isinstance(e, m.WhenEffect):
            if self.holds(e.condition, state, b):
                self._effects(e.body, state, b, adds, dels, costs)
        elif isinstance(e, m.Atom):
            adds.add((e.predicate, tuple(b.get(a, a) for a in e.args)))
        elif isinstance(e, m.Not):
            dels.add((e.formula.predicate, tuple(b.get(a, a) for a in e.formula.args)))
        elif isinstance(e, m.NumericEffect):
            costs.append(self.cost_value(e.value, b))

    def successors(self, state: frozenset) -> dict[tuple, tuple[frozenset, object]]:
        """(action name, args) -> (successor, cost) for every applicable instance."""
        out = {}
        for action in self.domain.actions:
            for b in self.bindings(action.params):
                if not self.holds(action.precondition, state, b):
                    continue
                adds, dels, costs = set(), set(), []
                self._effects(action.effect, state, b, adds, dels, costs)
                if any(c is None for c in costs):
                    continue   # an undefined cost makes the instance inapplicable
                cost = sum(costs) if self.uses_costs else 1
                label = (action.name, tuple(b[p.name] for p in action.params))
                out[label] = (self.close(frozenset((state - dels) | adds)), cost)
        return out

    def initial(self) -> frozenset:
        return self.close(frozenset((a.predicate, a.args) for a in self.problem.init))

    def is_goal(self, state) -> bool:
        return self.holds(self.problem.goal, state, {})


def compare(domain, problem, task, limit: int = 2000) -> dict:
    """Walk the naive and the grounded state spaces in lockstep (breadth first, at most `limit`
    states) and assert they agree: same states (on the task's facts), same applicable actions
    (up to actions that change nothing), same successors, costs, derived facts and goal tests."""
    naive = Naive(domain, problem)
    names = {i: f for i, f in enumerate(task.facts)}
    derived = set(task.derived)
    basic = {f: i for i, f in names.items() if i not in derived and not f[0].startswith("@")}
    shown = {f: i for i, f in names.items() if not f[0].startswith("@")}
    by_label: dict[tuple, list] = {}
    for a in task.actions:
        by_label.setdefault((a.name, a.args), []).append(a)

    def project(state):
        return frozenset(a for a in state if a in basic)

    def facts_of(bits):
        return frozenset(f for f, i in basic.items() if bits >> i & 1)

    start = naive.initial()
    seen = {project(start)}
    queue = deque([(start, task.init)])
    goals = 0
    while queue and len(seen) < limit:
        state, bits = queue.popleft()
        assert facts_of(bits) == project(state)
        for f, i in shown.items():
            assert bool(bits >> i & 1) == (f in state), f"fact {f} differs"
        assert task.is_goal(bits) == naive.is_goal(state)
        goals += naive.is_goal(state)
        expected = naive.successors(state)
        grounded = {}
        for label, variants in by_label.items():
            for a in variants:
                if a.applicable(bits):
                    grounded.setdefault(label, set()).add((task.successor(bits, a), a.cost))
        for label, results in grounded.items():
            assert label in expected, f"{label} applicable only in the grounded task"
            succ, cost = expected[label]
            assert len(results) == 1, f"{label}: variants disagree"
            bits2, grounded_cost = next(iter(results))
            assert grounded_cost == cost, f"{label}: cost {grounded_cost}, expected {cost}"
            assert facts_of(bits2) == project(succ), f"{label}: successors differ"
            if project(succ) not in seen:
                seen.add(project(succ))
                queue.append((succ, bits2))
        for label, (succ, _) in expected.items():
            if label not in grounded:
                assert project(succ) == project(state), f"{label} missing from the grounded task"
    return {"states": len(seen), "goal_states": goals}
