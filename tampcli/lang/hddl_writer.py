"""The HDDL model -> canonical HDDL text: writer.py's PDDL form plus tasks, methods and task networks.

The form, beyond writer.py's:

* a domain's compound tasks after its functions, one `(:task t :parameters (...))` per line,
  then its methods, then its actions;
* a method's items in the order :parameters, :task, :precondition (left out when there is
  none), then its network: :subtasks or :ordered-subtasks, :ordering, :constraints;
* a network list with one element is written bare, with several as `(and ...)`, on one line
  when it fits, otherwise one subtask (pair, constraint) per line; an unnamed subtask stays
  unnamed, an ordering pair is always `(< before after)`;
* :ordered-subtasks carries the chain through its subtasks, so :ordering holds only the
  pairs beyond it;
* a parameter list too long for its line filled into lines 2 columns deeper; atoms
  (subtasks, a method's task) are never broken;
* a problem's (:htn ...) after its objects (its :parameters left out when it has none); a
  goal only when the problem has one.
"""
from __future__ import annotations

from .hddl_model import HtnDomain, HtnProblem, Method, Subtask, TaskDef, TaskNetwork
from .model import TRUE
from .writer import (
    OBJECT, WIDTH, _after, _atom, _document, _Node, _render, _typed_words, write_domain, write_problem, write_typed,
)

__all__ = ["write_hddl", "write_htn_domain", "write_htn_problem"]


def _parameters(prefix: str, params, trail: int = 0) -> str:
    """`prefix(?x - t ...)` on one line when it fits, otherwise filled into lines 2 columns deeper
    than the prefix's keyword (a `- type` stays with the name before it)."""
    words = _typed_words(((p.name, p.types) for p in params), OBJECT)
    one = f"{prefix}({' '.join(words)})"
    if len(one) + trail <= WIDTH or len(words) < 2:
        return one
    pad = " " * (len(prefix) - len(prefix.lstrip()) + 2)
    lines, line = [], f"{prefix}({words[0]}"
    for w in words[1:]:
        if len(line) + 1 + len(w) + 1 + trail > WIDTH:
            lines.append(line)
            line = pad + w
        else:
            line += " " + w
    return "\n".join([*lines, line + ")"])


def _subtask(s: Subtask) -> str:
    task = _atom(s.task, s.args)
    return f"({s.id} {task})" if s.named else task


def _list_after(prefix: str, docs: list, indent: int, trail: int) -> str:
    """`prefix` then a network list: `()`, its one element, or `(and ...)` broken when too long."""
    if not docs:
        return prefix + "()"
    doc = docs[0] if len(docs) == 1 else _Node("and", docs)
    return prefix + _render(None, len(prefix), indent, trail, WIDTH, doc)


def _network_items(network: TaskNetwork) -> list[tuple[str, list]]:
    """(keyword, element documents) of each section a network needs."""
    items = []
    n = len(network.subtasks)
    extra = network.ordering
    if network.ordered:
        extra = network.ordering[max(n - 1, 0):]   # the chain the keyword stands for comes first
    if n or network.ordered:
        keyword = ":ordered-subtasks" if network.ordered else ":subtasks"
        items.append((keyword, [_subtask(s) for s in network.subtasks]))
    if extra:
        items.append((":ordering", [f"(< {a} {b})" for a, b in extra]))
    literals = [_document(f) for f in network.constraints.parts] if network.constraints != TRUE else []
    literals.extend(f"(sortof {c.variable} - {c.type})" for c in network.type_constraints)
    if literals:
        items.append((":constraints", literals))
    return items


def _items_block(head: str, fixed: list[str], network: TaskNetwork, precondition=TRUE) -> str:
    """`head` on its line, then `fixed` lines, the precondition and the network's sections at
    4 columns, closed by ')'."""
    lines = [head, *fixed]
    sections = _network_items(network)
    if precondition != TRUE:
        lines.append(_after("    :precondition ", precondition, 4, 0 if sections else 1))
    for keyword, docs in sections:
        lines.append(_list_after(f"    {keyword} ", docs, 4, 1))
    if len(lines) == 1:
        return head + ")"
    return "\n".join(lines) + ")"


def _task(t: TaskDef) -> str:
    one = f"  (:task {t.name} :parameters ({write_typed(t.params)}))"
    if len(one) <= WIDTH:
        return one
    return f"  (:task {t.name}\n" + _parameters("    :parameters ", t.params, 2) + ")"


def _method(m: Method) -> str:
    fixed = [_parameters("    :parameters ", m.params), f"    :task {_atom(m.task, m.task_args)}"]
    return _items_block(f"  (:method {m.name}", fixed, m.network, m.precondition)


def write_htn_domain(domain: HtnDomain) -> str:
    hierarchy = [_task(t) for t in domain.tasks]
    for m in domain.methods:
        hierarchy.append("")
        hierarchy.append(_method(m))
    return write_domain(domain, hierarchy)


def write_htn_problem(problem: HtnProblem) -> str:
    if problem.htn is None:
        return write_problem(problem)
    fixed = [_parameters("    :parameters ", problem.htn_params)] if problem.htn_params else []
    return write_problem(problem, _items_block("  (:htn", fixed, problem.htn))


def write_hddl(model: HtnDomain | HtnProblem) -> str:
    if isinstance(model, HtnDomain):
        return write_htn_domain(model)
    return write_htn_problem(model)
