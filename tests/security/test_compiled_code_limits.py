"""--time-limit, --memory-limit and SIGTERM inside one long call into compiled code, which holds
back Python's alarm and signal handlers until it returns: pybullet loading a large mesh, a stream
whose code calls a C function that runs for hours. The command runs supervised
(tampcli/commands/error_handling.py `supervise`); each hostile input is built here."""
from __future__ import annotations

import os
import shutil
import signal
import time
from pathlib import Path

import pytest

from tampcli import exitcodes
from tamp_process import ROOT, WALL_BOUND, kill, start, tamp_process

KITCHEN = ROOT / "examples" / "kitchen"
GRIPPER = ROOT / "tests" / "data" / "gripper"


def _with_statue(folder: Path, n: int = 820) -> Path:
    """The kitchen with one more fixed body: a URDF whose mesh is an n x n grid (n = 820: a 50 MB
    OBJ, which pybullet loads in one long call; docs/performance.md has its time and memory)."""
    for f in KITCHEN.iterdir():
        if f.is_file():
            shutil.copy(f, folder)
    with open(folder / "statue.obj", "w") as obj:
        obj.writelines(f"v {i / n:.6f} {j / n:.6f} {(i * j) % 7 / 700:.6f}\n" for i in range(n) for j in range(n))
        obj.writelines(f"f {a} {a + 1} {a + n}\nf {a + 1} {a + n + 1} {a + n}\n"
                       for i in range(n - 1) for j in range(n - 1) for a in [i * n + j + 1])
    (folder / "statue.urdf").write_text(
        '<?xml version="1.0"?><robot name="statue"><link name="base"><inertial><mass value="0"/>'
        '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>'
        '<visual><geometry><mesh filename="statue.obj"/></geometry></visual>'
        '<collision><geometry><mesh filename="statue.obj"/></geometry></collision></link></robot>')
    scene = (folder / "scene.json").read_text()
    (folder / "scene.json").write_text(scene.replace(
        '"fixed": [\n', '"fixed": [\n    {"name": "statue", "urdf": "statue.urdf", "pose": [-1.5, -1.5, 0]},\n'))
    return folder


@pytest.fixture(scope="module")
def statue_kitchen(tmp_path_factory):
    pytest.importorskip("pybullet", reason="robot problems need pybullet: pip install 'tamp[robot]'")
    folder = _with_statue(tmp_path_factory.mktemp("statue"))
    return folder / "domain.pddl", folder / "problem.pddl"


def _hours_in_c(folder: Path) -> tuple[Path, Path]:
    """point-robot whose sampler first makes one call into compiled code that runs for hours and
    never looks at signals (sum over a range of 10^13 integers); it leaves the file `in-c` first."""
    shutil.copytree(ROOT / "examples" / "point-robot", folder, dirs_exist_ok=True)
    code = folder / "streams.py"
    text = code.read_text()
    assert "def sample_conf(region, rng):\n" in text
    code.write_text(text.replace("def sample_conf(region, rng):\n", "def sample_conf(region, rng):\n"
                                 "    open(__file__[:-len('streams.py')] + 'in-c', 'w').close()\n"
                                 "    sum(range(10 ** 13))\n"))
    return folder / "domain.pddl", folder / "problem.pddl"


# --------------------------------------------------------------------------- time

def test_the_time_limit_ends_a_call_into_compiled_code_that_runs_for_hours(tmp_path):
    # the call would run for hours: that the process ends at all (within WALL_BOUND) is the point,
    # and the supervisor says it was the one that ended it
    domain, problem = _hours_in_c(tmp_path)
    code, out, err, _ = tamp_process("plan", domain, problem, "--time-limit", "2", "-o", tmp_path / "run.mcap",
                                     timeout=WALL_BOUND)
    assert code == exitcodes.OUT_OF_TIME, err
    assert err.splitlines()[-1] == ("no plan: time limit reached; ended 1 s past it, inside one call into compiled "
                                    "code (pybullet, OMPL, ...) that Python cannot interrupt")
    assert not list(tmp_path.glob("*.mcap*")) and not list(tmp_path.glob(".run.mcap.*"))    # nothing half-written


def test_the_time_limit_ends_loading_a_large_mesh(statue_kitchen):
    # the limit holds whenever it falls: during the imports (a loaded machine), inside the load
    # (the supervisor ends it; test_the_time_limit_ends_a_call_into_compiled_code_that_runs_for_hours
    # shows that path alone) or just after it
    code, out, err, _ = tamp_process("plan", *statue_kitchen, "--time-limit", "2")
    assert code == exitcodes.OUT_OF_TIME, err
    assert err.splitlines()[-1].startswith("no plan: time limit reached") and "Traceback" not in err


def test_the_supervisor_lets_an_anytime_search_end_with_its_plan(tmp_path):
    # lama in Python hears its alarm and stops with its best plan: exit 0, nothing killed
    from test_command_limits import _gripper

    plan_file = tmp_path / "plan"
    code, out, err, _ = tamp_process("plan", GRIPPER / "domain.pddl", _gripper(tmp_path, 30), "-p", "lama",
                                     "--time-limit", "3", "--plan-file", plan_file, "-o", tmp_path / "run.mcap")
    assert code == exitcodes.SUCCESS, err
    assert "search stopped (out of time); the plan is the best found" in err
    from tampcli.record import read_run

    assert len(read_run(tmp_path / "run.mcap").plan) == len(plan_file.read_text().splitlines()) - 1


