"""Verifying an HTN plan in the IPC 2020 format against its HDDL domain and problem.

What the IPC verifier checks, on the lifted model (nothing of tamp's grounding or planners):

* the primitive steps are executable in order and reach the goal (the classical validator,
  `tampcli.validate.check.execute`, runs them);
* the decomposition is a tree: every id it names has a line, no task is the subtask of two
  methods, every step and every decomposition hangs below `root`;
* the root tasks are the problem's initial network (names, arguments, ordering);
* each decomposition uses a method of the domain whose task is the line's task, whose subtasks
  are the line's subtasks (matched up to order, binding the method's parameters to objects of
  the right types), whose ordering the steps below respect, and whose precondition (with its
  :constraints) holds somewhere between the steps that must come before the task and its first
  step, which is where a method precondition action may stand.

Every failure names the line of the plan and, for decompositions, the method.
"""
from __future__ import annotations

import difflib
import functools
import itertools
from dataclasses import dataclass

from ..lang.hddl_model import HtnDomain, HtnProblem, Method, TaskNetwork
from ..lang.model import TRUE, And, is_variable
from ..htn.decomposition import fold_up
from ..plan import Plan, PlanStep
from .check import execute
from .report import KINDS, Failure

HTN_KINDS = {
    **KINDS,
    "structure": "the decomposition is not a tree below root",
    "orphan": "a step or a decomposition is not below root",
    "root": "the root tasks are not the problem's initial network",
    "unknown-method": "a decomposition names a method the domain does not have",
    "task-mismatch": "a method is applied to a task it does not decompose",
    "subtasks": "a decomposition's subtasks are not its method's",
    "ordering": "the steps do not respect the ordering of a method",
    "method-precondition": "a method's precondition does not hold where it is applied",
}
MAX_FREE_BINDINGS = 100_000   # bindings tried for method parameters that only the precondition mentions


@dataclass(frozen=True)
class HtnReport:
    name: str
    valid: bool
    steps: int
    decompositions: int
    failures: tuple[Failure, ...] = ()

    @property
    def headline(self) -> str:
        if self.valid:
            return (f"{self.name}: valid HTN plan: {self.steps} step{'s' * (self.steps != 1)}, "
                    f"{self.decompositions} decomposition{'s' * (self.decompositions != 1)}")
        first = self.failures[0]
        where = f"line {first.loc.line}: " if first.loc else ""
        return f"{self.name}: INVALID: {where}{HTN_KINDS.get(first.kind, first.kind)}"

    def render(self) -> str:
        return "\n".join([self.headline, *(f.render() for f in self.failures)])

    def to_json(self) -> dict:
        return {"name": self.name, "valid": self.valid, "steps": self.steps,
                "decompositions": self.decompositions, "failures": [f.to_json() for f in self.failures]}


@functools.lru_cache(maxsize=4096)
def ordering_closure(ordering: tuple[tuple[str, str], ...]) -> tuple[tuple[str, str], ...]:
    """Every (a, b) with a ordered before b, directly or through other subtasks."""
    after: dict[str, set[str]] = {}
    for a, b in ordering:
        after.setdefault(a, set()).add(b)
    closure = []
    for a in list(after):
        seen, todo = set(), list(after[a])
        while todo:
            b = todo.pop()
            if b not in seen:
                seen.add(b)
                todo.extend(after.get(b, ()))
        closure.extend((a, b) for b in sorted(seen))
    return tuple(closure)


def _unify(pattern, values, binding: dict) -> dict | None:
    """Extend `binding` so that the terms `pattern` (variables or constants) read as `values`."""
    if len(pattern) != len(values):
        return None
    out = dict(binding)
    for p, v in zip(pattern, values):
        if is_variable(p):
            if out.setdefault(p, v) != v:
                return None
        elif p != v:
            return None
    return out


def _text(name, args) -> str:
    return f"({' '.join((name, *args))})"


def _on_line(line: int) -> str:
    return f" (line {line})" if line else ""


