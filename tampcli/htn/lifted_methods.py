"""The domain's actions and methods in normal form, as the lifted HTN planner decomposes with them.

Each method becomes (name, head terms, subtasks in execution order, where each subtask is
listed, the conjunctions that bind its parameters): its precondition, the precondition of its
first subtask when that is an action (it runs in the state where the method is chosen), and the
static literals of its other primitive subtasks (they hold in every state). A parameter that
only one later subtask names is chosen where that subtask starts (`CHOICE` tasks, split.py's
rewrite done lifted). Where a method's first subtask, or a choice's subtask, is compound, what
every method of that task needs where it starts (`_entry`) is added to the conjunction: it is
needed in the same state. A method's conjunctions and an action's precondition are compiled for the
matcher when the planner first meets the task (`compile_for`, `compile_actions`): a small
problem uses few of the domain's tasks.
"""
from __future__ import annotations

from dataclasses import replace
from typing import NamedTuple

from ..ground.normalize import EQUALITY, Literal, normalize
from ..lang.errors import UnsupportedError
from ..lang.hddl_model import TaskNetwork
from ..lang.model import TRUE, is_variable
from .method_action import CHOICE, METHOD, ROOT_TASK, method_as_action
from .state_match import Matcher



class LiftedMethod(NamedTuple):
    name: str
    head: tuple                 # the task's terms
    subtasks: tuple             # (task, terms) in execution order, choice tasks in place
    listed: tuple               # the execution index of each subtask as the method lists them
    conjunctions: tuple | None  # compiled: what binds the parameters (one per first action variant);
                                # None until the planner first decomposes the task
    tests: tuple                # the precondition's static literals
    literals: tuple             # the conjunctions as literals
    compound: tuple = ()        # the positions of the subtasks that are compound tasks


def unify(terms: tuple, values: tuple) -> dict | None:
    """The binding that makes the schema terms equal the ground values, or None."""
    binding = {}
    for t, v in zip(terms, values):
        if (binding.setdefault(t, v) if is_variable(t) else t) != v:
            return None
    return binding


