"""`tamp check DOMAIN [PROBLEM]`: parse and check PDDL files, print what they declare.

Errors stop the command with exit code 31 (located, worded, at most --max-errors of them);
warnings (a feature used without its requirement, a problem naming another domain, ...)
are printed after the summary and become errors under --strict.
"""
from __future__ import annotations

import json
import sys

import click

from .. import exitcodes

SHOWN_NAMES = 8   # names listed per row of the summary table before "… N more"


# --------------------------------------------------------------------------- what the files declare


def _typed(items) -> list[dict]:
    return [{"name": t.name, "types": list(t.types)} for t in items]


def _signature(name: str, params) -> str:
    return f"{name}/{len(params)}"


def domain_summary(domain, path: str) -> dict:
    return {
        "file": path,
        "name": domain.name,
        "requirements": list(domain.requirements),
        "types": [{"name": t.name, "parents": list(t.parents)} for t in domain.types],
        "constants": _typed(domain.constants),
        "predicates": [{"name": p.name, "arity": p.arity, "parameters": _typed(p.params)} for p in domain.predicates],
        "functions": [{"name": f.name, "arity": f.arity, "type": f.type} for f in domain.functions],
        "actions": [{"name": a.name, "parameters": _typed(a.params)} for a in domain.actions],
        "axioms": [{"predicate": x.predicate, "parameters": _typed(x.params)} for x in domain.axioms],
        **({"tasks": [{"name": t.name, "parameters": _typed(t.params)} for t in domain.tasks],
            "methods": [{"name": m.name, "task": m.task} for m in domain.methods]} if hasattr(domain, "tasks") else {}),
    }


def _goal_atoms(formula) -> int:
    parts = getattr(formula, "parts", None)
    if parts is not None:
        return sum(_goal_atoms(p) for p in parts)
    for child in ("formula", "body"):
        if hasattr(formula, child):
            return _goal_atoms(getattr(formula, child))
    if hasattr(formula, "condition"):
        return _goal_atoms(formula.condition) + _goal_atoms(formula.consequence)
    return 1


def problem_summary(problem, path: str) -> dict:
    from ..lang.writer import write_expression, write_formula

    return {
        "file": path,
        "name": problem.name,
        "domain": problem.domain_name,
        "requirements": list(problem.requirements),
        "objects": _typed(problem.objects),
        "init": len(problem.init),
        "numeric_init": len(problem.numeric_init),
        "goal": write_formula(problem.goal, width=None),
        "goal_atoms": _goal_atoms(problem.goal),
        "metric": (f"{problem.metric.direction} {write_expression(problem.metric.expression)}"
                   if problem.metric else None),
    }


def counts(domain: dict | None, problem: dict | None) -> dict:
    out = {}
    if domain:
        out.update({k: len(domain[k]) for k in
                    ("requirements", "types", "constants", "predicates", "functions", "actions", "axioms")})
    if problem:
        out.update(objects=len(problem["objects"]), init=problem["init"], numeric_init=problem["numeric_init"],
                   goal_atoms=problem["goal_atoms"])
    return out


# --------------------------------------------------------------------------- printing


def _names(items: list[str]) -> str:
    shown = " ".join(items[:SHOWN_NAMES])
    if len(items) > SHOWN_NAMES:
        shown += f" … {len(items) - SHOWN_NAMES} more"
    return shown


def _table(rows: list[tuple[str, int | str, str]]):
    from rich.table import Table

    table = Table(show_header=True, header_style="bold")
    table.add_column("section")
    table.add_column("count", justify="right")
    table.add_column("contents", overflow="fold")
    for section, count, contents in rows:
        table.add_row(section, str(count), contents)
    return table


def _domain_rows(d: dict):
    return [
        ("requirements", len(d["requirements"]), " ".join(d["requirements"])),
        ("types", len(d["types"]), _names([t["name"] for t in d["types"]])),
        ("constants", len(d["constants"]), _names([c["name"] for c in d["constants"]])),
        ("predicates", len(d["predicates"]), _names([f"{p['name']}/{p['arity']}" for p in d["predicates"]])),
        ("functions", len(d["functions"]), _names([f"{f['name']}/{f['arity']}" for f in d["functions"]])),
        ("actions", len(d["actions"]), _names([f"{a['name']}/{len(a['parameters'])}" for a in d["actions"]])),
        ("axioms", len(d["axioms"]), _names([x["predicate"] for x in d["axioms"]])),
    ] + ([("tasks", len(d["tasks"]), _names([f"{t['name']}/{len(t['parameters'])}" for t in d["tasks"]])),
          ("methods", len(d["methods"]), _names([m["name"] for m in d["methods"]]))] if "tasks" in d else [])


def _problem_rows(p: dict):
    goal = p["goal"] if len(p["goal"]) <= 120 else p["goal"][:117] + "..."
    rows = [
        ("objects", len(p["objects"]), _names([o["name"] for o in p["objects"]])),
        ("init facts", p["init"], f"and {p['numeric_init']} numeric values" if p["numeric_init"] else ""),
        ("goal", p["goal_atoms"], goal),
    ]
    if p["requirements"]:
        rows.insert(0, ("requirements", len(p["requirements"]), " ".join(p["requirements"])))
    if p["metric"]:
        rows.append(("metric", "", p["metric"]))
    return rows


