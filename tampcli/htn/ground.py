"""Grounding an HTN problem: relaxed reachability over states and the task decomposition graph.

Methods are normalised as if they were actions without effects (their precondition and
:constraints as the precondition), so `tampcli.ground.normalize` does all the work on
formulas: `forall`, negation, equality, types, disjunction. Then one Datalog program (run by
`tampcli.ground.datalog.least_model`) computes what can be ground. By default it is the
top-down program of topdown.py: only what the initial network demands, the facts those
demanded actions reach, the fixpoint of both. With `top_down=False`, it is this one, bottom up:

    fact        <- action                           (delete-relaxed effects)
    action      <- its precondition's positive literals
    prim(a)     <- action a with those arguments    (the primitive task)
    method      <- its precondition, and each subtask derivable (prim(..) or task(..))
    task(t)     <- a method for t

so a method survives only if every subtask can be fully decomposed into reachable actions.
Then, top down from the initial network, only the tasks and methods reachable in the task
decomposition graph are kept, and the facts are reduced to those that the remaining actions
can reach (one more relaxed fixpoint, now only over the kept actions; top down, the facts
are those already). What is left is numbered into an `HtnTask`.
"""
from __future__ import annotations

import itertools
import operator
import time
from dataclasses import replace

from ..ground.datalog import Rule, least_model
from ..ground.normalize import EQUALITY, ActionSchema, normalize
from ..ground.task import ConditionalEffect, GroundAction, GroundAxiom, Task
from ..lang import model as m
from ..lang.hddl_model import HtnDomain, HtnProblem, TaskNetwork
from .method_action import METHOD, method_as_action
from .rules import ACTION, AXIOM, METHOD_ATOM, PRIM, TASK, axiom_rules, effect_rules, split_literals
from .task import ROOT_METHOD, ROOT_TASK, GroundMethod, HtnTask
from .topdown import seeds, top_down_rules

FALSE_FACT = ("@false", ())


