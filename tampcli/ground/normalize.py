"""Normalisation: the typed model -> schemas whose conditions are conjunctions of literals.

What the grounder needs is a Datalog-like program, so every condition is reduced to
conjunctions of literals, the way Fast Downward's translator does it:

* negations are pushed down to atoms and `imply` becomes `or` (`lang.nnf`, shared with the
  stream evaluator), then quantified variables are renamed apart;
* `forall` in a condition (precondition, effect condition, axiom body, goal) becomes the
  negation of a new derived predicate `@forall-N(free vars) <- exists vars: not body`.
  We never expand a `forall` over the objects of its type: followed by the DNF below,
  expansion is exponential in the number of objects (miconic-fulladl), the axiom is linear.
  The static atoms conjoined with the forall go into the axiom too (projected on its free
  variables, `@relevant-N`), so it is instantiated only for bindings the condition can have;
* disjunctions are moved to the top (DNF) and split: an action becomes several variants that
  share its name and arguments, an axiom several rules with the same head, an effect
  several effects. When an action's DNF would exceed `DNF_LIMIT` conjunctions, each
  disjunctive conjunct is replaced by a new derived predicate `@or-N` instead;
* existential variables become extra parameters of the action / effect / axiom (they are
  not printed: `ActionSchema.args` has one term per declared parameter);
* `forall`/`when` effects become effects with their own parameters and a condition;
* every variable gets a static unary type literal (`@type:T`, or `@type:either:A:B`) whose
  extension is the objects of that type or any subtype (multiple inheritance included);
* `(= a b)` is not a fact: a positive equality between variables local to the schema is
  solved by substitution (so `(= ?s side1)` puts `side1` into the head or the arguments),
  what remains is a constraint literal with predicate `=` that the grounder checks on the
  binding;
* ground literals on static predicates are decided here.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass, field

from ..lang import model as m
from ..lang.errors import UnsupportedError
from ..lang.nnf import TRUE, Lit, NAnd, NOr, NQuant, conjoin, disjoin, free_variables, negate, nnf

EQUALITY = "="
TOTAL_COST = "total-cost"
TOTAL_TIME = "total-time"
# what a planner is told of a numeric task it cannot take (exit 34), and `tamp planners` says
NUMERIC_FLUENTS = ("numeric fluents are parsed and checked, but no tamp planner searches them yet, "
                   "only (increase (total-cost) ...) action costs (tamp planners)")
DNF_LIMIT = 64
TYPE_PREFIX = "@type:"
OBJECT_TYPE = TYPE_PREFIX + m.OBJECT
GOAL = "@goal"     # the derived predicate that stands for a goal that is not a conjunction of literals
FALSE = "@false"   # a fact that never holds: the goal of a task whose goal is contradictory


# --------------------------------------------------------------------------- the normalised schemas

@dataclass(frozen=True, slots=True)
class Literal:
    """An atom of the normal form (variables renamed apart), maybe negated."""
    predicate: str
    args: tuple[str, ...]
    negated: bool = False

    def negate(self) -> "Literal":
        return Literal(self.predicate, self.args, not self.negated)

    def substitute(self, sigma: dict[str, str]) -> "Literal":
        if not sigma:
            return self
        return Literal(self.predicate, tuple([sigma.get(a, a) for a in self.args]), self.negated)

    def __str__(self) -> str:
        text = f"({' '.join((self.predicate, *self.args))})"
        return f"(not {text})" if self.negated else text


@dataclass(frozen=True, slots=True)
class EffectSchema:
    """Add (`literal.negated` false) or delete `literal` for every binding of `params` (beyond the
    action's) that satisfies `condition`."""
    params: tuple[str, ...]
    condition: tuple[Literal, ...]
    literal: Literal


@dataclass(frozen=True, slots=True)
class ActionSchema:
    """An action with its precondition as a conjunction of literals, ready to be instantiated."""
    name: str
    args: tuple[str, ...]          # printed terms, one per declared parameter (variables or constants)
    params: tuple[str, ...]        # every variable the precondition binds (declared ones, then existentials)
    precondition: tuple[Literal, ...]
    effects: tuple[EffectSchema, ...]
    cost: m.NumExpr | None = None  # the total-cost increase; None: no increase
    loc: m.Loc | None = field(default=None, compare=False)


@dataclass(frozen=True, slots=True)
class AxiomSchema:
    """A derived-predicate rule with its body as a conjunction of literals."""
    predicate: str
    args: tuple[str, ...]          # head terms
    params: tuple[str, ...]        # every variable of the rule
    body: tuple[Literal, ...]
    loc: m.Loc | None = field(default=None, compare=False)


@dataclass(frozen=True)
class NormalTask:
    """The domain and problem in normal form: the grounder's input."""
    name: str
    objects: tuple[str, ...]
    actions: tuple[ActionSchema, ...]
    axioms: tuple[AxiomSchema, ...]
    goal: tuple[Literal, ...]                       # ground literals
    static_facts: dict[str, list[tuple[str, ...]]]  # static predicate (types included) -> its true tuples
    init: dict[str, list[tuple[str, ...]]]          # fluent predicate -> its initially true tuples
    fluents: frozenset[str]                         # predicates some effect changes
    derived: frozenset[str]                         # axiom heads (declared and generated)
    predicate_order: tuple[str, ...]                # fluent and derived predicates, declaration order first
    numeric_init: dict[tuple[str, tuple[str, ...]], int | float]
    uses_costs: bool

    def is_static(self, predicate: str) -> bool:
        """True for predicates no effect changes and no axiom derives (types included); false for
        the grounder's own `@` predicates."""
        if predicate in self.static_facts:
            return True
        return predicate not in self.fluents and predicate not in self.derived and not predicate.startswith("@")


# --------------------------------------------------------------------------- NNF -> DNF

# The NNF trees here are `lang.nnf`'s with `Literal` leaves: variables renamed apart, each
# quantifier's parameters under their fresh names (see `_Normalizer.literal_tree`).

def _dnf_size(node) -> int:
    if isinstance(node, Literal):
        return 1
    if isinstance(node, NAnd):
        size = 1
        for p in node.parts:
            size *= _dnf_size(p)
        return size
    if isinstance(node, NOr):
        return sum(_dnf_size(p) for p in node.parts)
    return _dnf_size(node.body)


def _dnf(node) -> list[tuple[tuple[str, ...], tuple[Literal, ...]]]:
    """Disjunction of (existential variables, conjunction of literals); no `forall` may remain."""
    if isinstance(node, Literal):
        return [((), (node,))]
    if isinstance(node, NAnd):
        result = [((), ())]
        for part in node.parts:
            conjuncts = _dnf(part)
            result = [(v1 + v2, l1 + l2) for v1, l1 in result for v2, l2 in conjuncts]
        return result
    if isinstance(node, NOr):
        return [c for p in node.parts for c in _dnf(p)]
    assert isinstance(node, NQuant) and not node.universal
    names = tuple([p.name for p in node.params])
    return [(names + v, lits) for v, lits in _dnf(node.body)]


# --------------------------------------------------------------------------- types

class TypeTable:
    """Objects of each type, with subtypes and multiple inheritance (a type may be declared
    several times with different parents: the parents accumulate)."""

    def __init__(self, domain: m.Domain, problem: m.Problem):
        self.parents: dict[str, set[str]] = {}
        for t in domain.types:
            self.parents.setdefault(t.name, set()).update(p for p in t.parents if p != t.name)
        objects: dict[str, tuple[str, ...]] = {}
        for o in (*domain.constants, *problem.objects):
            objects[o.name] = tuple(dict.fromkeys(objects.get(o.name, ()) + o.types))
        self.objects = tuple(objects)
        self.members: dict[str, list[str]] = {m.OBJECT: list(objects)}
        for name, types in objects.items():
            for t in self._closure(types):
                if t != m.OBJECT:
                    self.members.setdefault(t, []).append(name)

    def _closure(self, types) -> list[str]:
        seen: list[str] = []
        stack = list(types)
        while stack:
            t = stack.pop()
            if t not in seen:
                seen.append(t)
                stack.extend(self.parents.get(t, ()))
        return seen

    @staticmethod
    def predicate(types: tuple[str, ...]) -> str:
        if len(types) == 1:
            return TYPE_PREFIX + types[0]
        return TYPE_PREFIX + "either:" + ":".join(sorted(set(types)))

    def extension(self, types: tuple[str, ...]) -> list[str]:
        if len(types) == 1:
            return self.members.get(types[0], [])
        members = set()
        for t in types:
            members.update(self.members.get(t, ()))
        return [o for o in self.objects if o in members]


# --------------------------------------------------------------------------- the normaliser

def _where(loc) -> str:
    return f" at {loc}" if loc else ""


class _Normalizer:
    def __init__(self, domain: m.Domain, problem: m.Problem):
        self.domain = domain
        self.problem = problem
        self.types = TypeTable(domain, problem)
        self.fluents = self._changed_predicates(domain)
        self.derived = {a.predicate for a in domain.axioms}
        self.static_facts: dict[str, list[tuple[str, ...]]] = {}
        self.init: dict[str, list[tuple[str, ...]]] = {}
        for atom in problem.init:
            if atom.predicate in self.derived:
                continue  # derived facts are computed, never given
            table = self.init if atom.predicate in self.fluents else self.static_facts
            table.setdefault(atom.predicate, []).append(atom.args)
        for table in (self.init, self.static_facts):
            for pred, rows in table.items():
                table[pred] = list(dict.fromkeys(rows))
        self.static_sets = {p: set(rows) for p, rows in self.static_facts.items()}
        self.static_functions = {f.name for f in domain.functions} - {TOTAL_COST}
        self.numeric_init = {(n.fluent.name, n.fluent.args): n.value for n in problem.numeric_init}
        self.axioms: list[AxiomSchema] = []
        self.counter = itertools.count()
        self.projections: dict[tuple, str] = {}    # literal shape -> its projection predicate

    # ------------------------------------------------------------------ helpers
    @staticmethod
    def _changed_predicates(domain: m.Domain) -> set[str]:
        changed: set[str] = set()

        def walk(effect):
            if isinstance(effect, m.Atom):
                changed.add(effect.predicate)
            elif isinstance(effect, m.Not):
                changed.add(effect.formula.predicate)
            elif isinstance(effect, m.AndEffect):
                for p in effect.parts:
                    walk(p)
            elif isinstance(effect, (m.ForallEffect, m.WhenEffect)):
                walk(effect.body)

        for action in domain.actions:
            walk(action.effect)
        return changed

    def is_static(self, predicate: str) -> bool:
        # the grounder's own static predicates (types, `@relevant-N`) have their rows in static_sets
        return (predicate not in self.fluents and predicate not in self.derived
                and not predicate.startswith("@")) or predicate.startswith(TYPE_PREFIX) or predicate in self.static_sets

    def _bind(self, params, scope: dict, rename: dict) -> tuple[tuple[str, ...], dict]:
        """Fresh names for quantified variables (so no quantifier captures another's variable):
        (the names, the renaming for the quantifier's body); `scope` receives their types."""
        inner = dict(rename)
        fresh = []
        for p in params:
            v = f"{p.name}#{next(self.counter)}"
            inner[p.name] = v
            scope[v] = p.types
            fresh.append(v)
        return tuple(fresh), inner

    def _type_literal(self, var: str, types: tuple[str, ...]) -> Literal:
        pred = TypeTable.predicate(types)
        if pred not in self.static_facts:
            rows = [(o,) for o in self.types.extension(types)]
            self.static_facts[pred] = rows
            self.static_sets[pred] = set(rows)
        return Literal(pred, (var,))

    # ------------------------------------------------------------------ formulas -> NNF
    def literal_tree(self, formula, scope: dict, rename: dict):
        """`formula` in NNF, its atoms as `Literal`s and its quantified variables under fresh
        names; `scope` receives their types."""
        return self._rename(nnf(formula), scope, rename)

    def _rename(self, node, scope: dict, rename: dict):
        t = type(node)
        if t is Lit:
            atom = node.atom
            return Literal(atom.predicate, tuple([rename.get(a, a) for a in atom.args]), not node.positive)
        if t is NAnd or t is NOr:
            # nnf() has already flattened the tree and renaming keeps its shape
            return t(tuple([self._rename(p, scope, rename) for p in node.parts]))
        if t is NQuant:
            fresh, inner = self._bind(node.params, scope, rename)
            params = tuple([m.TypedName(v, scope[v]) for v in fresh])
            return NQuant(node.universal, params, self._rename(node.body, scope, inner))
        f = node.comparison
        raise UnsupportedError(f"numeric condition ({f.op} ...){_where(f.loc)}: {NUMERIC_FLUENTS}")

    def remove_forall(self, node, scope: dict, loc, context: tuple[NAnd, ...] = ()):
        """Every `forall` -> a negated new derived predicate; `context`: the conjunctions above
        `node` (their literals hold wherever `node` is read)."""
        if isinstance(node, Literal):
            return node
        if isinstance(node, NAnd):
            context += (node,)
            return conjoin([self.remove_forall(p, scope, loc, context) for p in node.parts])
        if isinstance(node, NOr):
            return disjoin([self.remove_forall(p, scope, loc, context) for p in node.parts])
        if not node.universal:
            return NQuant(False, node.params, self.remove_forall(node.body, scope, loc, context))
        free = tuple(free_variables(node))
        pred = f"@forall-{next(self.counter)}"
        body = NQuant(False, node.params, negate(node.body))
        relevant = self._relevant(free, context)
        if relevant:
            body = conjoin([*relevant, body])
        self.add_axiom(pred, free, body, scope, loc)
        return Literal(pred, free, negated=True)

    def _relevant(self, free: tuple[str, ...], context: tuple[NAnd, ...]) -> list[Literal]:
        """Static literals over the variables `free` that hold wherever the forall is read.

        The forall's axiom `@forall(free) <- exists vars: not body` is read only as `(not
        @forall(free))` next to the context, so it may as well assume the context: `A and not
        F` is `A and not (F and A)`. Without it, a free variable that the body binds only
        negatively (`(imply (at-pose ?b2 ?p2) (cfree ?b ?p ?b2 ?p2))` binds ?b ?p in no positive
        atom) is instantiated for every object of its type: n^2 axioms per at-pose fact with
        the hundreds of objects of a stream run. A context literal with other variables too
        (`(kin ?b ?q ?p)`) is replaced by its projection on `free`, a new static predicate, so
        that its other variables do not multiply the axiom's instances."""
        wanted = set(free)
        out = []
        for lit in (p for conjunction in context for p in conjunction.parts):
            if (not isinstance(lit, Literal) or lit.negated or lit.predicate == EQUALITY
                    or not self.is_static(lit.predicate) or not wanted.intersection(lit.args)):
                continue
            others = [a for a in lit.args if a.startswith("?") and a not in wanted]
            out.append(self._projection(lit, wanted) if others else lit)
        return out

    def _projection(self, lit: Literal, keep: set[str]) -> Literal:
        """`lit` projected on its variables in `keep`: a static literal true where `lit` can be."""
        kept = list(dict.fromkeys(a for a in lit.args if a in keep))
        # the shape of the literal, variables numbered by first occurrence: one predicate per shape
        numbers: dict[str, int] = {}
        for a in lit.args:
            if a.startswith("?"):
                numbers.setdefault(a, len(numbers))
        shape = (lit.predicate, tuple([numbers.get(a, a) for a in lit.args]), tuple([numbers[a] for a in kept]))
        pred = self.projections.get(shape)
        if pred is None:
            pred = self.projections[shape] = f"@relevant-{len(self.projections)}"
            rows: dict[tuple[str, ...], None] = {}
            for row in self.static_facts.get(lit.predicate, ()):
                binding: dict[str, str] = {}
                if len(row) == len(lit.args) and all(
                        binding.setdefault(a, v) == v if a.startswith("?") else a == v
                        for a, v in zip(lit.args, row)):
                    rows[tuple([binding[a] for a in kept])] = None
            self.static_facts[pred] = list(rows)
            self.static_sets[pred] = set(rows)
        return Literal(pred, tuple(kept))

    def limit_dnf(self, node, scope: dict, loc):
        """Keep the DNF below DNF_LIMIT conjunctions by moving disjunctive conjuncts into axioms."""
        if _dnf_size(node) <= DNF_LIMIT:
            return node
        if isinstance(node, NOr):
            return disjoin([self.limit_dnf(p, scope, loc) for p in node.parts])
        if isinstance(node, NQuant):
            return NQuant(False, node.params, self.limit_dnf(node.body, scope, loc))
        parts = []
        for p in node.parts:
            if _dnf_size(p) == 1:
                parts.append(p)
            else:
                free = tuple(free_variables(p))
                pred = f"@or-{next(self.counter)}"
                self.add_axiom(pred, free, p, scope, loc)
                parts.append(Literal(pred, free))
        return conjoin(parts)

    def condition(self, node, scope: dict, loc):
        """NNF tree -> list of (existential variables, literals)."""
        node = self.remove_forall(node, scope, loc)
        node = self.limit_dnf(node, scope, loc)
        return _dnf(node)

    # ------------------------------------------------------------------ conjunctions
    def resolve(self, literals, local: list[str]):
        """Solve equalities, decide static ground literals, drop duplicates.

        `local` lists the variables this conjunction may substitute, most preferred first as
        representatives; other variables (an action's, seen from its effects) only get
        constraints. Returns (substitution, literals) or None if the conjunction is false."""
        parent: dict[str, str] = {}

        def find(t):
            while parent.get(t, t) != t:
                t = parent[t]
            return t

        rest = []
        for lit in literals:
            if lit.predicate == EQUALITY and not lit.negated:
                a, b = find(lit.args[0]), find(lit.args[1])
                if a != b:
                    parent[a] = b
            else:
                rest.append(lit)
        sigma: dict[str, str] = {}
        constraints = []
        if parent:
            classes: dict[str, list[str]] = {}
            for t in dict.fromkeys([*parent, *parent.values()]):     # (a set's order is the hash seed's)
                classes.setdefault(find(t), []).append(t)
            rank = {v: i for i, v in enumerate(local)}
            for members in classes.values():
                members = sorted(set(members), key=lambda t: (t.startswith("?"), t in rank, rank.get(t, 0), t))
                consts = [t for t in members if not t.startswith("?")]
                if len(consts) > 1:
                    return None
                rep = members[0]
                for t in members[1:]:
                    if t in rank:
                        sigma[t] = rep
                    else:
                        constraints.append(Literal(EQUALITY, (rep, t)))
        out: dict[Literal, None] = {}
        for lit in rest:
            lit = lit.substitute(sigma)
            args = lit.args
            if lit.predicate == EQUALITY:
                a, b = args
                if a == b:
                    return None
                if not a.startswith("?") and not b.startswith("?"):
                    continue
            elif self.is_static(lit.predicate) and not any(a.startswith("?") for a in args):
                if (args in self.static_sets.get(lit.predicate, ())) == lit.negated:
                    return None
                continue
            out[lit] = None
        for lit in constraints:
            out[lit] = None
        for lit in out:
            if lit.negate() in out:
                return None
        return sigma, self._drop_redundant_object_types(list(out))

    @staticmethod
    def _drop_redundant_object_types(literals: list[Literal]) -> list[Literal]:
        bound = {a for lit in literals if not lit.negated and lit.predicate not in (EQUALITY, OBJECT_TYPE)
                 for a in lit.args}
        return [lit for lit in literals if lit.predicate != OBJECT_TYPE or lit.args[0] not in bound]

    # ------------------------------------------------------------------ axioms
    def add_axiom(self, predicate: str, head: tuple[str, ...], body, scope: dict, loc):
        self.derived.add(predicate)
        for exvars, lits in self.condition(body, scope, loc):
            local = list(dict.fromkeys([a for a in head if a.startswith("?")] + list(exvars)))
            typed = list(lits) + [self._type_literal(v, scope[v]) for v in local]
            resolved = self.resolve(typed, local)
            if resolved is None:
                continue
            sigma, body_lits = resolved
            args = tuple([sigma.get(a, a) for a in head])
            params = tuple(dict.fromkeys(v for v in local if v not in sigma))
            self.axioms.append(AxiomSchema(predicate, args, params, tuple(body_lits), loc))

    # ------------------------------------------------------------------ actions
    def action(self, action: m.Action) -> list[ActionSchema]:
        scope = {p.name: p.types for p in action.params}
        declared = [p.name for p in action.params]
        pre = self.condition(self.literal_tree(action.precondition, scope, {}), scope, action.loc)
        effects, cost = self.effects(action, scope)
        variants = []
        for exvars, lits in pre:
            local = declared + list(exvars)
            typed = list(lits) + [self._type_literal(v, scope[v]) for v in local]
            resolved = self.resolve(typed, local)
            if resolved is None:
                continue
            sigma, pre_lits = resolved
            params = tuple(dict.fromkeys(v for v in local if v not in sigma))
            ground_effects = []
            for eparams, conjuncts, literal in effects:
                for e_exvars, clits in conjuncts:
                    e_local = list(eparams) + list(e_exvars)
                    ctyped = [c.substitute(sigma) for c in clits] + [self._type_literal(v, scope[v]) for v in e_local]
                    e_resolved = self.resolve(ctyped, e_local)
                    if e_resolved is None:
                        continue
                    e_sigma, cond = e_resolved
                    lit = literal.substitute(sigma).substitute(e_sigma)
                    e_params = tuple(dict.fromkeys(v for v in e_local if v not in e_sigma))
                    ground_effects.append(EffectSchema(e_params, tuple(cond), lit))
            variant_cost = cost
            if cost is not None and sigma:
                variant_cost = _substitute_expr(cost, sigma)
            variants.append(ActionSchema(action.name, tuple([sigma.get(v, v) for v in declared]), params,
                                         tuple(pre_lits), tuple(ground_effects), variant_cost, action.loc))
        return variants

    def effects(self, action: m.Action, scope: dict):
        """Flatten the effect: [(params, DNF of the condition, literal)], and the cost expression."""
        flat = []
        costs = []

        def walk(effect, params, conds, rename, nested):
            if isinstance(effect, m.AndEffect):
                for p in effect.parts:
                    walk(p, params, conds, rename, nested)
            elif isinstance(effect, m.ForallEffect):
                fresh, inner = self._bind(effect.params, scope, rename)
                walk(effect.body, params + fresh, conds, inner, True)
            elif isinstance(effect, m.WhenEffect):
                walk(effect.body, params, conds + (self.literal_tree(effect.condition, scope, rename),), rename, True)
            elif isinstance(effect, (m.Atom, m.Not)):
                atom = effect if isinstance(effect, m.Atom) else effect.formula
                lit = Literal(atom.predicate, tuple([rename.get(a, a) for a in atom.args]), isinstance(effect, m.Not))
                flat.append((params, conjoin(conds) if conds else TRUE, lit))
            elif isinstance(effect, m.NumericEffect):
                if effect.fluent.name != TOTAL_COST or effect.fluent.args:
                    raise UnsupportedError(f"numeric effect ({effect.op} ({effect.fluent.name} ...)){_where(effect.loc)}"
                                           f" in action '{action.name}': {NUMERIC_FLUENTS}")
                if effect.op != "increase":
                    raise UnsupportedError(f"({effect.op} (total-cost) ...){_where(effect.loc)} in action "
                                           f"'{action.name}': only (increase (total-cost) ...) is supported")
                if nested:
                    raise UnsupportedError(f"(increase (total-cost) ...) inside forall/when{_where(effect.loc)} in "
                                           f"action '{action.name}': conditional action costs are not supported")
                costs.append(_rename_expr(effect.value, rename, self.static_functions, effect.loc))
            else:
                raise TypeError(f"not an effect: {effect!r}")

        walk(action.effect, (), (), {}, False)
        effects = [(params, self.condition(cond, scope, action.loc), lit) for params, cond, lit in flat]
        cost = None
        for c in costs:
            cost = c if cost is None else m.Arithmetic("+", (cost, c))
        return effects, cost

    # ------------------------------------------------------------------ goal
    def goal(self, goal: m.Formula) -> tuple[Literal, ...]:
        scope: dict = {}
        tree = self.literal_tree(goal, scope, {})
        parts = tree.parts if isinstance(tree, NAnd) else (tree,)
        literals = [p for p in parts if isinstance(p, Literal)]
        complex_parts = [p for p in parts if not isinstance(p, Literal)]
        if complex_parts:
            self.add_axiom(GOAL, (), conjoin(complex_parts), scope, goal.loc)
            literals.append(Literal(GOAL, ()))
        resolved = self.resolve(literals, [])
        if resolved is None:
            return (Literal(FALSE, ()),)
        return tuple(resolved[1])

    # ------------------------------------------------------------------ costs
    def uses_costs(self) -> bool:
        metric = self.problem.metric
        if metric is None:
            return self.domain.uses_action_costs
        expr = metric.expression
        if metric.direction == "minimize" and isinstance(expr, m.FunctionTerm) and not expr.args:
            if expr.name == TOTAL_COST:
                return True
            if expr.name == TOTAL_TIME:     # sequential plans: one step, one time unit (lang/checks.py warns)
                return False
        raise UnsupportedError(f"metric ({metric.direction} ...){_where(metric.loc)}: only "
                               "(:metric minimize (total-cost)) and (:metric minimize (total-time)) are supported")

    def run(self) -> NormalTask:
        uses_costs = self.uses_costs()
        actions = [v for a in self.domain.actions for v in self.action(a)]
        for d in self.domain.axioms:
            scope = {p.name: p.types for p in d.params}
            self.add_axiom(d.predicate, tuple(p.name for p in d.params), self.literal_tree(d.body, scope, {}),
                           scope, d.loc)
        goal = self.goal(self.problem.goal)
        declared = [p.name for p in self.domain.predicates]
        generated = sorted({a.predicate for a in self.axioms} - set(declared))
        order = tuple(p for p in (*declared, *generated) if p in self.fluents or p in self.derived)
        return NormalTask(
            name=self.problem.name, objects=self.types.objects, actions=tuple(actions), axioms=tuple(self.axioms),
            goal=goal, static_facts=self.static_facts, init=self.init, fluents=frozenset(self.fluents),
            derived=frozenset(self.derived), predicate_order=order, numeric_init=self.numeric_init,
            uses_costs=uses_costs)


def _rename_expr(expr, rename: dict, static_functions: set, loc):
    if isinstance(expr, m.Number):
        return expr
    if isinstance(expr, m.FunctionTerm):
        if expr.name not in static_functions:
            raise UnsupportedError(f"action cost ({expr.name} ...){_where(expr.loc or loc)}: a cost must be a "
                                   "number or a function that no action changes")
        return m.FunctionTerm(expr.name, tuple([rename.get(a, a) for a in expr.args]), expr.loc)
    if isinstance(expr, m.Arithmetic):
        return m.Arithmetic(expr.op, tuple(_rename_expr(e, rename, static_functions, loc) for e in expr.operands))
    raise TypeError(f"not a numeric expression: {expr!r}")


def _substitute_expr(expr, sigma: dict):
    if isinstance(expr, m.FunctionTerm):
        return m.FunctionTerm(expr.name, tuple([sigma.get(a, a) for a in expr.args]), expr.loc)
    if isinstance(expr, m.Arithmetic):
        return m.Arithmetic(expr.op, tuple(_substitute_expr(e, sigma) for e in expr.operands))
    return expr


def normalize(domain: m.Domain, problem: m.Problem) -> NormalTask:
    return _Normalizer(domain, problem).run()
