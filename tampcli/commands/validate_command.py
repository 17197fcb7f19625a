"""`tamp validate`: check plans the way VAL does, for people and for CI.

    tamp validate run.mcap [more.mcap ...]
    tamp validate DOMAIN PROBLEM PLAN [PLAN ...]

Every plan is checked even when an earlier one fails; the exit code is the worst outcome.
"""
from __future__ import annotations

import json
import time
from pathlib import Path

import click

from .. import exitcodes
from .limit_options import max_run_size_option
from .output_path import OutputPath, refuse_overwriting

HELP = f"""Check plans: each step's action, argument types and preconditions, the goal, the cost.

\b
  tamp validate run.mcap [more.mcap ...]        run files from `tamp plan -o`
  tamp validate DOMAIN PROBLEM PLAN [PLAN ...]  IPC / Fast Downward / VAL plan files

Plan files may have `;` comments, any case, a `; cost = N (unit cost)` line (checked
against the plan's real cost), and VAL's `0.001: (step)` timestamps. On an invalid plan
the first failing step is named, with each false precondition and the earlier step that
made it false, or the goal literals left false.

A robot run (stream values that are motions, and a scene) is also re-checked in a fresh
pybullet world: collisions along every motion at --resolution, joint, velocity and
acceleration limits, motions that meet, grasps and placements where the plan says.

A stream plan file (`tamp plan` for a domain with stream.pddl and streams.py beside it)
carries its bound values in `; value NAME = {...}` lines: its tests are re-run with the stream
code beside the domain, as `tamp plan` ran it, and a robot plan's motions in that code's scene.

A stream run's tests are re-run with the stream code only when you name it (--streams) or
trust the run's own (--trust-run-code): a run file never decides what code runs. Without
either, everything else is checked and the skipped tests are listed; they do not change the
exit code.

\b
Exit codes: {exitcodes.SUCCESS} every plan valid; {exitcodes.PLAN_INVALID} a plan is invalid (or a run file records
none: a failed `tamp plan -p llm` or `--goal` run); {exitcodes.INPUT_ERROR} an input (run, domain,
problem or plan file) cannot be read; the worst outcome wins.
"""


def looks_like_run(path: str) -> bool:
    """Whether a file is a run file: named .mcap, or starting with the MCAP magic bytes."""
    if path.lower().endswith(".mcap"):
        return True
    from ..record.reader import MAGIC

    try:
        with open(path, "rb") as f:
            return f.read(len(MAGIC)) == MAGIC
    except OSError:
        return False


def _looks_like_definition(path: str) -> bool:
    """Whether a file starts a PDDL or HDDL definition, `(define` after comments (a cheap look, not a parse)."""
    import re

    try:
        with open(path, "rb") as f:
            head = f.read(4096).decode("utf-8", errors="replace")
    except OSError:
        return False
    return re.match(r"(\s|;[^\n]*\n)*\(\s*define\b", head, re.IGNORECASE) is not None


def _check_runs(paths, resolution=None, streams=None, trust_run_code=False, max_run_size=None):
    from ..lang.errors import TampError
    from ..record import read_run
    from ..record.schemas import RUN_METADATA
    from ..validate import validate_plan
    from ..validate.junit import Outcome
    from ..validate.runs import task_of_run

    folder = Path(streams).parent if streams and streams.endswith(".py") else None   # the named code's scene
    for path in paths:
        start = time.perf_counter()
        try:
            run = read_run(path, max_run_size)
            from ..record.htn import is_htn_run

            if is_htn_run(run):  # HDDL: the HTN verifier, on the /plan steps and the /htn/decomposition tree
                from ..validate.htn import verify_htn_run

                domain, report = verify_htn_run(run)
                yield Outcome(path, report, seconds=time.perf_counter() - start, suite=domain.name), None
                continue
            if "no_plan" in run.metadata.get(RUN_METADATA, {}):    # a failed run kept for its model's answers (/llm)
                yield Outcome(path, _no_plan_report(run, path), seconds=time.perf_counter() - start), None
                continue
            domain, problem = task_of_run(run)
            if "tamp.execution" in run.metadata:   # tamp execute: the trajectory run, from several plans
                from ..validate.geometry import DEFAULT_RESOLUTION, executed_run_report

                report = executed_run_report(run, resolution or DEFAULT_RESOLUTION, folder)
            elif "stream" in run.inputs:  # PDDLStream: re-check the certified facts by calling the streams again
                from ..streams import validate_run
                from ..validate.stream_report import stream_report

                report = stream_report(validate_run(run, streams, trust_run_code), path, run.plan)
                # A robot plan's motions are re-checked in a fresh world: samplers' values are not trusted.
                from ..validate.geometry import DEFAULT_RESOLUTION, with_geometry

                report = with_geometry(run, report, resolution or DEFAULT_RESOLUTION, folder)
            else:
                report = validate_plan(domain, problem, run.plan, claimed_cost=run.claimed_cost,
                                       check_step_costs=True, name=path)
        except TampError as exc:
            yield Outcome(path, error=exc.render(), seconds=time.perf_counter() - start), exc.exit_code
            continue
        yield Outcome(path, report, seconds=time.perf_counter() - start, suite=domain.name), None


