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
  tried in the order the matching finds them, lazily (depth first mostly needs the first).
* A parameter that only one later subtask names is chosen where that subtask starts (a choice
  task, split.py's rewrite done lifted), so that backtracking over it stays local.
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

CHOOSE = "@choose:"     # a choice task: binds a subtask's own parameters where the subtask starts

# step kinds of a compiled conjunction: tests of a literal whose terms are bound, then enumerations
FLUENT, NOT_FLUENT, STATIC, NOT_STATIC, EQ, NEQ, DERIVED, NOT_DERIVED, ENUM_STATIC, ENUM_FLUENT, ENUM_DERIVED = range(11)


class _OutOfTime(Exception):
    pass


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
        self.work, self.deadline = 0, None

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

    def compile(self, literals: tuple, bound) -> tuple:
        """The literals as steps, in an order where each binds what the later ones test: checks as
        soon as their terms are bound, then literals that share a bound term, type literals last."""
        bound = frozenset(bound)
        steps = self.compiled.get((literals, bound))
        if steps is not None:
            return steps
        key, bound, todo, steps = (literals, bound), set(bound), list(dict.fromkeys(literals)), []

        def cost(lit):
            free = {t for t in lit.args if _is_var(t) and t not in bound}
            if not free:
                return 0
            if lit.negated or lit.predicate == EQUALITY:
                return None                       # tested only once its terms are bound
            kind = 3 if lit.predicate in self.axioms else 1 if self.norm.is_static(lit.predicate) else 2
            anchored = len(free) < len({t for t in lit.args if _is_var(t)}) or not all(map(_is_var, lit.args))
            return (0 if anchored else 4) + kind + (10 if lit.predicate.startswith(TYPE_PREFIX) else 0)
        while todo:
            costs = [(c, k) for k, lit in enumerate(todo) if (c := cost(lit)) is not None]
            if not costs:
                raise UnsupportedError(f"a condition tests {todo[0]} with a variable nothing binds")
            lit = todo.pop(min(costs)[1])
            steps.append(self._step(lit, bound))
            bound.update(t for t in lit.args if _is_var(t))
        steps = self.compiled[key] = tuple(steps)
        return steps

    def _step(self, lit, bound: set) -> tuple:
        """(kind, predicate, terms, bound positions, the table it reads, the positions it binds)."""
        p, terms = lit.predicate, lit.args
        positions = tuple(i for i, t in enumerate(terms) if not _is_var(t) or t in bound)
        free = tuple((i, t) for i, t in enumerate(terms) if i not in positions)
        static = self.norm.is_static(p) and p not in self.axioms
        if p == EQUALITY:
            kind, table = NEQ if lit.negated else EQ, None
        elif free:
            kind = ENUM_DERIVED if p in self.axioms else ENUM_STATIC if static else ENUM_FLUENT
            table = (None if p in self.axioms else self._index(self.static_index, self.norm.static_facts.get(p, ()),
                                                               p, positions) if static
                     else self._index(self.fluent_index, self.of_predicate.get(p, ()), p, positions))
        elif p in self.axioms:
            kind, table = NOT_DERIVED if lit.negated else DERIVED, None
        elif static:
            kind, table = NOT_STATIC if lit.negated else STATIC, self.static.get(p, frozenset())
        else:
            kind, table = NOT_FLUENT if lit.negated else FLUENT, None
        return kind, p, terms, positions, table, free

    def solutions(self, steps: tuple, binding: dict, state: int, k: int = 0):
        """Every extension of `binding` under which steps[k:] hold in `state`."""
        get, ids, n = binding.get, self.ids, len(steps)
        while k < n:                       # the checks in a row, without recursion
            kind, predicate, terms, positions, table, free = steps[k]
            if kind >= ENUM_STATIC:
                break
            args = tuple([get(t, t) for t in terms])
            if kind <= NOT_FLUENT:
                b = ids.get((predicate, args))
                if (b is not None and state >> b & 1) != (kind == FLUENT):
                    return
            elif kind <= NOT_STATIC:
                if (args in table) != (kind == STATIC):
                    return
            elif kind <= NEQ:
                if (args[0] == args[1]) != (kind == EQ):
                    return
            elif (next(self.derive(predicate, args, tuple(range(len(args))), state), None) is None) == (kind == DERIVED):
                return
            k += 1
        if k == n:
            yield binding
            return
        values = tuple([get(terms[i], terms[i]) for i in positions])
        if kind == ENUM_DERIVED:
            rows = self.derive(predicate, values, positions, state)
        elif kind == ENUM_STATIC:
            rows = table.get(values, ())
        else:   # (an atom numbered while this waits is not in `state`: the list may grow meanwhile)
            rows = (args for args, b in table.get(values, ()) if state >> b & 1)
        for args in rows:
            self.work += 1
            if not self.work & 4095 and self.deadline is not None and time.monotonic() > self.deadline:
                raise _OutOfTime   # one match can be long (a product of parameters, none of them good)
            extended = dict(binding)
            for i, t in free:
                if extended.setdefault(t, args[i]) != args[i]:
                    break
            else:
                yield from self.solutions(steps, extended, state, k + 1)

    def derive(self, predicate, values, positions, state):
        """Argument tuples of the derived atoms that hold, given the values at `positions`."""
        given = dict(zip(positions, values))
        for ax in self.axioms[predicate]:
            binding = {}
            for i, t in enumerate(ax.args):
                if i in given and (binding.setdefault(t, given[i]) if _is_var(t) else t) != given[i]:
                    break
            else:
                for b in self.solutions(self.compile(ax.body, binding), binding, state):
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
        self.choices: dict[str, tuple] = {}     # choice task -> (subtask, its terms, the compiled conditions)
        for a in self.norm.actions:
            if a.name not in sources and a.name != f"{METHOD}root":
                self.actions.setdefault(a.name, []).append(a)
        compile = self.matcher.compile
        self.compiled = {name: [(a, compile(a.precondition, filter(_is_var, a.args)),
                                 tuple(compile(e.condition, a.params) if e.params or e.condition else None
                                       for e in a.effects)) for a in variants]
                         for name, variants in self.actions.items()}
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
        head = tuple(sigma.get(x, x) for x in task_args)
        general, subtasks = self._defer(a.precondition + tuple(static), head, subtasks, set(filter(_is_var, a.args)))
        conjunctions = tuple(dict.fromkeys(general + first for first in firsts))
        conjunctions = tuple(self.matcher.compile(c, filter(_is_var, head)) for c in conjunctions)
        return name, head, subtasks, listed, conjunctions

    def _defer(self, literals: tuple, head: tuple, subtasks: tuple, declared: set) -> tuple[tuple, tuple]:
        """A parameter that only one later subtask names, and the method's conditions only in
        static literals, is chosen when that subtask is reached (split.py's rewrite, lifted): the
        subtask becomes a choice task over the method's other terms, whose one step binds the
        parameter by those literals (and, for an action, its precondition in that state).
        Backtracking over it then stays local instead of redoing every earlier subtask.
        Returns the method's literals left and its subtasks with the choice tasks in their place."""
        occurs: dict[str, set] = {}
        for k, (_, args) in enumerate(subtasks):
            for x in filter(_is_var, args):
                occurs.setdefault(x, set()).add(k)
        deferred: dict[int, set] = {}
        for x, ks in occurs.items():
            (k,) = ks if len(ks) == 1 else (0,)
            mentions = [lit for lit in literals if x in lit.args]
            if k and x not in head and all(lit.predicate != EQUALITY and self.norm.is_static(lit.predicate)
                                           and lit.predicate not in self.matcher.axioms for lit in mentions):
                deferred.setdefault(k, set()).add(x)
        if not deferred:
            return literals, subtasks
        out = list(subtasks)
        for k, xs in deferred.items():
            moved = tuple(lit for lit in literals if xs & set(lit.args))
            sub, args = subtasks[k]
            variants = self.actions.get(sub, ())
            lent = _lend(variants[0], args, variants[0].precondition, k) if len(variants) == 1 else None
            needed = tuple(dict.fromkeys(x for lit in moved + (lent or ()) for x in (*lit.args, *args)
                                         if _is_var(x) and x not in xs and "@" not in x))
            if not set(needed) <= declared - xs:
                continue                   # (an existential variable of the method's, say)
            literals = tuple(lit for lit in literals if not xs & set(lit.args))
            name = f"{CHOOSE}{len(self.choices)}"
            self.choices[name] = (sub, args, needed, self.matcher.compile(moved + (lent or ()), needed))
            out[k] = (name, needed)
        return literals, tuple(out)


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


def solve(domain, problem, time_limit: float | None = None, method_order: str = "domain"):
    """(status, decomposition, statistics); status is 'solved', 'exhausted' or 'timeout'. The methods
    of a task are tried in the domain's order, or with `method_order="reverse"` last first."""
    if method_order not in ("domain", "reverse"):
        raise ValueError(f"unknown method order '{method_order}' (domain or reverse)")
    deadline = None if time_limit is None else time.monotonic() + time_limit
    schemas = _Schemas(domain, problem)
    if method_order == "reverse":
        for methods in schemas.methods.values():
            methods.reverse()
    schemas.matcher.deadline = deadline
    try:
        return _search(schemas)
    except _OutOfTime:
        return "timeout", None, {"atoms": len(schemas.matcher.ids)}


def _search(schemas: _Schemas):
    deadline = schemas.matcher.deadline
    matcher, methods, actions, choices = schemas.matcher, schemas.methods, schemas.compiled, schemas.choices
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
        for a, pre, conditions in actions.get(name, ()):
            binding = _unify(a.args, args)
            if binding is None:
                continue
            found = next(matcher.solutions(pre, binding, state), None)
            if found is None:
                continue
            key = (id(a), args)
            masks = effects_of.get(key)
            if masks is None:
                masks = _effects(matcher, a, conditions, found, state)
                if not any(conditions):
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
                for b in matcher.solutions(conjunction, binding, state):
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
        if task[0] in choices:
            sub, terms, needed, steps = choices[task[0]]
            seen = set()
            for b in matcher.solutions(steps, dict(zip(needed, task[1])), state):
                chosen = (sub, tuple([b.get(x, x) for x in terms]))
                network = (chosen, uid, rest, hash((chosen, rest_hash)), ancestors)
                if chosen not in seen and (state, network[3]) not in visited:
                    seen.add(chosen)
                    visited.add((state, network[3]))
                    counts["generated"] += 1
                    yield state, network, trace
            return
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


def _effects(matcher: _Matcher, a, conditions: tuple, binding: dict, state: int) -> tuple[int, int]:
    """(add mask, delete mask) of the action under `binding` in `state`; `conditions` are the
    compiled conditions of its forall and when effects (None for a plain one)."""
    add = delete = 0
    for e, condition in zip(a.effects, conditions):
        bindings = (binding,) if condition is None else matcher.solutions(condition, binding, state)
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
