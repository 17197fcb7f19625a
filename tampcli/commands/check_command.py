"""`tamp check DOMAIN [PROBLEM]`: parse and check PDDL files, print what they declare.

Beside a PDDLStream or robot domain it checks the stream file, the stream code's names and
the scene file too (stream_check.py); a stream file or a scene file may be checked alone.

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


def _stream_rows(s: dict):
    return [
        ("streams", len(s["streams"]), _names([x["name"] for x in s["streams"]])),
        ("functions", len(s["functions"]), _names(s["functions"])),
        ("predicates", len(s["predicates"]), _names(s["predicates"])),
        ("rules", s["rules"], ""),
    ] + ([("optimizers", len(s["optimizers"]), _names(s["optimizers"]))] if s["optimizers"] else [])


def _scene_rows(s: dict):
    robots = s.get("robots", [s["robot"]])
    return [("robots" if len(robots) > 1 else "robot", len(robots), " ".join(robots))] + [
        (key, len(s[key]), _names(s[key])) for key in ("fixed", "movable", "surfaces", "regions")]


def print_summary(domain: dict | None, problem: dict | None, warnings, streams: dict | None = None,
                  scene: dict | None = None, checked: list[str] = ()):
    from rich.console import Console
    from rich.text import Text

    console = Console(highlight=False)
    # titles as plain Text: a file name may hold '[' that rich would read as markup
    if domain:
        console.print(Text(f"domain {domain['name']} ({domain['file']})", style="bold"))
        console.print(_table(_domain_rows(domain)))
    if problem:
        console.print(Text(f"problem {problem['name']} for domain {problem['domain']} ({problem['file']})",
                           style="bold"))
        console.print(_table(_problem_rows(problem)))
    if streams:
        console.print(Text(f"stream file {streams['name']} ({streams['file']})", style="bold"))
        console.print(_table(_stream_rows(streams)))
    if scene:
        console.print(Text(f"scene {scene['name']} ({scene['file']})", style="bold"))
        console.print(_table(_scene_rows(scene)))
    if checked:
        click.echo(f"checked {', '.join(checked)}")
    for w in warnings:
        click.echo(w.render(), err=True)
    verdict = "ok" if not warnings else f"ok, {len(warnings)} warning{'s' if len(warnings) > 1 else ''}"
    click.echo(verdict)


def _json_report(domain, problem, diagnostics, ok: bool, streams=None, scene=None, checked=(), notes=()) -> str:
    return json.dumps({
        "ok": ok,
        "files": list(checked),
        "notes": list(notes),
        "counts": counts(domain, problem),
        "domain": domain,
        "problem": problem,
        "streams": streams,
        "scene": scene,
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
              help="Print a machine-readable report (files checked, counts, names, warnings, errors with file, "
                   "line, column).")
@click.option("--max-errors", type=click.IntRange(min=1), default=10, show_default=True,
              help="Stop after this many errors.")
def command(domain_file, problem_file, strict, as_json, max_errors):
    """Parse and check a PDDL (or HDDL) domain, and a problem against it; print a summary.

    \b
    Beside a PDDLStream or robot domain, as `tamp plan` finds them, also:
      stream.pddl  parsed and checked against the domain and problem
      streams.py   every stream, function and predicate has code (names read, code not run)
      scene.json   read as the robot streams read it
    DOMAIN may also be a stream file or a scene file alone. The files checked are listed.
    """
    from ..lang.detect import grammar_of
    from ..lang.errors import Diagnostic, Reporter, SourceError, UsageError

    alone = "scene" if domain_file.lower().endswith(".json") else grammar_of(domain_file)
    if alone in ("scene", "stream") and problem_file is not None:
        raise UsageError(f"{domain_file} is a {alone} file: check it alone (tamp check {domain_file}), or check "
                         "the domain beside it (tamp check DOMAIN [PROBLEM])")
    reporter = Reporter(limit=max_errors, strict=strict)
    domain = problem = streams = scene = None
    checked = [domain_file] + ([problem_file] if problem_file else [])
    code_note = None
    try:
        if alone == "scene":
            scene = _check_scene_alone(domain_file, reporter)
        elif alone == "stream":
            from .stream_check import check_stream_file_alone

            reporter.sources[str(domain_file)] = _text(domain_file)
            streams = check_stream_file_alone(domain_file, reporter)
        else:
            domain, problem, found = _check_task(domain_file, problem_file, alone == "hddl", reporter)
            if found is not None:
                streams, scene, code_note = found.streams, found.scene_summary, found.code_note
                checked += found.checked
    except SourceError as exc:
        reporter.diagnostics.extend(exc.diagnostics)
    _add_source_lines(reporter.diagnostics)
    notes = [code_note] if code_note else []

    errors = [d for d in reporter.diagnostics if d.severity == "error"]
    warnings = [d for d in reporter.diagnostics if d.severity == "warning"]
    if as_json:
        click.echo(_json_report(domain, problem, reporter.diagnostics, not errors, streams, scene, checked, notes))
        return SourceError(errors).exit_code if errors else exitcodes.SUCCESS
    if errors:
        shown = list(errors)
        if len(errors) >= max_errors:
            shown.append(Diagnostic(None, f"stopped after {max_errors} errors; --max-errors N shows more",
                                    severity="note"))
        elif warnings:
            shown.append(Diagnostic(None, f"and {len(warnings)} warning{'s' if len(warnings) > 1 else ''}, "
                                          "shown once the errors are fixed", severity="note"))
        raise SourceError(shown)
    shown = [f"{c} ({code_note})" if code_note and c.endswith(".py") else c for c in checked]
    print_summary(domain, problem, warnings, streams, scene, shown)
    return exitcodes.SUCCESS


def _check_task(domain_file, problem_file, hddl: bool, reporter):
    """(domain summary, problem summary, the files beside the domain that were checked)."""
    if hddl:
        from ..htn.load import parse_htn_domain as parse_domain, parse_htn_problem as parse_problem
    else:
        from ..lang.parser import parse_domain, parse_problem

    domain_model = parse_domain(domain_file)
    domain = domain_summary(domain_model, domain_file)
    reporter.sources[str(domain_file)] = _text(domain_file)
    problem_model = problem = None
    if problem_file is not None:
        problem_model = parse_problem(problem_file)
        problem = problem_summary(problem_model, problem_file)
        reporter.sources[str(problem_file)] = _text(problem_file)
    if hddl:
        from ..lang.hddl_checks import check_htn_domain, check_htn_problem

        check_htn_domain(domain_model, reporter)
        if problem_model is not None and not reporter.error_count:
            check_htn_problem(domain_model, problem_model, reporter)
        return domain, problem, None
    from .stream_check import check_with_companions

    return domain, problem, check_with_companions(domain_model, problem_model, domain_file, reporter)


def _check_scene_alone(path, reporter):
    from .stream_check import check_scene

    return check_scene(path, reporter)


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
