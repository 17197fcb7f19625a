"""The incremental algorithm: sample everything up to a complexity level, plan, raise the level.

At level L every instance over real objects is called until its complexity (its level plus
the calls made) passes L, the new values making new instances as it goes; then the planner
searches over the real facts alone. Complete, and slow: it samples what no plan needs.
Fluent streams cannot be sampled ahead of a state, so they stay optimistic in the plan and
are called afterwards, in the states the plan reaches (as the focused algorithm does).
"""
from __future__ import annotations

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
    bound_to: dict[int, tuple] = {}              # instance id -> the outputs bound to it here
    for entry in skeleton.entries:
        if entry.certifier.stream is None:
            continue
        inst = run.instance_for(entry, mapping, skeleton.steps)
        if inst is None:
            made = None
        else:
            made = bound_to[id(inst)] if id(inst) in bound_to else _call(run, inst)
        if made is None:
            run.record(skeleton, f"failed: {entry.label} certified nothing")
            return None
        bound_to[id(inst)] = made
        mapping = run.bind(entry, mapping, made)
    real, trace = run.verify(skeleton.steps, mapping)
    if trace is not None and trace.valid:
        run.record(skeleton, "solved")
        return run.solution(real)
    run.record(skeleton, "the plan " + (trace.failure if trace else "kept a placeholder"))
    return None


def _call(run: Run, inst):
    """The outputs of a call of the instance (the last ones made when it makes no new ones), or None."""
    made = run.ev.call(inst)
    if made:
        return made[0]
    return inst.outputs[-1] if inst.outputs else None
