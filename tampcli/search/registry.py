"""The one place where tamp's searches, heuristics and named configurations are named.

The command line's `--planner`/`--heuristic` choices and `tamp planners` come from here; a search
does not know which heuristic it runs, the registry and the driver (tampcli.search.run) put them
together and refuse, with UnsupportedError, a combination that cannot handle the task.

Three kinds of entry, each with a one-line description and its Capabilities:

* heuristic: `factory(task, cost_type="normal")` returns an object following the protocol of
  tampcli.search.heuristics (`evaluate(state)`, optional preferred operators, path dependence);
* search: `search(ctx: tampcli.search.context.SearchContext) -> SearchResult`, taking between
  `heuristics[0]` and `heuristics[1]` heuristics (None: any number) from `ctx.heuristics()`;
* configuration: a search with fixed heuristics and options (`--planner lama-first`), usable
  wherever a search name is.

Targets are "module:attribute" strings imported on first use, so listing planners imports nothing.

Plugin protocol. A third-party distribution adds planners with no change to tamp by declaring an
entry point in the group "tamp.planners" whose object is a function taking the Registry:

    # pyproject.toml of the plugin
    [project.entry-points."tamp.planners"]
    myplanner = "my_package.tamp_plugin:register"

    # my_package/tamp_plugin.py
    from tampcli.search.registry import Capabilities
    def register(registry):
        registry.add_heuristic("hmine", "my heuristic", "my_package.heuristic:MyHeuristic",
                               Capabilities(conditional_effects=False))
        registry.add_search("mysearch", "my search", "my_package.search:search", heuristics=(1, 1))
        registry.add_configuration("my-config", "my search with h_FF", search="mysearch",
                                   heuristics=("hff",), options={"preferred": True})

A plugin that fails to load is reported as a warning (`registry.plugin_errors`) and skipped;
a plugin may not replace a built-in name.
"""
from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

from ..lang.errors import UnsupportedError, UsageError
from .spec import format_value, parse_call

ENTRY_POINT_GROUP = "tamp.planners"


@dataclass(frozen=True)
class Capabilities:
    """What a planner or heuristic handles; a planner refuses a task needing more (exit 34)."""
    action_costs: bool = True          # takes action costs into account (else treats every action as cost 1)
    conditional_effects: bool = True
    axioms: bool = True                # derived predicates
    admissible: bool = False           # heuristic: never overestimates the optimal cost
    preferred_operators: bool = False  # heuristic: computes preferred (helpful) operators
    optimal: bool = False              # search: cost-optimal plans given admissible heuristics
    complete: bool = True              # search: finds a plan if one exists, and proves unsolvability
    anytime: bool = False              # search: goes on improving its plan until stopped

    def summary(self, kind: str) -> str:
        if kind == "heuristic":
            flags = [("admissible", self.admissible), ("preferred ops", self.preferred_operators)]
        else:
            flags = [("optimal", self.optimal), ("complete", self.complete), ("anytime", self.anytime)]
        return ", ".join(name for name, on in flags if on) or "-"


@dataclass(frozen=True)
class Entry:
    """One registered search, heuristic or configuration: its name, one-line description, target and capabilities."""
    kind: str                          # "search" | "heuristic" | "configuration"
    name: str
    description: str
    target: str | Callable | None      # "module:attribute", the object itself, or None (configuration)
    capabilities: Capabilities = Capabilities()
    heuristics: tuple[int, int | None] = (0, 0)   # search: how many heuristics it takes
    default_heuristics: tuple[str, ...] = ()       # search: used when --heuristic is not given
    search: str | None = None          # configuration: the search it runs ...
    heuristic_names: tuple[str, ...] = ()          # ... with these heuristics
    options: dict[str, Any] = field(default_factory=dict)   # ... and these SearchOptions fields
    origin: str = "tamp"               # "tamp" or the entry point that registered it
    arguments: tuple[str, ...] = ()    # heuristic: the keyword arguments its factory takes (`-H 'h(k=v)'`)

    def load(self) -> Callable:
        if not isinstance(self.target, str):
            return self.target
        module, _, attribute = self.target.partition(":")
        return getattr(importlib.import_module(module), attribute)


