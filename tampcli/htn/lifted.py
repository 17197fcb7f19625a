"""Lifted total-order forward decomposition (SHOP-style): planning without grounding the task.

htn-dfs searches a grounded task, and grounding makes every method instance that the
hierarchy could ever use (Monroe's root `(tlt)` asks for every top-level task with every
argument). Here nothing is ground ahead: the planner works on the first task of the network
and binds what it needs in the state where it is needed.

* A compound task `(t args)` is decomposed by each method of t in domain order: the method's
  head is unified with the arguments and its remaining parameters are bound by matching the
  conjunctions lifted_methods.py makes of it against the state (state_match.py), lazily, in
  the order the matching finds them (depth first mostly needs the first).
* A primitive task is applied if its action's precondition holds (the action's extra
  existential variables bound by matching); forall and when effects are matched in the
  state before the action. Derived predicates are evaluated on demand (not recursive ones).
* What grounding's reachability would have removed is pruned as networks are made: a method
  instance with a compound subtask whose static conditions (and atoms that can ever hold) cannot
  be met (static_reach.py), and a network whose actions cannot add the goal facts the state lacks
  (goal_reach.py, on predicates) or an atom that the goal needs, backward through what every
  achiever needs (goal_atoms.py, htn-dfs's needed facts lifted), or an atom that one of its
  actions needs, that the state lacks and that no effect can add (static_reach.py's lasting needs).
* Tasks alike but for arguments that only static tests read (static_reach.py's `canonical`) are
  one task for the closed set: one of the 15 glazers of a colour is tried, not each.

Ground atoms are numbered as they are first seen, so a state is an int bitset and the loop
pruning is htn-dfs's: each (state, remaining network) is expanded once, and a compound task
is not decomposed inside itself in the state where its ancestor was.

With `deepening` (htn-lifted-deepening), the search is run with a bound on the number of
compound tasks on a path from the root, 1, 2, ..., until one finds a plan or cuts nothing (then
the unbounded search would find none either). Each network carries how many levels its tasks
have left, and goal_reach.py's achievers are the ones reachable within those levels.
"""
from __future__ import annotations

import functools
import itertools
import time

from ..search.limits import collector_paused, release
from . import ancestry as anc
from .decomposition import APPLY, DECOMPOSE, Decomposition, assemble, events_of
from .goal_atoms import GoalAtoms
from .goal_reach import GoalReach
from .landmark_chain import LandmarkChain, best_first
from .least_levels import least_levels
from .lifted_methods import MethodSchemas, unify
from .static_reach import StaticReach
from .state_match import Matcher, OutOfTime
from .method_action import ROOT_TASK

CUT = "cut"     # a bounded search's status where the bound cut a network


class LiftedProblem:
    """What the lifted planners search, made once from the parsed files: the method schemas (in the
    domain's order: a search's method order is its own), the goal's reach, the static reach, and
    when first asked the goal's needed atoms, the landmark chain and the least levels of each task.
    The slices of `auto` and the bounds of a deepening search share one (planners.py)."""

    def __init__(self, domain, problem):
        self.schemas = MethodSchemas(domain, problem)
        self.reach = GoalReach(self.schemas)
        self.static = StaticReach(self.schemas)

    @functools.cached_property
    def atoms(self) -> GoalAtoms | None:
        """None where the problem has no goal atoms."""
        return GoalAtoms(self.reach) if self.reach.goal else None

    @functools.cached_property
    def chain(self) -> LandmarkChain:
        return LandmarkChain(self.reach)

    @functools.cached_property
    def least(self) -> dict[str, int]:
        return least_levels(self.schemas)


def solve(domain, problem, time_limit: float | None = None, **options):
    """`search` on the parsed domain and problem."""
    return search(LiftedProblem(domain, problem), time_limit, **options)


