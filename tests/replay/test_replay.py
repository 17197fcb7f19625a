"""`tamp replay`: the facts each step adds and deletes, and the replay log it writes."""
from __future__ import annotations

import json
from dataclasses import replace

from cli_support import tamp
from run_fixtures import costed_plan, make_run

from tampcli import exitcodes
from tampcli.record import read_run
from tampcli.replay import replay_run


def test_replay_lists_each_steps_adds_and_deletes(tmp_path):
    replay = replay_run(read_run(make_run(tmp_path / "run.mcap", "blocks")))
    assert replay.report.valid and len(replay.steps) == 6 == len(replay.states) - 1
    first = replay.steps[0]
    assert first.label == "(pick-up b)"
    assert set(first.added) == {"(holding b)"}
    assert set(first.deleted) == {"(ontable b)", "(clear b)", "(handempty)"}
    # a state is the one before with the step's changes applied
    before, after = set(replay.states[0].facts), set(replay.states[1].facts)
    assert after == (before - set(first.deleted)) | set(first.added)


def test_derived_facts_and_costs_show_in_the_replay(tmp_path):
    psr = replay_run(read_run(make_run(tmp_path / "psr.mcap", "psr-middle")))
    assert psr.report.valid and any(s.derived_added or s.derived_deleted for s in psr.steps)
    elevators = replay_run(read_run(make_run(tmp_path / "el.mcap", "elevators")))
    assert elevators.steps[0].fluents == (("(total-cost)", 0, 7),)


def test_the_command_prints_a_table_and_writes_a_replay_log(tmp_path, capsys):
    from mcap.reader import make_reader

    run = make_run(tmp_path / "run.mcap", "gripper")
    out_path = tmp_path / "replay.mcap"
    code, out, _ = tamp(capsys, "replay", run, "-o", out_path)
    assert code == exitcodes.SUCCESS
    assert "adds" in out and "deletes" in out and "(carry " in out
    assert f"wrote {out_path}: 14 states" in out
    with open(out_path, "rb") as f:
        messages = [(ch.topic, m.log_time, json.loads(m.data)) for _, ch, m in make_reader(f).iter_messages()]
    states = [(t, body) for topic, t, body in messages if topic == "/state"]
    origin = read_run(out_path).metadata["tamp.run"]["clock_origin_ns"]
    assert [t - origin for t, _ in states] == [k * 10 ** 9 for k in range(14)]
    assert states[1][1]["action"] == costed_plan("gripper").steps[0].label
    assert states[1][1]["added"] and states[1][1]["deleted"]
    logs = [body for topic, _, body in messages if topic == "/log"]
    assert len(logs) == 13 and logs[0]["message"].startswith("step 1 (")
    # the replay log is itself a run file
    assert tamp(capsys, "validate", out_path)[0] == exitcodes.SUCCESS


def test_a_plan_that_breaks_replays_up_to_the_failing_step(tmp_path, capsys):
    plan = costed_plan("blocks")
    broken = replace(plan, steps=plan.steps[:2] + plan.steps[3:])
    run = make_run(tmp_path / "run.mcap", "blocks", plan=broken, claimed_cost=plan.cost)
    out_path = tmp_path / "replay.mcap"
    code, out, _ = tamp(capsys, "replay", run, "-o", out_path)
    assert code == exitcodes.PLAN_INVALID
    assert "INVALID: step 3 of 5" in out
    replayed = read_run(out_path)
    assert len(replayed.plan) == 2 and len(replayed.states) == 3
    assert replayed.metadata["tamp.replay"] == {"source": str(run), "valid": False, "steps_applied": 2}
    assert replayed.log[-1].level == "error"


def test_step_mode_pauses_only_in_a_terminal(tmp_path, capsys):
    code, out, _ = tamp(capsys, "replay", "--step", make_run(tmp_path / "run.mcap", "visitall"))
    assert code == exitcodes.SUCCESS and "(move" in out


def test_trace_gives_the_states_a_run_file_records(tmp_path):
    from run_fixtures import task_files

    from tampcli.lang import load_task
    from tampcli.replay import trace

    plan = costed_plan("childsnack")
    states = trace(*load_task(*task_files("childsnack"))[:2], plan)
    assert len(states) == len(plan) + 1
    run = read_run(make_run(tmp_path / "run.mcap", "childsnack", plan=plan, states=states))
    assert run.states == states


def test_json_is_one_document_with_each_steps_facts_and_the_verdict(tmp_path, capsys):
    replay = replay_run(read_run(make_run(tmp_path / "run.mcap", "blocks")))
    code, out, err = tamp(capsys, "replay", tmp_path / "run.mcap", "--json", "-o", tmp_path / "replay.mcap")
    assert code == exitcodes.SUCCESS
    doc = json.loads(out)
    assert doc["schema"] == "tamp.replay/1" and doc["kind"] == "symbolic" and doc["valid"] is True
    assert doc["exit_code"] == 0 and doc["report"]["valid"] is True
    assert [(s["action"], set(s["added"]), set(s["deleted"])) for s in doc["steps"]] == [
        (s.label, set(s.added), set(s.deleted)) for s in replay.steps]
    assert "wrote" in err                   # stdout holds the document alone
    elevators = make_run(tmp_path / "el.mcap", "elevators")
    doc = json.loads(tamp(capsys, "replay", elevators, "--json")[1])
    assert doc["steps"][0]["fluents"] == [{"name": "(total-cost)", "before": 0, "after": 7}]


def test_json_of_a_plan_that_breaks_exits_1_and_says_where(tmp_path, capsys):
    plan = costed_plan("blocks")
    broken = replace(plan, steps=plan.steps[:2] + plan.steps[3:])
    run = make_run(tmp_path / "run.mcap", "blocks", plan=broken, claimed_cost=plan.cost)
    code, out, _ = tamp(capsys, "replay", run, "--json")
    doc = json.loads(out)
    assert code == doc["exit_code"] == exitcodes.PLAN_INVALID and doc["valid"] is False
    assert len(doc["steps"]) == 2 and doc["report"]["failures"][0]["step"] == 3


def test_json_and_step_are_refused_together(tmp_path, capsys):
    code, _, err = tamp(capsys, "replay", make_run(tmp_path / "run.mcap", "blocks"), "--json", "--step")
    assert code == exitcodes.USAGE_ERROR and "--json and --step" in err
