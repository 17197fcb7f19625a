"""A small Datalog engine: the least model of positive rules, by semi-naive evaluation.

Relaxed reachability is such a model (see `reachability.py`). The engine compiles each rule
into Python source once, per body position, and runs it on every new atom of that
position's predicate ("trigger"): the new atom binds some variables, then the other body
atoms are joined in a precomputed order through hash indices keyed on the variables bound
so far, and the head is emitted. Generated code finds every index, reached set and
function as a global of its own namespace (see codegen.execute), so the inner loops do no
attribute lookup and allocate nothing but the tuples they emit. Rules that only project
one atom (`add(args) :- @action-i(params)`) are emitted inline by that atom's handler.

Semi-naive invariant: an atom is inserted into the indices of its predicate when it is
taken off the work stack, and only then fires its triggers, so each combination of body
atoms is joined when the last of them is processed, and never before all are known.
"""
from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass

from .codegen import Source, execute, key_expr, tuple_expr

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
        self.functions = Source()
        self.n_functions = 0
        self.consumed = {p for r in self.rules for p, _ in r.body}
        self.fanout_cache: dict[tuple, float] = {}
        self.projections: dict[str, list[Rule]] = defaultdict(list)

    # ------------------------------------------------------------------ names
    def reached(self, pred: str) -> str:
        return f"R{self.pred_id[pred]}"

    def handler(self, pred: str) -> str:
        return f"H{self.pred_id[pred]}"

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
        if not fluent_positions:
            self.seeds.append(self.compile_join(rule, None))
        for i in fluent_positions:
            self.triggers_of[rule.body[i][0]].append(self.compile_join(rule, i))

    def compile_join(self, rule: Rule, trigger: int | None) -> str:
        name = f"F{self.n_functions}"
        self.n_functions += 1
        src = self.functions
        names: dict[str, str] = {}

        def var(t):
            if t not in names:
                names[t] = f"v{len(names)}"
            return names[t]

        def term(t):
            return names[t] if _is_var(t) else repr(t)

        pending_constraints = list(rule.constraints)
        depth = 1

        def fail():
            return "return" if depth == 1 else "continue"

        def check_constraints():
            nonlocal pending_constraints
            ready = [c for c in pending_constraints if all(not _is_var(t) or t in names for t in c[:2])]
            pending_constraints = [c for c in pending_constraints if c not in ready]
            for a, b, equal in ready:
                op = "!=" if equal else "=="
                src.add(depth, f"if {term(a)} {op} {term(b)}: {fail()}")

        remaining = list(range(len(rule.body)))
        if trigger is None:
            src.add(0, f"def {name}():")
        else:
            src.add(0, f"def {name}(a):")
            remaining.remove(trigger)
            _, args = rule.body[trigger]
            targets, checks = [], []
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
                src.add(depth, f"{', '.join(targets)}{',' if len(targets) == 1 else ''} = a")
            for c in checks:
                src.add(depth, f"if {c}: return")
        check_constraints()
        while remaining:
            pos = min(remaining, key=lambda j: self._join_cost(rule.body[j], names))
            remaining.remove(pos)
            pred, args = rule.body[pos]
            consts, eqs, key, value, key_terms, value_vars = [], [], [], [], [], []
            first_free: dict[str, int] = {}
            for k, t in enumerate(args):
                if not _is_var(t):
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
            spec = (pred, tuple(consts), tuple(eqs), tuple(key), tuple(value))
            index = self.index(spec)
            if not value:
                src.add(depth, f"if {key_expr(key_terms) if key else '()'} not in {index}: {fail()}")
            else:
                target = ", ".join(var(t) for t in value_vars)
                if key:
                    src.add(depth, f"for {target} in {index}.get({key_expr(key_terms)}, ()):")
                else:
                    src.add(depth, f"for {target} in {index}:")
                depth += 1
            check_constraints()
        assert not pending_constraints, rule
        self.emit(src, depth, rule.head, [term(t) for t in rule.head_args])
        return name

    def emit(self, src: Source, depth: int, head: str, terms: list[str]):
        reached = self.reached(head)
        src.add(depth, f"h = {tuple_expr(terms) if terms else '()'}")
        src.add(depth, f"if h not in {reached}:")
        src.add(depth + 1, f"{reached}[h] = None")
        if head in self.consumed:
            src.add(depth + 1, f"push(({self.handler(head)}, h))")

    def projection_lines(self, pred: str) -> list[str]:
        rules = self.projections.get(pred)
        if not rules:
            return []
        src = Source()
        arity = len(rules[0].body[0][1])
        if arity:
            src.add(1, f"{', '.join(f'a{k}' for k in range(arity))}{',' if arity == 1 else ''} = a")
        for rule in rules:
            position = {t: f"a{k}" for k, t in enumerate(rule.body[0][1])}
            self.emit(src, 1, rule.head, [position[t] if _is_var(t) else repr(t) for t in rule.head_args])
        return src.lines

    def _join_cost(self, atom, names) -> tuple:
        """Expected number of matches (static atoms: exact average; fluent ones: a guess), so that
        filters come first, then joins on bound variables, and products last."""
        pred, args = atom
        unbound = len({t for t in args if _is_var(t) and t not in names})
        if not unbound:
            return (0.0, 0, 0)
        key = tuple(k for k, t in enumerate(args) if not _is_var(t) or t in names)
        if pred in self.static:
            consts = tuple((k, t) for k, t in enumerate(args) if not _is_var(t))
            estimate = self._static_fanout(pred, consts, key)
        else:
            size = max(len(self.init.get(pred, ())), 10)
            estimate = 2.0 * unbound if key else float(size * unbound)
        return (estimate, not key, pred not in self.static)

    def _static_fanout(self, pred: str, consts: tuple, key: tuple) -> float:
        cache_key = (pred, consts, key)
        fanout = self.fanout_cache.get(cache_key)
        if fanout is None:
            rows = [r for r in self.static[pred] if all(r[k] == c for k, c in consts)]
            keys = {tuple(r[k] for k in key) for r in rows}
            fanout = self.fanout_cache[cache_key] = len(rows) / max(1, len(keys))
        return fanout

    # ------------------------------------------------------------------ index maintenance
    def adder_lines(self, pred: str, depth: int) -> list[str]:
        lines = []
        for spec in self.index_specs_of.get(pred, ()):
            _, consts, eqs, key, value = spec
            index = self.indices[spec]
            conds = [f"a[{k}] == {c!r}" for k, c in consts] + [f"a[{k}] == a[{j}]" for k, j in eqs]
            key_e = key_expr([f"a[{k}]" for k in key]) if key else "()"
            if not value:
                stmt = f"{index}.add({key_e})"
            elif not key:
                stmt = f"{index}.append({key_expr([f'a[{k}]' for k in value])})"
            else:
                stmt = f"{index}[{key_e}].append({key_expr([f'a[{k}]' for k in value])})"
            if conds:
                lines.append("    " * depth + f"if {' and '.join(conds)}:")
                lines.append("    " * (depth + 1) + stmt)
            else:
                lines.append("    " * depth + stmt)
        return lines

    def build(self):
        for rule in self.rules:
            self.compile_rule(rule)
        src = Source()
        src.lines.extend(self.functions.lines)
        handlers = {}
        for pred in self.pred_id:
            if pred in self.static or pred not in self.consumed:
                continue
            name = self.handler(pred)
            handlers[pred] = name
            src.add(0, f"def {name}(a):")
            body = (self.adder_lines(pred, 1) + self.projection_lines(pred)
                    + [f"    {t}(a)" for t in self.triggers_of.get(pred, ())])
            src.lines.extend(body or ["    pass"])
        loaders = {}
        for pred in self.static:
            lines = self.adder_lines(pred, 2)
            if lines:
                name = loaders[pred] = f"L{self.pred_id[pred]}"
                src.add(0, f"def {name}(rows):")
                src.add(1, "for a in rows:")
                src.lines.extend(lines)
        src.add(0, "RESULT = {" + ", ".join(
            [f"'seeds': [{', '.join(self.seeds)}]"]
            + [f"'handlers': {{{', '.join(f'{p!r}: {h}' for p, h in handlers.items())}}}"]
            + [f"'loaders': {{{', '.join(f'{p!r}: {h}' for p, h in loaders.items())}}}"]) + "}")
        return "\n".join(src.lines) + "\n"

    def index_objects(self) -> dict:
        return {name: set() if not value else [] if not key else defaultdict(list)
                for (_, _, _, key, value), name in self.indices.items()}


