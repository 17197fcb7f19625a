"""One run (tampcli/bench/runner.py): its limits, a peer's placeholders, the status from the exit
code, and the plan checked by `tamp validate`."""
from __future__ import annotations

import sys

import pytest
from bench_support import DATA

from tampcli.bench import runner
from tampcli.bench.suite import Config, Generator, Problem, Run

GRIPPER = Problem("gripper/p01.pddl", "gripper", str(DATA / "gripper" / "p01.pddl"),
                  str(DATA / "gripper" / "domain.pddl"))
FD_PLAN = DATA / "gripper" / "plans-fd" / "p01.opt.plan"


def peer(command: str, expansions: str | None = None, time_limit: float = 30, memory_limit: str = "1G",
         seed: int = 0) -> dict:
    return runner.run_one(Run(GRIPPER, Config("peer", command, peer=True, expansions=expansions), seed,
                              time_limit, memory_limit))


def python(code: str) -> str:
    return "{python} -c " + repr(code)


def test_a_peer_gets_its_placeholders_and_its_plan_is_validated():
    row = peer(python("import shutil, sys; shutil.copy(sys.argv[1], sys.argv[2]); print('Expanded 42 state(s).')")
               + f" {FD_PLAN} {{plan}}", expansions=r"Expanded (\d+) state")
    assert (row["status"], row["valid"], row["exit_code"]) == ("solved", True, 0)
    assert (row["plan_cost"], row["plan_length"], row["expansions"]) == (11, 11, 42)
    assert row["error"] is None


def test_an_invalid_plan_is_marked_invalid():
    row = peer(python("import sys; open(sys.argv[1], 'w').write('(move roomb rooma)\\n')") + " {plan}")
    assert row["status"] == "solved" and row["valid"] is False


def test_an_anytime_peer_s_last_numbered_plan_counts():
    row = peer(python("import shutil, sys; open(sys.argv[2] + '.1', 'w').write('(move rooma roomb)\\n');"
                      "shutil.copy(sys.argv[1], sys.argv[2] + '.2')") + f" {FD_PLAN} {{plan}}")
    assert row["valid"] is True and row["plan_length"] == 11


@pytest.mark.parametrize("code, status", [(11, "unsolvable"), (12, "unsolved"), (22, "out-of-memory"),
                                          (23, "out-of-time"), (34, "unsupported"), (3, "error"), (0, "error")])
def test_the_status_is_the_exit_code_s_meaning(code, status):
    row = peer(python(f"import sys; print('gave up', file=sys.stderr); raise SystemExit({code})"))
    assert (row["status"], row["exit_code"], row["valid"]) == (status, code, None)
    assert row["error"] == "gave up"        # the last line of stderr says why


def test_a_run_past_its_time_limit_is_stopped_from_outside(monkeypatch):
    monkeypatch.setattr(runner, "GRACE", 0.2)
    row = peer(python("import time; time.sleep(120)"), time_limit=0.3)
    assert row["status"] == "out-of-time" and row["exit_code"] < 0     # by a signal


def test_the_memory_limit_is_the_run_s_address_space():
    row = peer(python("import resource; print(resource.getrlimit(resource.RLIMIT_AS)[0])"),
               expansions=r"^(\d+)$", memory_limit="700M")
    assert row["expansions"] == 700 * 2**20


@pytest.mark.skipif(runner.PRLIMIT is None, reason="util-linux's prlimit is not on this machine: the limit is then "
                    "set on the started process")
def test_the_memory_limit_holds_before_the_run_s_program_starts(monkeypatch):
    # a runner slow to set the limit on the started process (here: never) left a quick program
    # without one (seen under load: the test above read RLIM_INFINITY)
    import resource

    monkeypatch.setattr(resource, "prlimit", lambda *args: None)
    row = peer(python("import resource; print(resource.getrlimit(resource.RLIMIT_AS)[0])"),
               expansions=r"^(\d+)$", memory_limit="700M")
    assert row["expansions"] == 700 * 2**20


def test_a_peer_gets_the_seed_and_the_limits():
    row = peer(python("import sys; print(sum(int(a) for a in sys.argv[1:]))") + " {seed} {time_limit} {memory_mb}",
               expansions=r"^(\d+)$", seed=7, time_limit=30, memory_limit="1G")
    assert row["expansions"] == 7 + 30 + 1024


def test_a_peer_program_that_is_not_there_is_an_error_row():
    row = peer("/nonexistent/planner {domain} {problem}")
    assert row["status"] == "error" and "cannot start" in row["error"]


def test_tamp_configurations_run_tamp_plan_with_the_limits_and_the_seed():
    run = Run(GRIPPER, Config("c", "astar(lmcut())", ("--keep-irrelevant",)), 3, 10, "1G")
    command = runner.planner_command(run, "PLAN", None)
    assert command[:4] == [sys.executable, "-m", "tampcli", "plan"]
    assert command[4:] == [GRIPPER.domain, GRIPPER.problem, "-p", "astar(lmcut())", "--keep-irrelevant",
                           "--time-limit", "10", "--memory-limit", "1G", "--seed", "3", "--plan-file", "PLAN"]


def test_with_run_files_a_tamp_run_is_validated_from_its_run_file():
    row = runner.run_one(Run(GRIPPER, Config("c", "gbfs(hff())"), 0, 60, "2G", run_files=True))
    assert (row["status"], row["valid"]) == ("solved", True) and row["plan_length"] >= 11


def generated(command: str) -> Run:
    generator = Generator(command, str(DATA))
    return Run(Problem("family/n1", "family", generator.problem, generator.domain, 1, generator),
               Config("c", "gbfs(hff())"), 0, 60, "2G")


def test_a_generated_problem_is_written_into_the_run_s_folder_then_planned():
    # the generator copies gripper p01 for its size and seed, from the suite's folder (tests/data here)
    row = runner.run_one(generated(python("import shutil, sys; assert sys.argv[1:3] == ['1', '0'];"
                                          "shutil.copy('gripper/p01.pddl', sys.argv[3] + '/problem.pddl');"
                                          "shutil.copy('gripper/domain.pddl', sys.argv[3] + '/domain.pddl')")
                                   + " {size} {seed} {folder}"))
    assert (row["problem"], row["size"], row["status"], row["valid"]) == ("family/n1", 1, "solved", True)
    assert row["plan_length"] == 11


@pytest.mark.parametrize("code, words", [
    ("import sys; print('no such size', file=sys.stderr); raise SystemExit(3)", "generator: no such size"),
    ("import sys; open(sys.argv[1] + '/problem.pddl', 'w')", "generator: wrote no problem.pddl and domain.pddl")])
def test_a_generator_that_fails_gives_an_error_row_and_no_run(code, words):
    row = runner.run_one(generated(python(code) + " {folder}"))
    assert row["status"] == "error" and row["error"] == words and row["wall_time"] == 0.0
