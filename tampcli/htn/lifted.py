"""Lifted total-order forward decomposition (SHOP-style): planning without grounding the task.

htn-dfs searches a grounded task, and grounding makes every method instance that the
hierarchy could ever use (Monroe's root `(tlt)` asks for every top-level task with every
argument). Here nothing is ground ahead: the planner works on the first task of the network
and binds what it needs in the state where it is needed.

* A compound task `(t args)` is decomposed by each method of t in domain order: the method's
  head is unified with the arguments, and its remaining parameters are bound by matching its
  precondition (a conjunction of literals, tampcli.ground.normalize's normal form: negation,
  equality, types as static `@type:` literals, constants) against the state. Two conditions
  every decomposition will meet anyway are matched with it, so that they bind parameters from
  the state instead of by their types: the precondition of the first subtask when it is
  primitive (it runs in this state: Monroe keeps its method preconditions there), and the
  static literals of every other primitive subtask (they hold in every state). Bindings are
  tried in the order of the objects' declaration, as htn-dfs tries its ground methods.
* A primitive task is applied if its action's precondition holds (the action's extra
  existential variables bound by matching); forall and when effects are matched in the
  state before the action.
* Derived predicates (`forall` in a condition becomes one, see normalize) are evaluated on
  demand by matching their rules' bodies; a recursive one is not supported.

Ground atoms are numbered as they are first seen, so a state is an int bitset and the loop
pruning is htn-dfs's: each (state, remaining network) is expanded once, and a compound task
is not decomposed inside itself in the state where its ancestor was.
"""
from __future__ import annotations

import itertools
import time
from dataclasses import replace

from ..ground.normalize import EQUALITY, TYPE_PREFIX, Literal, normalize
from ..lang.errors import UnsupportedError
from ..lang.hddl_model import TaskNetwork
from ..lang.model import TRUE
from .decomposition import APPLY, DECOMPOSE, Decomposed, Decomposition, Step
from .ground import METHOD, method_as_action
from .task import ROOT_TASK

# step kinds of a compiled conjunction
CHECK, NEG_CHECK, EQ, NEQ, ENUM_STATIC, ENUM_FLUENT, DERIVED, NEG_DERIVED = range(8)


def _is_var(term: str) -> bool:
    return term[:1] == "?"