class _Verifier:
    def __init__(self, domain: HtnDomain, problem: HtnProblem, plan, name: str, recorded: Plan | None = None,
                 claimed_cost=None):
        self.domain, self.problem, self.plan, self.name = domain, problem, plan, name
        self.recorded, self.claimed_cost = recorded, claimed_cost
        self.failures: list[Failure] = []
        self.methods = {m.name: m for m in domain.methods}
        self.tasks = {t.name for t in domain.tasks}
        self.steps = {s.id: s for s in plan.steps}
        self.position = {s.id: i for i, s in enumerate(plan.steps)}
        self.decs = plan.decompositions
        # a plan file's items have lines; a run's tree (from its decomposition channel) has none
        self.item = "line" if plan.root_line else "decomposition"

    def fail(self, kind: str, line: int | None, message: str, hint: str | None = None):
        loc = self.plan.loc(line) if line else None
        self.failures.append(Failure(kind, message, loc=loc, hint=hint))

    # ------------------------------------------------------------------ the tree
    def check_tree(self) -> dict[int, int]:
        """parent id of every listed id (-1 for root's), after reporting what is not a tree."""
        parent: dict[int, int] = {}
        where: dict[int, int] = {}

        def claim(child: int, owner: int, line: int):
            if child not in self.steps and child not in self.decs:
                self.fail("structure", line, f"id {child} is listed as a subtask but has no {self.item} of its own",
                          hint="a primitive task is listed as a step (id action args), a compound one "
                               "decomposed (id task args -> method ids)")
            elif child in parent:
                also = f" (also on line {where[child]})" if where[child] else ""
                self.fail("structure", line, f"id {child} is a subtask twice{also}")
            else:
                parent[child] = owner
                where[child] = line

        for c in self.plan.root:
            claim(c, -1, self.plan.root_line)
        for d in self.decs.values():
            for c in d.children:
                claim(c, d.id, d.line)
        # below root: walk down, so a cycle of decompositions is found as what root never reaches
        reached, todo = set(), [c for c in self.plan.root if c in parent]
        while todo:
            x = todo.pop()
            if x in reached:
                continue
            reached.add(x)
            if x in self.decs:
                todo.extend(c for c in self.decs[x].children if parent.get(c) == x)
        for s in self.plan.steps:
            if s.id not in reached:
                self.fail("orphan", s.line, f"step {s.id} {_text(s.name, s.args)} is not part of the decomposition: "
                                            "no method below root lists it")
        for d in self.decs.values():
            if d.id not in reached:
                self.fail("orphan", d.line, f"the decomposition of task {d.id} {_text(d.name, d.args)} is not below "
                                            "root")
        self.reached = reached
        return parent

    def spans(self) -> dict[int, tuple[int, int] | None]:
        """(first, last) plan position of the steps below each node; None for a node with none."""
        out: dict[int, tuple[int, int] | None] = {}

        def below(x):
            return self.decs[x].children if x in self.decs else ()

        def combine(parts):
            parts = [p for p in parts if p is not None]
            return (min(p[0] for p in parts), max(p[1] for p in parts)) if parts else None

        for x in self.position:
            out[x] = (self.position[x], self.position[x])
        for x in itertools.chain(self.steps, self.decs):
            fold_up(x, below, out, combine)     # a cycle (reported already) counts as no steps
        return out

    # ------------------------------------------------------------------ one network against its listed children
    def child_label(self, c: int):
        node = self.steps.get(c) or self.decs.get(c)
        return (node.name, node.args) if node else None

    def match(self, net: TaskNetwork, children, binding: dict):
        """Assign each subtask of `net` a distinct child (name equal, arguments unifying):
        (subtask id -> child id, binding) for the first assignment found, or None."""
        labels = [self.child_label(c) for c in children]
        subtasks = net.subtasks
        used = [False] * len(children)
        assignment: dict[str, int] = {}

        def search(i, b):
            if i == len(subtasks):
                return b
            s = subtasks[i]
            for j, label in enumerate(labels):
                if used[j] or label is None or label[0] != s.task:
                    continue
                b2 = _unify(s.args, label[1], b)
                if b2 is None:
                    continue
                used[j] = True
                assignment[s.id] = children[j]
                found = search(i + 1, b2)
                if found is not None:
                    return found
                used[j] = False
            return None

        if len(subtasks) != len(children):
            return None
        found = search(0, binding)
        return None if found is None else (dict(assignment), found)

    def check_ordering(self, net: TaskNetwork, assignment: dict[str, int], spans, line: int, owner: str):
        # the closure: a subtask with no steps below it still orders the ones before and after it
        for a, b in ordering_closure(net.ordering):
            sa, sb = spans.get(assignment.get(a)), spans.get(assignment.get(b))
            if sa is None or sb is None or sa[1] < sb[0]:
                continue
            late = self.plan.steps[sa[1]]
            early = self.plan.steps[sb[0]]
            self.fail("ordering", line,
                      f"{owner} orders {a} before {b}, but step {early.id} {_text(early.name, early.args)}"
                      f"{_on_line(early.line)}, below {b}, comes before step {late.id} "
                      f"{_text(late.name, late.args)}{_on_line(late.line)}, below {a}")

    # ------------------------------------------------------------------ decompositions
    def check_root(self, spans) -> dict[int, tuple]:
        """Root against the initial network; returns, per root id, its siblings' ordering context."""
        net = self.problem.htn or TaskNetwork()
        root = tuple(self.plan.root)
        if len(net.subtasks) != len(root):
            self.fail("root", self.plan.root_line, f"root lists {len(root)} task{'s' * (len(root) != 1)}, but the "
                                                   f"problem's initial network has {len(net.subtasks)}")
            return {}
        found = self.match(net, root, {})
        if found is None:
            want = " ".join(str(s) for s in net.subtasks)
            self.fail("root", self.plan.root_line, f"the root tasks are not the problem's initial network {want}")
            return {}
        assignment = found[0]
        self.check_ordering(net, assignment, spans, self.plan.root_line, "the initial network")
        return {child: (net, assignment, sub) for sub, child in assignment.items()}

    def top_down(self) -> list:
        """The decompositions below root, parents before children (the windows need the parents')."""
        out, todo, seen = [], list(self.plan.root), set()
        while todo:
            x = todo.pop(0)
            if x in self.decs and x not in seen:
                seen.add(x)
                out.append(self.decs[x])
                todo.extend(self.decs[x].children)
        return out

    def check_decompositions(self, spans, context: dict[int, tuple], states, sim):
        parents = {}
        for d in self.top_down():
            method = self.methods.get(d.method)
            if method is None:
                close = difflib.get_close_matches(d.method, list(self.methods), n=1)
                self.fail("unknown-method", d.line, f"task {d.id}: the domain has no method '{d.method}'",
                          hint=f"did you mean '{close[0]}'?" if close else None)
                continue
            owner = f"method '{method.name}'"
            if method.task != d.name:
                self.fail("task-mismatch", d.line, f"task {d.id} {_text(d.name, d.args)}: {owner} decomposes "
                                                   f"'{method.task}', not '{d.name}'")
                continue
            binding = _unify(method.task_args, d.args, {})
            if binding is None:
                self.fail("task-mismatch", d.line, f"task {d.id} {_text(d.name, d.args)}: {owner} decomposes "
                                                   f"{_text(method.task, method.task_args)}, which does not match")
                continue
            found = self.match(method.network, d.children, binding)
            if found is None:
                want = " ".join(str(s) for s in method.network.subtasks) or "no subtasks"
                got = " ".join(_text(*lab) for c in d.children if (lab := self.child_label(c))) or "none"
                n, k = len(method.network.subtasks), len(d.children)
                count = f" ({n} subtask{'s' * (n != 1)}, the {self.item} lists {k})" if n != k else ""
                self.fail("subtasks", d.line, f"task {d.id}: the subtasks are not those of {owner}{count}: "
                                              f"it has {want}, the {self.item} lists {got}")
                continue
            assignment, binding = found
            self.check_types(method, binding, d, owner)
            self.check_ordering(method.network, assignment, spans, d.line, owner)
            for sub, child in assignment.items():
                context[child] = (method.network, assignment, sub)
                parents[child] = d.id
            self.check_precondition(method, binding, d, spans, context, parents, states, sim)

    def check_types(self, method: Method, binding: dict, d, owner: str):
        world = self.sim.world
        for p in method.params:
            value = binding.get(p.name)
            if value is not None and not world.has_type(value, p.types):
                self.fail("type", d.line, f"task {d.id}: {owner} binds {p.name} to '{value}', which is not a "
                                          f"{' or '.join(p.types)}")

    def window(self, node: int, spans, context, parents) -> tuple[int, int]:
        """The states (indices) where a method precondition for `node` may be checked."""
        lo, hi = 0, len(self.plan.steps)
        own = spans.get(node)
        if own is not None:
            hi = own[0]
        x = node
        while x in context:
            net, assignment, sub = context[x]
            for a, b in ordering_closure(net.ordering):
                if b == sub and (s := spans.get(assignment.get(a))) is not None:
                    lo = max(lo, s[1] + 1)
                if a == sub and own is None and (s := spans.get(assignment.get(b))) is not None:
                    hi = min(hi, s[0])
            x = parents.get(x, -1)
        return lo, hi

    def check_precondition(self, method: Method, binding, d, spans, context, parents, states, sim):
        parts = tuple(f for f in (method.precondition, method.network.constraints) if f != TRUE)
        if not parts:
            return
        formula = parts[0] if len(parts) == 1 else And(parts)
        lo, hi = self.window(d.id, spans, context, parents)
        hi = min(hi, len(states) - 1)   # a failed step ends the states known
        if lo > hi:
            return  # the ordering failure already says why
        free = [p for p in method.params if p.name not in binding]
        choices = [sim.world.objects(p.types) for p in free]
        for tried, values in enumerate(itertools.product(*choices), 1):
            b = {**binding, **{p.name: v for p, v in zip(free, values)}}
            for i in range(lo, hi + 1):
                if sim.holds(formula, states[i], b):
                    return
            if tried >= MAX_FREE_BINDINGS:
                break
        where = f"before step {self.plan.steps[hi].id}" if hi < len(self.plan.steps) else "at the end of the plan"
        span = "" if lo == hi else f" (nor anywhere from state {lo} to {hi})"
        self.fail("method-precondition", d.line, f"task {d.id} {_text(d.name, d.args)}: the precondition of method "
                                                 f"'{method.name}' does not hold {where}{span}")

    # ------------------------------------------------------------------ everything
    def run(self) -> HtnReport:
        steps = tuple(PlanStep(s.name, s.args) for s in self.plan.steps)
        locs = [self.plan.loc(s.line) if s.line else None for s in self.plan.steps]
        if self.recorded is None:
            execution = execute(self.domain, self.problem, Plan(steps), name=self.name, step_locs=locs)
        else:   # a run's /plan: the tree's steps, whose recorded costs are checked in the same execution
            execution = execute(self.domain, self.problem, self.recorded, claimed_cost=self.claimed_cost,
                                check_step_costs=True, name=self.name, step_locs=locs)
        self.sim = execution.simulator
        self.failures.extend(execution.report.failures)
        self.check_tree()
        spans = self.spans()
        context = self.check_root(spans)
        self.check_decompositions(spans, context, list(execution.states), execution.simulator)
        failures = sorted(self.failures, key=lambda f: (f.loc.line if f.loc else 1 << 30))
        return HtnReport(self.name, not failures, len(steps), len(self.decs), tuple(failures))


