"""The incremental algorithm: sample everything up to a complexity level, plan, raise the level.

At level L every instance over real objects is called until its complexity (its level plus
the calls made) passes L, the new values making new instances as it goes; then the planner
searches over the real facts alone. Complete, and slow: it samples what no plan needs.
Fluent streams cannot be sampled ahead of a state, so they stay optimistic in the plan and
are called afterwards, in the states the plan reaches (as the focused algorithm does).
"""
from __future__ import annotations

from dataclasses import replace

from .closure import real_instances
from .engine import Run
from .result import EXHAUSTED


def incremental(run: Run):
    run.limit = 0
    ev = run.ev
    while True:
        progress = True
        while progress:
            progress = False
            for inst in real_instances(ev):
                if not inst.exhausted and inst.complexity <= run.limit:
                    ev.call(inst)
                    progress = True
                    stop = run.stop_reason()
                    if stop:
                        return run.failure(stop)
        stop = run.stop_reason()
        if stop:
            return run.failure(stop)
        skeleton, _ = run.find_skeleton(float("inf"), lambda inst: False, lambda s: bool(s.fluents))
        if skeleton is not None:
            solution = _finish(run, skeleton)
            if solution is not None:
                return solution
        if all(inst.exhausted for inst in real_instances(ev)):
            if skeleton is None:
                return run.failure(EXHAUSTED)
        run.limit += 1


def _finish(run: Run, skeleton):
    """Call the fluent streams the plan needs, in its states; the solution if all succeed."""
    mapping = {}
    fluent = []
    for entry in skeleton.entries:
        if entry.certifier.stream is None:
            continue
        fluent.append(entry)
        made = _call(run, entry, mapping, skeleton.steps)
        if made is None:
            run.record(skeleton, f"failed: {entry.label} certified nothing")
            return None
        mapping = run.bind(entry, mapping, made)
    real, trace = run.verify(skeleton.steps, mapping)
    # A fluent stream's placeholder is sampled in the first state that needs it; a plan over
    # real objects often uses it again later, in another state (the same carry of the cup, with
    # the plate moved since): there it is sampled again, for that step alone.
    again: set[tuple[int, int]] = set()
    while real is not None and not trace.valid and trace.failed_step is not None:
        k = trace.failed_step
        entry = next((e for e in fluent if e.state != k and (id(e), k) not in again
                      and {o.name for o in e.certifier.outputs} & set(skeleton.steps[k][1])), None)
        if entry is None:
            break
        again.add((id(entry), k))
        made = _call(run, replace(entry, state=k), mapping, real)
        if made is None:
            run.record(skeleton, f"failed: {entry.certifier.label} in state {k} certified nothing")
            return None
        local = run.bind(entry, {}, made)
        name, args = skeleton.steps[k]
        real[k] = (name, tuple(local[a].name if a in local else r for a, r in zip(args, real[k][1])))
        real, trace = run.verify(real, {})
    if trace is not None and trace.valid:
        run.record(skeleton, "solved")
        return run.solution(real)
    run.record(skeleton, "the plan " + (trace.failure if trace else "kept a placeholder"))
    return None


def _call(run: Run, entry, mapping: dict, steps):
    """The outputs of the entry's instance in its state (the last ones made when it has no new
    ones), or None."""
    inst = run.instance_for(entry, mapping, steps)
    if inst is None:
        return None
    made = run.ev.call(inst)
    if made:
        return made[0]
    return inst.outputs[-1] if inst.outputs else None