class Registry:
    def __init__(self, builtins: bool = True):
        self.entries: dict[str, Entry] = {}
        self.plugin_errors: list[str] = []
        self._origin = "tamp"
        self._plugins_loaded = False
        if builtins:
            _builtins(self)

    # ------------------------------------------------------------------ adding
    def add(self, entry: Entry) -> Entry:
        existing = self.entries.get(entry.name)
        if existing is not None:
            raise ValueError(f"planner name {entry.name!r} is already registered by {existing.origin}")
        self.entries[entry.name] = entry
        return entry

    def add_heuristic(self, name: str, description: str, target, capabilities: Capabilities = Capabilities(),
                      arguments: tuple[str, ...] = ()):
        return self.add(Entry("heuristic", name, description, target, capabilities, origin=self._origin,
                              arguments=tuple(arguments)))

    def add_search(self, name: str, description: str, target, capabilities: Capabilities = Capabilities(),
                   heuristics: tuple[int, int | None] = (1, 1), default_heuristics: tuple[str, ...] = ("hff",)):
        if heuristics[0] == 0:
            default_heuristics = ()
        return self.add(Entry("search", name, description, target, capabilities, heuristics,
                              tuple(default_heuristics), origin=self._origin))

    def add_configuration(self, name: str, description: str, search: str, heuristics: tuple[str, ...] = (),
                          options: dict | None = None):
        """A named combination; its capabilities are what its search and heuristics allow together
        (see configuration_capabilities)."""
        return self.add(Entry("configuration", name, description, None, search=search,
                              heuristic_names=tuple(heuristics), options=dict(options or {}), origin=self._origin))

    def load_plugins(self) -> None:
        """Register every installed plugin; done on the first lookup a built-in name cannot answer and
        before any listing, so naming a built-in planner never scans the installed packages."""
        if self._plugins_loaded:
            return
        self._plugins_loaded = True
        from importlib.metadata import entry_points

        for ep in entry_points(group=ENTRY_POINT_GROUP):
            self._origin = f"plugin {ep.name} ({ep.value})"
            try:
                ep.load()(self)
            except Exception as exc:  # a broken plugin must not break tamp
                self.plugin_errors.append(f"planner plugin {ep.name!r} ({ep.value}) failed to load: {exc}")
            finally:
                self._origin = "tamp"

    # ------------------------------------------------------------------ looking up
    def of_kind(self, kind: str) -> list[Entry]:
        self.load_plugins()
        return [e for e in self.entries.values() if e.kind == kind]

    def get(self, name: str, kinds: tuple[str, ...] = ("search", "configuration", "heuristic")) -> Entry:
        entry = self.entries.get(name)
        if entry is None:
            self.load_plugins()
            entry = self.entries.get(name)
        if entry is not None and entry.kind in kinds:
            return entry
        names = [e.name for e in self.entries.values() if e.kind in kinds]
        what = "heuristic" if kinds == ("heuristic",) else "planner"
        import difflib

        close = difflib.get_close_matches(name, names, n=3)
        hint = f"; did you mean {' or '.join(close)}?" if close else ""
        # the name may well be the broken plugin's
        broken = "".join(f"\n  note: {message}" for message in self.plugin_errors)
        raise UsageError(f"unknown {what} {name!r}{hint} (`tamp planners` lists them: {', '.join(sorted(names))})"
                         + broken)

    def resolve(self, planner: str, heuristics: tuple[str, ...] = ()) -> tuple[Entry, list[Entry], dict]:
        """(search entry, heuristic entries, option overrides) for a planner name and --heuristic names."""
        entry = self.get(planner, ("search", "configuration"))
        options: dict = {}
        if entry.kind == "configuration":
            if heuristics:
                raise UsageError(f"configuration {planner!r} fixes its heuristics "
                                 f"({', '.join(entry.heuristic_names) or 'none'}); drop --heuristic")
            options = dict(entry.options)
            heuristics = entry.heuristic_names
            entry = self.get(entry.search, ("search",))
        least, most = entry.heuristics
        if not heuristics:
            heuristics = entry.default_heuristics
        if len(heuristics) < least or (most is not None and len(heuristics) > most):
            wanted = f"exactly {least}" if least == most else f"{least} to {most if most is not None else 'any'}"
            raise UsageError(f"search {entry.name!r} takes {wanted} heuristic(s), got {len(heuristics)}")
        return entry, [self.heuristic(h) for h in heuristics], options

    def heuristic(self, written: str) -> Entry:
        """A heuristic by name, or with arguments for its factory: `learned(model=h.json)`."""
        name, arguments = parse_call(written, "heuristic")
        entry = self.get(name, ("heuristic",))
        if arguments is None:
            return entry
        accepted = set(entry.arguments)
        unknown = sorted(set(arguments) - accepted)
        if unknown:
            takes = f"takes {', '.join(sorted(accepted))}" if accepted else "takes no arguments"
            raise UsageError(f"heuristic {entry.name!r} {takes}, not {', '.join(unknown)}")
        import functools

        return replace(entry, target=functools.partial(entry.load(), **arguments))

    def refuse_overrides(self, planner: str, options: dict) -> None:
        """A configuration's options are what it is: an option saying otherwise (None: not given) is
        a UsageError rather than being overridden in silence."""
        entry = self.get(planner, ("search", "configuration"))
        if entry.kind != "configuration":
            return
        for key, value in options.items():
            if value is not None and key in entry.options and entry.options[key] != value:
                raise UsageError(f"configuration {planner!r} fixes {key}={format_value(entry.options[key])}; "
                                 f"name its search to choose {key} yourself (`tamp planners` shows it)")

    def configuration_capabilities(self, entry: Entry) -> Capabilities:
        """What a configuration can do: the weakest of its search and heuristics."""
        if entry.kind != "configuration":
            return entry.capabilities
        search, heuristics, options = self.resolve(entry.name)
        caps = [search.capabilities, *(h.capabilities for h in heuristics)]
        admissible = all(h.capabilities.admissible for h in heuristics)
        unit_weight = options.get("weight", 1) == 1 and options.get("cost_type", "normal") == "normal"
        return Capabilities(
            action_costs=all(c.action_costs for c in caps),
            conditional_effects=all(c.conditional_effects for c in caps),
            axioms=all(c.axioms for c in caps),
            optimal=search.capabilities.optimal and admissible and unit_weight,
            complete=search.capabilities.complete or bool(options.get("fallback")),
            anytime=search.capabilities.anytime,
        )

    def refuse_unsupported(self, task, entries: list[Entry]) -> None:
        """UnsupportedError naming the first feature of `task` that one of `entries` cannot handle."""
        features = []
        if task.has_conditional_effects:
            example = next(a for a in task.actions if a.conditional)
            features.append(("conditional_effects", f"conditional effects (e.g. in {example.label})"))
        if task.has_axioms:
            features.append(("axioms", "derived predicates (axioms)"))
        for entry in entries:
            for capability, words in features:
                if not getattr(entry.capabilities, capability):
                    alternatives = ", ".join(e.name for e in self.of_kind(entry.kind)
                                             if getattr(e.capabilities, capability)
                                             and e.capabilities.admissible == entry.capabilities.admissible)
                    hint = f"; {entry.kind}s that support them: {alternatives}" if alternatives else ""
                    raise UnsupportedError(f"{entry.kind} {entry.name!r} does not support {words}, "
                                           f"which task {task.name!r} uses{hint}")



