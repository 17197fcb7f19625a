"""`tamp plan` and `tamp planners` end to end: exit codes, stdout, the plan file."""
import json
import re
from pathlib import Path

import pytest
from cli_support import tamp

from tampcli import exitcodes
from tampcli.lang import load_task
from tampcli.planfile import parse_plan_text, read_plan_file
from tampcli.validate import validate_plan

DATA = Path(__file__).resolve().parent.parent / "data"
GRIPPER = (str(DATA / "gripper" / "domain.pddl"), str(DATA / "gripper" / "p01.pddl"))
BRIEFCASE = (str(DATA / "briefcaseworld" / "domain.pddl"), str(DATA / "briefcaseworld" / "p01.pddl"))
ELEVATORS = (str(DATA / "elevators" / "domain.pddl"), str(DATA / "elevators" / "p01.pddl"))
HERE = Path(__file__).resolve().parent / "data"
TOKENS = str(HERE / "tokens-domain.pddl")


@pytest.fixture
def terminal(monkeypatch):
    """stdout as a terminal for `tamp plan` (the statistics rows stay plain text)."""
    from tampcli.commands import plan_output

    monkeypatch.setattr(plan_output, "is_terminal", lambda err=False: not err)


def test_on_a_terminal_plan_prints_numbered_steps_and_statistics_and_writes_an_ipc_plan_file(capsys, tmp_path,
                                                                                                terminal):
    plan_file = tmp_path / "sas_plan"
    code, out, err = tamp(capsys, "plan", *GRIPPER, "--plan-file", str(plan_file))
    assert code == exitcodes.SUCCESS
    text = plan_file.read_text()
    steps = [line for line in text.splitlines() if line.startswith("(")]
    assert text.splitlines()[-1].startswith("; cost = ") and text.rstrip().endswith("(unit cost)")
    for i, step in enumerate(steps, 1):
        assert f"{i}  {step}" in out
    for row in ("parse time", "ground time", "search time", "expanded", "generated", "evaluated", "plan length",
                "plan cost"):
        assert row in out
    domain, problem, _ = load_task(*GRIPPER)
    report = validate_plan(domain, problem, read_plan_file(str(plan_file)).plan)
    assert report.valid and report.cost == len(steps)
    assert not list(tmp_path.glob(".sas_plan.*"))          # the temporary file was renamed


def test_piped_stdout_is_the_plan_file_and_the_statistics_go_to_stderr(capsys, tmp_path):
    plan_file = tmp_path / "sas_plan"
    code, out, err = tamp(capsys, "plan", *GRIPPER, "--plan-file", str(plan_file))
    assert code == exitcodes.SUCCESS
    assert out == plan_file.read_text()
    assert "plan length" in err and "expanded" in err and "plan length" not in out
    # the whole command's time too, which holds the planner's own times
    process = float(re.search(r"^process +([0-9.]+) s since tamp started", err, re.MULTILINE).group(1))
    search = float(re.search(r"^search time +([0-9.]+) s", err, re.MULTILINE).group(1))
    assert process >= search
    piped = tmp_path / "plan.txt"
    piped.write_text(out)
    code, report, _ = tamp(capsys, "validate", *GRIPPER, str(piped))
    assert code == exitcodes.SUCCESS and "1 valid" in report


def test_quiet_prints_only_the_plan_even_on_a_terminal(capsys, terminal):
    code, out, err = tamp(capsys, "plan", *GRIPPER, "-q", "-p", "astar", "-H", "lmcut")
    assert code == 0
    plan_file = parse_plan_text(out)
    domain, problem, _ = load_task(*GRIPPER)
    report = validate_plan(domain, problem, plan_file.plan, claimed_cost=plan_file.claimed_cost)
    assert report.valid and plan_file.claimed_cost == len(plan_file.plan) > 0
    assert err == ""


