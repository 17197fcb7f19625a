"""What a classical or HTN `tamp plan` leaves unimported, and the plain statistics table it prints
instead of importing rich (see tampcli/console.py)."""
import gc
import io
import json
import subprocess
import sys
from pathlib import Path

import pytest
from rich.console import Console
from rich.table import Table

from tampcli.console import plain_rows

GRIPPER = Path(__file__).parent / "data" / "gripper"
HTN_TRANSPORT = Path(__file__).parent / "data" / "htn" / "transport"

# module prefixes a classical plan has no use for: the stream machinery, HDDL, the robot
# stack, run files, rich (only for a terminal), lark (the LALR driver runs automata built ahead
# of time, tampcli/lang/lalr; lark parses a text again only to report a syntax error) and
# fractions with decimal's large extension (only for decimal action costs)
NOT_FOR_CLASSICAL = ("rich", "lark", "tampcli.lang.lalr.generate", "tampcli.lang.syntax_errors",
                     "tampcli.commands.stream_plan", "tampcli.commands.htn_plan", "tampcli.commands.robot_run",
                     "tampcli.streams.stream_code", "tampcli.lang.stream_model", "tampcli.lang.hddl_model",
                     "tampcli.htn", "tampcli.geometry", "tampcli.record", "tampcli.replay", "tampcli.validate",
                     "pybullet", "ompl", "mcap", "numpy", "fractions", "decimal", "_decimal")
# and an HTN plan that htn-lifted solves: the HTN grounder with its Datalog (the lifted planner
# needs neither), the classical grounder's phases after normalize, the grounded HTN task and the
# classical ground task it holds (htn/task.py, ground/task.py: six dataclasses the lifted planner
# has no use for), the choice tasks of a grounded task (htn/split.py) with the stream checks
# it uses, the search registry and the classical searches, the stream model, pathlib (with
# urllib.parse and ipaddress), random (htn-dfs-random only; a plan file's name is drawn by tempfile,
# which imports it), rich, lark, the robot stack, run files
NOT_FOR_HTN = ("tampcli.htn.ground", "tampcli.htn.topdown", "tampcli.ground.datalog", "tampcli.ground.build", "tampcli.ground.instantiate", "tampcli.ground.reachability",
               "tampcli.ground.relevance", "tampcli.ground.stratify", "tampcli.htn.split", "tampcli.lang.stream_checks",
               "tampcli.htn.task", "tampcli.ground.task", "tampcli.search.registry",
               "tampcli.search.context", "tampcli.search.run", "tampcli.search.successors", "tampcli.lang.stream_model",
               "tampcli.commands.classical_plan", "tampcli.commands.stream_plan", "tampcli.streams.loading",
               "pathlib", "random", "rich", "lark", "tampcli.lang.syntax_errors", "tampcli.geometry", "tampcli.record",
               "tampcli.validate", "pybullet", "numpy", "mcap")
# a run file (-o) of a classical or HTN plan: the run-file writer, without the robot stack (only a
# robot plan's run has motion channels, tampcli/record/robot.py)
NOT_FOR_RUN_FILE = ("tampcli.record.robot", "tampcli.geometry", "pybullet", "ompl", "numpy")


def test_plain_rows_match_what_rich_prints_off_a_terminal():
    rows = [("planner", "lama-first = lazy-gbfs(hff, lmcount, preferred=true, cost_type=one)"),
            ("status", "solved"), ("facts / actions / axioms", "20 / 36 / 0"), ("plan cost", "13 (unit cost)")]
    table = Table(show_header=False, box=None, pad_edge=False)
    table.add_column("what", style="bold")
    table.add_column("value")
    for what, value in rows:
        table.add_row(what, value)
    out = io.StringIO()
    Console(file=out, force_terminal=False, width=200, highlight=False).print(table)
    assert plain_rows(rows) == "".join(line.rstrip() + "\n" for line in out.getvalue().splitlines())
    # a long value does not push the short ones to the right
    assert "status                    solved\n" in plain_rows(rows)


def test_classical_plan_imports_only_what_it_uses(tmp_path):
    domain, problem = _tiny_task()
    code, out, err, modules = _plan_imports(domain, problem, "--plan-file", tmp_path / "plan")
    assert code == 0, err
    assert "plan cost" in err and out.splitlines()[-2].startswith("; cost = ")
    assert out.startswith((tmp_path / "plan").read_text())     # the plan printed is the plan written
    assert _among(modules, NOT_FOR_CLASSICAL) == []