def _builtins(r: Registry) -> None:
    H = "tampcli.search.heuristics."
    S = "tampcli.search."
    r.add_heuristic("blind", "0 at goal states, the cheapest action cost elsewhere", H + "blind:Blind",
                    Capabilities(admissible=True))
    r.add_heuristic("goalcount", "number of unsatisfied goal literals", H + "goalcount:GoalCount",
                    Capabilities(action_costs=False))
    r.add_heuristic("hmax", "h_max: costliest goal in the delete relaxation", H + "hmax:HMax",
                    Capabilities(admissible=True))
    r.add_heuristic("hadd", "h_add: sum of the goals' relaxed costs", H + "hadd:HAdd")
    r.add_heuristic("hff", "h_FF: cost of a relaxed plan, with preferred operators", H + "hff:HFF",
                    Capabilities(preferred_operators=True))
    r.add_heuristic("lmcut", "LM-cut: action landmarks by h_max cuts (Helmert & Domshlak)", H + "lmcut:LMCut",
                    Capabilities(admissible=True))
    r.add_heuristic("lmcount", "landmark count: relaxed-planning-graph landmarks with orderings (LAMA); "
                    "factory=zg (default) or rhw", H + "lmcount:LandmarkCount", arguments=("factory",))
    # trained by `tamp learn --heuristic` (a driver, tampcli.learn); imported only when named
    r.add_heuristic("learned", "h_FF plus a correction learned on a domain's solved problems: "
                    "-H 'learned(model=h.json)'", "tampcli.learn.heuristic:LearnedHeuristic",
                    Capabilities(preferred_operators=True), arguments=("model",))

    r.add_search("astar", "A*: f = g + h, optimal with an admissible heuristic", S + "astar:astar",
                 Capabilities(optimal=True), default_heuristics=("lmcut",))
    r.add_search("wastar", "weighted A*: f = g + W*h (--weight, default 5; --lazy for lazy)",
                 S + "astar:weighted_astar", heuristics=(1, None))
    r.add_search("gbfs", "greedy best-first search, eager (--lazy for lazy), several heuristics alternate",
                 S + "gbfs:greedy", heuristics=(1, None))
    r.add_search("lazy-gbfs", "lazy greedy best-first search (evaluates states when expanded)",
                 S + "lazy:lazy_greedy", heuristics=(1, None))
    r.add_search("lazy-wastar", "lazy weighted A* (--weight, default 5)", S + "lazy:lazy_wastar",
                 heuristics=(1, None))
    r.add_search("ehc", "enforced hill climbing (FF); incomplete", S + "ehc:enforced_hill_climbing",
                 Capabilities(complete=False))
    r.add_search("bfs", "breadth-first search, no heuristic: fewest steps", S + "bfs:breadth_first",
                 Capabilities(action_costs=False), heuristics=(0, 0))
    r.add_search("iterated", "LAMA's anytime schedule: lazy greedy, then lazy weighted A* with W = 5, 3, 2, 1",
                 S + "lama:iterated", Capabilities(anytime=True), heuristics=(1, None))

    r.add_configuration("lama", "LAMA 2011: anytime, h_FF + landmark count, preferred operators",
                        "iterated", ("hff", "lmcount"), {"preferred": True})
    r.add_configuration("seq-sat-lama-2011", "lama under Fast Downward's other name for it",
                        "iterated", ("hff", "lmcount"), {"preferred": True})
    r.add_configuration("lama-first", "LAMA's first iteration: lazy greedy h_FF + landmark count, preferred ops",
                        "lazy-gbfs", ("hff", "lmcount"), {"preferred": True, "cost_type": "one",
                                                          "reopen_closed": False})
    r.add_configuration("seq-sat-ff", "lazy greedy h_FF with preferred operators", "lazy-gbfs", ("hff",),
                        {"preferred": True, "cost_type": "one"})
    r.add_configuration("ff", "FF: enforced hill climbing with h_FF and helpful actions, then greedy "
                        "best-first search if it fails", "ehc", ("hff",),
                        {"preferred": True, "cost_type": "one", "fallback": True})
    r.add_configuration("seq-opt-lmcut", "A* with LM-cut: optimal", "astar", ("lmcut",))
    r.add_configuration("seq-opt-hmax", "A* with h_max: optimal, supports every feature", "astar", ("hmax",))
    r.add_configuration("seq-opt-blind", "uniform-cost search (A* with blind): optimal", "astar", ("blind",))


_registry: Registry | None = None


def registry() -> Registry:
    """The registry with tamp's own entries and (loaded on demand) every installed plugin's, built once."""
    global _registry
    if _registry is None:
        _registry = Registry()
    return _registry
