"""Hostile inputs and command lines for `tamp plan` and `tamp replay`: limits that hold for the
whole command, outputs that would overwrite inputs, values no limit can hold, nesting, files that
are not regular, signals. Each input is built here; the resource cases run tamp as its own
process (tamp_process.py), bounded by a timeout, and read its peak memory. Limits inside compiled
code (pybullet, OMPL): test_compiled_code_limits.py."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from tampcli import exitcodes

from cli_support import tamp
from tamp_process import ROOT, WALL_BOUND, kill, rss_mib, start, tamp_process

GRIPPER = [str(ROOT / "tests" / "data" / "gripper" / name) for name in ("domain.pddl", "p01.pddl")]
KITCHEN = ROOT / "examples" / "kitchen"


# --------------------------------------------------------------------------- limits on the command line

@pytest.mark.parametrize("option, value", [("--time-limit", "nan"), ("--time-limit", "inf"),
                                           ("--time-limit", "1e308"), ("--time-limit", "0"),
                                           ("--memory-limit", "99999999999999G"), ("--memory-limit", "0"),
                                           ("--memory-limit", "lots")])
def test_a_limit_no_run_can_hold_is_a_usage_error(capsys, monkeypatch, option, value):
    import tampcli.lang

    monkeypatch.setattr(tampcli.lang, "load_task", lambda *a, **k: pytest.fail("planned with " + value))
    code, out, err = tamp(capsys, "plan", *GRIPPER, option, value)
    assert code == exitcodes.USAGE_ERROR
    assert f"Invalid value for '{option}'" in err and "Traceback" not in err and out == ""


def test_replay_refuses_a_time_limit_no_run_can_hold(capsys, tmp_path):
    (tmp_path / "r.mcap").write_bytes(b"")
    code, _, err = tamp(capsys, "replay", tmp_path / "r.mcap", "--time-limit", "inf")
    assert code == exitcodes.USAGE_ERROR and "Invalid value for '--time-limit'" in err


# --------------------------------------------------------------------------- outputs onto inputs

@pytest.fixture
def gripper_copy(tmp_path):
    import shutil

    for name in GRIPPER:
        shutil.copy(name, tmp_path)
    return tmp_path / "domain.pddl", tmp_path / "p01.pddl"


@pytest.mark.parametrize("option, target", [("--plan-file", "problem"), ("-o", "domain"), ("--plan-file", "domain")])
def test_an_output_onto_an_input_is_refused_before_planning(capsys, monkeypatch, gripper_copy, option, target):
    import tampcli.lang

    domain, problem = gripper_copy
    before = {p: p.read_bytes() for p in gripper_copy}
    monkeypatch.setattr(tampcli.lang, "load_task", lambda *a, **k: pytest.fail("planned"))
    path = {"domain": domain, "problem": problem}[target]
    # the same file by another name: a relative path from the folder
    monkeypatch.chdir(path.parent)
    code, out, err = tamp(capsys, "plan", domain, problem, option, path.name)
    assert code == exitcodes.USAGE_ERROR
    assert f"{option} {path.name}: that is an input of this command" in err and out == ""
    assert {p: p.read_bytes() for p in gripper_copy} == before


def test_two_outputs_onto_one_file_are_refused(capsys, tmp_path):
    code, _, err = tamp(capsys, "plan", *GRIPPER, "--plan-file", tmp_path / "x", "-o", tmp_path / "x")
    assert code == exitcodes.USAGE_ERROR and "--plan-file and -o name the same file" in err


@pytest.mark.parametrize("option", ["-o", "--plan-file"])
def test_an_empty_output_name_is_refused_before_planning(capsys, monkeypatch, option):
    import tampcli.lang

    monkeypatch.setattr(tampcli.lang, "load_task", lambda *a, **k: pytest.fail("planned"))
    code, out, err = tamp(capsys, "plan", *GRIPPER, option, "")
    assert code == exitcodes.USAGE_ERROR and "an empty file name" in err and out == ""


def test_validate_junit_onto_its_run_and_replay_onto_its_input_are_refused(capsys, tmp_path):
    from run_fixtures import make_run

    run = make_run(tmp_path / "r.mcap", "depots")
    before = run.read_bytes()
    code, out, err = tamp(capsys, "validate", run, "--junit", run)
    assert code == exitcodes.USAGE_ERROR and "--junit" in err and "that is an input of this command" in err
    code, out, err = tamp(capsys, "replay", run, "-o", run)
    assert code == exitcodes.USAGE_ERROR and "-o" in err and "that is an input of this command" in err
    assert out == "" and run.read_bytes() == before


# --------------------------------------------------------------------------- input files that are not files

def test_a_device_as_a_pddl_file_is_read_no_further_than_the_cap(capsys):
    code, out, err, peak = tamp_process("check", "/dev/zero", GRIPPER[1])
    assert code == exitcodes.INPUT_ERROR
    assert "/dev/zero:1:1: error: file is more than the limit of 32 MiB" in err
    assert peak < 200       # 32 MiB read, not the endless device


def _endless_writer(fifo: Path, chunk: bytes) -> None:
    def endless():
        with open(fifo, "wb") as f:
            try:
                while True:
                    f.write(chunk)
            except BrokenPipeError:
                pass
    threading.Thread(target=endless, daemon=True).start()


@pytest.mark.parametrize("command", [["check", "{fifo}", GRIPPER[1]], ["fmt", "{fifo}"]])
def test_a_pipe_as_a_pddl_file_is_read_once_and_capped(tmp_path, command):
    fifo = tmp_path / "domain.pddl"
    os.mkfifo(fifo)
    args = [str(a).format(fifo=fifo) for a in command]
    _endless_writer(fifo, b"; a comment\n" * 4096)
    code, _, err, peak = tamp_process(*args)
    assert code == exitcodes.INPUT_ERROR and f"{fifo}:1:1: error: file is more than the limit of 32 MiB" in err
    assert peak < 200

    def once():
        with open(fifo, "wb") as f:
            f.write(Path(GRIPPER[0]).read_bytes())
    threading.Thread(target=once, daemon=True).start()
    code, out, err, _ = tamp_process(*args, timeout=30)    # opened once: a second open would wait for ever
    assert code == exitcodes.SUCCESS, err


def test_fmt_reads_standard_input_no_further_than_the_cap():
    with open("/dev/zero", "rb") as zeros:
        code, out, err, peak = tamp_process("fmt", "-", stdin=zeros)
    assert code == exitcodes.INPUT_ERROR and out == ""
    assert err.startswith("<stdin>:1:1: error: file is more than the limit of 32 MiB")
    assert peak < 200       # 32 MiB read, not the endless device


def test_fmt_reads_an_endless_pipe_on_standard_input_no_further_than_the_cap():
    proc = subprocess.Popen([sys.executable, "-c", "import sys\nwhile True: sys.stdout.write('; a comment\\n' * 4096)"],
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    try:
        code, out, err, peak = tamp_process("fmt", "-", stdin=proc.stdout)
    finally:
        proc.kill()
        proc.wait()
    assert code == exitcodes.INPUT_ERROR and "<stdin>:1:1: error: file is more than the limit of 32 MiB" in err
    assert peak < 200


def test_a_scene_file_is_read_no_further_than_the_cap(tmp_path):
    fifo = tmp_path / "scene.json"
    os.mkfifo(fifo)
    _endless_writer(fifo, b" " * 65536)
    code, _, err, peak = tamp_process("check", fifo)
    assert code == exitcodes.INPUT_ERROR
    assert err.startswith(f"{fifo}:1:1: error: file is more than the limit of 32 MiB"), err
    assert peak < 250


# --------------------------------------------------------------------------- nesting

def _nested(kind: str, depth: int, leaf: str) -> str:
    heads = {"and": "(and ", "or": "(or ", "not": "(not ", "imply": "(imply (p) ", "exists": "(exists (?x) "}
    return heads[kind] * depth + leaf + ")" * depth


@pytest.mark.parametrize("kind", ["and", "or", "not", "imply", "exists"])
@pytest.mark.parametrize("command", ["check", "ground", "plan", "validate"])
def test_the_deepest_nesting_the_parser_accepts_goes_through_every_pass(tmp_path, kind, command):
    from tampcli.lang.parser import MAX_NESTING

    # exists nests cost grounding time that grows fast with depth (a few levels less keep it short)
    depth = (MAX_NESTING - 10) if kind != "exists" or command in ("check", "validate") else 300
    depth -= depth % 2          # an even number of nots: the precondition holds
    domain = tmp_path / "d.pddl"
    domain.write_text("(define (domain deep) (:requirements :adl) (:predicates (p) (q))\n"
                      f"(:action a :parameters () :precondition {_nested(kind, depth, '(p)')} :effect (q)))")
    problem = tmp_path / "p.pddl"
    problem.write_text(f"(define (problem x) (:domain deep) (:objects o) (:init (p)) (:goal {_nested('and', depth, '(q)')}))")
    plan = tmp_path / "plan"
    plan.write_text("(a)\n")
    args = [command, domain, problem] + ([plan] if command == "validate" else [])
    code, out, err, _ = tamp_process(*args)
    assert code == exitcodes.SUCCESS, err
    assert "RecursionError" not in err


def test_nesting_past_the_limit_is_a_located_error(tmp_path):
    from tampcli.lang.parser import MAX_NESTING

    domain = tmp_path / "d.pddl"
    domain.write_text("(define (domain deep) (:predicates (p) (q))\n"
                      f"(:action a :parameters () :precondition {_nested('and', MAX_NESTING, '(p)')} :effect (q)))")
    code, _, err, _ = tamp_process("check", domain, GRIPPER[1])
    assert code == exitcodes.INPUT_ERROR
    assert "d.pddl:2:" in err and f"nested more than {MAX_NESTING} levels deep" in err


# --------------------------------------------------------------------------- the time limit holds for the whole command

def _exploding_htn(folder: Path, objects: int = 40) -> tuple[Path, Path]:
    """An HDDL task whose one method has five parameters over `objects` objects: grounding it
    takes far longer than any time limit given here."""
    domain = folder / "domain.hddl"
    domain.write_text("""(define (domain blow) (:requirements :hierarchy :typing)
  (:types obj) (:predicates (p ?a - obj) (done))
  (:task goal :parameters ())
  (:method m :parameters (?a ?b ?c ?d ?e - obj) :task (goal) :ordered-subtasks (and (act ?a ?b ?c ?d ?e)))
  (:action act :parameters (?a ?b ?c ?d ?e - obj)
    :precondition (and (p ?a) (p ?b) (p ?c) (p ?d) (p ?e)) :effect (done)))""")
    names = [f"o{i}" for i in range(objects)]
    problem = folder / "p.hddl"
    problem.write_text(f"(define (problem b) (:domain blow) (:objects {' '.join(names)} - obj) "
                       f"(:htn :ordered-subtasks (goal)) (:init {' '.join(f'(p {n})' for n in names)}))")
    return domain, problem


def test_the_time_limit_ends_htn_grounding(tmp_path):
    domain, problem = _exploding_htn(tmp_path)
    # a grounded planner: auto's lifted planners solve it without grounding
    code, out, err, peak = tamp_process("plan", domain, problem, "-p", "htn-dfs", "--time-limit", "2", timeout=30)
    assert code == exitcodes.OUT_OF_TIME, err
    assert "no plan: time limit reached" in out + err
    assert peak < 1000



def _pigeonhole_htn(folder: Path, holes: int = 12) -> tuple[Path, Path]:
    """An HDDL task with no plan that only a search finds out: one pigeon more than holes, each
    placed by a recursive method. Grounding is quick (pigeons x holes actions) and relaxed
    reachability sees every pigeon placed, so the search is the whole run."""
    domain = folder / "domain.hddl"
    domain.write_text("""(define (domain pigeons) (:requirements :hierarchy :typing :negative-preconditions)
  (:types pigeon hole) (:predicates (placed ?p - pigeon) (used ?h - hole))
  (:task place-all :parameters ())
  (:method m-place :parameters (?p - pigeon ?h - hole) :task (place-all)
    :precondition (and (not (placed ?p)) (not (used ?h))) :ordered-subtasks (and (put ?p ?h) (place-all)))
  (:method m-done :parameters () :task (place-all) :ordered-subtasks (and))
  (:action put :parameters (?p - pigeon ?h - hole) :precondition (and (not (placed ?p)) (not (used ?h)))
    :effect (and (placed ?p) (used ?h))))""")
    pigeons, places = [f"p{i}" for i in range(holes + 1)], [f"h{i}" for i in range(holes)]
    problem = folder / "p.hddl"
    problem.write_text(f"(define (problem ph) (:domain pigeons) (:objects {' '.join(pigeons)} - pigeon "
                       f"{' '.join(places)} - hole) (:htn :ordered-subtasks (place-all)) (:init) "
                       f"(:goal (and {' '.join(f'(placed {p})' for p in pigeons)})))")
    return domain, problem


def test_an_htn_search_out_of_time_reports_what_it_tried(tmp_path):
    # the searches stop themselves at the deadline; the command's alarm, a moment later, must not
    # cut them off before they return their counts
    import json

    domain, problem = _pigeonhole_htn(tmp_path)
    code, out, err, _ = tamp_process("plan", domain, problem, "--time-limit", "3", "--json", timeout=30)
    assert code == exitcodes.OUT_OF_TIME, err
    report = json.loads(out)
    assert report["status"] == "out of time"
    assert report["statistics"]["methods"] > 0 and report["statistics"]["expanded"] > 0
    assert report["timings"]["search"] > 0 and report["planner"]


# --------------------------------------------------------------------------- replay

@pytest.fixture(scope="module")
def kitchen_run(tmp_path_factory):
    pytest.importorskip("pybullet", reason="robot replays need pybullet: pip install 'tamp[robot]'")
    path = tmp_path_factory.mktemp("kitchen") / "run.mcap"
    code, _, err, _ = tamp_process("plan", KITCHEN / "domain.pddl", KITCHEN / "problem.pddl", "--algorithm", "focused",
                                   "-q", "-o", path)
    assert code == 0, err
    return path


def _slowed(run_path: Path, out: Path, factor: float) -> Path:
    """The run with every trajectory's times multiplied by `factor`: the same motion, said to last longer."""
    import json
    from dataclasses import replace

    from tampcli.record import read_run, write_run

    def stretch(data):
        if isinstance(data, dict):
            if "times" in data and "positions" in data:
                data["times"] = [t * factor for t in data["times"]]
            for v in data.values():
                stretch(v)
        elif isinstance(data, list):
            for v in data:
                stretch(v)
        return data

    run = read_run(run_path)
    steps = tuple(replace(s, values=stretch(json.loads(json.dumps(s.values)))) for s in run.plan.steps)
    write_run(out, replace(run.plan, steps=steps), run.inputs, {})
    return out