def search(lifted: LiftedProblem, time_limit: float | None = None, method_order: str = "domain",
           deepening: bool = False, landmarks: bool = False, dive: float | None = None):
    """(status, decomposition, statistics); status is 'solved', 'exhausted' or 'timeout'. The methods
    of a task are tried in the domain's order, or with `method_order="reverse"` last first. With
    `deepening`, depth first is bounded by the depth of the decomposition tree (1, 2, ... compound
    tasks on a path from the root), and the goal must be reachable within the bound (goal_reach.py's
    levels): the shallowest decompositions come first, as Lilotane's layers do. With `landmarks`, the
    networks are expanded best first by the action landmarks left (landmark_chain.py); without any
    landmark in the initial state, 'exhausted' at once. With `dive` (seconds), plain depth first may
    go on past the time limit, to `dive` seconds in all, for as long as it has not backtracked: every
    first choice so far has led on, as on a recursion such as Towers', where no other method order
    or planner searches a different path."""
    if method_order not in ("domain", "reverse"):
        raise ValueError(f"unknown method order '{method_order}' (domain or reverse)")
    schemas = lifted.schemas
    start = time.monotonic()
    deadline = None if time_limit is None else start + time_limit
    # the matcher's deadline is the one that holds now: _search moves it back at the first backtrack
    diving = dive is not None and deadline is not None and not deepening and not landmarks
    schemas.matcher.deadline = start + max(time_limit, dive) if diving else deadline
    reverse = method_order == "reverse"
    try:
        chain = lifted.chain if landmarks else None
        if chain is not None and not chain.remaining(schemas.initial_state()):
            return "exhausted", None, {"atoms": len(schemas.matcher.ids)}     # no landmark to order by
        with collector_paused():
            if not deepening:
                return _search(lifted, reverse, chain=chain, deadline=deadline)
            totals = {}
            for bound in itertools.count(1):
                status, decomposition, stats = _search(lifted, reverse, bound, deadline=deadline)
                for k in ("expanded", "generated"):
                    totals[k] = totals.get(k, 0) + stats.get(k, 0)
                if status != CUT:
                    return status, decomposition, {**stats, **totals, "depth_bound": bound}
    except OutOfTime:
        return "timeout", None, {"atoms": len(schemas.matcher.ids)}