def test_json_is_one_document_with_the_plan_cost_status_statistics_and_planner(capsys, tmp_path):
    code, out, err = tamp(capsys, "plan", *GRIPPER, "--json", "-p", "astar(lmcut())", "--plan-file",
                          str(tmp_path / "sas_plan"))
    assert code == exitcodes.SUCCESS
    doc = json.loads(out)
    assert doc["schema"] == "tamp.plan/1" and doc["status"] == "solved" and doc["exit_code"] == 0
    assert doc["planner"] == "astar(lmcut)"              # what -p reads back
    assert doc["plan_text"] == (tmp_path / "sas_plan").read_text()
    steps = parse_plan_text(doc["plan_text"]).plan.steps
    assert [(s["action"], tuple(s["args"])) for s in doc["plan"]] == [(s.action, s.args) for s in steps]
    assert doc["cost"] == doc["length"] == len(steps) and doc["unit_cost"] is True
    assert doc["statistics"]["optimal"] is True and doc["statistics"]["expanded"] > 0
    assert set(doc["timings"]) == {"parse", "ground", "search"}
    assert "plan length" not in err


def test_json_without_a_plan_says_why(capsys):
    code, out, _ = tamp(capsys, "plan", TOKENS, str(HERE / "tokens-p01.pddl"), "--json")
    doc = json.loads(out)
    assert code == doc["exit_code"] == exitcodes.UNSOLVABLE
    assert doc["status"] == "unsolvable" and doc["plan"] is None and doc["cost"] is None
    assert any("unsolvable" in note for note in doc["notes"])


def test_progress_lines_go_to_a_stderr_that_is_not_a_terminal(capsys, monkeypatch):
    import time

    from tampcli import search
    from tampcli.commands import classical_plan

    monkeypatch.setattr(classical_plan, "STATUS_DELAY", 0.001)
    solve = search.solve

    def slow_solve(*args, **kwargs):        # a long search: the progress thread gets its turn
        time.sleep(0.3)
        return solve(*args, **kwargs)

    monkeypatch.setattr(search, "solve", slow_solve)
    code, out, err = tamp(capsys, "plan", *GRIPPER, "-p", "astar", "-H", "blind")
    assert code == exitcodes.SUCCESS
    progress = [line for line in err.splitlines() if line.startswith("progress: astar: ")]
    assert progress and all("expanded" in line and "evaluated" in line and line.endswith(" s") for line in progress)
    assert "progress" not in out
    code, out, err = tamp(capsys, "plan", *GRIPPER, "-p", "astar", "-H", "blind", "-q")
    assert code == exitcodes.SUCCESS and "progress" not in err


@pytest.mark.parametrize("args", [("-p", "gbfs", "-H", "hff", "--lazy", "--preferred"), ("-p", "wastar", "-w", "2"),
                                  ("-p", "ehc", "-H", "hadd"), ("-p", "gbfs", "-H", "hff", "-H", "lmcount"),
                                  ("-p", "lama", "--time-limit", "30"), ("--seed", "3", "--memory-limit", "4G"),
                                  ("--planner=gbfs", "--heuristic", "hff", "--heuristic=lmcount", "--no-preferred"),
                                  ("-w", "2.5", "--keep-irrelevant", "--strict", "--trace")])
def test_search_options(capsys, args):
    code, out, err = tamp(capsys, "plan", *GRIPPER, *args)
    assert code == 0
    assert "plan length" in err
    domain, problem, _ = load_task(*GRIPPER)
    assert validate_plan(domain, problem, parse_plan_text(out).plan).valid


def test_options_may_stand_between_the_files(capsys):
    code, out, _ = tamp(capsys, "plan", "--quiet", GRIPPER[0], "-p", "astar", "-Hblind", GRIPPER[1])
    assert code == 0 and "(pick" in out and "plan length" not in out


def test_an_input_error_is_a_located_error_and_its_exit_code(capsys, tmp_path):
    broken = tmp_path / "p.pddl"
    broken.write_text("(define (problem p) (:domain gripper-strips) (:objects a b")
    code, out, err = tamp(capsys, "plan", GRIPPER[0], str(broken))
    assert code == exitcodes.INPUT_ERROR
    assert "p.pddl:1:" in err and "Traceback" not in err and out == ""


def test_unsolvable_and_incomplete_exit_codes(capsys):
    code, out, err = tamp(capsys, "plan", TOKENS, str(HERE / "tokens-p01.pddl"))
    assert code == exitcodes.UNSOLVABLE
    assert "proved unsolvable" in err
    code, _, err = tamp(capsys, "plan", TOKENS, str(HERE / "tokens-p01.pddl"), "-p", "ehc", "-H", "hff")
    assert code == exitcodes.UNSOLVED_INCOMPLETE
    code, out, _ = tamp(capsys, "plan", TOKENS, str(HERE / "tokens-p02.pddl"), "-q")
    assert code == 0 and "(do j1)" in out


