"""The lark transformer for HDDL: the PDDL builder plus tasks, methods and task networks.

The grammar lets the items of a method and of `(:htn ...)` come in any order; this builder
says, at the offending keyword's expression, when one is missing or given twice.
"""
from __future__ import annotations

from dataclasses import fields

from .build import ModelBuilder, _alias_imported_rules, _Section
from .errors import Diagnostic, SourceError
from .hddl_model import HtnDomain, HtnProblem, Method, Subtask, TaskDef, TaskNetwork, TypeConstraint
from .model import TRUE, And, Domain, Not, Problem

_DOMAIN_FIELDS = [f.name for f in fields(Domain)]
_PROBLEM_FIELDS = [f.name for f in fields(Problem)]


class _Item(tuple):
    """(kind, loc, payload) for one item of a method or a task network."""


def _is_empty(item) -> bool:
    return isinstance(item, tuple) and not isinstance(item, _Item) and len(item) == 2 and item[0] == "empty"


class HddlBuilder(ModelBuilder):
    # ------------------------------------------------------------ tasks
    def task_def(self, c):
        params = c[2][1] if len(c) > 3 else ()
        return TaskDef(str(c[1]), params, self._loc(c[0]))

    def method_task(self, c):
        return _Item(("task", self._loc(c[0]), (str(c[1]), tuple([str(t) for t in c[2:-1]]))))

    # ------------------------------------------------------------ networks
    def subtask(self, c):
        return Subtask("", str(c[1]), tuple([str(t) for t in c[2:-1]]), False, self._loc(c[0]))

    def named_subtask(self, c):
        return Subtask(str(c[1]), str(c[3]), tuple([str(t) for t in c[4:-2]]), True, self._loc(c[2]))

    def subtask_and(self, c):
        return list(c[1:-1])

    def _listed(self, item) -> list:
        if _is_empty(item):
            return []
        return item if isinstance(item, list) else [item]

    def subtasks(self, c):
        return _Item(("subtasks", self._first_loc(c[0]), self._listed(c[0])))

    def ordered_subtasks(self, c):
        return _Item(("ordered-subtasks", self._first_loc(c[0]), self._listed(c[0])))

    def order_pair(self, c):
        op, a, b, loc = str(c[1]), str(c[2]), str(c[3]), self._loc(c[0])
        if op == ">":   # some generators write the pair the other way round
            a, b = b, a
        elif op != "<":
            self._error(c[1], f"'{op}' is not an ordering relation", hint="write (< id1 id2): id1 comes before id2")
        return (a, b, loc)

    def ordering_and(self, c):
        return list(c[1:-1])

    def ordering(self, c):
        return _Item(("ordering", self._first_loc(c[0]), self._listed(c[0])))

    def constraint_not(self, c):
        return Not(c[1], self._loc(c[0]))

    def constraint_equal(self, c):
        return self.gd_equal(c)

    def constraint_sortof(self, c):
        return TypeConstraint(str(c[1]), str(c[2]), self._loc(c[0]))

    def constraint_and(self, c):
        return list(c[1:-1])

    def constraints(self, c):
        return _Item(("constraints", self._first_loc(c[0]), self._listed(c[0])))

    @staticmethod
    def _first_loc(item):
        if _is_empty(item):
            return item[1]
        first = item[0] if isinstance(item, list) and item else item
        if isinstance(first, tuple) and len(first) == 3 and not hasattr(first, "loc"):
            return first[2]
        return getattr(first, "loc", None)

    def _network(self, items: list[_Item], owner: str) -> TaskNetwork:
        """The task network from its items, reporting a section given twice."""
        seen: dict[str, object] = {}
        for kind, loc, _ in items:
            group = "subtasks" if kind in ("subtasks", "ordered-subtasks") else kind
            if group in seen:
                raise SourceError(Diagnostic(loc, f"{owner} has two {':' + group} sections",
                                             hint="list every subtask (or ordering pair) in one section"))
            seen[group] = kind
        by_kind = {kind: payload for kind, _, payload in items}
        ordered = "ordered-subtasks" in by_kind
        raw = by_kind.get("ordered-subtasks", by_kind.get("subtasks", []))
        subtasks = []
        for i, s in enumerate(raw):
            subtasks.append(s if s.named else Subtask(f"@{i}", s.task, s.args, False, s.loc))
        ordering = [(a, b) for a, b, _ in by_kind.get("ordering", [])]
        ordering_locs = [loc for _, _, loc in by_kind.get("ordering", [])]
        if ordered:
            chain = [(subtasks[i].id, subtasks[i + 1].id) for i in range(len(subtasks) - 1)]
            ordering = chain + ordering
            ordering_locs = [s.loc for s in subtasks[1:]] + ordering_locs
        literals, sorts = [], []
        for item in by_kind.get("constraints", []):
            (sorts if isinstance(item, TypeConstraint) else literals).append(item)
        constraints = TRUE if not literals else And(tuple(literals), getattr(literals[0], "loc", None))
        return TaskNetwork(tuple(subtasks), tuple(ordering), constraints, tuple(sorts), ordered,
                           tuple(ordering_locs))

    # ------------------------------------------------------------ methods
    def method(self, c):
        name, loc = str(c[1]), self._loc(c[0])
        where = f"method '{name}'"
        single: dict[str, object] = {}
        network_items = []
        for item in c[2:-1]:
            kind, payload = (item[0], item[2]) if isinstance(item, _Item) else item
            item_loc = item[1] if isinstance(item, _Item) else loc
            if kind in ("subtasks", "ordered-subtasks", "ordering", "constraints"):
                network_items.append(item)
                continue
            if kind in single:
                keyword = {"params": ":parameters", "pre": ":precondition", "task": ":task"}[kind]
                raise SourceError(Diagnostic(item_loc, f"{where} has two {keyword} sections"))
            single[kind] = (payload, item_loc)
        if "task" not in single:
            raise SourceError(Diagnostic(loc, f"{where} has no :task", expected=":task (task-name args...)",
                                         hint="a method says which compound task it decomposes"))
        (task, task_args), task_loc = single["task"]
        return Method(name, single.get("params", ((), None))[0], task, task_args,
                      single.get("pre", (TRUE, None))[0], self._network(network_items, where), loc, task_loc)

    # ------------------------------------------------------------ domain and problem
    def domain(self, c):
        tasks = [x for x in c if isinstance(x, TaskDef)]
        methods = [x for x in c if isinstance(x, Method)]
        base = super().domain([x for x in c if not isinstance(x, (TaskDef, Method))])
        values = {f: getattr(base, f) for f in _DOMAIN_FIELDS}
        return HtnDomain(**values, tasks=tuple(tasks), methods=tuple(methods))

    def htn(self, c):
        params, items = (), []
        for item in c[1:-1]:
            if isinstance(item, _Item):
                items.append(item)
            else:
                params = item[1]
        return _Section((":htn", self._loc(c[0]), (params, self._network(items, "the problem's :htn"))))

    def problem(self, c):
        htn_sections = [x for x in c[5:-1] if x[0] == ":htn"]
        if len(htn_sections) > 1:
            raise SourceError(Diagnostic(htn_sections[1][1], "the problem has two (:htn ...) sections"))
        base = super().problem([x for x in c if not (isinstance(x, _Section) and x[0] == ":htn")])
        values = {f: getattr(base, f) for f in _PROBLEM_FIELDS}
        if not htn_sections:
            return HtnProblem(**values)
        _, loc, (params, network) = htn_sections[0]
        return HtnProblem(**values, htn=network, htn_params=params, htn_loc=loc)


_alias_imported_rules(HddlBuilder)
