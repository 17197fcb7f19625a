"""`tamp planners`: the registry's searches, heuristics and named configurations, with capabilities."""
from __future__ import annotations

import json

import click

KINDS = (("configuration", "Configurations (--planner NAME)"), ("search", "Searches (--planner NAME)"),
         ("heuristic", "Heuristics (--heuristic NAME)"))


def _supports(caps) -> str:
    """The task features it handles, in words; "-" for none."""
    features = [("costs", caps.action_costs), ("cond. effects", caps.conditional_effects), ("axioms", caps.axioms)]
    return ", ".join(name for name, on in features if on) or "-"


@click.command("planners")
@click.option("--json", "as_json", is_flag=True, default=False, help="Print the registry as JSON (for scripts).")
def command(as_json: bool) -> int:
    """List every registered planner: configurations, searches and heuristics, with what they support.

    Third-party packages add entries through the `tamp.planners` entry-point group
    (see tampcli/search/registry.py for the protocol).
    """
    from ..search.registry import registry

    from ..search.spec import format_planner
    from .llm_options import register_llm_planner
    from .saycan_plan import register_saycan_planner

    reg = registry()
    register_llm_planner(reg)
    register_saycan_planner(reg)
    if as_json:
        out = []
        for kind, _ in KINDS:
            for e in reg.of_kind(kind):
                caps = reg.configuration_capabilities(e)
                item = {"kind": kind, "name": e.name, "description": e.description, "origin": e.origin,
                        "capabilities": caps.__dict__}
                if kind == "configuration":
                    item.update(search=e.search, heuristics=list(e.heuristic_names), options=e.options,
                                expression=format_planner(e.search, e.heuristic_names, e.options))
                out.append(item)
        for kind, name, description, properties in _other_planners():
            out.append({"kind": kind, "name": name, "description": description, "properties": properties})
        click.echo(json.dumps(out, indent=2))
        return 0

    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    console = Console(highlight=False)
    for kind, title in KINDS:
        table = Table(title=title, title_justify="left", title_style="bold", expand=False)
        table.add_column("name", style="cyan", no_wrap=True)
        table.add_column("description", ratio=3)
        table.add_column("supports", ratio=1)
        table.add_column("properties", ratio=1)
        for e in reg.of_kind(kind):
            caps = reg.configuration_capabilities(e)
            description = e.description + ("" if e.origin == "tamp" else f" [{e.origin}]")
            if kind == "configuration":
                description += f"\n[dim]= {format_planner(e.search, e.heuristic_names, e.options)}[/dim]"
            table.add_row(e.name, description, _supports(caps),
                          caps.summary("heuristic" if kind == "heuristic" else "search"))
        console.print(table)
    titles = {"htn": "HTN planners (HDDL input, --planner NAME)", "stream": "Stream algorithms (--algorithm NAME)",
              "motion": "Motion planners (robot problems, --motion-planner NAME; OMPL, and the "
                        "optimisers, also as --smooth NAME)",
              "model": "Language models acting in a robot scene (tamp policy INSTRUCTION --scene SCENE.json)"}
    others = _other_planners()
    for kind, title in titles.items():
        table = Table(title=title, title_justify="left", title_style="bold", expand=False)
        table.add_column("name", style="cyan", no_wrap=True)
        table.add_column("description", ratio=3)
        table.add_column("properties", ratio=1)
        for k, name, description, properties in others:
            if k == kind:
                table.add_row(name, description, properties)
        console.print(table)
        if not table.rows and kind == "motion":
            console.print(escape("none: OMPL's Python bindings are not installed (pip install 'tamp[robot]')"),
                          soft_wrap=True)
    from ..ground.normalize import NUMERIC_FLUENTS

    console.print(NUMERIC_FLUENTS.replace(" (tamp planners)", "") + ": a task with others exits 34, naming the first",
                  soft_wrap=True)
    from ..search.heuristics import kernel

    if kernel.available():
        console.print("hmax, hadd, hff and lmcut run compiled (tampcli/search/heuristics/*.c)")
    else:
        why = ("TAMP_PURE_PYTHON is set" if kernel.Exploration and kernel.LMCut
               else "tamp was built without a C compiler")
        console.print(f"hmax, hadd, hff and lmcut run their Python code ({why}): "
                      "same results, several times slower")
    for message in reg.plugin_errors:
        click.echo(f"warning: {message}", err=True)
    return 0


def _other_planners() -> list[tuple[str, str, str, str]]:
    """(kind, name, description, properties) of the HTN planners and the PDDLStream algorithms."""
    from ..htn.planners import AUTO, GROUND_PROBE_AT, LIFTED_PORTFOLIO, OBSERVED_PORTFOLIO, PLANNERS, PORTFOLIOS
    from ..streams.algorithms import ALGORITHMS

    before, after, total, partial = (", ".join(name for name, *_ in turns) for turns in (
        LIFTED_PORTFOLIO[:GROUND_PROBE_AT], LIFTED_PORTFOLIO[GROUND_PROBE_AT:], PORTFOLIOS[True], PORTFOLIOS[False]))
    probe = f", a short grounding with htn-dfs, {after}" if after else ", a short grounding with htn-dfs"
    first = OBSERVED_PORTFOLIO[0][0]
    portfolio = (f"portfolio: {before}{probe} on total-order domains ({first} first for a short turn where "
                 "the initial state needs more action landmarks than it lacks goal atoms), "
                 f"then grounded: {total} (total order), "
                 f"else {partial}; each with a share of the time")
    rows = [("htn", AUTO, portfolio, "default")]
    for p in PLANNERS:
        properties = ", ".join(w for w, on in (("partial order", p.partial_order), ("complete", p.complete)) if on)
        rows.append(("htn", p.name, p.description, properties or "total order"))
    rows.extend(("stream", a.name, a.description, "") for a in ALGORITHMS.values())
    from .policy_command import MODES

    rows.extend(("model", name, description, "") for name, description in MODES)
    from ..lang.errors import UnsupportedError

    try:
        from ..geometry.motion import MotionSettings, motion_planners, planner_options

        default = MotionSettings().planner
        rows.extend(("motion", name, description, "default" if name == default else planner_options(name))
                    for name, description in motion_planners().items())
    except (ImportError, UnsupportedError):     # the robot extra (ompl) is not installed: none to list
        pass
    return rows
