"""`tamp ground DOMAIN PROBLEM`: ground a task by relaxed reachability; print counts and timings."""
from __future__ import annotations

import json
import time
from pathlib import Path

import click

from .. import exitcodes


def _dump(task) -> str:
    derived = set(task.derived)
    lines = [f"; {len(task.facts)} facts"]
    lines += [f"{i:6d} {task.fact_name(i)}{'  [derived]' if i in derived else ''}"
              for i in range(len(task.facts))]
    lines.append(f"; {len(task.actions)} actions")
    for a in task.actions:
        names = [task.fact_name(f) for f in a.pre] + [f"(not {task.fact_name(f)})" for f in a.pre_neg]
        effects = [task.fact_name(f) for f in a.add] + [f"(not {task.fact_name(f)})" for f in a.delete]
        for ce in a.conditional:
            cond = [task.fact_name(f) for f in ce.condition] + [f"(not {task.fact_name(f)})" for f in ce.condition_neg]
            body = [task.fact_name(f) for f in ce.add] + [f"(not {task.fact_name(f)})" for f in ce.delete]
            effects.append(f"(when (and {' '.join(cond)}) (and {' '.join(body)}))")
        lines.append(f"{a.label} cost {a.cost}\n    pre: {' '.join(names)}\n    eff: {' '.join(effects)}")
    lines.append(f"; {len(task.axioms)} axioms")
    for ax in task.axioms:
        body = [task.fact_name(f) for f in ax.body] + [f"(not {task.fact_name(f)})" for f in ax.body_neg]
        lines.append(f"[layer {ax.layer}] {task.fact_name(ax.head)} <- {' '.join(body)}")
    return "\n".join(lines)


@click.command("ground")
@click.argument("domain", type=click.Path(exists=True, dir_okay=False))
@click.argument("problem", type=click.Path(exists=True, dir_okay=False))
@click.option("--json", "as_json", is_flag=True, default=False, show_default=True,
              help="Print counts and timings as one JSON object (for scripts).")
@click.option("--dump", is_flag=True, default=False, show_default=True,
              help="Also print every fact, ground action and axiom.")
@click.option("--strict", is_flag=True, default=False, show_default=True,
              help="Treat the checker's warnings as errors.")
@click.option("--keep-irrelevant", is_flag=True, default=False, show_default=True,
              help="Keep the facts and actions that cannot help reach the goal (taken out by default).")
def command(domain: str, problem: str, as_json: bool, dump: bool, strict: bool, keep_irrelevant: bool) -> int:
    """Ground PROBLEM of DOMAIN by relaxed reachability and print what came out.

    Counts: facts (reachable and not static; derived ones included), derived facts, ground
    actions, axioms and axiom layers, and the facts and actions taken out as irrelevant to the
    goal (nothing relevant reads the fact; the action has no effect that helps). Times (seconds)
    for each phase: parse, check, normalize, ground (reachability, instantiation, axiom layers,
    task building and the relevance pass).
    """
    from ..ground import GroundingStats, ground
    from ..lang import check, parse_domain, parse_problem

    clock = time.perf_counter
    t0 = clock()
    domain_model = parse_domain(domain)
    problem_model = parse_problem(problem)
    t1 = clock()
    sources = {path: Path(path).read_text(encoding="utf-8", errors="replace") for path in (domain, problem)}
    warnings = check(domain_model, problem_model, strict=strict, sources=sources)
    t2 = clock()
    stats = GroundingStats()
    task = ground(domain_model, problem_model, stats=stats, keep_irrelevant=keep_irrelevant)
    times = {"parse": t1 - t0, "check": t2 - t1, "normalize": stats.times["normalize"],
             "ground": stats.total_time - stats.times["normalize"]}
    counts = {"facts": stats.facts, "derived facts": stats.derived_facts, "actions": stats.actions,
              "axioms": stats.axioms, "axiom layers": stats.axiom_layers,
              "irrelevant facts": stats.irrelevant_facts, "irrelevant actions": stats.irrelevant_actions}
    if as_json:
        click.echo(json.dumps({
            "domain": domain, "problem": problem, "task": task.name,
            "counts": {k.replace(" ", "_"): v for k, v in counts.items()},
            "uses_costs": task.uses_costs,
            "times": {**times, "total": sum(times.values())},
            "ground_phases": stats.times,
            "relaxed": {"atoms": stats.relaxed_atoms, "actions": stats.relaxed_actions,
                        "action_schemas": stats.action_schemas, "axiom_schemas": stats.axiom_schemas},
            "warnings": [w.to_json() for w in warnings],
        }, indent=2))
    else:
        from rich.console import Console
        from rich.table import Table

        for w in warnings:
            click.echo(w.render(), err=True)
        table = Table(title=f"ground {task.name}", show_header=True)
        table.add_column("count")
        table.add_column("value", justify="right")
        for name, value in counts.items():
            table.add_row(name, str(value))
        table.add_row("action costs", "yes" if task.uses_costs else "no (unit)")
        phases = Table(show_header=True)
        phases.add_column("phase")
        phases.add_column("seconds", justify="right")
        for name, value in times.items():
            phases.add_row(name, f"{value:.3f}")
        phases.add_row("total", f"{sum(times.values()):.3f}", style="bold")
        console = Console()
        console.print(table)
        console.print(phases)
        if dump:
            click.echo(_dump(task))
    return exitcodes.SUCCESS