class MethodSchemas:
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
        self.matcher = Matcher(self.norm)
        sources = {f"{METHOD}{i}": m for i, m in enumerate(domain.methods)}
        self.actions: dict[str, list] = {}
        self.methods: dict[str, list] = {}
        self.choices: dict[str, tuple] = {}     # choice task -> (subtask, its terms, the compiled conditions)
        self._moved: dict[str, tuple] = {}      # choice task -> the method's literals it binds by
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
        for methods in self.methods.values():
            methods[:] = [m._replace(compound=tuple(k for k, (sub, _) in enumerate(m.subtasks) if sub in self.methods))
                          for m in methods]
        for methods in self.methods.values():     # a compound first subtask starts where its method does
            for k, m in enumerate(methods):
                if m.subtasks and m.subtasks[0][0] in self.methods:
                    entry = self._entry(*m.subtasks[0])
                    if entry:
                        methods[k] = m._replace(literals=tuple(tuple(dict.fromkeys(c + entry)) for c in m.literals))
        for name, (sub, args, needed, _) in self.choices.items():
            entry = self._entry(sub, args) if sub in self.methods else ()
            if entry:
                self.choices[name] = (sub, args, needed, self.matcher.compile(self._moved[name] + entry, needed))

    def initial_state(self) -> int:
        """The problem's initial state as a bit mask of the matcher's atoms."""
        state = 0
        for predicate, rows in self.norm.init.items():
            for args in rows:
                state |= 1 << self.matcher.bit(predicate, args)
        return state

    def _method(self, a, name: str, task: str, task_args: tuple, network: TaskNetwork, declared: tuple):
        sigma = dict(zip(declared, a.args))         # what normalisation substituted (an equality)
        order = network.linear_order()
        by_id = {s.id: s for s in network.subtasks}
        subtasks = tuple((by_id[i].task, tuple(sigma.get(x, x) for x in by_id[i].args)) for i in order)
        listed = tuple(order.index(s.id) for s in network.subtasks)
        firsts, static = [()], []
        for k, (sub, args) in enumerate(subtasks):
            variants = self.actions.get(sub, ())
            if k == 0 and variants:
                firsts = [c for v in variants if (c := lend(v, args, v.precondition, k)) is not None]
            elif len(variants) == 1:
                lent = lend(variants[0], args, tuple(lit for lit in variants[0].precondition
                                                      if self.norm.is_static(lit.predicate)), k)
                if lent is None:
                    firsts = []
                    break
                static.extend(lent)
        head = tuple(sigma.get(x, x) for x in task_args)
        general, subtasks = self._defer(a.precondition + tuple(static), head, subtasks, set(filter(is_variable, a.args)))
        literals = tuple(dict.fromkeys(general + first for first in firsts))
        tests = tuple(lit for lit in a.precondition if lit.predicate == EQUALITY or self.is_static(lit.predicate))
        return LiftedMethod(name, head, subtasks, listed, None, tests, literals)

    def _entry(self, task: str, terms: tuple) -> tuple:
        """The literals over its head that every method of the compound `task` needs in the state where
        the task starts (its precondition and its first action's, as the method's conjunctions hold
        them), written over `terms`: a choice of the task's arguments binds by them too (Woodworking's
        `(grindnplane ?p ?oldsurface ?oldcolour ...)` chooses the colour the part has, not any). A
        method whose head has a constant, or a variable twice, applies only where the terms fit it,
        and then needs its literals as written over them."""
        common = None
        for m in self.methods[task]:
            sigma, fixed = {}, []
            for t, v in zip(m.head, terms):
                if is_variable(t):
                    sigma.setdefault(t, v)
                else:       # it applies where the term is the constant: then both are the same
                    sigma.setdefault(t, v)
                    fixed.append(Literal(EQUALITY, (v, t)))
            for conjunction in m.literals:
                found = fixed + [Literal(lit.predicate, tuple(sigma.get(t, t) for t in lit.args), lit.negated)
                                 for lit in conjunction if all(t in sigma for t in filter(is_variable, lit.args))]
                common = found if common is None else [lit for lit in common if lit in found]
        return tuple(dict.fromkeys(common or ()))

    def compile_actions(self, name: str) -> list:
        """(variant, compiled precondition, compiled conditions of its forall and when effects: None
        for a plain one) for each variant of the action."""
        compile = self.matcher.compile
        return [(a, compile(a.precondition, filter(is_variable, a.args)),
                 tuple(compile(e.condition, a.params) if e.params or e.condition else None for e in a.effects))
                for a in self.actions.get(name, ())]

    def compile_for(self, head: tuple, literals: tuple) -> tuple:
        """Each conjunction compiled with the head's variables bound."""
        return tuple(self.matcher.compile(c, filter(is_variable, head)) for c in literals)

    def is_static(self, predicate: str) -> bool:
        """Whether every state has the same atoms of the predicate (and it is not derived)."""
        return self.norm.is_static(predicate) and predicate not in self.matcher.axioms

    def _defer(self, literals: tuple, head: tuple, subtasks: tuple, declared: set) -> tuple[tuple, tuple]:
        """A parameter that only one later subtask names, and the method's conditions only in
        static literals, is chosen when that subtask is reached (split.py's rewrite, lifted): the
        subtask becomes a choice task over the method's other terms, whose one step binds the
        parameter by those literals (and, for an action, its precondition in that state).
        Backtracking over it then stays local instead of redoing every earlier subtask.
        Returns the method's literals left and its subtasks with the choice tasks in their place."""
        occurs: dict[str, set] = {}
        for k, (_, args) in enumerate(subtasks):
            for x in filter(is_variable, args):
                occurs.setdefault(x, set()).add(k)
        deferred: dict[int, set] = {}
        for x, ks in occurs.items():
            (k,) = ks if len(ks) == 1 else (0,)
            mentions = [lit for lit in literals if x in lit.args]
            if k and x not in head and all(lit.predicate != EQUALITY and self.is_static(lit.predicate)
                                           for lit in mentions):
                deferred.setdefault(k, set()).add(x)
        if not deferred:
            return literals, subtasks
        out = list(subtasks)
        for k, xs in deferred.items():
            moved = tuple(lit for lit in literals if xs & set(lit.args))
            sub, args = subtasks[k]
            variants = self.actions.get(sub, ())
            lent = lend(variants[0], args, variants[0].precondition, k) if len(variants) == 1 else None
            needed = tuple(dict.fromkeys(x for lit in moved + (lent or ()) for x in (*lit.args, *args)
                                         if is_variable(x) and x not in xs and "@" not in x))
            if not set(needed) <= declared - xs:
                continue                   # (an existential variable of the method's, say)
            literals = tuple(lit for lit in literals if not xs & set(lit.args))
            name = f"{CHOICE}{len(self.choices)}"
            self._moved[name] = moved + (lent or ())
            self.choices[name] = (sub, args, needed, self.matcher.compile(self._moved[name], needed))
            out[k] = (name, needed)
        return literals, tuple(out)


def lend(action, args: tuple, literals: tuple, k: int) -> tuple | None:
    """`literals` of `action` as the method's subtask k `(action args)` needs them: written over the
    method's terms, the action's other variables renamed apart; None if the terms cannot match."""
    return rename_apart(action.args, args, literals, f"@{k}")


def rename_apart(schema_terms: tuple, terms: tuple, literals, suffix: str) -> tuple | None:
    """`literals` over `schema_terms` written over `terms`, the other variables given `suffix`
    (equalities first where a constant meets a variable or a variable repeats); None where two
    constants differ."""
    sigma, equal = {}, []
    for t, v in zip(schema_terms, terms):
        if not is_variable(t):
            if is_variable(v):
                equal.append((v, t))
            elif t != v:
                return None
        elif t in sigma:
            equal.append((sigma[t], v))
        else:
            sigma[t] = v
    out = [Literal(EQUALITY, pair) for pair in equal]
    for lit in literals:
        out.append(Literal(lit.predicate, tuple(sigma.get(x, f"{x}{suffix}") if is_variable(x) else x
                                                for x in lit.args), lit.negated))
    return tuple(out)