def test_replay_refuses_motions_longer_than_it_simulates(kitchen_run, tmp_path):
    from tampcli.replay.simulation import MAX_STEP_SECONDS

    slow = _slowed(kitchen_run, tmp_path / "slow.mcap", 1000)
    assert slow.stat().st_size < 100_000
    code, out, err, peak = tamp_process("replay", slow, timeout=30)
    assert code == exitcodes.INPUT_ERROR
    assert err.count("\n") == 1 and "longer than a replay simulates" in err and f"{MAX_STEP_SECONDS:g} s for each" in err
    assert peak < 400


def test_replay_of_a_motion_value_that_does_not_read_is_bad_input(kitchen_run, tmp_path):
    import json
    from dataclasses import replace

    from tampcli.record import read_run, write_run

    run = read_run(kitchen_run)
    values = json.loads(json.dumps(run.plan.steps[0].values))
    motion = next(e["value"] for e in values.values() if isinstance(e.get("value"), dict) and "positions" in e["value"])
    motion["positions"] = [[1.0, 2.0]] * len(motion["times"])       # rows of 2 numbers for a 7-joint arm
    steps = (replace(run.plan.steps[0], values=values), *run.plan.steps[1:])
    write_run(tmp_path / "bad.mcap", replace(run.plan, steps=steps), run.inputs, {})
    code, _, err, _ = tamp_process("replay", tmp_path / "bad.mcap")
    assert code == exitcodes.INPUT_ERROR, err
    assert err.count("\n") == 1 and "a motion value does not read" in err


