"""The IPC 2020 HTN plan format: writing a Decomposition, reading any planner's plan.

    ==>
    0 drive truck-0 city-loc-2 city-loc-1          primitive steps, in plan order: id name args
    1 pick-up truck-0 city-loc-1 package-0 capacity-0 capacity-1
    root 5 6                                       the tasks of the initial network
    5 deliver package-0 city-loc-0 -> m-deliver 7 1 8 9     id task args -> method subtask-ids
    <==

The reader is lenient where planners differ (text before `==>`, blank lines, `;` comments,
case) and exact about what the verifier needs; each item keeps its line so that the
verifier's messages can name it.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from ..lang.errors import Diagnostic, SourceError
from ..lang.model import Loc
from .decomposition import Decomposition, fold_up

INF = float("inf")

BEGIN, END = "==>", "<=="


def write_plan(d: Decomposition, spelling: dict[str, str] | None = None) -> str:
    """The plan text, names spelled as `spelling` (default: the decomposition's own) says, and the
    root's and each method's subtasks listed in the order they are executed, as the IPC 2020
    verifier matches them."""
    spelling = spelling if spelling is not None else d.spelling or {}

    def names(*words: str) -> list[str]:
        return [spelling.get(w, w) for w in words]

    order = _execution_order(d)
    lines = [BEGIN]
    lines.extend(" ".join((str(s.id), *names(s.action, *s.args))) for s in d.steps)
    lines.append(" ".join(("root", *map(str, order(d.root)))))
    for n in d.nodes:
        lines.append(" ".join((str(n.id), *names(n.task, *n.args), "->", *names(n.method),
                               *map(str, order(n.children)))))
    lines.append(END)
    return "\n".join(lines) + "\n"


def _execution_order(d: Decomposition):
    """A function putting sibling ids in the order their first steps are executed; a subtask with
    no step below it keeps its place after the sibling listed before it."""
    children = {n.id: n.children for n in d.nodes}
    first: dict[int, float] = {s.id: s.id for s in d.steps}

    def first_step(x: int) -> float:
        # a cycle (the verifier reports it) has no first step
        return fold_up(x, lambda y: children.get(y, ()), first, lambda below: min(below, default=INF), INF)

    def order(ids) -> tuple[int, ...]:
        keys, last = [], -1.0
        for i, x in enumerate(ids):
            key = first_step(x)
            if key == INF:
                key = last                    # an empty subtask stays behind its predecessor
            last = key
            keys.append((key, i))
        return tuple(ids[i] for _, i in sorted(keys))

    return order


@dataclass(frozen=True, slots=True)
class PlanLine:
    """One primitive step or one decomposition of a plan file, with where it stands."""
    id: int
    name: str
    args: tuple[str, ...]
    line: int
    method: str | None = None            # decompositions only
    children: tuple[int, ...] = ()


@dataclass
class ParsedPlan:
    """A plan file in the IPC 2020 format as read: its steps, decomposition lines and root."""
    file: str
    steps: list[PlanLine] = field(default_factory=list)            # in plan order
    decompositions: dict[int, PlanLine] = field(default_factory=dict)
    root: tuple[int, ...] = ()
    root_line: int = 0

    def loc(self, line: int, col: int = 1) -> Loc:
        return Loc(self.file, line, col)


def parsed_plan(d: Decomposition, file: str) -> ParsedPlan:
    """A Decomposition (a run's, say) as the verifier reads plans: the same items, without lines
    (line 0), in lower case as read_plan gives them. Raises ValueError naming an id used twice."""
    def low(words):
        return tuple(w.lower() for w in words)

    seen: set[int] = set()
    for i in [s.id for s in d.steps] + [n.id for n in d.nodes]:
        if i in seen:
            raise ValueError(f"id {i} is used twice")
        seen.add(i)
    return ParsedPlan(file, [PlanLine(s.id, s.action.lower(), low(s.args), 0) for s in d.steps],
                      {n.id: PlanLine(n.id, n.task.lower(), low(n.args), 0, n.method.lower(), n.children)
                       for n in d.nodes}, d.root)


def _ints(words, file, line, text, what) -> tuple[int, ...]:
    out = []
    for w in words:
        if not w.lstrip("-").isdigit():
            col = text.find(w) + 1
            raise SourceError(Diagnostic(Loc(file, line, col), f"'{w}' is not a task id ({what})",
                                         source_line=text, expected="whole numbers"))
        out.append(int(w))
    return tuple(out)


def read_plan(text: str, file: str = "<plan>") -> ParsedPlan:
    plan = ParsedPlan(file)
    lines = text.splitlines()
    try:
        start = next(i for i, t in enumerate(lines) if t.strip() == BEGIN)
    except StopIteration:
        raise SourceError(Diagnostic(Loc(file, 1, 1), f"no '{BEGIN}' line: this is not an IPC 2020 HTN plan",
                                     hint=f"an HTN plan starts with '{BEGIN}' and ends with '{END}'")) from None
    seen: dict[int, int] = {}
    ended = False
    for number in range(start + 2, len(lines) + 1):
        raw = lines[number - 1]
        body = raw.split(";", 1)[0].strip().lower()
        if not body:
            continue
        if body == END:
            ended = True
            break
        words = body.split()
        if words[0] == "root":
            if plan.root_line:
                raise SourceError(Diagnostic(Loc(file, number, 1), f"a second 'root' line (the first is line "
                                             f"{plan.root_line})", source_line=raw))
            plan.root = _ints(words[1:], file, number, raw, "in the root line")
            plan.root_line = number
            continue
        (node_id,) = _ints(words[:1], file, number, raw, "at the start of a line")
        if node_id in seen:
            raise SourceError(Diagnostic(Loc(file, number, 1), f"id {node_id} is used twice (first on line "
                                         f"{seen[node_id]})", source_line=raw))
        seen[node_id] = number
        if "->" in words:
            arrow = words.index("->")
            if arrow < 2 or arrow == len(words) - 1:
                raise SourceError(Diagnostic(Loc(file, number, 1), "a decomposition line needs a task before '->' "
                                             "and a method after it", source_line=raw,
                                             expected="id task args -> method subtask-ids"))
            children = _ints(words[arrow + 2:], file, number, raw, "a subtask of the method")
            plan.decompositions[node_id] = PlanLine(node_id, words[1], tuple(words[2:arrow]), number,
                                                    words[arrow + 1], children)
        else:
            if len(words) < 2:
                raise SourceError(Diagnostic(Loc(file, number, 1), "a step line needs an action name",
                                             source_line=raw, expected="id action args"))
            plan.steps.append(PlanLine(node_id, words[1], tuple(words[2:]), number))
    if not ended:
        raise SourceError(Diagnostic(Loc(file, len(lines), 1), f"the plan does not end with '{END}'"))
    if not plan.root_line:
        raise SourceError(Diagnostic(Loc(file, start + 1, 1), "the plan has no 'root' line",
                                     hint="list the ids of the initial network's tasks: root 3 4"))
    return plan
