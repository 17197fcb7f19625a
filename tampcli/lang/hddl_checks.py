"""Semantic checks of HDDL: the PDDL checks, then the hierarchy.

HTN errors: a task declared twice or named like an action, a method for an undefined task
or for an action, a method whose task arguments are not its parameters (or constants), a
subtask naming neither a task nor an action, wrong arity or types, a subtask id declared
twice or used in :ordering without being declared, and a cyclic ordering (with the cycle
spelt out). The messages and locations follow `checks.py`, whose checker does the work on
formulas, arguments and types.
"""
from __future__ import annotations

from dataclasses import replace

from .checks import (
    HTN_REQUIREMENTS,
    _Checker,
    _did_you_mean,
    _Scope,
    check_domain,
    check_problem,
    expand_requirements,
)
from .errors import Reporter
from .hddl_model import HtnDomain, HtnProblem, Method, TaskNetwork
from .model import TypedName


# the PDDL checks would take HDDL's requirements for unknown ones
def _without_htn_requirements(x):
    return replace(x, requirements=tuple(r for r in x.requirements if r not in HTN_REQUIREMENTS))


class _HtnChecker:
    def __init__(self, domain: HtnDomain, reporter: Reporter, problem: HtnProblem | None = None):
        self.domain = domain
        requirements = domain.requirements + (problem.requirements if problem else ())
        self.checker = _Checker(domain, reporter, problem=problem, requirements=expand_requirements(requirements))
        if problem is not None:
            for obj in problem.objects:
                self.checker.names.setdefault(obj.name, obj.types)
        self.tasks = {}
        for t in domain.tasks:
            self.tasks.setdefault(t.name, t)
        self.actions = {a.name: a for a in domain.actions}

    def error(self, loc, message, context=(), hint=None):
        self.checker.error(loc, message, context, hint)

    # ------------------------------------------------------------ declarations
    def check_tasks(self):
        ctx0 = (f"in domain '{self.domain.name}'",)
        first = {}
        for t in self.domain.tasks:
            ctx = ctx0 + (f"in task '{t.name}'",)
            if t.name in first:
                prev = first[t.name].loc
                self.error(self.checker.locate.element(t.loc, 1), f"task '{t.name}' is declared twice"
                                     + (f" (first at line {prev.line})" if prev else ""), ctx)
            first.setdefault(t.name, t)
            if t.name in self.actions:
                self.error(self.checker.locate.element(t.loc, 1), f"'{t.name}' is declared both as a compound task and as an action", ctx,
                           hint="a task is primitive (an action) or compound (decomposed by methods), not both")
            self._params(t.params, ctx)

    def _params(self, params: tuple[TypedName, ...], ctx):
        seen = {}
        for p in params:
            self.checker.check_type_names(p, ctx + ("in :parameters",))
            if p.name in seen:
                self.error(p.loc, f"parameter '{p.name}' is declared twice", ctx + ("in :parameters",))
            seen[p.name] = p

    def check_methods(self):
        first = {}
        for m in self.domain.methods:
            if self.checker.full:
                return
            ctx = (f"in method '{m.name}'",)
            if m.name in first:
                prev = first[m.name].loc
                self.error(self.checker.locate.element(m.loc, 1), f"method '{m.name}' is defined twice"
                           + (f" (first at line {prev.line})" if prev else ""), ctx,
                           hint="plans name the method of each decomposition, so method names must be unique")
            first.setdefault(m.name, m)
            self.check_method(m, ctx)

    def check_method(self, m: Method, ctx):
        self._params(m.params, ctx)
        binder = "it is not a parameter of the method"
        scope = _Scope({p.name: p.types for p in m.params}, ctx, binder)
        task = self.tasks.get(m.task)
        task_ctx = ctx + ("in :task",)
        if task is None:
            name_loc = self.checker.locate.element(m.task_loc, 0)   # (looked for in the text only for an error)
            if m.task in self.actions:
                self.error(name_loc, f"method '{m.name}' decomposes '{m.task}', which is an action, not a "
                                     "compound task", task_ctx, hint=f"declare (:task {m.task} ...) and rename the action")
            else:
                self.error(name_loc, f"undefined task '{m.task}'", task_ctx,
                           hint=_did_you_mean(m.task, self.tasks) or "declare it with (:task ...)")
        else:
            params = {p.name for p in m.params}
            for i, arg in enumerate(m.task_args):
                if arg.startswith("?") and arg not in params:
                    self.error(self.checker.locate.element(m.task_loc, i + 1),
                               f"argument '{arg}' of the method's task is not a parameter of method '{m.name}'",
                               task_ctx, hint=f"add {arg} to the method's :parameters")
            self.checker.check_arguments("task", task.name, m.task_args, task.params, m.task_loc,
                                         scope.within("in :task"))
        self.checker.check_formula(m.precondition, scope.within("in :precondition"))
        self.check_network(m.network, scope)

    # ------------------------------------------------------------ networks
    def check_network(self, net: TaskNetwork, scope: _Scope):
        ids = {}
        sub_scope = scope.within("in :subtasks")
        for s in net.subtasks:
            if s.id in ids and s.named:
                self.error(s.loc, f"subtask id '{s.id}' is declared twice", sub_scope.context)
            ids.setdefault(s.id, s)
            self.check_subtask(s, sub_scope)
        order_ctx = scope.context + ("in :ordering",)
        locs = net.ordering_locs or (None,) * len(net.ordering)
        for (a, b), loc in zip(net.ordering, locs):
            for k, x in enumerate((a, b)):
                if x not in ids:
                    self.error(self.checker.locate.element(loc, k + 1) if loc else loc,
                               f"subtask id '{x}' is used in :ordering but not declared", order_ctx,
                               hint=_did_you_mean(x, [i for i in ids if not i.startswith("@")])
                               or "declare it in :subtasks as (id (task args))")
        cycle = _cycle(net)
        if cycle:
            loc = next((loc for (a, _), loc in zip(net.ordering, locs) if a == cycle[0]), None)
            self.error(loc, f"the ordering is cyclic: {' < '.join(cycle + [cycle[0]])}", order_ctx,
                       hint="no sequence of the subtasks satisfies it")
        self.checker.check_formula(net.constraints, scope.within("in :constraints"))
        for tc in net.type_constraints:
            if tc.variable not in scope.variables:
                self.error(tc.loc, f"unbound variable '{tc.variable}': {scope.binder}",
                           scope.context + ("in :constraints",))
            self.checker.check_type_names(TypedName(tc.variable, (tc.type,), tc.loc),
                                          scope.context + ("in :constraints",))

    def check_subtask(self, s, scope: _Scope):
        target = self.tasks.get(s.task) or self.actions.get(s.task)
        if target is None:
            self.error(self.checker.locate.element(s.loc, 0),
                       f"undefined task '{s.task}': neither a compound task nor an action", scope.context,
                       hint=_did_you_mean(s.task, [*self.tasks, *self.actions]))
            return
        kind = "task" if s.task in self.tasks else "action"
        self.checker.check_arguments(kind, s.task, s.args, target.params, s.loc, scope)

    def check_problem(self, problem: HtnProblem):
        ctx = (f"in problem '{problem.name}'", "in :htn")
        if problem.htn is None:
            if not problem.has_goal:
                self.checker.warn(problem.loc, "the problem has neither an (:htn ...) task network nor a goal",
                                  ctx[:1], hint="the empty plan solves it", strict_error=False)
            return
        self._params(problem.htn_params, ctx)
        binder = "it is not a parameter of the (:htn ...) network"
        scope = _Scope({p.name: p.types for p in problem.htn_params}, ctx, binder)
        self.check_network(problem.htn, scope)