def _no_plan_report(run, path: str):
    """An invalid report for a run that records no plan: why, with the code `tamp plan` exited with."""
    from ..record.schemas import RUN_METADATA
    from ..validate.report import Failure, ValidationReport

    info = run.metadata[RUN_METADATA]
    exchanges = len(run.channels.get("/llm", ()))
    notes = (f"its /llm channel holds the {exchanges} request{'s' * (exchanges != 1)} to the language model "
             "and the answers (docs/run-format.md)",) if exchanges else ()
    failure = Failure("no-plan", f"the run exited {info.get('exit_code', '?')}: {info['no_plan']}")
    return ValidationReport(path, False, 0, 0, None, None, bool(info.get("unit_cost", True)), (failure,), notes=notes)


def _with_scene_geometry(task, plan, report, resolution):
    """A robot plan's report with its motions re-checked in a fresh world of the scene its
    stream code reads (the scene.json beside it); any other report unchanged."""
    from ..geometry.execution import is_robot_plan
    from ..streams import task_geometry

    scene = getattr(task_geometry(task), "scene", None)
    try:
        robot = scene is not None and is_robot_plan(plan)
    except (ValueError, KeyError, TypeError):
        robot = True                    # motion values that do not read: the geometric check says so
    if not robot:
        return report
    from ..validate.geometry import DEFAULT_RESOLUTION, RobotRunReport, validate_geometry

    return RobotRunReport(report, validate_geometry(scene, plan, resolution or DEFAULT_RESOLUTION,
                                                    scene_origin=str(scene.path or "the stream code's scene")))


def _check_plan_files(domain_path, problem_path, plan_paths, resolution=None):
    """Plan files against one domain and problem: IPC 2020 HTN plans for HDDL, IPC plans otherwise."""
    from ..lang.detect import is_hddl

    if is_hddl(domain_path) or is_hddl(problem_path):
        from ..htn.load import load_htn
        from ..validate.htn import verify_htn_plan_file

        def verify(domain, problem, path, _):
            return verify_htn_plan_file(domain, problem, path)
        yield from _check_each(load_htn, verify, domain_path, problem_path, plan_paths)
        return
    from ..planfile import read_plan_file
    from ..streams.file_names import stream_files_next_to

    if stream_files_next_to(domain_path):     # PDDLStream: the plan's `; value` lines, re-checked with the streams
        from ..streams import load_task as load_stream_task
        from ..streams.validation import validate_plan as validate_stream_plan
        from ..validate.stream_report import stream_report

        def load_streams(domain, problem):
            task = load_stream_task(domain, problem)
            return task.domain, task.problem, task

        def verify(domain, problem, path, task):
            from dataclasses import replace

            plan_file = read_plan_file(path)
            report = stream_report(validate_stream_plan(task, plan_file.plan), path, plan_file.plan)
            # a plan file does not say what each step costs, and stream costs are not recomputed
            report = replace(report, cost=plan_file.claimed_cost, step_costs=(),
                             notes=(*report.notes, "the cost is the plan file's own (`; cost =`), not recomputed"))
            return _with_scene_geometry(task, plan_file.plan, report, resolution)
        yield from _check_each(load_streams, verify, domain_path, problem_path, plan_paths)
        return
    from ..lang import load_task
    from ..validate import validate_plan

    def verify(domain, problem, path, _):
        plan_file = read_plan_file(path)
        return validate_plan(domain, problem, plan_file.plan, claimed_cost=plan_file.claimed_cost,
                             name=path, step_locs=plan_file.step_locs)
    yield from _check_each(load_task, verify, domain_path, problem_path, plan_paths)


