"""One run of a suite: the planner as a separate process under the suite's limits, its plan
checked by `tamp validate`, the outcome as one results row (results.py). A generated problem is
written first, by its generator's command, into the run's folder (not timed).

The same function runs in a local thread (`tamp bench -j`) and on a cluster's worker, so a run
means the same wherever it runs; its commands start with the worker's own Python. The time
limit is passed to the planner (`--time-limit`, `{time_limit}`) and enforced from outside a
little later (SIGTERM, then SIGKILL, to the run's process group); the memory limit is the
process's address space (RLIMIT_AS), also passed to `tamp plan`. CPU time and peak memory are
the kernel's account of the process and the children it waited for (wait4).
"""
from __future__ import annotations

import json
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import replace

from .. import exitcodes
from ..search.limits import parse_memory
from .suite import TAMP_EXPANSIONS, Run

# seconds past the time limit before the run is stopped from outside, then killed
GRACE = 5.0
KILL_AFTER = 5.0
ERROR_WIDTH = 200           # the last line of a failed run's stderr, cut to this
# util-linux's prlimit sets a run's address space before its program starts; without it the limit
# is set on the started process, and a program quicker than the runner reads none
PRLIMIT = shutil.which("prlimit")
_RUNNING: set[int] = set()  # process groups of the runs going on in this process (stop_all)

STATUS = {
    exitcodes.UNSOLVABLE: "unsolvable",
    exitcodes.UNSOLVED_INCOMPLETE: "unsolved",
    exitcodes.OUT_OF_MEMORY: "out-of-memory",
    exitcodes.OUT_OF_TIME: "out-of-time",
    exitcodes.UNSUPPORTED: "unsupported",
    exitcodes.INPUT_ERROR: "input-error",
    exitcodes.USAGE_ERROR: "usage-error",
    exitcodes.CRITICAL_ERROR: "crashed",
}