def print_summary(domain: dict, problem: dict | None, warnings):
    from rich.console import Console
    from rich.text import Text

    console = Console(highlight=False)
    # titles as plain Text: a file name may hold '[' that rich would read as markup
    console.print(Text(f"domain {domain['name']} ({domain['file']})", style="bold"))
    console.print(_table(_domain_rows(domain)))
    if problem:
        console.print(Text(f"problem {problem['name']} for domain {problem['domain']} ({problem['file']})",
                           style="bold"))
        console.print(_table(_problem_rows(problem)))
    for w in warnings:
        click.echo(w.render(), err=True)
    verdict = "ok" if not warnings else f"ok, {len(warnings)} warning{'s' if len(warnings) > 1 else ''}"
    click.echo(verdict)


def _json_report(domain, problem, diagnostics, ok: bool) -> str:
    return json.dumps({
        "ok": ok,
        "counts": counts(domain, problem),
        "domain": domain,
        "problem": problem,
        "errors": [d.to_json() for d in diagnostics if d.severity == "error"],
        "warnings": [d.to_json() for d in diagnostics if d.severity == "warning"],
    }, indent=2)


# --------------------------------------------------------------------------- the command


@click.command("check")
@click.argument("domain_file", metavar="DOMAIN", type=click.Path(exists=True, dir_okay=False))
@click.argument("problem_file", metavar="[PROBLEM]", required=False, type=click.Path(exists=True, dir_okay=False))
@click.option("--strict", is_flag=True, default=False, show_default="off",
              help="Treat warnings (missing requirements, a problem naming another domain, ...) as errors.")
@click.option("--json", "as_json", is_flag=True, default=False, show_default="off",
              help="Print a machine-readable report (counts, names, warnings, errors with file, line, column).")
@click.option("--max-errors", type=click.IntRange(min=1), default=10, show_default=True,
              help="Stop after this many errors.")
def command(domain_file, problem_file, strict, as_json, max_errors):
    """Parse and check a PDDL (or HDDL) domain, and a problem against it; print a summary."""
    from ..lang.detect import is_hddl
    from ..lang.errors import Diagnostic, Reporter, SourceError

    if is_hddl(domain_file) or (problem_file is not None and is_hddl(problem_file)):
        from ..htn.load import parse_htn_domain as parse_domain, parse_htn_problem as parse_problem
        from ..lang.hddl_checks import check_htn_domain as check_domain, check_htn_problem as check_problem
    else:
        from ..lang.checks import check_domain, check_problem
        from ..lang.parser import parse_domain, parse_problem

    reporter = Reporter(limit=max_errors, strict=strict)
    domain = problem = None
    try:
        domain_model = parse_domain(domain_file)
        domain = domain_summary(domain_model, domain_file)
        reporter.sources[str(domain_file)] = _text(domain_file)
        check_domain(domain_model, reporter)
        if problem_file is not None:
            problem_model = parse_problem(problem_file)
            problem = problem_summary(problem_model, problem_file)
            if not reporter.error_count:
                reporter.sources[str(problem_file)] = _text(problem_file)
                check_problem(domain_model, problem_model, reporter)
    except SourceError as exc:
        reporter.diagnostics.extend(exc.diagnostics)
    _add_source_lines(reporter.diagnostics)

    errors = [d for d in reporter.diagnostics if d.severity == "error"]
    warnings = [d for d in reporter.diagnostics if d.severity == "warning"]
    if as_json:
        click.echo(_json_report(domain, problem, reporter.diagnostics, ok=not errors))
        return exitcodes.INPUT_ERROR if errors else exitcodes.SUCCESS
    if errors:
        shown = list(errors)
        if len(errors) >= max_errors:
            shown.append(Diagnostic(None, f"stopped after {max_errors} errors; --max-errors N shows more",
                                    severity="note"))
        elif warnings:
            shown.append(Diagnostic(None, f"and {len(warnings)} warning{'s' if len(warnings) > 1 else ''}, "
                                          "shown once the errors are fixed", severity="note"))
        raise SourceError(shown)
    print_summary(domain, problem, warnings)
    return exitcodes.SUCCESS


def _add_source_lines(diagnostics):
    """Errors raised before the checks (wrong kind of file, bad bytes) come without their line."""
    from ..lang.errors import source_line

    texts = {}
    for d in diagnostics:
        if d.loc is not None and d.source_line is None:
            if d.loc.file not in texts:
                texts[d.loc.file] = _text(d.loc.file)
            d.source_line = source_line(texts[d.loc.file], d.loc.line) or None


def _text(path) -> str:
    """The text to quote lines from; "" for a vanished file, a pipe or a device (the parser has read it already)."""
    from ..lang import read_sources

    return read_sources(path).get(str(path), "")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(command())
