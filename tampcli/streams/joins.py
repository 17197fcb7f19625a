"""Which instances of a fluent stream can be of use: the static facts its neighbours in a plan need.

A fluent stream's fact (a motion from one configuration to another) is used by an action A (a
move). In a plan A comes after some action B, or first; and before some action C, or last.
After B, B's effects hold and A needs its precondition there; after A, A's effects hold and C
needs its own. Predicates of which at most one fact is true in every reachable state (the
robot's configuration; the hand empty or holding one grasp: `exclusive_groups`) join the two:
a move holding o with grasp g can follow only the pick of o with g at the move's first
configuration (the pick leaves the hand holding that grasp there), and precede only a place of
o with g at its second. When every possible neighbour needs a static fact of the stream's
inputs (the pick's and place's kinematics), the fact is added to the stream's :domain
(`joined_streams`): the closure then instantiates the stream where it holds, not for every
pair of configurations and every grasp, and grows as facts of the added predicates arrive.

No plan is lost that does not end in a useless step: A is taken to be possibly first when the
initial state allows its precondition, and possibly last unless it changes nothing the goal
depends on (a plan ending in such a step reaches the goal without it).
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from itertools import combinations

from ..lang.model import Action, AndEffect, Atom, DerivedPredicate, ForallEffect, Not, WhenEffect, conjuncts
from ..lang.nnf import literal_predicates, nnf
from ..lang.stream_model import StreamDef

ANY = "_"                   # a variable of a neighbour's fact that nothing else binds


@dataclass(frozen=True)
class _Step:
    """An action's top-level precondition literals and its unconditional effects."""
    action: Action
    positive: tuple[Atom, ...]
    negative: tuple[Atom, ...]
    adds: tuple[Atom, ...]
    deletes: tuple[Atom, ...]
    conditional: frozenset[str]        # predicates its conditional or universal effects may change

    @property
    def changed(self) -> frozenset[str]:
        return self.conditional | {a.predicate for a in (*self.adds, *self.deletes)}

    def true_after(self, fluent) -> list[Atom]:
        touched = {a.predicate for a in self.deletes} | self.conditional
        kept = [a for a in self.positive if a.predicate in fluent and a.predicate not in touched]
        return [*self.adds, *kept]

    def false_after(self) -> list[Atom]:
        touched = {a.predicate for a in self.adds} | self.conditional
        return [a for a in self.deletes if a.predicate not in touched]


def joined_streams(task, streams: list[StreamDef]) -> list[StreamDef]:
    """The streams, each fluent sampler with the static facts its every use needs added to its :domain."""
    analysis = _Analysis(task)
    return [analysis.joined(s) if s.fluents and not s.is_test else s for s in streams]


def exclusive_groups(actions: list[_Step], init, fluent) -> list[frozenset[str]]:
    """Sets of one or two predicates of which at most one fact holds in every reachable state:
    at most one initially, and every action adding one deletes one its precondition requires."""
    candidates = [frozenset([p]) for p in sorted(fluent)]
    candidates += [frozenset(pair) for pair in combinations(sorted(fluent), 2)]
    out = []
    for group in candidates:
        if sum(1 for f in init if f[0] in group) > 1:
            continue
        if all(_keeps_at_most_one(step, group) for step in actions):
            out.append(group)
    return out


def _keeps_at_most_one(step: _Step, group: frozenset[str]) -> bool:
    added = [a for a in step.adds if a.predicate in group]
    if step.conditional & group or len(added) > 1:
        return False
    deleted = {(a.predicate, a.args) for a in step.deletes}
    return not added or any(a.predicate in group and (a.predicate, a.args) in deleted for a in step.positive)