class _Matcher:
    """Matching conjunctions of normalised literals against a state: the facts it has seen,
    numbered, and the static facts indexed by whichever argument positions a query binds."""

    def __init__(self, norm):
        self.norm = norm
        self.static = {p: set(rows) for p, rows in norm.static_facts.items()}
        self.static_index: dict[tuple, dict] = {}
        self.ids: dict[tuple, int] = {}                    # (predicate, args) -> bit
        self.fluent_index: dict[tuple, dict] = {}          # (predicate, positions) -> values -> [(args, bit)]
        self.of_predicate: dict[str, list] = {}            # predicate -> [(args, bit)]
        self.axioms: dict[str, list] = {}
        for ax in norm.axioms:
            self.axioms.setdefault(ax.predicate, []).append(ax)
        self._reject_recursive_axioms()
        self.compiled: dict[tuple, tuple] = {}

    def _reject_recursive_axioms(self):
        uses = {p: {lit.predicate for ax in rules for lit in ax.body if lit.predicate in self.axioms}
                for p, rules in self.axioms.items()}
        done: set[str] = set()

        def visit(p, path):
            if p in path:
                raise UnsupportedError(f"the lifted planner does not evaluate recursive derived predicates "
                                       f"('{p}'); use a grounded planner (htn-dfs)")
            if p not in done:
                for q in uses[p]:
                    visit(q, path | {p})
                done.add(p)
        for p in uses:
            visit(p, frozenset())

    def bit(self, predicate: str, args: tuple) -> int:
        """The atom's bit, numbering it (and indexing it) when it is new."""
        key = (predicate, args)
        b = self.ids.get(key)
        if b is None:
            b = self.ids[key] = len(self.ids)
            self.of_predicate.setdefault(predicate, []).append((args, b))
            for (p, positions), index in self.fluent_index.items():
                if p == predicate:
                    index.setdefault(tuple([args[i] for i in positions]), []).append((args, b))
        return b

    def _index(self, table: dict, rows, predicate: str, positions: tuple) -> dict:
        index = table.get((predicate, positions))
        if index is None:
            index = table[(predicate, positions)] = {}
            for row in rows:
                args = row[0] if table is self.fluent_index else row
                index.setdefault(tuple([args[i] for i in positions]), []).append(row)
        return index

    def compile(self, literals: tuple, bound: frozenset) -> tuple:
        """The literals as steps, in an order where each binds what the later ones test: checks as
        soon as their terms are bound, then literals that share a bound term, type literals last."""
        key = (literals, bound)
        steps = self.compiled.get(key)
        if steps is not None:
            return steps
        bound, todo, steps = set(bound), list(literals), []
        while todo:
            def cost(lit):
                free = {t for t in lit.args if _is_var(t) and t not in bound}
                if not free:
                    return 0
                if lit.negated or lit.predicate == EQUALITY:
                    return None                       # tested only once its terms are bound
                kind = 1 if self.norm.is_static(lit.predicate) and lit.predicate not in self.axioms else 2
                if lit.predicate in self.axioms:
                    kind = 3
                anchored = len(free) < len({t for t in lit.args if _is_var(t)}) or any(not _is_var(t) for t in lit.args)
                typed = lit.predicate.startswith(TYPE_PREFIX)
                return (0 if anchored else 4) + kind + (10 if typed else 0)
            costs = [(c, k) for k, lit in enumerate(todo) if (c := cost(lit)) is not None]
            if not costs:
                raise UnsupportedError(f"a condition tests {todo[0]} with a variable nothing binds")
            lit = todo.pop(min(costs)[1])
            positions = tuple(i for i, t in enumerate(lit.args) if not _is_var(t) or t in bound)
            steps.append((self._kind(lit, len(positions) == len(lit.args)), lit.predicate, lit.args, positions))
            bound.update(t for t in lit.args if _is_var(t))
        steps = self.compiled[key] = tuple(steps)
        return steps

    def _kind(self, lit, ground: bool) -> int:
        if lit.predicate == EQUALITY:
            return NEQ if lit.negated else EQ
        if lit.predicate in self.axioms:
            return NEG_DERIVED if lit.negated else DERIVED
        if ground:
            return NEG_CHECK if lit.negated else CHECK
        return ENUM_STATIC if self.norm.is_static(lit.predicate) else ENUM_FLUENT

    def solutions(self, steps: tuple, binding: dict, state: int, k: int = 0):
        """Every extension of `binding` under which steps[k:] hold in `state`."""
        if k == len(steps):
            yield binding
            return
        kind, predicate, terms, positions = steps[k]
        get = binding.get
        if kind <= NEQ:
            args = tuple([get(t, t) for t in terms])
            if kind == EQ or kind == NEQ:
                holds = (args[0] == args[1]) == (kind == EQ)
            elif self.norm.is_static(predicate):
                holds = (args in self.static.get(predicate, ())) == (kind == CHECK)
            else:
                b = self.ids.get((predicate, args))
                holds = (b is not None and state >> b & 1) == (kind == CHECK)
            if holds:
                yield from self.solutions(steps, binding, state, k + 1)
            return
        values = tuple([get(terms[i], terms[i]) for i in positions])
        if kind == NEG_DERIVED:
            if next(self.derive(predicate, terms, values, positions, state), None) is None:
                yield from self.solutions(steps, binding, state, k + 1)
            return
        if kind == DERIVED:
            rows = self.derive(predicate, terms, values, positions, state)
        elif kind == ENUM_STATIC:
            rows = self._index(self.static_index, self.norm.static_facts.get(predicate, ()), predicate,
                               positions).get(values, ())
        else:
            rows = [args for args, b in self._index(self.fluent_index, self.of_predicate.get(predicate, ()),
                                                    predicate, positions).get(values, ()) if state >> b & 1]
        for args in rows:
            extended = dict(binding)
            for t, v in zip(terms, args):
                if _is_var(t) and extended.setdefault(t, v) != v:
                    break
            else:
                yield from self.solutions(steps, extended, state, k + 1)

    def derive(self, predicate, terms, values, positions, state):
        """Argument tuples of the derived atoms that hold, given the values at `positions`."""
        given = dict(zip(positions, values))
        for ax in self.axioms[predicate]:
            binding = {}
            for i, t in enumerate(ax.args):
                if i in given and (binding.setdefault(t, given[i]) if _is_var(t) else t) != given[i]:
                    break
            else:
                steps = self.compile(ax.body, frozenset(binding))
                for b in self.solutions(steps, binding, state):
                    yield tuple([b.get(t, t) for t in ax.args])


def _unify(terms: tuple, values: tuple) -> dict | None:
    """The binding that makes the schema terms equal the ground values, or None."""
    binding = {}
    for t, v in zip(terms, values):
        if (binding.setdefault(t, v) if _is_var(t) else t) != v:
            return None
    return binding


