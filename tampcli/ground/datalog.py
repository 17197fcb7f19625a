"""A small Datalog engine: the least model of positive rules, by semi-naive evaluation.

Relaxed reachability is such a model (see `reachability.py`). The engine compiles each rule
into Python source once, per body position, and runs it on every new atom of that
position's predicate ("trigger"): the new atom binds some variables, then the other body
atoms are joined in a precomputed order through hash indices keyed on the variables bound
so far, and the head is emitted. Generated code finds every index, reached set and
function as a global of its own namespace (see codegen.define), so the inner loops do no
attribute lookup and allocate nothing but the tuples they emit. Rules that only project
one atom (`add(args) :- @action-i(params)`) are emitted inline by that atom's handler.

Semi-naive invariant: an atom is inserted into the indices of its predicate when it is
taken off the work stack, and only then fires its triggers, so each combination of body
atoms is joined when the last of them is processed, and never before all are known.
"""
from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass
from operator import itemgetter

from .codegen import Function, define, key_expr, tuple_expr

_FILTER = (0.0, 0, 0)   # the join cost of an atom whose variables are all bound
MAX_BODY = 12   # longer bodies are split into a chain of joins (Python nests at most 20 loops)


@dataclass(frozen=True, slots=True)
class Rule:
    """`head(head_args) :- body atoms, constraints`; constraint (a, b, True) is a == b, False is a != b."""
    head: str
    head_args: tuple[str, ...]
    body: tuple[tuple[str, tuple[str, ...]], ...]
    constraints: tuple[tuple[str, str, bool], ...] = ()


def _is_var(term: str) -> bool:
    return term.startswith("?")


def _connected_order(body):
    """The atoms in an order where each shares as many variables as possible with those before,
    so that splitting it in two never leaves a cross product of unrelated atoms in one half."""
    remaining = list(body)
    order, bound = [], set()
    while remaining:
        atom = max(remaining, key=lambda a: (len({t for t in a[1] if _is_var(t)} & bound), -len(a[1])))
        remaining.remove(atom)
        order.append(atom)
        bound.update(t for t in atom[1] if _is_var(t))
    return tuple(order)