class _Analysis:
    def __init__(self, task):
        domain = task.domain
        self.steps = [_step(a) for a in domain.actions]
        self.derived = {a.predicate for a in domain.axioms}
        self.fluent = set(task.fluent_predicates) - self.derived
        fluent_made = {a.predicate for s in task.streams.streams if s.fluents for a in s.certified}
        code_decided = {p.name for p in task.streams.predicates}
        self.not_static = self.fluent | self.derived | fluent_made | code_decided | {"="}
        self.init = [f for f in task.init if f[0] in self.fluent]
        self.groups = exclusive_groups(self.steps, self.init, self.fluent)
        self.goal_depends = _depends(task.problem.goal, domain.axioms)
        self.elsewhere = _uses_elsewhere(domain, task.problem.goal)

    def joined(self, stream: StreamDef) -> StreamDef:
        certified = {a.predicate: a for a in stream.certified}
        if set(certified) & self.elsewhere:
            return stream                  # used where this analysis does not look
        inputs = set(stream.input_names)
        common: set | None = None
        for step in self.steps:
            for atom in step.positive:
                if atom.predicate not in certified:
                    continue
                needs = self._needs(step, atom, certified[atom.predicate], inputs)
                if needs is None:
                    return stream
                if needs is not False:
                    common = needs if common is None else common & needs
        if not common:
            return stream
        extra, n = [], 0
        for predicate, args in sorted(common):
            named = []
            for a in args:
                if a == ANY:
                    n += 1
                    a = f"?join{n}"
                named.append(a)
            extra.append(Atom(predicate, tuple(named)))
        known = {(a.predicate, a.args) for a in stream.domain}
        return replace(stream, domain=stream.domain + tuple(a for a in extra if (a.predicate, a.args) not in known))

    def _needs(self, step: _Step, atom: Atom, certified: Atom, inputs: set):
        """The facts (over the stream's variables) every use of `atom` by `step` needs; False if
        no use is possible, None if the use cannot be analysed."""
        if len(set(atom.args)) != len(atom.args) or not all(a.startswith("?") for a in atom.args):
            return None
        names = {("A", a): s for a, s in zip(atom.args, certified.args) if s in inputs}
        before = None if self._possibly_first(step) else self._joins(
            [(b, step) for b in self.steps], "B", "A", names)
        if before is False:
            return False
        after = None if step.changed & self.goal_depends else self._joins(
            [(step, c) for c in self.steps], "A", "C", names)
        if after is False:
            return False
        return (before or set()) | (after or set())

    def _joins(self, pairs, first: str, second: str, names: dict):
        """The static facts every compatible (earlier, later) pair needs, over the stream's
        variables (the intersection); False when no pair is compatible."""
        common = None
        for earlier, later in pairs:
            s: dict = {}
            if not self._compatible(earlier, first, later, second, s):
                continue
            classes = {_find(s, k): v for k, v in names.items()}
            facts = set()
            for tag, step in ((first, earlier), (second, later)):
                for a in step.positive:
                    if a.predicate not in self.not_static:
                        fact = _canonical(a, tag, s, classes)
                        if fact is not None:
                            facts.add(fact)
            common = facts if common is None else common & facts
        return False if common is None else common

    def _compatible(self, earlier: _Step, first: str, later: _Step, second: str, s: dict) -> bool:
        """Whether `later` may be applicable right after `earlier` (unifying their variables in s)."""
        for tag, step in ((first, earlier), (second, later)):
            for a in step.positive:
                if a.predicate == "=" and not _unify(s, _term(tag, a.args[0]), _term(tag, a.args[1])):
                    return False
        true = [(a, first) for a in earlier.true_after(self.fluent)]
        for r in later.positive:
            if r.predicate not in self.fluent:
                continue
            for t, tag in true:
                if not any(r.predicate in g and t.predicate in g for g in self.groups):
                    continue
                if t.predicate != r.predicate or len(t.args) != len(r.args):
                    return False         # another fact of the group holds
                for x, y in zip(t.args, r.args):
                    if not _unify(s, _term(tag, x), _term(second, y)):
                        return False
        false = [_ground(a, first, s) for a in earlier.false_after()]
        held = [_ground(a, first, s) for a, _ in true]
        if any(_ground(r, second, s) in false for r in later.positive if r.predicate in self.fluent):
            return False
        return not any(_ground(r, second, s) in held for r in later.negative if r.predicate in self.fluent)

    def _possibly_first(self, step: _Step) -> bool:
        for r in step.positive:
            if r.predicate in self.fluent and not any(
                    f[0] == r.predicate and len(f) == len(r.args) + 1
                    and all(a.startswith("?") or a == v for a, v in zip(r.args, f[1:])) for f in self.init):
                return False
        return True