class _Schemas:
    """The domain's actions and methods in normal form, with what decomposing needs of each method."""

    def __init__(self, domain, problem):
        network = problem.htn if problem.htn is not None else TaskNetwork()
        if not network.total_order or not all(m.network.total_order for m in domain.methods):
            raise UnsupportedError("the lifted planner needs totally ordered methods, and this domain has "
                                   "partially ordered ones; use htn-gbfs")
        pseudo = [method_as_action(f"{METHOD}{i}", m.params, m.precondition, m.network)
                  for i, m in enumerate(domain.methods)]
        pseudo.append(method_as_action(f"{METHOD}root", problem.htn_params, TRUE, network))
        self.norm = normalize(replace(domain, actions=domain.actions + tuple(pseudo)), problem)
        self.matcher = _Matcher(self.norm)
        sources = {f"{METHOD}{i}": m for i, m in enumerate(domain.methods)}
        self.actions: dict[str, list] = {}
        self.methods: dict[str, list] = {}
        for a in self.norm.actions:
            if a.name not in sources and a.name != f"{METHOD}root":
                self.actions.setdefault(a.name, []).append(a)
        for a in self.norm.actions:
            if a.name == f"{METHOD}root":
                self.methods.setdefault(ROOT_TASK, []).append(
                    self._method(a, ROOT_TASK, ROOT_TASK, (), network, tuple(p.name for p in problem.htn_params)))
            elif a.name in sources:
                m = sources[a.name]
                self.methods.setdefault(m.task, []).append(
                    self._method(a, m.name, m.task, m.task_args, m.network, tuple(p.name for p in m.params)))

    def _method(self, a, name: str, task: str, task_args: tuple, network: TaskNetwork, declared: tuple):
        """(method name, head terms, subtasks in execution order, the execution index of each subtask
        as the method lists them, the conjunctions to match)."""
        sigma = dict(zip(declared, a.args))         # what normalisation substituted (an equality)
        order = network.linear_order()
        by_id = {s.id: s for s in network.subtasks}
        subtasks = tuple((by_id[i].task, tuple(sigma.get(x, x) for x in by_id[i].args)) for i in order)
        listed = tuple(order.index(s.id) for s in network.subtasks)
        firsts, static = [()], []
        for k, (sub, args) in enumerate(subtasks):
            variants = self.actions.get(sub, ())
            if k == 0 and variants:
                firsts = [c for v in variants if (c := _lend(v, args, v.precondition, k)) is not None]
            elif len(variants) == 1:
                lent = _lend(variants[0], args, tuple(lit for lit in variants[0].precondition
                                                      if self.norm.is_static(lit.predicate)), k)
                if lent is None:
                    firsts = []
                    break
                static.extend(lent)
        conjunctions = tuple(dict.fromkeys(a.precondition + first + tuple(static) for first in firsts))
        return name, tuple(sigma.get(x, x) for x in task_args), subtasks, listed, conjunctions


def _lend(action, args: tuple, literals: tuple, k: int) -> tuple | None:
    """`literals` of `action` as the method's subtask k `(action args)` needs them: written over the
    method's terms, the action's other variables renamed apart; None if the terms cannot match."""
    sigma, equal = {}, []
    for t, v in zip(action.args, args):
        if not _is_var(t):
            if _is_var(v):
                equal.append((v, t))
            elif t != v:
                return None
        elif t in sigma:
            equal.append((sigma[t], v))
        else:
            sigma[t] = v
    out = [Literal(EQUALITY, pair) for pair in equal]
    for lit in literals:
        out.append(Literal(lit.predicate, tuple(sigma.get(x, f"{x}@{k}" if _is_var(x) else x) for x in lit.args),
                           lit.negated))
    return tuple(out)