class _Grounder:
    def __init__(self, domain: HtnDomain, problem: HtnProblem, top_down: bool = True):
        self.domain = domain
        self.top_down = top_down
        self.problem = problem
        network = problem.htn if problem.htn is not None else TaskNetwork()
        # normalised name -> (task, task args, network, declared parameter names)
        self.networks: dict[str, tuple[str, tuple[str, ...], TaskNetwork, tuple[str, ...]]] = {}
        pseudo = []
        for i, method in enumerate(domain.methods):
            name = f"{METHOD}{i}"
            self.networks[name] = (method.task, method.task_args, method.network, tuple(p.name for p in method.params))
            pseudo.append(method_as_action(name, method.params, method.precondition, method.network))
        root = f"{METHOD}root"
        self.networks[root] = (ROOT_TASK, (), network, tuple(p.name for p in problem.htn_params))
        pseudo.append(method_as_action(root, problem.htn_params, m.TRUE, network))
        self.method_names = {f"{METHOD}{i}": meth.name for i, meth in enumerate(domain.methods)}
        self.method_names[root] = ROOT_METHOD
        self.primitive_names = {a.name for a in domain.actions}
        self.norm = normalize(replace(domain, actions=domain.actions + tuple(pseudo)), problem)
        self.static_sets = {p: set(rows) for p, rows in self.norm.static_facts.items()}
        self._templates: dict[int, tuple] = {}
        self._conjunctions: dict[int, tuple] = {}

    # ------------------------------------------------------------------ the Datalog program
    def subtask_atom(self, task: str, args) -> tuple[str, tuple[str, ...]]:
        return ((PRIM if task in self.primitive_names else TASK) + task, tuple(args))

    def rules(self, keep_actions=None) -> list[Rule]:
        """The program; with `keep_actions` (action indices), only those actions and no methods."""
        rules = []
        for i, a in enumerate(self.norm.actions):
            body, constraints = split_literals(a.precondition)
            if a.name in self.networks:
                if keep_actions is not None:
                    continue
                task, task_args, net, _ = self.networks[a.name]
                sigma = self.sigma(a)
                body = body + [self.subtask_atom(s.task, [sigma.get(x, x) for x in s.args]) for s in net.subtasks]
                head = f"{METHOD_ATOM}{i}"
                rules.append(Rule(head, a.params, tuple(body), tuple(constraints)))
                rules.append(Rule(TASK + task, tuple([sigma.get(x, x) for x in task_args]), ((head, a.params),)))
                continue
            if keep_actions is not None and i not in keep_actions:
                continue
            head = f"{ACTION}{i}"
            rules.append(Rule(head, a.params, tuple(body), tuple(constraints)))
            rules.append(Rule(PRIM + a.name, a.args, ((head, a.params),)))
            rules += effect_rules(head, a)
        return rules + axiom_rules(self.norm.axioms)

    def sigma(self, a: ActionSchema) -> dict[str, str]:
        """What normalisation substituted for a method's declared parameters (an equality made one a
        constant or another parameter)."""
        declared = self.networks[a.name][3]
        return {v: t for v, t in zip(declared, a.args) if v != t}

    def templates(self, i: int) -> tuple[tuple, tuple]:
        """(task, args) of method variant `i`'s task and of its subtasks, written over its Datalog
        variables (what normalisation substituted for the declared parameters applied)."""
        cached = self._templates.get(i)
        if cached is None:
            a = self.norm.actions[i]
            task, task_args, net, _ = self.networks[a.name]
            sigma = self.sigma(a)
            cached = ((task, tuple([sigma.get(x, x) for x in task_args])),
                      tuple((s.task, tuple([sigma.get(x, x) for x in s.args])) for s in net.subtasks))
            self._templates[i] = cached
        return cached


    # ------------------------------------------------------------------ instantiation
    def conjunction(self, lits) -> tuple:
        """`lits` as what `literals` checks: (predicate, args, negated, the static rows or None),
        equalities left out (the Datalog constraints enforced them) and so are positive static
        literals (the Datalog body did)."""
        cached = self._conjunctions.get(id(lits))
        if cached is None or cached[0] is not lits:
            out = []
            for lit in lits:
                if lit.predicate == EQUALITY:
                    continue
                if self.norm.is_static(lit.predicate):
                    if lit.negated:
                        out.append((lit.predicate, lit.args, True, self.static_sets.get(lit.predicate, ())))
                    continue
                out.append((lit.predicate, lit.args, lit.negated, None))
            cached = self._conjunctions[id(lits)] = (lits, tuple(out))
        return cached[1]

    def literals(self, lits, binding: dict, facts: dict):
        """(pre, pre_neg) fact ids of a ground conjunction, or None if it can never hold."""
        pos, neg = [], []
        get = binding.get
        for predicate, terms, negated, static in self.conjunction(lits):
            args = tuple([get(x, x) for x in terms])
            if static is not None:
                if args in static:
                    return None
                continue
            fact = facts.get((predicate, args))
            if negated:
                if fact is not None:
                    neg.append(fact)
            elif fact is None:
                return None
            else:
                pos.append(fact)
        return tuple(dict.fromkeys(pos)), tuple(dict.fromkeys(neg))

    def effect_bindings(self, e, binding: dict):
        """Bindings of an effect's own (forall) variables: the objects of their types."""
        if not e.params:
            yield binding
            return
        domains = []
        for v in e.params:
            types = [lit.predicate for lit in e.condition if lit.args == (v,) and lit.predicate.startswith("@type:")]
            rows = self.norm.static_facts.get(types[0], []) if types else [(o,) for o in self.norm.objects]
            domains.append([r[0] for r in rows])
        for values in itertools.product(*domains):
            yield {**binding, **dict(zip(e.params, values))}

    def ground_action(self, a: ActionSchema, binding: dict, facts: dict) -> GroundAction | None:
        pre = self.literals(a.precondition, binding, facts)
        if pre is None:
            return None
        add, delete, conditional = [], [], []
        for e in a.effects:
            for b in self.effect_bindings(e, binding):
                cond = self.literals(e.condition, b, facts)
                if cond is None:
                    continue
                fact = facts.get((e.literal.predicate, tuple([b.get(x, x) for x in e.literal.args])))
                if fact is None:
                    continue  # an add the fixpoint did not reach has an unreachable condition; a delete of a fact that never holds
                if cond == ((), ()):
                    (delete if e.literal.negated else add).append(fact)
                else:
                    effect = ((), (fact,)) if e.literal.negated else ((fact,), ())
                    conditional.append(ConditionalEffect(cond[0], cond[1], *effect))
        args = tuple([binding.get(x, x) for x in a.args])
        return GroundAction(a.name, args, pre[0], pre[1], tuple(dict.fromkeys(add)), tuple(dict.fromkeys(delete)),
                            tuple(conditional))

    # ------------------------------------------------------------------ the whole pipeline
    def run(self) -> HtnTask:
        t0 = time.perf_counter()
        norm = self.norm
        if self.top_down:
            model = least_model(top_down_rules(self), norm.static_facts, {**norm.init, **seeds()})
        else:
            model = least_model(self.rules(), norm.static_facts, norm.init)
        t1 = time.perf_counter()
        tasks, methods = self.decomposition_graph(model)
        if not self.top_down:  # top down, the facts are already those the demanded actions reach
            # the actions some reachable method uses: reach facts once more with them alone
            used = {i for rows in tasks["prim"].values() for i, _ in rows}
            model = least_model(self.rules(keep_actions=used), norm.static_facts, norm.init)
        facts = self.number_facts(model)
        htn = self.build(model, facts, tasks, methods)
        htn.statistics.update(ground_s=time.perf_counter() - t0, datalog_s=t1 - t0)
        return htn

    def decomposition_graph(self, model):
        """Top-down reachability from the root over the bottom-up derivable methods.

        Returns the reachable tasks, {"prim": {primitive task: [(action variant, binding)]},
        "compound": {compound task}}, and the ground methods as (normalised action index,
        binding, task, subtasks)."""
        by_task: dict[tuple, list] = {}
        sub_keys = {}
        for i, a in enumerate(self.norm.actions):
            if a.name not in self.networks:
                continue
            task, subtasks = self.templates(i)
            task_key = _keyer(task, a.params)
            sub_keys[i] = [_keyer(t, a.params) for t in subtasks]
            for row in model.get(f"{METHOD_ATOM}{i}", ()):
                by_task.setdefault(task_key(row), []).append((i, row))
        prim_rows: dict[tuple, list] = {}
        for i, a in enumerate(self.norm.actions):
            if a.name in self.networks:
                continue
            key_of = _keyer((a.name, a.args), a.params)
            for row in model.get(f"{ACTION}{i}", ()):
                prim_rows.setdefault(key_of(row), []).append((i, row))
        rank = {o: r for r, o in enumerate(self.norm.objects)}
        root = (ROOT_TASK, ())
        seen = {root}
        todo = [root]
        methods, prims = [], {}
        primitive_names = self.primitive_names
        while todo:
            key = todo.pop()
            rows = by_task.get(key, [])
            # methods in domain order, each method's bindings in the order the objects are declared
            rows.sort(key=lambda row: (row[0], [rank.get(v, -1) for v in row[1]]))
            for i, row in rows:
                subs = tuple([k(row) for k in sub_keys[i]])  # only for the methods reached
                methods.append((i, dict(zip(self.norm.actions[i].params, row)), key, subs))
                for sub in subs:
                    if sub[0] in primitive_names:
                        if sub not in prims:
                            prims[sub] = [(k, dict(zip(self.norm.actions[k].params, r)))
                                          for k, r in prim_rows.get(sub, ())]
                    elif sub not in seen:
                        seen.add(sub)
                        todo.append(sub)
        return {"prim": prims, "compound": seen}, methods

    def number_facts(self, model) -> dict:
        facts: dict[tuple, int] = {}
        for pred in (*self.norm.predicate_order, *sorted(self.norm.fluents | self.norm.derived)):
            for args in model.get(pred, ()):
                facts.setdefault((pred, args), len(facts))
        return facts

    def build(self, model, facts, tasks, methods) -> HtnTask:
        norm = self.norm
        # primitive tasks and their actions
        actions: list[GroundAction] = []
        primitive, primitive_actions, prim_index = [], [], {}
        for key, rows in tasks["prim"].items():
            variants = []
            for i, binding in rows:
                ground = self.ground_action(norm.actions[i], binding, facts)
                if ground is not None:
                    variants.append(len(actions))
                    actions.append(ground)
            prim_index[key] = len(primitive)
            primitive.append(key)
            primitive_actions.append(tuple(variants))
        n_prim = len(primitive)
        compound_index = {}
        compound = []
        for key in sorted(tasks["compound"], key=lambda k: (k[0] != ROOT_TASK, k)):
            compound_index[key] = n_prim + len(compound)
            compound.append(key)
        ground_methods: list[GroundMethod] = []
        orderings: dict[int, tuple] = {}
        for i, binding, key, subs in methods:
            a = norm.actions[i]
            pre = self.literals(a.precondition, binding, facts)
            if pre is None:
                continue
            ordering = orderings.get(i)
            if ordering is None:
                net = self.networks[a.name][2]
                ids = {s.id: k for k, s in enumerate(net.subtasks)}
                ordering = orderings[i] = tuple((ids[x], ids[y]) for x, y in net.ordering if x in ids and y in ids)
            subtasks = [prim_index[sub] if sub[0] in self.primitive_names else compound_index[sub] for sub in subs]
            args = tuple([binding.get(x, x) for x in a.args])
            ground_methods.append(GroundMethod(self.method_names[a.name], args, compound_index[key],
                                               tuple(subtasks), ordering, pre[0], pre[1]))
        methods_of = _usable_methods(primitive_actions, len(compound), ground_methods,
                                     compound_index[(ROOT_TASK, ())])
        classical = self.classical(model, facts, actions)
        return HtnTask(classical, tuple(primitive), tuple(primitive_actions), tuple(compound), tuple(ground_methods),
                       methods_of, compound_index[(ROOT_TASK, ())],
                       statistics={"facts": len(facts), "actions": len(actions), "primitive_tasks": n_prim,
                                   "compound_tasks": len(compound),
                                   "methods": sum(len(x) for x in methods_of)})

    def classical(self, model, facts: dict, actions: list[GroundAction]) -> Task:
        norm = self.norm
        axioms = []
        derived_preds = norm.derived
        layers = _strata(norm.axioms, derived_preds)
        for k, ax in enumerate(norm.axioms):
            for row in model.get(f"{AXIOM}{k}", ()):
                binding = dict(zip(ax.params, row))
                body = self.literals(ax.body, binding, facts)
                head = facts.get((ax.predicate, tuple([binding.get(x, x) for x in ax.args])))
                if body is not None and head is not None:
                    axioms.append(GroundAxiom(head, body[0], body[1], layers[ax.predicate]))
        axioms.sort(key=lambda ax: ax.layer)
        init = 0
        for pred, rows in norm.init.items():
            for args in rows:
                fact = facts.get((pred, args))
                if fact is not None:
                    init |= 1 << fact
        goal = self.literals(norm.goal, {}, facts)
        if goal is None:  # a goal fact that nothing reaches: give it an id no action adds
            facts.setdefault(FALSE_FACT, len(facts))
            goal = ((facts[FALSE_FACT],), ())
        derived = tuple(sorted(f for (pred, _), f in facts.items() if pred in derived_preds))
        names = [None] * len(facts)
        for key, f in facts.items():
            names[f] = key
        task = Task(norm.name, tuple(names), init, goal[0], goal[1], tuple(actions), tuple(axioms), derived, False)
        return replace(task, init=task.close(init))