def _step(action: Action) -> _Step:
    positive, negative = [], []
    for lit in conjuncts(action.precondition):
        if isinstance(lit, Atom):
            positive.append(lit)
        elif isinstance(lit, Not) and isinstance(lit.formula, Atom):
            negative.append(lit.formula)
    adds, deletes, conditional = [], [], set()
    _effects(action.effect, adds, deletes, conditional, True)
    return _Step(action, tuple(positive), tuple(negative), tuple(adds), tuple(deletes), frozenset(conditional))


def _effects(e, adds, deletes, conditional, plain: bool) -> None:
    """The unconditional adds and deletes; the predicates conditional or universal effects change."""
    if isinstance(e, AndEffect):
        for part in e.parts:
            _effects(part, adds, deletes, conditional, plain)
    elif isinstance(e, (WhenEffect, ForallEffect)):
        _effects(e.body, adds, deletes, conditional, False)
    elif isinstance(e, (Atom, Not)):
        atom = e if isinstance(e, Atom) else e.formula
        if not isinstance(atom, Atom):
            return
        if not plain:
            conditional.add(atom.predicate)
        elif isinstance(e, Atom):
            adds.append(atom)
        else:
            deletes.append(atom)


def _predicates(f) -> set[str]:
    """The predicates of a formula's literals."""
    return {p for p, _ in literal_predicates(nnf(f))}


def _depends(goal, axioms: tuple[DerivedPredicate, ...]) -> frozenset[str]:
    """The predicates the goal depends on, through the derived predicates."""
    bodies = {}
    for a in axioms:
        bodies.setdefault(a.predicate, []).append(a.body)
    out, todo = set(), list(_predicates(goal))
    while todo:
        p = todo.pop()
        if p not in out:
            out.add(p)
            todo.extend(q for body in bodies.get(p, ()) for q in _predicates(body))
    return frozenset(out)


def _uses_elsewhere(domain, goal) -> set[str]:
    """Predicates used other than as a top-level positive precondition of an action."""
    out = _predicates(goal)
    for ax in domain.axioms:
        out |= _predicates(ax.body)
    for action in domain.actions:
        for lit in conjuncts(action.precondition):
            if not isinstance(lit, Atom):
                out |= _predicates(lit)
        out |= set(_effect_conditions(action.effect))
    return out


def _effect_conditions(e):
    """The predicates of the conditions of `e`'s conditional effects."""
    if isinstance(e, AndEffect):
        for part in e.parts:
            yield from _effect_conditions(part)
    elif isinstance(e, WhenEffect):
        yield from _predicates(e.condition)
        yield from _effect_conditions(e.body)
    elif isinstance(e, ForallEffect):
        yield from _effect_conditions(e.body)


def _term(tag: str, arg: str):
    return (tag, arg) if arg.startswith("?") else arg


def _find(s: dict, t):
    while t in s:
        t = s[t]
    return t


def _unify(s: dict, a, b) -> bool:
    a, b = _find(s, a), _find(s, b)
    if a == b:
        return True
    if isinstance(a, tuple):
        s[a] = b
    elif isinstance(b, tuple):
        s[b] = a
    else:
        return False                     # two different objects
    return True


def _ground(atom: Atom, tag: str, s: dict) -> tuple:
    return (atom.predicate, *(_find(s, _term(tag, a)) for a in atom.args))


def _canonical(atom: Atom, tag: str, s: dict, classes: dict) -> tuple | None:
    """The fact over the stream's variables (`classes`: the unified term each stands for; ANY for
    the others); None if it binds none of them."""
    args = []
    for a in atom.args:
        t = _find(s, _term(tag, a))
        args.append(classes.get(t, ANY if isinstance(t, tuple) else t))
    if not any(a in classes.values() for a in args):
        return None
    return (atom.predicate, tuple(args))