def _cycle(net: TaskNetwork) -> list[str] | None:
    """One cycle of the ordering relation, as a list of ids, or None."""
    succ: dict[str, list[str]] = {}
    for a, b in net.ordering:
        succ.setdefault(a, []).append(b)
    state: dict[str, int] = {}   # 1 = on the path, 2 = done

    for start in succ:
        if state.get(start):
            continue
        path, stack = [], [(start, iter(succ.get(start, ())))]
        state[start] = 1
        path.append(start)
        while stack:
            node, children = stack[-1]
            child = next(children, None)
            if child is None:
                stack.pop()
                path.pop()
                state[node] = 2
            elif state.get(child) == 1:
                return path[path.index(child):]
            elif not state.get(child):
                state[child] = 1
                path.append(child)
                stack.append((child, iter(succ.get(child, ()))))
    return None


# --------------------------------------------------------------------------- entry points


def check_htn_domain(domain: HtnDomain, reporter: Reporter) -> None:
    """Report every problem found in an HDDL domain: the PDDL parts, then tasks and methods."""
    check_domain(_without_htn_requirements(domain), reporter)
    checker = _HtnChecker(domain, reporter)
    checker.check_tasks()
    checker.check_methods()


def check_htn_problem(domain: HtnDomain, problem: HtnProblem, reporter: Reporter) -> None:
    """Report every problem found in an HDDL problem, read against its (checked) domain."""
    check_problem(_without_htn_requirements(domain), _without_htn_requirements(problem), reporter)
    _HtnChecker(domain, reporter, problem).check_problem(problem)