def test_unsupported_feature_exit_code(capsys, monkeypatch):
    from tampcli.search.registry import Capabilities, Entry, registry

    monkeypatch.setitem(registry().entries, "test-no-conditional", Entry(
        "heuristic", "test-no-conditional", "refuses conditional effects", "tampcli.search.heuristics.hmax:HMax",
        Capabilities(conditional_effects=False)))
    code, out, err = tamp(capsys, "plan", *BRIEFCASE, "-p", "astar", "-H", "test-no-conditional")
    assert code == exitcodes.UNSUPPORTED
    assert "conditional effects" in err and "Traceback" not in err
    assert out == ""


@pytest.mark.parametrize("args, words", [(("-p", "astra"), "did you mean astar"),
                                         (("-p", "lama", "-H", "hff"), "fixes its heuristics"),
                                         (("--memory-limit", "lots"), "memory-limit")])
def test_usage_errors(capsys, args, words):
    code, _, err = tamp(capsys, "plan", *GRIPPER, *args)
    assert code == exitcodes.USAGE_ERROR
    assert words in err


def test_time_limit_reached_before_the_search(capsys, monkeypatch):
    import time

    import tampcli.ground

    monkeypatch.setattr(tampcli.ground, "ground", lambda *args, **kwargs: time.sleep(60))
    code, _, err = tamp(capsys, "plan", *GRIPPER, "--time-limit", "0.2")
    assert code == exitcodes.OUT_OF_TIME
    assert "time limit" in err


def test_planners_lists_the_registry(capsys):
    code, out, _ = tamp(capsys, "planners")
    assert code == 0
    for name in ("lama", "lama-first", "seq-opt-lmcut", "astar", "gbfs", "ehc", "bfs", "hff", "lmcut", "lmcount",
                 "hmax", "hadd", "blind", "goalcount"):
        assert name in out
    code, out, _ = tamp(capsys, "planners", "--json")
    entries = {e["name"]: e for e in json.loads(out)}
    assert entries["lmcut"]["capabilities"]["admissible"] is True
    assert entries["goalcount"]["capabilities"]["action_costs"] is False
    assert entries["seq-opt-lmcut"]["capabilities"]["optimal"] is True
    assert entries["lama-first"]["capabilities"]["optimal"] is False
    assert entries["lama"]["capabilities"]["anytime"] is True


def test_anytime_search_stopped_by_the_time_limit_keeps_its_best_plan(capsys, tmp_path):
    """LAMA needs far longer than the limit to prove its last plan optimal on elevators p01 (its
    first plan takes a fraction of a second)."""
    plan_file = tmp_path / "plan"
    code, out, err = tamp(capsys, "plan", *ELEVATORS, "-p", "lama", "--time-limit", "1.5", "--plan-file", str(plan_file))
    assert code == exitcodes.SUCCESS
    assert "best found" in err and "out of time" in err
    domain, problem, _ = load_task(*ELEVATORS)
    assert validate_plan(domain, problem, read_plan_file(str(plan_file)).plan).valid


def test_statistics_say_what_the_grounding_left_out(capsys):
    satellite = (str(DATA / "satellite" / "domain.pddl"), str(DATA / "satellite" / "p01.pddl"))
    from tampcli.ground import GroundingStats, ground

    stats = GroundingStats()
    ground(*load_task(*satellite)[:2], stats)
    assert stats.irrelevant_actions > 0
    code, _, err = tamp(capsys, "plan", *satellite)
    assert code == exitcodes.SUCCESS
    assert f"{stats.irrelevant_facts} facts, {stats.irrelevant_actions} actions" in err
    code, _, err = tamp(capsys, "plan", *satellite, "--keep-irrelevant")
    assert code == exitcodes.SUCCESS and "left out as irrelevant" not in err


def test_an_anytime_search_reports_each_cheaper_plan_as_it_is_found():
    from tampcli.ground import ground
    from tampcli.search import solve

    domain, problem, _ = load_task(*ELEVATORS)
    task = ground(domain, problem)
    heard = []
    result = solve(task, "lama", time_limit=3, on_plan=lambda cost, plan: heard.append((cost, plan)))
    assert len(heard) >= 2, "elevators p01 should give LAMA more than one plan"
    costs = [cost for cost, _ in heard]
    assert costs == sorted(set(costs), reverse=True)            # each cheaper than the one before
    assert heard[-1] == (result.cost, list(result.plan))
    from tampcli.plan import Plan, PlanStep

    actions = task.actions
    for cost, plan in heard:
        steps = tuple(PlanStep(actions[a].name, actions[a].args) for a in plan)
        report = validate_plan(domain, problem, Plan(steps, unit_cost=False))
        assert report.valid and report.cost == cost