def test_replay_stops_at_its_time_limit(kitchen_run, tmp_path):
    slow = _slowed(kitchen_run, tmp_path / "slow.mcap", 40)       # within the cap, minutes of physics
    code, out, err, _ = tamp_process("replay", slow, "--time-limit", "2", timeout=30)
    assert code == exitcodes.OUT_OF_TIME
    assert "replay stopped: time limit of 2 s reached" in err


def test_replay_takes_the_run_size_limit(tmp_path, capsys):
    from run_fixtures import make_run

    run = make_run(tmp_path / "r.mcap", "depots")
    assert tamp(capsys, "replay", run)[0] == exitcodes.SUCCESS
    (tmp_path / "big.mcap").write_bytes(run.read_bytes() + b"\0" * (1 << 20))
    code, _, err = tamp(capsys, "replay", tmp_path / "big.mcap", "--max-run-size", "1")
    assert code == exitcodes.INPUT_ERROR and "larger than the run size limit" in err


# --------------------------------------------------------------------------- signals

def _gripper(folder: Path, balls: int) -> Path:
    objects = " ".join(f"ball{i}" for i in range(1, balls + 1))
    problem = folder / "p.pddl"
    problem.write_text(
        "(define (problem big) (:domain gripper-strips) (:objects rooma roomb left right " + objects + ")\n"
        "(:init (room rooma) (room roomb) (gripper left) (gripper right) (at-robby rooma) (free left) (free right) "
        + " ".join(f"(ball ball{i}) (at ball{i} rooma)" for i in range(1, balls + 1)) + ")\n"
        "(:goal (and " + " ".join(f"(at ball{i} roomb)" for i in range(1, balls + 1)) + ")))")
    return problem