def _keyer(template: tuple, params: tuple):
    """row -> (task name, ground arguments) of a task template over a Datalog rule's variables
    `params`, a row holding their values (the template's constants appended to pick them too)."""
    name, args = template
    index = {p: k for k, p in enumerate(params)}
    constants = tuple(t for t in args if t not in index)
    extra = {c: len(params) + k for k, c in enumerate(dict.fromkeys(constants))}
    positions = [index[t] if t in index else extra[t] for t in args]
    if not positions:
        return lambda row: (name, ())
    pick = operator.itemgetter(*positions)
    tail = tuple(dict.fromkeys(constants))
    if len(positions) == 1:
        return lambda row: (name, (pick(row + tail),))
    return lambda row: (name, pick(row + tail))


def _usable_methods(primitive_actions, n_compound: int, methods: list[GroundMethod], root: int):
    """Per compound task, the methods that can be used: every subtask can be carried out (bottom
    up: a primitive task with an action left, a compound task with a usable method) and the task
    is reachable from the root (top down)."""
    n_prim = len(primitive_actions)
    productive = [bool(v) for v in primitive_actions] + [False] * n_compound
    missing = [0] * len(methods)
    users: list[list[int]] = [[] for _ in productive]
    ready = []
    for k, gm in enumerate(methods):
        for t in set(gm.subtasks):
            if not productive[t]:
                missing[k] += 1
                users[t].append(k)
        if not missing[k]:
            ready.append(k)
    while ready:
        task = methods[ready.pop()].task
        if productive[task]:
            continue
        productive[task] = True
        for k in users[task]:
            missing[k] -= 1
            if not missing[k]:
                ready.append(k)
    by_task: list[list[int]] = [[] for _ in range(n_compound)]
    for k, gm in enumerate(methods):
        if not missing[k]:
            by_task[gm.task - n_prim].append(k)
    reached = {root}
    todo = [root]
    while todo:
        for k in by_task[todo.pop() - n_prim]:
            for t in methods[k].subtasks:
                if t >= n_prim and t not in reached:
                    reached.add(t)
                    todo.append(t)
    return tuple(tuple(ks) if n_prim + c in reached else () for c, ks in enumerate(by_task))


def _strata(axioms, derived) -> dict[str, int]:
    """Evaluation layer of each derived predicate: above what it depends on, strictly above what it negates."""
    layer = {ax.predicate: 0 for ax in axioms}
    for _ in range(len(layer) + 1):
        changed = False
        for ax in axioms:
            for lit in ax.body:
                if lit.predicate in derived and lit.predicate in layer:
                    need = layer[lit.predicate] + (1 if lit.negated else 0)
                    if layer[ax.predicate] < need:
                        layer[ax.predicate] = need
                        changed = True
        if not changed:
            break
    return layer


def ground_htn(domain: HtnDomain, problem: HtnProblem, split: bool = True, top_down: bool = True) -> HtnTask:
    """The grounded task; `split` first moves each subtask's own parameters into a choice task
    (tampcli/htn/split.py), which keeps the product of independent choices out of the grounding;
    `top_down` grounds only what the initial network demands (tampcli/htn/topdown.py) instead of
    everything derivable bottom up."""
    if split:
        from .split import split_choices

        domain, problem = split_choices(domain, problem)
    return _Grounder(domain, problem, top_down).run()