def test_sigterm_stops_an_anytime_search_with_its_plan_file_already_written(tmp_path):
    """The plan file is written when the first plan is found, long before LAMA would end on its own;
    SIGTERM then ends tamp as Ctrl-C does: exit 0 with the best plan."""
    import signal
    import subprocess
    import sys
    import time

    plan_file = tmp_path / "plan"
    process = subprocess.Popen([sys.executable, "-m", "tampcli", "plan", *ELEVATORS, "-p", "lama",
                                "--plan-file", str(plan_file)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True)
    try:
        deadline = time.monotonic() + 120
        while not plan_file.exists() and process.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        assert plan_file.exists() and process.poll() is None, "no plan file while LAMA was still improving"
        written_early = read_plan_file(str(plan_file)).plan
        process.send_signal(signal.SIGTERM)
        out, err = process.communicate(timeout=60)
    finally:
        process.kill()
    assert process.returncode == exitcodes.SUCCESS, err
    assert "interrupted" in err and "best found" in err
    domain, problem, _ = load_task(*ELEVATORS)
    final = read_plan_file(str(plan_file)).plan
    assert validate_plan(domain, problem, written_early).valid
    assert validate_plan(domain, problem, final).valid
    assert parse_plan_text(out).plan == final           # stdout, a pipe: the same plan, in the same format


def test_planners_says_whether_the_heuristics_run_compiled(capsys, monkeypatch):
    from tampcli.search.heuristics import kernel

    monkeypatch.setenv("TAMP_PURE_PYTHON", "1")
    _, out, _ = tamp(capsys, "planners")
    assert "run their Python code" in out
    monkeypatch.delenv("TAMP_PURE_PYTHON")
    _, out, _ = tamp(capsys, "planners")
    assert ("run compiled" in out) == kernel.available()


def test_planners_lists_everything_else_without_the_robot_extra(capsys, monkeypatch):
    # an install without ompl (no robot extra): the motion planners are simply not there
    from tampcli.geometry import motion
    from tampcli.lang.errors import UnsupportedError

    def no_ompl():
        raise UnsupportedError("motion planning needs OMPL's Python bindings")

    monkeypatch.setattr(motion, "_ompl", no_ompl)
    code, out, err = tamp(capsys, "planners")
    assert code == 0, err
    assert "lama-first" in out and "OMPL's Python bindings are not installed (pip install 'tamp[robot]')" in out
    code, out, _ = tamp(capsys, "planners", "--json")
    assert code == 0
    kinds = {e["kind"] for e in json.loads(out)}
    assert "motion" not in kinds and {"configuration", "htn", "stream"} <= kinds


def test_with_a_plan_every_family_exits_0_whatever_stopped_it(capsys):
    """The anytime rule (README, next to the exit codes) is the writer's, not each family's."""
    from tampcli.commands.plan_output import PlanOutput, PlanResult
    from tampcli.plan import Plan, PlanStep

    plan = Plan((PlanStep("pick", ("a",)),))
    for code in (exitcodes.OUT_OF_TIME, exitcodes.OUT_OF_MEMORY, exitcodes.INTERRUPTED):
        assert PlanOutput().write(PlanResult(plan, code, status="out of time")) == exitcodes.SUCCESS
        assert capsys.readouterr().out == "(pick a)\n; cost = 1 (unit cost)\n"
        assert PlanOutput(as_json=True).write(PlanResult(plan, code, status="out of time")) == exitcodes.SUCCESS
        doc = json.loads(capsys.readouterr().out)
        assert doc["exit_code"] == exitcodes.SUCCESS and doc["status"] == "out of time"
        assert PlanOutput().write(PlanResult(None, code)) == code


def test_let_plans_from_the_command_line(capsys):
    code, out, _ = tamp(capsys, "plan", *GRIPPER, "-q", "-p", "let(h, ff(), lazy_greedy([h], preferred=[h]))")
    assert code == 0 and "(drop" in out