def _search(lifted: LiftedProblem, reverse: bool, bound: int | None = None, chain: LandmarkChain | None = None,
            deadline: float | None = None):
    """One depth-first search, each task's methods last first where `reverse`; with a depth `bound`,
    status CUT where the bound cut a network that could otherwise have been searched; with a
    `chain`, best first by its landmarks instead. It stops at the matcher's deadline, which is moved
    back to `deadline` at the first backtrack (search's `dive`)."""
    schemas, reach, static = lifted.schemas, lifted.reach, lifted.static
    matcher, methods, actions, choices = schemas.matcher, schemas.methods, schemas.actions, schemas.choices
    norm = schemas.norm
    state = schemas.initial_state()
    goal = matcher.compile(norm.goal, frozenset())
    feasible, canonical = static.feasible, static.canonical

    # a task's methods (strengthened by static_reach.py) and an action's variants are compiled
    # when the search first meets the task
    methods_of: dict[str, list] = {}
    variants_of: dict[str, list] = {}
    achievers = reach.task_mask if reach.goal else None
    atoms = lifted.atoms      # what the goal needs must be added
    needed_atoms = atoms.needed if atoms else (lambda state: 0)
    adds = atoms.adds if atoms else (lambda name, args: 0)
    possible = reach.possible
    masks_of: dict[tuple, tuple] = {}

    def lacks(state, can, kept) -> int:
        """Non-zero where `state` lacks a needed atom no task left can add (`can`), or an atom an
        action left needs that nothing adds (`kept`): a dead end."""
        return needed_atoms(state) & ~can or kept & ~state

    def masks(task, levels) -> tuple[int, int, int]:
        """The task's achievers within `levels` (goal_reach.py), the needed atoms it can add
        (goal_atoms.py), what its action needs that nothing adds (static_reach.py): alike for tasks
        alike by `canonical`."""
        key = (canonical(task), levels)
        found = masks_of.get(key)
        if found is None:
            found = masks_of[key] = (achievers(*task, levels) if achievers else 0, adds(*task),
                                     static.lasting_needs(task) if task[0] in actions else 0)
        return found
    unified: dict[tuple, dict | None] = {}     # (terms, values) -> unify's binding (never changed)

    def bind(terms, values):
        key = (terms, values)
        try:
            return unified[key]
        except KeyError:
            binding = unified[key] = unify(terms, values)
            return binding
    effects_of: dict[tuple, tuple] = {}

    def successors(task, state):
        """(action name, args, next state) for each action variant that applies."""
        name, args = task
        variants = variants_of.get(name)
        if variants is None:
            variants = variants_of[name] = schemas.compile_actions(name)
        for a, pre, conditions in variants:
            binding = bind(a.args, args)
            if binding is None:
                continue
            found = matcher.first(pre, binding, state)
            if found is None:
                continue
            key = (id(a), args)
            masks = effects_of.get(key)
            if masks is None:
                masks = _effects(matcher, a, conditions, found, state)
                if not any(conditions):
                    effects_of[key] = masks      # the same in every state
            add, delete = masks
            yield name, args, (state & ~delete) | add

    def decompositions(task, state):
        """(method name, subtasks in execution order, listed positions) for each method instance whose
        conditions hold, as the matcher finds them (lazily: depth first mostly needs the first)."""
        name, args = task
        compiled = methods_of.get(name)
        if compiled is None:
            ordered = static.methods(name)
            compiled = methods_of[name] = [m._replace(conjunctions=schemas.compile_for(m.head, m.literals))
                                           for m in (reversed(ordered) if reverse else ordered)]
        for method, head, subtasks, listed, conjunctions, _, _, compound in compiled:
            binding = bind(head, args)
            if binding is None:
                continue
            seen = set()
            for conjunction in conjunctions:
                for b in matcher.solutions(conjunction, binding, state):
                    ground = tuple([(s, tuple([b.get(x, x) for x in xs])) for s, xs in subtasks])
                    alike = tuple([canonical(sub) for sub in ground])
                    if alike not in seen:
                        seen.add(alike)
                        for k in compound:
                            if not feasible(ground[k]):
                                break       # a subtask that cannot be decomposed
                        else:
                            yield method, ground, listed

    # a network is None or a cell (task, uid, rest, the network's id, ancestors, the achievers of the
    # goal it can come to: goal_reach.py, the needed atoms it can add: goal_atoms.py, the atoms its
    # actions need that nothing adds: static_reach.py), as in htn-dfs;
    # the stack holds each expanded node's children as a generator: depth first needs only the next
    visited = set()
    # networks are numbered as dfs.py's sequences are: by their first task (as `canonical` has it),
    # its depth where bounded and the id of the rest; 0 is the empty network
    network_ids: dict[tuple, int] = {}

    def network_id(key: tuple) -> int:
        return network_ids.setdefault(key, len(network_ids) + 1)
    uids = itertools.count(1)
    counts = {"expanded": 0, "generated": 0, "backtracked": 0}
    cut = []        # set when the depth bound cut a network
    least = lifted.least if bound is not None else {}

    def levels(ancestors) -> int | None:
        """How many compound tasks the bound leaves on a path down from a task below `ancestors`."""
        return None if bound is None else bound - anc.depth(ancestors)

    def note_cut(state, network):
        """A network out of the goal's reach within the bound is a cut where it is within reach
        without the bound (a bound no larger could find its plan)."""
        mask, cell = 0, network
        while cell is not None:
            mask |= achievers(*cell[0])
            cell = cell[2]
        if possible(state, mask):
            cut.append(True)

    def children(state, seq, trace):
        task, uid, rest, _, ancestors, _, _, _ = seq
        rest_id, rest_mask, rest_adds, rest_lasting = (0, 0, 0, 0) if rest is None else (rest[3], rest[5], rest[6], rest[7])
        if task[0] in choices:
            sub, terms, needed, steps = choices[task[0]]
            seen = set()
            for b in matcher.solutions(steps, dict(zip(needed, task[1])), state):
                chosen = (sub, tuple([b.get(x, x) for x in terms]))
                alike = canonical(chosen)
                if alike in seen or (sub in methods and not feasible(chosen)):
                    continue
                seen.add(alike)
                key = (state, network_id((alike, anc.depth(ancestors) if bound else 0, rest_id)))
                if key not in visited:
                    visited.add(key)
                    reaches, added, needs = masks(chosen, levels(ancestors))
                    mask = rest_mask | reaches
                    if mask != seq[5] and not possible(state, mask):
                        if bound is not None:
                            note_cut(state, (chosen, uid, rest))
                        continue
                    can, kept = rest_adds | added, rest_lasting | needs
                    if lacks(state, can, kept):
                        continue
                    counts["generated"] += 1
                    yield state, (chosen, uid, rest, key[1], ancestors, mask, can, kept), trace
            return
        if task[0] in actions:
            for name, args, after in successors(task, state):
                if rest_mask != seq[5] and not possible(after, rest_mask):
                    if bound is not None:
                        note_cut(after, rest)
                    continue
                if lacks(after, rest_adds, rest_lasting):
                    continue
                if (after, rest_id) not in visited:
                    visited.add((after, rest_id))
                    counts["generated"] += 1
                    yield after, rest, ((APPLY, uid, name, args), trace)
            return
        inner = anc.add(ancestors, (task, state))
        depth = anc.depth(inner) if bound else 0
        if bound is not None and depth > bound:
            cut.append(True)
            return
        below = levels(inner)
        for method, subtasks, listed in decompositions(task, state):
            network, new, mask, can, kept = rest, [], rest_mask, rest_adds, rest_lasting
            if bound is not None and any(least.get(sub[0], 0) > below for sub in subtasks):
                cut.append(True)        # a subtask that needs more levels than the bound leaves
                continue
            for sub in reversed(subtasks):
                new.append(next(uids))
                reaches, added, needs = masks(sub, below)
                mask, can, kept = mask | reaches, can | added, kept | needs
                network = (sub, new[-1], network, network_id((canonical(sub), depth, 0 if network is None else network[3])), inner,
                           mask, can, kept)
            key = (state, 0 if network is None else network[3])
            if key not in visited:
                visited.add(key)
                if mask != seq[5] and not possible(state, mask):
                    if bound is not None:
                        note_cut(state, network)
                    continue      # the goal is out of the network's reach
                if lacks(state, can, kept):
                    continue
                counts["generated"] += 1
                new.reverse()
                yield state, network, ((DECOMPOSE, uid, method, task, tuple(new[k] for k in listed)), trace)

    def expandable(state, seq) -> bool:
        """Not the task again, inside itself, in the same state (a loop)."""
        return seq[0][0] in actions or not anc.holds(seq[4], (seq[0], state))

    root = (ROOT_TASK, ())
    start = (state, (root, 0, None, network_id((root, 0, 0)), anc.EMPTY, achievers(*root) if achievers else 0, adds(*root), 0),
             None)
    try:   # a long match raises OutOfTime: the counts so far are still reported
        if chain is not None:
            status, trace = best_first(start, children, expandable, lambda s: matcher.first(goal, {}, s) is not None,
                                       chain.remaining, counts, deadline)
            return status, _decomposition(trace) if status == "solved" else None, {**counts, "atoms": len(matcher.ids)}
        stack = [iter([start])]
        while stack:
            node = next(stack[-1], None)
            if node is None:
                stack.pop()
                counts["backtracked"] += 1
                matcher.deadline = deadline     # the dive, if any, is over
                continue
            counts["expanded"] += 1
            if not counts["expanded"] & 255 and matcher.deadline is not None and time.monotonic() > matcher.deadline:
                release(stack, visited, network_ids)
                return "timeout", None, {**counts, "atoms": len(matcher.ids)}
            state, seq, trace = node
            if seq is None:
                if matcher.first(goal, {}, state) is not None:
                    return "solved", _decomposition(trace), {**counts, "atoms": len(matcher.ids)}
            elif expandable(state, seq):
                stack.append(children(state, seq, trace))
        return CUT if cut else "exhausted", None, {**counts, "atoms": len(matcher.ids)}
    except OutOfTime:
        return "timeout", None, {**counts, "atoms": len(matcher.ids)}


def _effects(matcher: Matcher, a, conditions: tuple, binding: dict, state: int) -> tuple[int, int]:
    """(add mask, delete mask) of the action under `binding` in `state`; `conditions` are the
    compiled conditions of its forall and when effects (None for a plain one)."""
    add = delete = 0
    for e, condition in zip(a.effects, conditions):
        bindings = (binding,) if condition is None else matcher.solutions(condition, binding, state)
        for b in bindings:
            bit = 1 << matcher.bit(e.literal.predicate, tuple([b.get(x, x) for x in e.literal.args]))
            if e.literal.negated:
                delete |= bit
            else:
                add |= bit
    return add, delete


def _decomposition(trace) -> Decomposition:
    """The tree of the solution (events carry the names and arguments themselves)."""
    return assemble(events_of(trace), 0, lambda e: (e[2], e[3]), lambda e: (*e[3], e[2], e[4]))