def _check_each(load, verify, domain_path, problem_path, plan_paths):
    """(Outcome, error exit code or None) for each plan; an unreadable domain or problem fails them all.
    `load` gives the domain, the problem and a third thing `verify` takes beside them."""
    from ..lang.errors import TampError
    from ..validate.junit import Outcome

    try:
        domain, problem, loaded = load(domain_path, problem_path)
    except TampError as exc:
        for path in plan_paths:
            yield Outcome(path, error=exc.render()), exc.exit_code
        return
    for path in plan_paths:
        start = time.perf_counter()
        try:
            report = verify(domain, problem, path, loaded)
        except TampError as exc:
            yield Outcome(path, error=exc.render(), seconds=time.perf_counter() - start), exc.exit_code
            continue
        yield Outcome(path, report, seconds=time.perf_counter() - start, suite=domain.name), None


def _severity(code: int) -> int:
    """Unreadable input outranks any other error, which outranks an invalid plan."""
    return {exitcodes.SUCCESS: 0, exitcodes.PLAN_INVALID: 1, exitcodes.INPUT_ERROR: 3}.get(code, 2)


def _summary(outcomes) -> dict:
    valid = sum(1 for o in outcomes if o.report is not None and o.report.valid)
    invalid = sum(1 for o in outcomes if o.report is not None and not o.report.valid)
    return {"checked": len(outcomes), "valid": valid, "invalid": invalid, "unreadable": len(outcomes) - valid - invalid}


@click.command("validate", help=HELP)
@click.argument("files", nargs=-1, required=True, type=click.Path(exists=True, dir_okay=False))
@click.option("--json", "as_json", is_flag=True, help="Print a machine-readable report (one JSON object) instead.")
@click.option("--junit", "junit_path", type=OutputPath(),
              help="Also write JUnit XML to this file: one test case per plan.")
@click.option("--resolution", type=click.FloatRange(min=0, min_open=True), default=None, metavar="RAD",
              help="Robot runs: joint-space distance between the configurations checked for collisions "
                   "(default: the motion planner's, 0.02).")
@click.option("--streams", "streams", metavar="FILE.py|MODULE",
              help="Stream runs: the stream code to re-run their tests with. A run file never decides what "
                   "code runs: without this (or --trust-run-code) the tests are reported as skipped.")
@click.option("--trust-run-code", is_flag=True,
              help="Stream runs: run the stream code attached to the run (or the module it names).")
@max_run_size_option
def command(files, as_json, junit_path, resolution, streams, trust_run_code, max_run_size):
    from ..lang.errors import UsageError
    from ..validate.junit import write_junit

    refuse_overwriting({"--junit": junit_path}, files)
    runs = [looks_like_run(f) for f in files]
    if len(files) == 2 and all(_looks_like_definition(f) for f in files):
        raise UsageError(f"a plan file is missing: {files[0]} and {files[1]} are a domain and a problem; "
                         "give the plan after them: tamp validate DOMAIN PROBLEM PLAN [PLAN ...]")
    if all(runs) or len(files) < 3:  # one or two files can only be runs: a plan file needs a domain and problem
        results = _check_runs(files, resolution, streams, trust_run_code, max_run_size)
    elif not any(runs):
        results = _check_plan_files(files[0], files[1], files[2:], resolution)
    else:
        raise UsageError("give either run files (tamp validate RUN.mcap ...) or DOMAIN PROBLEM PLAN [PLAN ...]")

    outcomes, worst = [], exitcodes.SUCCESS
    for outcome, error_code in results:
        outcomes.append(outcome)
        code = error_code if outcome.report is None else (
            exitcodes.SUCCESS if outcome.report.valid else exitcodes.PLAN_INVALID)
        worst = max(worst, code, key=_severity)
        if as_json:
            continue
        if outcome.report is None:
            click.echo(outcome.error, err=True)
        else:
            click.echo(outcome.report.render())   # a valid plan's report is its headline
    summary = _summary(outcomes)
    if as_json:
        doc = {"plans": [o.report.to_json() if o.report else {"name": o.name, "error": o.error} for o in outcomes],
               "summary": summary, "exit_code": worst}
        click.echo(json.dumps(doc, indent=2))
    else:
        click.echo(f"{summary['checked']} plan{'s' * (summary['checked'] != 1)} checked: {summary['valid']} valid, "
                   f"{summary['invalid']} invalid, {summary['unreadable']} unreadable")
    if junit_path:
        write_junit(junit_path, outcomes)
    return worst