def solve(domain, problem, time_limit: float | None = None):
    """(status, decomposition, statistics); status is 'solved', 'exhausted' or 'timeout'."""
    deadline = None if time_limit is None else time.monotonic() + time_limit
    schemas = _Schemas(domain, problem)
    matcher, methods, actions = schemas.matcher, schemas.methods, schemas.actions
    norm = schemas.norm
    state = 0
    for predicate, rows in norm.init.items():
        for args in rows:
            state |= 1 << matcher.bit(predicate, args)
    goal = matcher.compile(norm.goal, frozenset())
    effects_of: dict[tuple, tuple] = {}

    def successors(task, state):
        """(action name, args, next state) for each action variant that applies."""
        name, args = task
        for a in actions.get(name, ()):
            binding = _unify(a.args, args)
            if binding is None:
                continue
            found = next(matcher.solutions(matcher.compile(a.precondition, frozenset(binding)), binding, state), None)
            if found is None:
                continue
            key = (id(a), args)
            masks = effects_of.get(key)
            if masks is None:
                masks = _effects(matcher, a, found, state)
                if all(not e.params and not e.condition for e in a.effects):
                    effects_of[key] = masks      # the same in every state
            add, delete = masks
            yield name, args, (state & ~delete) | add

    def decompositions(task, state):
        """(method name, subtasks in execution order, listed positions) for each method instance whose
        conditions hold, as the matcher finds them (lazily: depth first mostly needs the first)."""
        name, args = task
        for method, head, subtasks, listed, conjunctions in methods.get(name, ()):
            binding = _unify(head, args)
            if binding is None:
                continue
            seen = set()
            for conjunction in conjunctions:
                for b in matcher.solutions(matcher.compile(conjunction, frozenset(binding)), binding, state):
                    ground = tuple([(s, tuple([b.get(x, x) for x in xs])) for s, xs in subtasks])
                    if ground not in seen:
                        seen.add(ground)
                        yield method, ground, listed

    # a network is None or a cell (task, uid, rest, hash of the network, ancestors), as in htn-dfs;
    # the stack holds each expanded node's children as a generator: depth first needs only the next
    visited = set()
    uids = itertools.count(1)
    counts = {"expanded": 0, "generated": 0}

    def children(state, seq, trace):
        task, uid, rest, _, ancestors = seq
        rest_hash = 0 if rest is None else rest[3]
        if task[0] in actions:
            for name, args, after in successors(task, state):
                if (after, rest_hash) not in visited:
                    visited.add((after, rest_hash))
                    counts["generated"] += 1
                    yield after, rest, ((APPLY, uid, name, args), trace)
            return
        inner = ancestors | {(task, state)}
        for method, subtasks, listed in decompositions(task, state):
            network, new = rest, []
            for sub in reversed(subtasks):
                new.append(next(uids))
                network = (sub, new[-1], network, hash((sub, 0 if network is None else network[3])), inner)
            key = (state, 0 if network is None else network[3])
            if key not in visited:
                visited.add(key)
                counts["generated"] += 1
                new.reverse()
                yield state, network, ((DECOMPOSE, uid, method, task, tuple(new[k] for k in listed)), trace)

    root = (ROOT_TASK, ())
    stack = [iter([(state, (root, 0, None, hash((root, 0)), frozenset()), None)])]
    while stack:
        node = next(stack[-1], None)
        if node is None:
            stack.pop()
            continue
        counts["expanded"] += 1
        if not counts["expanded"] & 255 and deadline is not None and time.monotonic() > deadline:
            return "timeout", None, {**counts, "atoms": len(matcher.ids)}
        state, seq, trace = node
        if seq is None:
            if next(matcher.solutions(goal, {}, state), None) is not None:
                return "solved", _decomposition(trace), {**counts, "atoms": len(matcher.ids)}
        elif seq[0][0] in actions or (seq[0], state) not in seq[4]:
            stack.append(children(state, seq, trace))
        # else the task again, inside itself, in the same state: a loop
    return "exhausted", None, {**counts, "atoms": len(matcher.ids)}


def _effects(matcher: _Matcher, a, binding: dict, state: int) -> tuple[int, int]:
    """(add mask, delete mask) of the action under `binding` in `state` (forall and when effects
    matched in it)."""
    add = delete = 0
    for e in a.effects:
        if e.params or e.condition:
            bindings = matcher.solutions(matcher.compile(e.condition, frozenset(binding)), binding, state)
        else:
            bindings = (binding,)
        for b in bindings:
            bit = 1 << matcher.bit(e.literal.predicate, tuple([b.get(x, x) for x in e.literal.args]))
            if e.literal.negated:
                delete |= bit
            else:
                add |= bit
    return add, delete


def _decomposition(trace) -> Decomposition:
    events = []
    while trace is not None:
        events.append(trace[0])
        trace = trace[1]
    events.reverse()
    ids, steps = {}, []
    for event in events:
        if event[0] == APPLY:
            ids[event[1]] = len(steps)
            steps.append(Step(len(steps), event[2], event[3]))
    for event in events:
        if event[0] == DECOMPOSE and event[1] != 0:
            ids[event[1]] = len(ids)
    nodes, root = [], ()
    for _, uid, method, (task, args), children in (e for e in events if e[0] == DECOMPOSE):
        if uid == 0:
            root = tuple(ids[c] for c in children)
        else:
            nodes.append(Decomposed(ids[uid], task, args, method, tuple(ids[c] for c in children)))
    return Decomposition(tuple(steps), tuple(nodes), root)
