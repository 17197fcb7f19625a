"""Grounding: a parsed domain and problem -> the `Task` that planners search.

    from tampcli.ground import ground, GroundingStats
    stats = GroundingStats()
    task = ground(domain, problem, stats=stats)   # stats is optional; it is filled in place

The phases, each a module:
  normalize.py     model -> schemas whose conditions are conjunctions of literals (NNF, forall
                   -> axioms, DNF, existentials -> parameters, types -> static predicates)
  reachability.py  schemas -> Datalog program; its least model (datalog.py) is the set of
                   relaxed-reachable atoms, action and axiom instances
  instantiate.py   reachable instances -> raw ground actions and axioms, static facts decided
  stratify.py      layers of the derived predicates
  build.py         constant facts folded away, the rest numbered compactly -> Task
  relevance.py     what cannot help reach the goal taken out (keep_irrelevant=True keeps it)
  codegen.py       datalog.py and instantiate.py compile each schema into Python once per task
                   (functions that differ only in the globals they read share one compilation)

Until pruning is done, the task's actions are `ActionDraft` tuples; each action kept is made a
`GroundAction` once, at the end (task.made).

The result is deterministic (fact and action order do not depend on hash seeds): facts are
numbered by predicate in declaration order, then in order of discovery.

Raises `UnsupportedError` for numeric fluents other than total-cost action costs, and
`SourceError` for axioms that cannot be stratified.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from ..lang import model as m

if TYPE_CHECKING:   # the lifted HTN planner imports this package for normalize, not the ground task
    from .task import Task

__all__ = ["ground", "GroundingStats"]

PHASES = ("normalize", "reachability", "instantiate", "axioms", "build", "relevance")


@dataclass
class GroundingStats:
    """Counts and per-phase wall-clock seconds of one `ground` call."""
    facts: int = 0                 # non-constant facts in the task (derived ones included)
    derived_facts: int = 0
    actions: int = 0
    axioms: int = 0
    axiom_layers: int = 0
    action_schemas: int = 0        # normalised action variants (disjunctions split)
    axiom_schemas: int = 0         # normalised axiom rules (forall, goal and disjunction axioms included)
    relaxed_atoms: int = 0         # fluent and derived atoms in the relaxed-reachable model
    relaxed_actions: int = 0       # action instances in that model, before static folding
    irrelevant_facts: int = 0      # facts that nothing relevant to the goal reads, taken out
    irrelevant_actions: int = 0    # actions with no useful effect (or none at all), taken out
    times: dict[str, float] = field(default_factory=dict)

    @property
    def total_time(self) -> float:
        return sum(self.times.values())


def ground(domain: m.Domain, problem: m.Problem, stats: GroundingStats | None = None,
           keep_irrelevant: bool = False) -> Task:
    """Ground `problem` of `domain` by relaxed reachability (see the module docstring); unless
    `keep_irrelevant`, without the facts and actions that cannot matter for its goal."""
    # the phases are imported here: HTN grounding (tampcli/htn) imports this package for
    # normalize, datalog and task alone, and every `tamp plan` of an HDDL file would pay for the rest
    from .build import build_task
    from .instantiate import instantiate
    from .normalize import normalize
    from .reachability import explore
    from .relevance import prune_irrelevant
    from .stratify import layers
    from .task import made

    if stats is None:
        stats = GroundingStats()
    clock = time.perf_counter
    t0 = clock()
    normal = normalize(domain, problem)
    t1 = clock()
    model = explore(normal)
    t2 = clock()
    raw = instantiate(normal, model)
    t3 = clock()
    layer_of = layers(normal.axioms, normal.derived)
    t4 = clock()
    task = build_task(normal, raw, layer_of, drafts=True)
    t5 = clock()
    if not keep_irrelevant:
        task, (stats.irrelevant_facts, stats.irrelevant_actions, _) = prune_irrelevant(
            task, ascending=True, drafts=True)
    t6 = clock()
    task = made(task)
    t7 = clock()
    stats.times.update(zip(PHASES, (t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4 + t7 - t6, t6 - t5)))
    stats.facts = len(task.facts)
    stats.derived_facts = len(task.derived)
    stats.actions = len(task.actions)
    stats.axioms = len(task.axioms)
    stats.axiom_layers = len({ax.layer for ax in task.axioms})
    stats.action_schemas = len(normal.actions)
    stats.axiom_schemas = len(normal.axioms)
    stats.relaxed_atoms = len(raw.facts)
    stats.relaxed_actions = sum(len(model.get(f"@action-{i}", ())) for i in range(len(normal.actions)))
    return task
