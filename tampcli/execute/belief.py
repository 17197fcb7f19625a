"""What the robot believes, and the planning task it makes from it.

A `Belief` is the planner's view of the world between steps: where each free object is (a pose
value and its name), what the hand holds and in which grasp, the arm's configuration, and the
symbolic facts the executed steps made true (`(cleaned celery)`). `task_from_belief` turns it
into a StreamTask of the same domain, streams and code as the original one, with the observed
poses as the new initial state: the same planner is then called on it.

Names never change value: a pose that an observation contradicts gets a new name and the old
one is retired, with every value made from it (transitively). The certified facts of earlier
plans are handed to the new task as initial facts when none of their inputs is retired, so the
samplers are not asked again for what still holds. Facts of fluent streams (motions, certified
around the objects where they stood then) are never handed on: their inputs include the state.

The predicates of tamp's robot domain (docs/execute.md) carry the geometric state: `at-pose`,
`at-grasp`, `at-conf`, `hand-empty`, `can-move`, with `pose`, `grasp`, `conf` and `supported`.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

from ..geometry.grasps import Grasp
from ..geometry.poses import Pose
from ..lang.errors import UsageError
from ..lang.model import AndEffect, Atom, Not, NumericEffect, TypedName

GEOMETRIC = frozenset({"at-pose", "at-grasp", "at-conf", "hand-empty", "can-move"})
START_POSE = "p0-"          # the problem's names for the objects' start poses (geometry/streams.py)


@dataclass
class Belief:
    poses: dict[str, tuple[str, Pose]]              # free object -> (value name, pose)
    held: tuple[str, str, Grasp] | None             # (object, grasp name, grasp)
    conf: tuple[str, tuple[float, ...]]             # (name, configuration)
    symbolic: frozenset = frozenset()               # true facts of the other fluent predicates

    def copy(self) -> Belief:
        return Belief(dict(self.poses), self.held, self.conf, self.symbolic)


@dataclass
class Knowledge:
    """What earlier plans made: each value by name, where it came from, and which names are retired."""
    values: dict[str, Any] = field(default_factory=dict)           # name -> Python value
    origins: dict[tuple, dict[int, str]] = field(default_factory=dict)   # (stream, inputs, call) -> output -> name
    retired: set[str] = field(default_factory=set)

    def learn(self, plan, decode) -> None:
        """The values a plan's steps bind, with their stream origins (the run file's form)."""
        for step in plan.steps:
            for name, entry in (step.values or {}).items():
                if name in self.values or "stream" not in entry:
                    continue
                self.values[name] = decode(entry["value"])
                key = (entry["stream"], tuple(entry["inputs"]), entry.get("call", 0))
                self.origins.setdefault(key, {})[entry.get("output", 0)] = name

    def keep_only(self, names: set[str]) -> None:
        """Forget every value and stream call not among `names`, the objects of the task just
        built: the next plan may give a forgotten name to another value."""
        self.values = {n: v for n, v in self.values.items() if n in names}
        self.origins = {key: outputs for key, outputs in self.origins.items()
                        if set(key[1]) <= names and set(outputs.values()) <= names}
        self.retired.clear()

    def retire(self, name: str) -> None:
        """`name` no longer holds (an observation contradicts it): it and all made from it go."""
        made_from: dict[str, list[str]] = {}
        for (_, inputs, _), outputs in self.origins.items():
            for i in inputs:
                made_from.setdefault(i, []).extend(outputs.values())
        self.retired.add(name)
        todo = list(self.retired)       # all retired so far: values learned since may be made from them
        while todo:
            for out in made_from.get(todo.pop(), ()):
                if out not in self.retired:
                    self.retired.add(out)
                    todo.append(out)

    def certified_facts(self, streams, known: set[str]) -> list[tuple]:
        """The facts the recorded stream calls certified, for those whose inputs are known and not
        retired and whose outputs are all recorded; none from fluent streams."""
        by_name = {s.name: s for s in streams.streams}
        facts = []
        for (stream, inputs, _), outputs in self.origins.items():
            s = by_name.get(stream)
            if s is None or s.fluents or len(outputs) != len(s.outputs):
                continue
            names = (*inputs, *(outputs[k] for k in sorted(outputs)))
            if any(n in self.retired or (n not in known and n not in self.values) for n in names):
                continue
            binding = dict(zip((v.name for v in (*s.inputs, *s.outputs)), names))
            facts.extend((a.predicate, *(binding.get(x, x) for x in a.args)) for a in s.certified)
        return facts


def effects(domain, action: str, args) -> tuple[set, set]:
    """The facts a step adds and deletes (its numeric effects aside)."""
    act = next(a for a in domain.actions if a.name == action)
    binding = dict(zip((p.name for p in act.params), args))
    adds, deletes = set(), set()

    def visit(e):
        if isinstance(e, AndEffect):
            for part in e.parts:
                visit(part)
        elif isinstance(e, Atom):
            adds.add((e.predicate, *(binding.get(a, a) for a in e.args)))
        elif isinstance(e, Not) and isinstance(e.formula, Atom):
            deletes.add((e.formula.predicate, *(binding.get(a, a) for a in e.formula.args)))
        elif not isinstance(e, NumericEffect):
            raise UsageError(f"tamp execute: action {action} has a conditional or universal effect, which the "
                             "executor does not follow (docs/execute.md)")

    visit(act.effect)
    return adds, deletes


def after(belief: Belief, domain, action: str, args, value_of) -> Belief:
    """What should hold after a step: the belief with the step's effects (`value_of` gives the
    value of a name)."""
    adds, deletes = effects(domain, action, args)
    new = belief.copy()
    for fact in deletes:
        if fact[0] == "at-pose":
            new.poses.pop(fact[1], None)
        elif fact[0] == "at-grasp":
            new.held = None
    for fact in adds:
        if fact[0] == "at-pose":
            new.poses[fact[1]] = (fact[2], value_of(fact[2]))
        elif fact[0] == "at-grasp":
            new.held = (fact[1], fact[2], value_of(fact[2]))
        elif fact[0] == "at-conf":
            new.conf = (fact[1], tuple(value_of(fact[1])))
    symbolic = set(belief.symbolic) - {f for f in deletes if f[0] not in GEOMETRIC}
    new.symbolic = frozenset(symbolic | {f for f in adds if f[0] not in GEOMETRIC})
    return new


def supports(scene, name: str, pose: Pose, poses) -> list[str]:
    """The surfaces and regions an object at `pose` rests on, with the free objects at `poses`
    (object -> Pose): a surface on a movable object is where that object is then."""
    from ..geometry.placements import is_on, surfaces_at

    body = scene.body(name)
    return [s.name for s in surfaces_at(scene, poses) if s.body != name and is_on(body, pose, s)]


def supported(scene, obj: str, pname: str, place: str, belief: Belief) -> tuple:
    """`(supported o p r)`; on a surface of a movable object b, `(supported-on o p r pb)` with b's
    pose pb in the belief (the form examples/stacking's problem and sample-pose-on give)."""
    support = scene.place(place).body
    if scene.body(support).movable:
        return ("supported-on", obj, pname, place, belief.poses[support][0])
    return ("supported", obj, pname, place)


def task_from_belief(base, belief: Belief, knowledge: Knowledge, scene):
    """The StreamTask of `base` (the loaded original) with `belief` as its initial state, and the
    certified facts it took over from earlier plans."""
    from ..streams.loading import build_task

    problem = base.problem
    fluents = base.fluent_predicates
    initial_values = {n: v.value for n, v in base.values.by_name.items()}
    believed = {name for name, _ in belief.poses.values()} | {belief.conf[0]}
    values: dict[str, Any] = {}
    init: list[tuple] = []
    # the problem's static facts, but those about the start poses: the belief says where objects are
    for atom in problem.init:
        if atom.predicate in fluents or any(a.startswith(START_POSE) for a in atom.args):
            continue
        init.append((atom.predicate, *atom.args))
    name, conf = belief.conf
    values[name] = conf
    init += [("conf", name), ("at-conf", name), ("can-move",)]
    seen = {obj: pose for obj, (_, pose) in belief.poses.items()}
    for obj, (pname, pose) in sorted(belief.poses.items()):
        values[pname] = pose
        init += [("pose", obj, pname), ("at-pose", obj, pname)]
        init += [supported(scene, obj, pname, place, belief) for place in supports(scene, obj, pose, seen)]
    if belief.held is None:
        init.append(("hand-empty",))
    else:
        obj, gname, grasp = belief.held
        values[gname] = grasp
        believed.add(gname)
        init += [("grasp", obj, gname), ("at-grasp", obj, gname)]
    known = set(initial_values) | believed
    reused = knowledge.certified_facts(base.streams, known)
    for fact in reused:
        for arg in fact[1:]:
            if arg in knowledge.values and arg not in values:
                values[arg] = knowledge.values[arg]
    init += reused
    objects = {o.name: o for o in problem.objects if not o.name.startswith(START_POSE)}
    for n in values:
        objects.setdefault(n, TypedName(n))
    for n, v in initial_values.items():
        if n in objects and n not in values and not n.startswith(START_POSE):
            values[n] = v
    # a fact naming a value the task no longer has (a look at a pose since retired, or left) is gone with it
    constants = {c.name for c in base.domain.constants}
    init += [f for f in sorted(belief.symbolic) if all(a in objects or a in constants for a in f[1:])]
    seen, atoms = set(), []
    for fact in init:
        if fact not in seen:
            seen.add(fact)
            atoms.append(Atom(fact[0], tuple(fact[1:])))
    new = replace(problem, objects=tuple(objects.values()), init=tuple(atoms))
    task = build_task(base.domain, new, base.streams, base.code, values, base.files, base.sources)
    knowledge.keep_only(set(task.values.by_name))
    return task, reused