@pytest.mark.parametrize("sent", ["to the group", "to the supervisor"])
def test_ctrl_c_stops_a_supervised_anytime_search_once(tmp_path, sent):
    # Ctrl-C reaches the whole process group, supervisor and command alike: the command hears it
    # once (not again while it writes its outputs); sent to the supervisor alone, it is passed on
    from test_command_limits import _gripper

    plan_file = tmp_path / "plan"
    proc = start(None, "plan", GRIPPER / "domain.pddl", _gripper(tmp_path, 30), "-p", "lama", "--time-limit", "600",
                 "--plan-file", plan_file)
    try:
        while not plan_file.exists():
            time.sleep(0.1)
            assert proc.poll() is None, proc.communicate()
        if sent == "to the group":
            os.killpg(proc.pid, signal.SIGINT)
        else:
            proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=WALL_BOUND)
    finally:
        kill(proc)
    assert proc.returncode == exitcodes.SUCCESS, err
    # the statistics go to stderr too (stdout is the plan): the note is said once, no other word of the signal
    notes = [line for line in err.splitlines() if "interrupt" in line and not line.startswith("status ")]
    assert notes == ["search stopped (interrupted); the plan is the best found"], err


def test_sigterm_ends_a_supervised_command_inside_compiled_code(tmp_path):
    # SIGTERM to the supervisor (as `kill PID` sends it): forwarded; the command, held in C, is
    # ended GRACE later
    domain, problem = _hours_in_c(tmp_path)
    proc = start(None, "plan", domain, problem, "--time-limit", "600")
    try:
        while not (tmp_path / "in-c").exists():
            time.sleep(0.1)
            assert proc.poll() is None, proc.communicate()
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=WALL_BOUND)     # held in C for hours: ending at all is the point
    finally:
        kill(proc)
    assert proc.returncode == exitcodes.INTERRUPTED, err
    assert err.splitlines()[-1] == "interrupted"


# --------------------------------------------------------------------------- memory

def _is_cxx_abort_text(line: str) -> bool:
    """What the C++ runtime itself prints on an exception nothing caught, before it aborts."""
    return line.startswith(("terminate called after throwing", "  what():"))


def test_the_memory_limit_holds_while_a_large_mesh_loads(statue_kitchen):
    # unbounded, loading the mesh takes several times the limit; under it pybullet's C++ fails to allocate and
    # aborts (std::bad_alloc) or crashes, and the supervisor says why
    code, out, err, peak = tamp_process("plan", *statue_kitchen, "--memory-limit", "400M")
    assert code == exitcodes.OUT_OF_MEMORY, err
    assert peak < 450
    *before, last = err.splitlines()
    assert "memory limit reached" in last and all(_is_cxx_abort_text(line) for line in before), err


def test_a_memory_limit_that_leaves_pybullet_no_room_is_exit_22():
    pytest.importorskip("pybullet", reason="robot problems need pybullet: pip install 'tamp[robot]'")
    code, out, err, peak = tamp_process("plan", KITCHEN / "domain.pddl", KITCHEN / "problem.pddl",
                                        "--memory-limit", "200M")
    assert code == exitcodes.OUT_OF_MEMORY, err
    *before, last = err.splitlines()
    assert "memory limit reached" in last and all(_is_cxx_abort_text(line) for line in before), err
    assert peak < 250


def test_a_robot_problem_plans_within_a_memory_limit_it_fits_in():
    # numpy's and scipy's OpenBLAS reserve address space for each of their threads and, refused,
    # retry for ever while the module loads (or leave OMPL no room for its thread); the kitchen's
    # address space peaks at about 0.5 GB (keep_upright's motions sample more)
    pytest.importorskip("pybullet", reason="robot problems need pybullet: pip install 'tamp[robot]'")
    code, out, err, peak = tamp_process("plan", KITCHEN / "domain.pddl", KITCHEN / "problem.pddl",
                                        "--memory-limit", "640M", "--seed", "0")
    assert code == exitcodes.SUCCESS, err
    assert "(place cup" in out and peak < 640


def test_in_process_the_memory_limit_is_checked_before_pybullet_meets_it(capsys):
    # a command run in-process (a test, an embedding) is not supervised: the limit is applied after
    # the robot world is loaded, if it leaves pybullet room
    pytest.importorskip("pybullet", reason="robot problems need pybullet: pip install 'tamp[robot]'")
    from tampcli.cli import main

    with pytest.raises(SystemExit) as info:
        main(["plan", str(KITCHEN / "domain.pddl"), str(KITCHEN / "problem.pddl"), "--memory-limit", "200M"])
    err = capsys.readouterr().err
    assert info.value.code == exitcodes.OUT_OF_MEMORY
    assert err.count("\n") == 1 and "no plan: memory limit reached: the loaded task and its robot world take" in err
    assert "give at least" in err


@pytest.mark.parametrize("limit, code, message", [
    (("--memory-limit", "4G"), exitcodes.OUT_OF_MEMORY,
     "no plan: memory limit reached: compiled code (pybullet, OMPL, ...) could not allocate within 4096 MiB and "
     "ended the process (SIGABRT)"),
    (("--time-limit", "60"), exitcodes.CRITICAL_ERROR, "internal error: the command ended on SIGABRT")])
def test_an_abort_in_compiled_code_is_a_documented_exit_code(tmp_path, limit, code, message):
    # under a memory limit an abort is what C++ does on an allocation the limit refused; without
    # one it is a crash
    shutil.copytree(ROOT / "examples" / "point-robot", tmp_path, dirs_exist_ok=True)
    streams = tmp_path / "streams.py"
    streams.write_text(streams.read_text().replace("def sample_conf(region, rng):\n",
                                                   "def sample_conf(region, rng):\n    __import__('os').abort()\n"))
    got, out, err, _ = tamp_process("plan", tmp_path / "domain.pddl", tmp_path / "problem.pddl", *limit)
    assert got == code, err
    assert message in err and "Traceback" not in err