def verify_htn_plan(domain: HtnDomain, problem: HtnProblem, plan, name: str = "plan", recorded: Plan | None = None,
                    claimed_cost=None) -> HtnReport:
    """The verdict on a parsed IPC 2020 HTN plan (`tampcli.htn.ipc_format.read_plan`). `recorded`:
    the same steps with the costs a run recorded for them (and `claimed_cost`, its total), checked too."""
    return _Verifier(domain, problem, plan, name, recorded, claimed_cost).run()


def verify_htn_plan_file(domain: HtnDomain, problem: HtnProblem, path) -> HtnReport:
    from pathlib import Path

    from ..htn.ipc_format import read_plan

    text = Path(path).read_text(encoding="utf-8", errors="replace")
    return verify_htn_plan(domain, problem, read_plan(text, str(path)), str(path))



def verify_htn_run(run) -> tuple[HtnDomain, HtnReport]:
    """The domain and verdict of a run of an HDDL problem (`tamp plan D.hddl P.hddl -o run.mcap`): its
    attached domain and problem, its /plan steps and the tree on /htn/decomposition, checked as
    `verify_htn_plan` checks a plan file. A run that cannot be read as one raises RunFileError or
    SourceError."""
    from ..htn.ipc_format import parsed_plan
    from ..htn.load import check_htn
    from ..record import RunFileError
    from ..record.htn import DECOMPOSITION_TOPIC, decomposition_of
    from .runs import parsed_attachments

    domain, problem, names = parsed_attachments(run, "hddl", (HtnDomain, HtnProblem))
    check_htn(domain, problem, sources={names[r]: run.inputs[r].text for r in names})
    decomposition = decomposition_of(run)
    if decomposition is None:
        raise RunFileError(run.path, f"an HTN run (its domain is HDDL) without {DECOMPOSITION_TOPIC}: there is no "
                                     "decomposition to check the steps against")
    try:
        parsed = parsed_plan(decomposition, run.path)
    except ValueError as exc:
        raise RunFileError(run.path, f"corrupt: the decomposition on {DECOMPOSITION_TOPIC}: {exc}") from None
    # the run's /plan steps (what replay steps through) must be the tree's, at the costs recorded
    def lowered(name, args):
        return name.lower(), tuple(a.lower() for a in args)

    if [lowered(s.action, s.args) for s in run.plan.steps] != [lowered(s.name, s.args) for s in parsed.steps]:
        failure = Failure("structure", "the run's steps on /plan are not the primitive steps of its decomposition")
        return domain, HtnReport(run.path, False, len(parsed.steps), len(parsed.decompositions), (failure,))
    return domain, verify_htn_plan(domain, problem, parsed, run.path, run.plan, run.claimed_cost)