def test_htn_plan_imports_only_what_it_uses(tmp_path):
    code, out, err, modules = _plan_imports(HTN_TRANSPORT / "domain.hddl", HTN_TRANSPORT / "p01.hddl", "-q")
    assert code == 0 and out.startswith("==>"), err
    assert _among(modules, NOT_FOR_HTN) == []
    code, out, err, modules = _plan_imports(HTN_TRANSPORT / "domain.hddl", HTN_TRANSPORT / "p01.hddl", "-q",
                                            "--plan-file", tmp_path / "plan")
    assert code == 0 and out.startswith((tmp_path / "plan").read_text()), err
    assert _among(modules, [m for m in NOT_FOR_HTN if m != "random"]) == []


@pytest.mark.parametrize("task", ["classical", "htn"])
def test_a_run_file_of_a_plan_without_motion_leaves_the_robot_stack_unimported(tmp_path, task):
    domain, problem = _tiny_task() if task == "classical" else (HTN_TRANSPORT / "domain.hddl",
                                                                 HTN_TRANSPORT / "p01.hddl")
    code, _, err, modules = _plan_imports(domain, problem, "-q", "-o", tmp_path / "run.mcap")
    assert code == 0, err
    assert (tmp_path / "run.mcap").stat().st_size > 0 and "tampcli.record.writer" in modules
    assert _among(modules, NOT_FOR_RUN_FILE) == []


def _among(modules, prefixes) -> list[str]:
    return [m for m in modules if any(m == p or m.startswith(p + ".") for p in prefixes)]


def test_only_a_plan_that_may_call_long_into_compiled_code_is_supervised():
    # the supervisor's fork (error_handling.supervise) for a classical plan, whose searches call
    # compiled kernels; an HTN plan is Python, which the alarm interrupts, and runs in one process
    htn = _plan_process(HTN_TRANSPORT / "domain.hddl", HTN_TRANSPORT / "p01.hddl", "-q", "--time-limit", "60")
    assert htn == {"code": 0, "forks": 0, "frozen": True}
    classical = _plan_process(*_tiny_task(), "-q", "--time-limit", "60")
    assert classical == {"code": 0, "forks": 1, "frozen": True}     # the command's process: the child
    memory = _plan_process(HTN_TRANSPORT / "domain.hddl", HTN_TRANSPORT / "p01.hddl", "-q", "--memory-limit", "2G")
    assert memory["forks"] == 1     # a memory limit holds for the process as a whole


def test_a_command_run_in_process_leaves_the_garbage_collector_as_it_was():
    # the process's own command line ends with its objects frozen (no last collection at the
    # exit); run in-process (tests, an embedding), a command must not freeze its caller's objects
    from tampcli.cli import main

    frozen = gc.get_freeze_count()
    with pytest.raises(SystemExit) as info:
        main(["plan", str(GRIPPER / "domain.pddl"), str(GRIPPER / "p01.pddl"), "-q"])
    assert info.value.code == 0
    assert gc.get_freeze_count() == frozen


def _plan_process(domain, problem, *options) -> dict:
    """`tamp plan` as the process's own command line: its exit code, the forks it made, and whether
    it ended with its objects frozen."""
    script = (
        "import gc, json, os, sys\n"
        "forks = []\n"
        "real_fork = os.fork\n"
        "def fork():\n    forks.append(1)\n    return real_fork()\n"
        "os.fork = fork\n"
        f"sys.argv = ['tamp', 'plan', {str(domain)!r}, {str(problem)!r}, *{list(options)!r}]\n"
        "from tampcli.entry import main\n"
        "try:\n    main()\nexcept SystemExit as exc:\n    code = exc.code\n"
        "print(json.dumps({'code': code, 'forks': len(forks), 'frozen': gc.get_freeze_count() > 0}))\n")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    return json.loads(done.stdout.splitlines()[-1])


def _plan_imports(domain, problem, *options) -> tuple[int, str, str, list[str]]:
    """`tamp plan` in a fresh interpreter: exit code, stdout, stderr, and the modules it imported
    beyond those of the interpreter's start (an editable install imports pathlib there)."""
    script = (
        "import json, sys\n"
        "started = set(sys.modules)\n"
        f"sys.argv = ['tamp', 'plan', {str(domain)!r}, {str(problem)!r}, *{list(map(str, options))!r}]\n"
        "from tampcli.entry import main\n"
        "try:\n    main()\nexcept SystemExit as exc:\n    code = exc.code\n"
        "print(json.dumps([code, sorted(set(sys.modules) - started)]))\n")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    code, modules = json.loads(done.stdout.splitlines()[-1])
    return code, done.stdout, done.stderr, modules


def _tiny_task():
    return GRIPPER / "domain.pddl", GRIPPER / "p01.pddl"
