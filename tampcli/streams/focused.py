"""The focused algorithm: plan with placeholders, then sample exactly what the plan needs.

Each iteration plans over the real facts plus the optimistic closure of the instances still
enabled, then calls the skeleton's stream plan in order, one sample per instance, up to the
first call that certifies nothing. When the skeleton came from a large task (more than
LARGE_TASK ground actions: many objects), the entries that do not depend on the failed one
are still called: their values are what the next plan can use, and a sample costs far less
than planning again in such a task (on small ones the samples would mostly go unused). Every
instance called is disabled (it makes no placeholders), so the next plan either uses the real
values just made or turns to other instances: that is the "block and retry". When planning
fails with instances disabled, those behind the last skeleton's failed calls come back first
(each failed call's instance and, recursively, the instances whose calls made its inputs): new
values for what failed, and for nothing else. Only when that fails too does everything come
back; then every instance called so far has a placeholder again, the optimistic closure is
whole, and each later skeleton is planned (and grounded) over all of it. When planning fails
with nothing disabled, the same closure is searched once more with a larger budget, then the
complexity limit goes up (`Run.widen`); when it fails with nothing left out by the limit
either, no plan exists whatever the streams produce.
"""
from __future__ import annotations

from .engine import Run
from .instances import instance_key
from .result import UNSOLVABLE

LARGE_TASK = 500


def focused(run: Run):
    run.limit = run.initial_limit()
    disabled: set[int] = set()
    behind_failure: set[int] = set()        # the last skeleton's failed calls and their inputs' makers
    while True:
        stop = run.stop_reason()
        if stop:
            return run.failure(stop)
        skeleton, closure = run.find_skeleton(run.limit, lambda inst: id(inst) not in disabled,
                                              budgeted=bool(disabled))
        if skeleton is None:
            if behind_failure & disabled:
                disabled -= behind_failure
                behind_failure = set()
            elif disabled:
                disabled.clear()
            elif closure.cut:
                run.widen()
            else:
                return run.failure(UNSOLVABLE, unsolvable_optimistically=True)
            continue
        solution, failed = attempt(run, skeleton, disabled)
        if solution is not None:
            return solution
        behind_failure = {id(inst) for inst in makers(run, failed)}


def sample_skeleton(run: Run, skeleton, disabled: set[int]):
    """Call the skeleton's stream plan in order, one sample per instance (disabling each), up to
    the first call that certifies nothing; the solution if the values make the plan real."""
    return attempt(run, skeleton, disabled)[0]


def attempt(run: Run, skeleton, disabled: set[int]):
    """`sample_skeleton`'s work: (the solution or None, the instances of the calls that certified
    nothing)."""
    mapping = {}
    failed = None
    failed_instances = []
    keep_going = skeleton.actions > LARGE_TASK
    bound_to: dict[int, tuple] = {}              # instance id -> the outputs bound to it here
    for entry in skeleton.entries:
        if failed and not keep_going:
            break
        if entry.certifier.stream is None:      # a rule: true once its domain facts are
            continue
        inst = run.instance_for(entry, mapping, skeleton.steps)
        if inst is None:
            failed = failed or f"{entry.label}: an input was not made"
            continue
        if id(inst) in bound_to:                 # a fluent stream needed in two states it sees alike
            mapping = run.bind(entry, mapping, bound_to[id(inst)])
            continue
        disabled.add(id(inst))
        made = run.ev.call(inst) if not inst.exhausted else []
        if not made and entry.certifier.real is None and inst.outputs:
            made = [inst.outputs[-1]]            # placeholders' inputs became values already used
        if not made:
            failed = failed or f"{inst.label()} certified nothing"
            failed_instances.append(inst)
            continue
        bound_to[id(inst)] = made[0]
        mapping = run.bind(entry, mapping, made[0])
        if run.stop_reason():
            failed = "stopped: " + run.stop_reason()
            break
    if failed:
        run.record(skeleton, f"failed: {failed}")
        return None, failed_instances
    real, trace = run.verify(skeleton.steps, mapping)
    if trace is not None and trace.valid:
        run.record(skeleton, "solved")
        return run.solution(real), []
    run.record(skeleton, "sampled, but the plan " + (trace.failure if trace else "kept a placeholder"))
    return None, []


def makers(run: Run, instances):
    """The instances and, recursively, the instances whose calls made their inputs."""
    out, todo = [], list(instances)
    seen = {id(inst) for inst in todo}
    while todo:
        current = todo.pop()
        out.append(current)
        for value in current.inputs:
            for origin in run.ev.origins.get(value.name, ()):
                maker = run.ev.instances.get(instance_key(origin.stream, origin.inputs))
                if maker is not None and id(maker) not in seen:
                    seen.add(id(maker))
                    todo.append(maker)
    return out