def _signalled_at(proc, rss: float) -> str:
    """SIGTERM to `proc` once it holds `rss` MiB; its stderr."""
    while proc.poll() is None and rss_mib(proc.pid) < rss:
        time.sleep(0.1)
    assert proc.poll() is None, proc.communicate()
    proc.send_signal(signal.SIGTERM)
    return proc.communicate(timeout=WALL_BOUND)[1]


# `python -m tampcli`, with an exit hook that only the interpreter's shutdown runs (the shutdown that
# goes on to free what the process holds, object by object)
SHUTDOWN_SAYS_SO = ("import atexit, sys\n"
                    "atexit.register(lambda: sys.stderr.write('interpreter shut down\\n'))\n"
                    "from tampcli.entry import main\n"
                    "main()\n")


def test_sigterm_ends_a_planner_holding_much_memory_at_once(tmp_path):
    # HTN grounding that holds 1.5 GB in small objects, which take seconds to free one by one
    # (docs/performance.md): the process ends without freeing them, not through the interpreter's shutdown
    domain, problem = _exploding_htn(tmp_path)
    proc = start(SHUTDOWN_SAYS_SO, "plan", domain, problem, "-p", "htn-dfs")   # grounded (htn-lifted grounds nothing)
    try:
        err = _signalled_at(proc, 1500)
    finally:
        kill(proc)
    assert proc.returncode == exitcodes.INTERRUPTED and err.split() == ["interrupted"], err


