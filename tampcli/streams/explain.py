"""Why a stream run found no plan, in sentences a user can act on.

PDDLStream's users get "No relaxed solution"; here a failed run says which streams never
produced a value (and for what inputs), which streams never had inputs at all (their
:domain never held), which certified facts the domain needs but never got for real
values, whether even optimistic planning fails (then the symbolic part is at fault: which
goal facts are unreachable whatever the streams do), and how the run ended.
"""
from __future__ import annotations

from .facts import fact_text
from .result import OUT_OF_TIME, SAMPLE_LIMIT, STALLED

MAX_LISTED = 3


def explain(run, status: str, unsolvable_optimistically: bool) -> list[str]:
    ev, task = run.ev, run.task
    out = []
    if status == OUT_OF_TIME:
        limit = "" if run.options.time_limit is None else f" ({run.options.time_limit:g} s)"    # None: the caller's
        out.append(f"the time limit{limit} ended the run after {ev.samples} samples "
                   f"and {run.skeleton_count} skeletons")
    elif status == STALLED:
        out.append(f"the planner proposed {run.stalls} skeletons in a row that no stream call could advance "
                   "(their stream plans could not be evaluated); this is worth a bug report")
    elif status == SAMPLE_LIMIT:
        out.append(f"the sample limit ({run.options.max_samples}) ended the run after {run.skeleton_count} "
                   "skeletons")
    if unsolvable_optimistically:
        out.append("no plan exists even if every stream instance not used up yet succeeded: the domain, "
                   "the initial facts and what the streams can still certify do not reach the goal")
        out.extend(_unreachable_goals(run))
    by_stream: dict[str, list] = {}
    for inst in ev.instances.values():
        by_stream.setdefault(inst.stream.name, []).append(inst)
    for s in task.streams.streams:
        instances = by_stream.get(s.name, [])
        stats = ev.stats[s.name]
        if not instances:
            if s.fluents:
                out.append(f"stream '{s.name}' was never called: no skeleton got as far as needing it")
            else:
                domain = " ".join(f"({a.predicate} {' '.join(a.args)})" for a in s.domain) or "()"
                out.append(f"stream '{s.name}' was never called: its :domain {domain} never held for real values")
        elif not stats.calls:
            out.append(f"stream '{s.name}' was never called: no skeleton got as far as needing it")
        elif stats.calls and not stats.successes:
            failed = [i for i in instances if i.calls]
            listed = ", ".join(i.label() for i in failed[:MAX_LISTED])
            more = f" and {len(failed) - MAX_LISTED} more" if len(failed) > MAX_LISTED else ""
            what = "passed" if s.is_test else "produced a value"
            calls = f"{stats.calls} call" + ("" if stats.calls == 1 else "s")
            out.append(f"stream '{s.name}' never {what} in {calls} ({listed}{more})")
        elif not s.is_test:
            out.extend(_inputs_never_served(s.name, instances))
    out.extend(_facts_never_certified(run))
    if not out:
        out.append("every stream produced values, but no combination of them made a plan")
    return out


def _inputs_never_served(name: str, instances) -> list[str]:
    """A stream that made values for some inputs and never for others (an object whose every IK
    solution collides, say): the inputs it failed on most, in one sentence."""
    failed = sorted((i for i in instances if i.calls and not i.outputs), key=lambda i: (-i.calls, i.label()))
    if not failed:
        return []
    served = sum(1 for i in instances if i.outputs)
    listed = ", ".join(f"{i.label()} {i.calls} call{'' if i.calls == 1 else 's'}" for i in failed[:MAX_LISTED])
    more = f" and {len(failed) - MAX_LISTED} more" if len(failed) > MAX_LISTED else ""
    return [f"stream '{name}' produced values for {served} of the {served + len(failed)} inputs it was "
            f"called on, never for {listed}{more}"]


def _facts_never_certified(run) -> list[str]:
    """Certified predicates the domain reads that no real values ever got, in one sentence."""
    task, ev = run.task, run.ev
    read = _read_predicates(task.domain)
    missing = []
    for s in task.streams.streams:
        for a in s.certified:
            if a.predicate in read and not s.fluents and not ev.facts.of(a.predicate):
                missing.append(f"({a.predicate} ...)")
    missing = list(dict.fromkeys(missing))
    if not missing:
        return []
    return [f"certified facts the domain needs that no real values ever got: {', '.join(missing)}"]


def _read_predicates(domain) -> set[str]:
    from .evaluate import literal_predicates, nnf

    out = set()
    for a in domain.actions:
        out.update(p for p, _ in literal_predicates(nnf(a.precondition)))
    for ax in domain.axioms:
        out.update(p for p, _ in literal_predicates(nnf(ax.body)))
    return out


def _unreachable_goals(run) -> list[str]:
    """Top-level goal atoms that the relaxed optimistic task cannot reach, one grounding each."""
    from dataclasses import replace

    from ..ground import ground
    from ..lang.model import And, Atom
    from .symbolic import build_problem

    closure = run.last_closure
    if closure is None:
        return []
    goal = run.task.problem.goal
    atoms = [p for p in (goal.parts if isinstance(goal, And) else (goal,)) if isinstance(p, Atom)]
    problem = build_problem(run.ev, closure)
    out = []
    for atom in atoms:
        task = ground(run.task.domain, replace(problem, goal=atom))
        if any(task.facts[g][0] == "@false" for g in task.goal):
            out.append(f"the goal fact {fact_text((atom.predicate, *atom.args))} is unreachable even relaxed "
                       "(ignoring deletes), with every stream assumed to succeed")
    return out