def planner_command(run: Run, plan: str, run_file: str | None) -> list[str]:
    python = sys.executable
    if run.config.peer:
        values = dict(python=python, domain=run.problem.domain, problem=run.problem.problem, plan=plan,
                      seed=run.seed, time_limit=f"{run.time_limit:g}", memory_limit=run.memory_limit,
                      memory_mb=parse_memory(run.memory_limit) // 2**20)
        return [token.format(**values) for token in shlex.split(run.config.planner)]
    command = [python, "-m", "tampcli", "plan", run.problem.domain, run.problem.problem, "-p", run.config.planner,
               *run.config.args, "--time-limit", f"{run.time_limit:g}", "--memory-limit", run.memory_limit,
               "--seed", str(run.seed), "--plan-file", plan]
    return command + (["-o", run_file] if run_file else [])


def run_one(run: Run) -> dict:
    """The results row of `run` (results.py names the fields)."""
    with tempfile.TemporaryDirectory(prefix="tamp-bench-") as folder:
        if run.problem.generator is not None:
            run, failure = _generate(run, os.path.join(folder, "problem"))
            if failure is not None:
                return dict(_row(run, "error", failure[0], 0.0, 0.0, 0.0, None), error=failure[1])
        plan = os.path.join(folder, "plan")
        run_file = os.path.join(folder, "run.mcap") if run.run_files and not run.config.peer else None
        out_path, err_path = os.path.join(folder, "stdout"), os.path.join(folder, "stderr")
        with open(out_path, "wb") as out, open(err_path, "wb") as err:
            code, killed, wall, cpu, peak = _limited(planner_command(run, plan, run_file), folder, out, err, run)
        with open(out_path, encoding="utf-8", errors="replace") as f:
            stdout = f.read()
        with open(err_path, encoding="utf-8", errors="replace") as f:
            stderr = f.read()
        plan_found = _best_plan(plan)
        status = _status(code, killed, plan_found is not None)
        row = _row(run, status, code, wall, cpu, peak, _expansions(stdout + "\n" + stderr, run))
        if status == "solved":
            row.update(_validate(run, run_file or plan_found))
        else:
            lines = [line for line in stderr.splitlines() if line.strip()]
            row["error"] = lines[-1][:ERROR_WIDTH] if lines else None
        return row


def _row(run: Run, status: str, code: int, wall: float, cpu: float, peak: float, expansions: int | None) -> dict:
    return dict(problem=run.problem.name, domain=run.problem.domain_name, size=run.problem.size,
                config=run.config.name, seed=run.seed, status=status, exit_code=code, wall_time=round(wall, 3),
                cpu_time=round(cpu, 3), peak_memory_mb=round(peak, 1), expansions=expansions,
                plan_cost=None, plan_length=None, valid=None,
                planner=run.config.definition, time_limit=run.time_limit, memory_limit=run.memory_limit,
                error=None)


def _generate(run: Run, folder: str) -> tuple[Run, tuple[int, str] | None]:
    """`run` with its problem written into `folder` (made here) by its generator, and None; or, when the
    generator failed, `run` and (its exit code, why)."""
    generator = run.problem.generator
    values = dict(python=sys.executable, size=run.problem.size, seed=run.seed, folder=folder)
    command = [token.format(**values) for token in shlex.split(generator.command)]
    os.makedirs(folder)
    try:
        done = subprocess.run(command, cwd=generator.cwd, capture_output=True, text=True, stdin=subprocess.DEVNULL,
                              timeout=run.time_limit)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return run, (127, f"generator: {exc}"[:ERROR_WIDTH])
    problem, domain = (os.path.join(folder, name) for name in (generator.problem, generator.domain))
    if done.returncode != 0 or not (os.path.isfile(problem) and os.path.isfile(domain)):
        lines = [line for line in done.stderr.splitlines() if line.strip()]
        why = lines[-1] if done.returncode != 0 and lines else f"wrote no {generator.problem} and {generator.domain}"
        return run, (done.returncode or 1, f"generator: {why}"[:ERROR_WIDTH])
    return replace(run, problem=replace(run.problem, problem=problem, domain=domain)), None


def _limited(command, folder, out, err, run: Run):
    """Run `command` under the limits: (exit code, stopped from outside, wall s, CPU s, peak MiB)."""
    limit = parse_memory(run.memory_limit)
    # (a program prlimit would not find is started as it is, so that its error is Popen's)
    ahead = PRLIMIT is not None and shutil.which(command[0]) is not None
    start = time.perf_counter()
    try:
        process = subprocess.Popen([PRLIMIT, f"--as={limit}", "--", *command] if ahead else command, cwd=folder,
                                   stdin=subprocess.DEVNULL, stdout=out, stderr=err, start_new_session=True)
    except OSError as exc:          # a peer's program that is not there
        err.write(f"cannot start {command[0]}: {exc.strerror or exc}\n".encode())
        err.flush()
        return 127, False, time.perf_counter() - start, 0.0, 0.0
    _RUNNING.add(process.pid)
    if not ahead:
        try:
            import resource
            resource.prlimit(process.pid, resource.RLIMIT_AS, (limit, limit))
        except (ImportError, OSError, ValueError):
            pass                    # the run ends before its limit is set, or the system has none
    stopped, done = threading.Event(), threading.Event()

    def stop():
        stopped.set()
        _signal_group(process.pid, signal.SIGTERM)
        if not done.wait(KILL_AFTER):
            _signal_group(process.pid, signal.SIGKILL)
    timer = threading.Timer(run.time_limit + GRACE, stop)
    timer.daemon = True
    timer.start()
    try:
        _, status, usage = os.wait4(process.pid, 0)
    finally:
        done.set()
        timer.cancel()
        _RUNNING.discard(process.pid)
    wall = time.perf_counter() - start
    process.returncode = os.waitstatus_to_exitcode(status)    # waited for here: Popen must not wait again
    _signal_group(process.pid, signal.SIGKILL)               # what the run left behind
    return (process.returncode, stopped.is_set(), wall, usage.ru_utime + usage.ru_stime,
            usage.ru_maxrss / 1024)   # KiB on Linux


def stop_all() -> None:
    """Kill the runs going on (a sweep interrupted): their process groups, which Ctrl-C does not reach."""
    for pid in list(_RUNNING):
        _signal_group(pid, signal.SIGKILL)


def _signal_group(pid: int, sig) -> None:
    try:
        os.killpg(pid, sig)
    except (ProcessLookupError, PermissionError):
        pass


def _best_plan(plan: str) -> str | None:
    """The plan file, or the last of an anytime peer's numbered ones (plan.1, plan.2, ...)."""
    if os.path.isfile(plan):
        return plan
    numbered = [p for p in os.listdir(os.path.dirname(plan)) if re.fullmatch(r"plan\.\d+", p)]
    if not numbered:
        return None
    return os.path.join(os.path.dirname(plan), max(numbered, key=lambda p: int(p.split(".")[1])))


def _status(code: int, stopped: bool, has_plan: bool) -> str:
    if stopped:
        return "out-of-time"
    if code == exitcodes.SUCCESS:
        return "solved" if has_plan else "error"
    if code < 0:
        return "crashed"            # a signal the run did not get from us
    return STATUS.get(code, "error")


def _expansions(output: str, run: Run) -> int | None:
    pattern = run.config.expansions if run.config.peer else TAMP_EXPANSIONS
    if pattern is None:
        return None
    found = re.findall(pattern, output, re.MULTILINE)
    return int(found[-1].replace(",", "")) if found else None


def _validate(run: Run, plan: str) -> dict:
    """valid, plan_cost, plan_length by `tamp validate --json`; an unreadable plan is invalid."""
    files = [plan] if plan.endswith(".mcap") else [run.problem.domain, run.problem.problem, plan]
    command = [sys.executable, "-m", "tampcli", "validate", *files, *run.validate_args, "--json"]
    try:
        out = subprocess.run(command, capture_output=True, text=True, stdin=subprocess.DEVNULL,
                             timeout=max(60.0, run.time_limit))
        doc = json.loads(out.stdout)
        report = doc["plans"][0]
    except (subprocess.TimeoutExpired, ValueError, KeyError, IndexError):
        return dict(valid=False, error="tamp validate gave no report")
    if "error" in report:
        return dict(valid=False, error=str(report["error"]).splitlines()[0][:ERROR_WIDTH])
    return dict(valid=bool(report.get("valid")), plan_cost=report.get("cost"), plan_length=report.get("steps"))