def _split_long(rules: list[Rule]) -> list[Rule]:
    out = []
    pending = list(rules)
    counter = 0
    while pending:
        rule = pending.pop()
        if len(rule.body) <= MAX_BODY:
            out.append(rule)
            continue
        body = _connected_order(rule.body)
        first, second = body[:MAX_BODY // 2], body[MAX_BODY // 2:]
        first_vars = {t for _, args in first for t in args if _is_var(t)}
        needed = {t for _, args in second for t in args} | set(rule.head_args) | {
            t for a, b, _ in rule.constraints for t in (a, b)}
        shared = tuple(sorted(first_vars & needed))
        inside = tuple(c for c in rule.constraints if {t for t in c[:2] if _is_var(t)} <= first_vars)
        outside = tuple(c for c in rule.constraints if c not in inside)
        joined = f"@join-{counter}"
        counter += 1
        pending.append(Rule(joined, shared, first, inside))
        pending.append(Rule(rule.head, rule.head_args, ((joined, shared),) + second, outside))
    return out


class _Compiler:
    def __init__(self, rules: list[Rule], static: dict[str, list[tuple]], init: dict[str, list[tuple]]):
        self.rules = _split_long(rules)
        self.static = static
        self.init = init
        preds = list(dict.fromkeys([*static, *init, *(r.head for r in self.rules),
                                    *(p for r in self.rules for p, _ in r.body)]))
        self.pred_id = {p: i for i, p in enumerate(preds)}
        self.indices: dict[tuple, str] = {}        # spec -> identifier
        self.index_specs_of: dict[str, list[tuple]] = defaultdict(list)
        self.triggers_of: dict[str, list[str]] = defaultdict(list)
        self.seeds: list[str] = []
        self.functions: list[Function] = []
        self.consumed = {p for r in self.rules for p, _ in r.body}
        self.fanout_cache: dict[tuple, float] = {}
        self.projections: dict[str, list[Rule]] = defaultdict(list)

    # ------------------------------------------------------------------ names
    def reached(self, pred: str) -> str:
        return f"R{self.pred_id[pred]}"

    def handler(self, pred: str) -> str:
        return f"H{self.pred_id[pred]}"

    def arrival(self, pred: str) -> str:
        return f"N{self.pred_id[pred]}"

    def index(self, spec: tuple) -> str:
        name = self.indices.get(spec)
        if name is None:
            name = self.indices[spec] = f"I{len(self.indices)}"
            self.index_specs_of[spec[0]].append(spec)
        return name

    # ------------------------------------------------------------------ rules
    def compile_rule(self, rule: Rule):
        if len(rule.body) == 1 and not rule.constraints:
            pred, args = rule.body[0]
            if pred not in self.static and all(_is_var(t) for t in args) and len(set(args)) == len(args):
                self.projections[pred].append(rule)   # emitted inline by the handler of `pred`
                return
        fluent_positions = [i for i, (p, _) in enumerate(rule.body) if p not in self.static]
        atom_vars = [{t for t in args if t.startswith("?")} for _, args in rule.body]
        if not fluent_positions:
            self.seeds.append(self.compile_join(rule, None, atom_vars))
        for i in fluent_positions:
            self.triggers_of[rule.body[i][0]].append(self.compile_join(rule, i, atom_vars))

    def compile_join(self, rule: Rule, trigger: int | None, atom_vars: list[set]) -> str:
        name = f"F{len(self.functions)}"
        fn = Function(name, "" if trigger is None else "a")
        self.functions.append(fn)
        names: dict[str, str] = {}

        def var(t):
            if t not in names:
                names[t] = f"v{len(names)}"
            return names[t]

        def term(t):
            return names[t] if _is_var(t) else repr(t)

        pending_constraints = list(rule.constraints)
        depth = 1
        # failing conditions not yet written; consecutive ones become one `if a or b ...:`, which
        # compiles faster than a statement each (the generated code's compilation dominates
        # grounding small tasks)
        checks: list[str] = []

        def flush_checks():
            if checks:
                fn.add(depth, f"if {' or '.join(checks)}: {'return' if depth == 1 else 'continue'}")
                checks.clear()

        def check_constraints():
            nonlocal pending_constraints
            if not pending_constraints:
                return
            ready = [c for c in pending_constraints if all(not _is_var(t) or t in names for t in c[:2])]
            pending_constraints = [c for c in pending_constraints if c not in ready]
            for a, b, equal in ready:
                checks.append(f"{term(a)} {'!=' if equal else '=='} {term(b)}")

        if trigger is not None:
            _, args = rule.body[trigger]
            targets = []
            for k, t in enumerate(args):
                if not _is_var(t):
                    targets.append(f"_{k}")
                    checks.append(f"_{k} != {t!r}")
                elif t in names:
                    targets.append(f"_{k}")
                    checks.append(f"_{k} != {names[t]}")
                else:
                    targets.append(var(t))
            if targets:
                fn.add(depth, f"{', '.join(targets)}{',' if len(targets) == 1 else ''} = a")
        check_constraints()
        order = self._join_order(rule, trigger, atom_vars)
        folded = set()
        for i, pos in enumerate(order):
            if pos in folded:
                continue
            pred, args = rule.body[pos]
            variables = atom_vars[pos]
            consts, eqs, key, value, key_terms, value_vars = [], [], [], [], [], []
            first_free: dict[str, int] = {}
            for k, t in enumerate(args):
                if t not in variables:
                    consts.append((k, t))
                elif t in names:
                    key.append(k)
                    key_terms.append(names[t])
                elif t in first_free:
                    eqs.append((k, first_free[t]))
                else:
                    first_free[t] = k
                    value.append(k)
                    value_vars.append(t)
            folds = ()
            if value and pred in self.static:
                folds = self._static_filters(rule, order[i + 1:], atom_vars, set(names), first_free)
                folded.update(j for j, _ in folds)
                folds = tuple(fold for _, fold in folds)
            spec = (pred, tuple(consts), tuple(eqs), tuple(key), tuple(value), folds)
            index = fn.use(self.index(spec))
            if not value:
                checks.append(f"{key_expr(key_terms) if key else '()'} not in {index}")
            else:
                flush_checks()
                target = ", ".join(var(t) for t in value_vars)
                if key:
                    fn.add(depth, f"for {target} in {index}.get({key_expr(key_terms)}, ()):")
                else:
                    fn.add(depth, f"for {target} in {index}:")
                depth += 1
            check_constraints()
        assert not pending_constraints, rule
        flush_checks()
        self.emit(fn, depth, rule.head, [term(t) for t in rule.head_args])
        return name

    def _static_filters(self, rule: Rule, later: list[int], atom_vars: list[set], bound: set,
                        first_free: dict[str, int]) -> list[tuple[int, tuple]]:
        """The static atoms that the join checks right after a loop over a static index, on the
        variables that the loop binds only, as (body position, (predicate, its terms as positions in
        the loop's atom or (None, constant)))): the loop's index leaves out the rows they reject, so
        that the join needs neither the checks nor the iterations they would reject. Typed domains
        check a type atom for every variable; in rovers p09 these are 30 of 150 checks."""
        new = set(first_free)
        filters = []
        for j in later:
            if not atom_vars[j] <= bound | new:
                break   # the next loop: what follows is checked deeper
            pred, args = rule.body[j]
            if pred in self.static and atom_vars[j] <= new:
                filters.append((j, (pred, tuple((first_free[t], None) if _is_var(t) else (None, t) for t in args))))
        return filters

    def _join_order(self, rule: Rule, trigger: int | None, atom_vars: list[set]) -> list[int]:
        """The body positions after the trigger, each time the cheapest by `_join_cost` given the
        variables bound so far (the first in body order among equals). An atom's cost changes only
        when one of its variables gets bound, so only those are estimated again."""
        body = rule.body
        bound = set(atom_vars[trigger]) if trigger is not None else set()
        remaining = [j for j in range(len(body)) if j != trigger]
        cost = {j: self._join_cost(body[j], atom_vars[j], bound) for j in remaining}
        order = []
        while remaining:
            pos = min(remaining, key=cost.__getitem__)
            remaining.remove(pos)
            order.append(pos)
            new = atom_vars[pos] - bound
            if new:
                bound |= new
                for j in remaining:
                    variables = atom_vars[j]
                    if not new.isdisjoint(variables):
                        cost[j] = _FILTER if variables <= bound else self._join_cost(body[j], variables, bound)
        return order

    def emit(self, fn: Function, depth: int, head: str, terms: list[str]):
        reached = fn.use(self.reached(head))
        atom = tuple_expr(terms) if terms else "()"
        if head in self.consumed:   # a call on each new atom compiles faster than its two statements
            fn.add(depth, f"if (h := {atom}) not in {reached}: {fn.use(self.arrival(head))}(h)")
        else:
            fn.add(depth, f"if (h := {atom}) not in {reached}: {reached}[h] = None")

    def add_projections(self, fn: Function, pred: str):
        rules = self.projections.get(pred)
        if not rules:
            return
        arity = len(rules[0].body[0][1])
        if arity:
            fn.add(1, f"{', '.join(f'a{k}' for k in range(arity))}{',' if arity == 1 else ''} = a")
        for rule in rules:
            position = {t: f"a{k}" for k, t in enumerate(rule.body[0][1])}
            self.emit(fn, 1, rule.head, [position[t] if _is_var(t) else repr(t) for t in rule.head_args])

    def _join_cost(self, atom, variables: set, bound: set) -> tuple:
        """Expected number of matches (static atoms: exact average; fluent ones: a guess), so that
        filters come first, then joins on bound variables, and products last. `variables`: the
        atom's."""
        pred, args = atom
        unbound = len(variables - bound)
        if not unbound:
            return _FILTER
        key = tuple([k for k, t in enumerate(args) if t in bound or t not in variables])
        if pred in self.static:
            consts = tuple([(k, t) for k, t in enumerate(args) if t not in variables])
            estimate = self._static_fanout(pred, consts, key)
        else:
            size = max(len(self.init.get(pred, ())), 10)
            estimate = 2.0 * unbound if key else float(size * unbound)
        return (estimate, not key, pred not in self.static)

    def _static_fanout(self, pred: str, consts: tuple, key: tuple) -> float:
        cache_key = (pred, consts, key)
        fanout = self.fanout_cache.get(cache_key)
        if fanout is None:
            rows = self.static[pred]
            if consts:
                rows = [r for r in rows if all(r[k] == c for k, c in consts)]
            distinct_keys = len(set(map(itemgetter(*key), rows))) if key else 1
            fanout = self.fanout_cache[cache_key] = len(rows) / max(1, distinct_keys)
        return fanout

    # ------------------------------------------------------------------ index maintenance
    def add_index_updates(self, fn: Function, pred: str):
        for spec in self.index_specs_of.get(pred, ()):
            _, consts, eqs, key, value, _ = spec   # fluent: nothing folded
            index = fn.use(self.indices[spec])
            conds = [f"a[{k}] == {c!r}" for k, c in consts] + [f"a[{k}] == a[{j}]" for k, j in eqs]
            key_e = key_expr([f"a[{k}]" for k in key]) if key else "()"
            if not value:
                stmt = f"{index}.add({key_e})"
            elif not key:
                stmt = f"{index}.append({key_expr([f'a[{k}]' for k in value])})"
            else:
                stmt = f"{index}[{key_e}].append({key_expr([f'a[{k}]' for k in value])})"
            if conds:
                fn.add(1, f"if {' and '.join(conds)}:")
                fn.add(2, stmt)
            else:
                fn.add(1, stmt)

    def build(self) -> tuple[list[Function], dict[str, str]]:
        """The generated functions, and the name of each predicate's handler."""
        for rule in self.rules:
            self.compile_rule(rule)
        handlers = {}
        for pred in self.pred_id:
            if pred in self.static or pred not in self.consumed:
                continue
            fn = Function(self.handler(pred), "a")
            handlers[pred] = fn.name
            self.add_index_updates(fn, pred)
            self.add_projections(fn, pred)
            for trigger in self.triggers_of.get(pred, ()):
                fn.add(1, f"{fn.use(trigger)}(a)")
            self.functions.append(fn)
        return self.functions, handlers

    def index_objects(self) -> dict:
        """Every index by name, those of static predicates filled (fluent ones fill as atoms come)."""
        objects = {}
        for spec, name in self.indices.items():
            pred, _, _, key, value, _ = spec
            if pred in self.static:
                objects[name] = _static_index(spec, self.static)
            else:
                objects[name] = set() if not value else [] if not key else defaultdict(list)
        return objects


def _getter(positions: tuple[int, ...]):
    """row -> its items at `positions` the way generated code writes keys: a scalar for one, else a tuple."""
    if not positions:
        return lambda row: ()
    return itemgetter(*positions)


def _static_index(spec: tuple, static: dict[str, list[tuple]]):
    """The index `spec` of a static predicate's rows, built here rather than by generated code: it is
    built once, and compiling a loader costs more than running it. The same contents, in the same
    order, as an index of a fluent predicate gets from its handler, less the rows that the folded
    static filters reject (see `_Compiler._static_filters`)."""
    pred, consts, eqs, key, value, folds = spec
    rows = static[pred]
    if consts or eqs:
        rows = [r for r in rows if all(r[k] == c for k, c in consts) and all(r[k] == r[j] for k, j in eqs)]
    for filter_pred, terms in folds:
        members = set(static[filter_pred])
        rows = [r for r in rows if tuple([c if k is None else r[k] for k, c in terms]) in members]
    if not value:
        return set(map(_getter(key), rows))
    if not key:
        return list(map(_getter(value), rows))
    index = defaultdict(list)
    key_of, value_of = _getter(key), _getter(value)
    for r in rows:
        index[key_of(r)].append(value_of(r))
    return index


def _arrival(reached: dict, handler, push):
    """What generated code calls on a new atom of a predicate that some rule reads: the atom is
    reached, and its handler is queued."""
    def arrive(atom):
        reached[atom] = None
        push((handler, atom))
    return arrive


def least_model(rules: list[Rule], static: dict[str, list[tuple]], init: dict[str, list[tuple]],
                debug_source: list | None = None) -> dict[str, dict[tuple, None]]:
    """Every atom derivable from `static` and `init` by `rules`: predicate -> args (dict keys, in
    order of discovery). Predicates in `static` must not occur in any head."""
    compiler = _Compiler(rules, static, init)
    functions, handler_names = compiler.build()
    if debug_source is not None:
        debug_source.append("".join(fn.source() for fn in functions))
    stack: list = []
    reached: dict[str, dict] = {p: {} for p in compiler.pred_id}
    for pred, rows in static.items():
        reached[pred] = dict.fromkeys(rows)
    namespace = {"push": stack.append, **compiler.index_objects()}
    namespace.update((compiler.reached(p), r) for p, r in reached.items())
    define(functions, "<datalog>", namespace)
    handlers = {pred: namespace[name] for pred, name in handler_names.items()}
    for pred, handler in handlers.items():
        namespace[compiler.arrival(pred)] = _arrival(reached[pred], handler, stack.append)
    for pred, rows in init.items():
        target = reached[pred]
        handler = handlers.get(pred)
        for args in rows:
            if args not in target:
                target[args] = None
                if handler is not None:
                    stack.append((handler, args))
    for seed in compiler.seeds:
        namespace[seed]()
    pop = stack.pop
    while stack:
        handler, args = pop()
        handler(args)
    return {p: r for p, r in reached.items() if not p.startswith("@join-")}