def test_sigterm_stops_an_anytime_search_and_keeps_its_plan(tmp_path):
    # lama finds a plan, then searches on: SIGTERM then ends it with the plan printed and written
    plan_file = tmp_path / "plan"
    proc = start(None, "plan", GRIPPER[0], _gripper(tmp_path, 40), "-p", "lama", "--plan-file", plan_file,
                 "-o", tmp_path / "run.mcap")
    try:
        while proc.poll() is None and not plan_file.exists():
            time.sleep(0.1)
        err = _signalled_at(proc, 0)
    finally:
        kill(proc)
    assert proc.returncode == exitcodes.SUCCESS, err
    assert "search stopped (interrupted); the plan is the best found" in err
    from tampcli.record import read_run

    assert plan_file.read_text().startswith("(") and len(read_run(tmp_path / "run.mcap").plan) > 0


def test_a_signal_while_the_outputs_are_written_waits_for_them(capsys, tmp_path, monkeypatch):
    from tampcli.commands import error_handling, plan_output
    from tampcli.record import read_run

    real = plan_output.PlanOutput.write_run
    ended = []

    def signalled_while_writing(self, plan, contents):
        os.kill(os.getpid(), signal.SIGTERM)        # delivered here, in the middle of the outputs
        real(self, plan, contents)

    monkeypatch.setattr(plan_output.PlanOutput, "write_run", signalled_while_writing)
    monkeypatch.setattr(error_handling.os, "_exit", lambda code: (ended.append(code), sys.exit(code)))
    monkeypatch.setattr(error_handling, "_interrupted_frames", [])
    import gc

    try:
        code, out, err = tamp(capsys, "plan", *GRIPPER, "-o", tmp_path / "run.mcap", "--plan-file", tmp_path / "plan")
    finally:
        gc.enable()
    assert code == exitcodes.SUCCESS and ended == [exitcodes.SUCCESS]
    assert "interrupted while writing the outputs: they were finished first" in err
    assert len(read_run(tmp_path / "run.mcap").plan) == len((tmp_path / "plan").read_text().splitlines()) - 1
