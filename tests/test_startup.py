"""What a classical `tamp plan` leaves unimported, and the plain statistics table it prints
instead of importing rich (see tampcli/console.py)."""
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

# module prefixes a classical plan has no use for: the stream machinery, HDDL, the robot stack,
# run files, rich (only for a terminal), lark's grammar compiler (the parse tables are built
# ahead of time: tampcli/lang/lalr) and its runtime with the tables it loads (only to report a
# syntax error: tamp parses with its own driver), fractions with decimal's large extension (only for
# decimal action costs)
NOT_FOR_CLASSICAL = ("rich", "lark", "tampcli.lang.lalr.runtime", "tampcli.lang.lalr.lexer",
                     "tampcli.lang.lalr.pddl_tables", "tampcli.lang.syntax_errors", "tampcli.commands.stream_plan",
                     "tampcli.commands.htn_plan", "tampcli.streams.stream_code", "tampcli.lang.stream_model",
                     "tampcli.lang.hddl_model", "tampcli.htn", "tampcli.geometry", "tampcli.record", "pybullet",
                     "ompl", "mcap", "numpy", "fractions", "decimal", "_decimal")


def test_plain_rows_match_what_rich_prints_off_a_terminal():
    rows = [("status", "solved"), ("facts / actions / axioms", "20 / 36 / 0"), ("plan cost", "13 (unit cost)")]
    table = Table(show_header=False, box=None, pad_edge=False)
    table.add_column("what", style="bold")
    table.add_column("value", justify="right")
    for what, value in rows:
        table.add_row(what, value)
    out = io.StringIO()
    Console(file=out, force_terminal=False, width=80, highlight=False).print(table)
    assert plain_rows(rows) == out.getvalue()


def test_classical_plan_imports_only_what_it_uses():
    domain, problem = _tiny_task()
    script = (
        "import json, sys\n"
        f"sys.argv = ['tamp', 'plan', {str(domain)!r}, {str(problem)!r}]\n"
        "from tampcli.entry import main\n"
        "try:\n    main()\nexcept SystemExit as exc:\n    code = exc.code\n"
        "print(json.dumps([code, sorted(sys.modules)]))\n")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    code, modules = json.loads(done.stdout.splitlines()[-1])
    assert code == 0, done.stderr
    assert "plan cost" in done.stdout
    loaded = [m for m in modules if any(m == p or m.startswith(p + ".") for p in NOT_FOR_CLASSICAL)]
    assert loaded == []


def _after_entry(command: list[str], epilogue: str) -> str:
    """Run tamp's entry point on `command` in a fresh process (it must succeed), then `epilogue`;
    the last line it prints."""
    script = (
        "import sys\n"
        f"sys.argv = ['tamp', *{command!r}]\n"
        "from tampcli.entry import main\n"
        "try:\n    main()\nexcept SystemExit as exc:\n    assert exc.code == 0, exc.code\n"
        f"{epilogue}\n")
    done = subprocess.run([sys.executable, "-c", script], check=False, capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    return done.stdout.splitlines()[-1]


@pytest.mark.skipif(sys.version_info >= (3, 12), reason="from Python 3.12 dataclasses calls inspect for every class")
def test_a_classical_plan_never_loads_inspect():
    # tampcli/startup.py defers it: dataclasses imports it but needs it only for a class without a docstring
    domain, problem = _tiny_task()
    last = _after_entry(["plan", str(domain), str(problem)],
                        "import dataclasses\n"
                        "print(type(dataclasses.inspect).__name__, 'signature' in vars(dataclasses.inspect))")
    assert last == "_DeferredModule False"


def test_inspect_loads_in_place_when_a_command_needs_it():
    # click's options clean their help text with inspect.cleandoc: `tamp check` goes through click
    domain, _ = _tiny_task()
    last = _after_entry(["check", str(domain)],
                        "import dataclasses, inspect\n"
                        "print(dataclasses.inspect.cleandoc('  a\\n  b') == 'a\\nb', inspect.signature(len),\n"
                        "      dataclasses.inspect.signature is inspect.signature, type(sys.modules['inspect']).__name__)")
    assert last == "True (obj, /) True module"


def _tiny_task():
    return GRIPPER / "domain.pddl", GRIPPER / "p01.pddl"


def _collector_seen(command: list[str], probe: str) -> dict:
    """Run tamp's entry point in a subprocess with `probe` (a module path and function) wrapped
    to record whether the collector ran and how many objects were frozen when it was called."""
    module, function = probe.rsplit(".", 1)
    script = (
        "import gc, importlib, json, sys\n"
        f"sys.argv = ['tamp', *{command!r}]\n"
        f"m = importlib.import_module({module!r})\n"
        f"real = m.{function}\n"
        "seen = {}\n"
        "def probe(*a, **k):\n"
        "    seen.update(enabled=gc.isenabled(), frozen=gc.get_freeze_count())\n"
        "    return real(*a, **k)\n"
        f"m.{function} = probe\n"
        "from tampcli.entry import main\n"
        "try:\n    main()\nexcept SystemExit as exc:\n    seen['code'] = exc.code\n"
        "seen['enabled_at_exit'] = gc.isenabled()\n"
        "print(json.dumps(seen))\n")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    return json.loads(done.stdout.splitlines()[-1])


def test_the_search_runs_with_the_collector_on_and_the_start_up_frozen():
    # tampcli/startup.py: start-up runs without the cyclic collector; the search must not
    domain, problem = _tiny_task()
    seen = _collector_seen(["plan", str(domain), str(problem)], "tampcli.search.solve")
    assert seen["code"] == 0
    assert seen["enabled"] is True and seen["frozen"] > 10_000    # the model, the task, the tables
    assert seen["enabled_at_exit"] is True


def test_other_commands_run_with_the_collector_on():
    domain, problem = _tiny_task()
    seen = _collector_seen(["check", str(domain), str(problem)], "tampcli.lang.parser.parse_domain")
    assert seen["code"] == 0 and seen["enabled"] is True