def least_model(rules: list[Rule], static: dict[str, list[tuple]], init: dict[str, list[tuple]],
                debug_source: list | None = None) -> dict[str, dict[tuple, None]]:
    """Every atom derivable from `static` and `init` by `rules`: predicate -> args (dict keys, in
    order of discovery). Predicates in `static` must not occur in any head."""
    compiler = _Compiler(rules, static, init)
    source = compiler.build()
    if debug_source is not None:
        debug_source.append(source)
    stack: list = []
    reached: dict[str, dict] = {p: {} for p in compiler.pred_id}
    for pred, rows in static.items():
        reached[pred] = dict.fromkeys(rows)
    namespace = {"push": stack.append, **compiler.index_objects()}
    namespace.update((compiler.reached(p), r) for p, r in reached.items())
    made = execute(source, "<datalog>", namespace)
    for pred, loader in made["loaders"].items():
        loader(static[pred])
    handlers = made["handlers"]
    for pred, rows in init.items():
        target = reached[pred]
        handler = handlers.get(pred)
        for args in rows:
            if args not in target:
                target[args] = None
                if handler is not None:
                    stack.append((handler, args))
    for seed in made["seeds"]:
        seed()
    pop = stack.pop
    while stack:
        handler, args = pop()
        handler(args)
    return {p: r for p, r in reached.items() if not p.startswith("@join-")}
