"""Run files: what goes in comes back, any MCAP reader decodes every channel, versions, atomic writes."""
from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from run_fixtures import costed_plan, make_run, task_files

from tampcli.plan import Plan, PlanStep
from tampcli.record import (
    FORMAT_VERSION,
    LogLine,
    RunFileError,
    StateRecord,
    read_run,
    schemas,
    write_run,
)

DOC = Path(__file__).resolve().parents[2] / "docs" / "run-format.md"


def test_what_is_written_is_read_back(tmp_path):
    plan = costed_plan("elevators")
    path = make_run(tmp_path / "run.mcap", "elevators", plan=plan,
                    log=["grounding done", LogLine("search started", "debug", 0.25, "search")])
    run = read_run(path)
    assert run.plan == plan and [s.cost for s in run.plan.steps] == [s.cost for s in plan.steps]
    assert run.plan.planner == plan.planner and run.plan.statistics == {"expanded": 12, "generated": 40}
    assert run.claimed_cost == 93 and not run.plan.unit_cost and run.format_version == FORMAT_VERSION
    domain, problem = task_files("elevators")
    assert run.inputs["domain"].text == domain.read_text() and run.inputs["problem"].text == problem.read_text()
    assert run.inputs["problem"].name == "p01.pddl"
    assert run.metadata["tamp.planner"] == {"search": "lazy_greedy", "heuristic": "ff"}
    assert run.metadata["tamp.timings"] == {"parse": 0.01, "search": 0.2}
    assert run.metadata["tamp.run"]["seed"] == 7 and run.metadata["tamp.run"]["steps"] == 22
    assert run.log == (LogLine("grounding done"), LogLine("search started", "debug", 0.25, "search"))
    assert run.states is None


def _conforms(value, schema) -> bool:
    """A small JSON Schema check (type, properties, required, items, oneOf/const, minimum/maximum):
    enough for the schemas a run file carries, and independent of tamp's code."""
    if "oneOf" in schema:
        return sum(_conforms(value, s) for s in schema["oneOf"]) == 1
    if "const" in schema:
        return value == schema["const"]
    kinds = schema.get("type")
    if kinds is not None:
        kinds = [kinds] if isinstance(kinds, str) else kinds
        python = {"object": dict, "array": list, "string": str, "integer": int, "number": (int, float),
                  "boolean": bool, "null": type(None)}
        if not any(isinstance(value, python[k]) and not (isinstance(value, bool) and k in ("integer", "number"))
                   for k in kinds):
            return False
    if isinstance(value, dict):
        if any(k not in value for k in schema.get("required", ())):
            return False
        props = schema.get("properties", {})
        extra = schema.get("additionalProperties")
        for k, v in value.items():
            sub = props.get(k, extra if isinstance(extra, dict) else None)
            if sub is not None and not _conforms(v, sub):
                return False
    if isinstance(value, list) and "items" in schema:
        return all(_conforms(v, schema["items"]) for v in value)
    is_number = isinstance(value, (int, float)) and not isinstance(value, bool)
    return not is_number or schema.get("minimum", value) <= value <= schema.get("maximum", value)


def test_the_mcap_library_alone_decodes_every_channel_with_its_schema(tmp_path):
    from mcap.reader import make_reader

    plan = costed_plan("sokoban")
    states = [StateRecord(("(at a b)",), {"(total-cost)": 0})] + [
        StateRecord((f"(at a b{i})",), {"(total-cost)": i}) for i in range(1, len(plan) + 1)]
    path = make_run(tmp_path / "run.mcap", "sokoban", plan=plan, states=states, log=["hello"])
    seen = {}
    with open(path, "rb") as f:
        reader = make_reader(f)
        for schema, channel, message in reader.iter_messages():
            assert (schema.encoding, channel.message_encoding) == ("jsonschema", "json")
            body = json.loads(schema.data)
            value = json.loads(message.data)
            assert _conforms(value, body), (channel.topic, value)
            seen.setdefault((channel.topic, schema.name), []).append((message.log_time, value))
        attachments = {a.name: a.media_type for a in reader.iter_attachments()}
    assert {k: len(v) for k, v in seen.items()} == {
        ("/plan", "tamp.PlanStep"): len(plan), ("/state", "tamp.State"): len(plan) + 1, ("/log", "foxglove.Log"): 1}
    plan_messages = seen[("/plan", "tamp.PlanStep")]
    origin = read_run(path).metadata["tamp.run"]["clock_origin_ns"]      # the run's clock on the wall clock
    assert [t - origin for t, _ in plan_messages] == [i * 10 ** 9 for i in range(1, len(plan) + 1)]
    assert [m["action"] for _, m in plan_messages] == [s.action for s in plan.steps]
    second = seen[("/state", "tamp.State")][1][1]
    assert second["added"] == ["(at a b1)"] and second["deleted"] == ["(at a b)"]
    assert attachments == {"domain/domain.pddl": "text/x-pddl", "problem/p01.pddl": "text/x-pddl"}


def test_the_format_doc_lists_every_channel_schema_and_the_version():
    doc = DOC.read_text()
    assert f"format version {FORMAT_VERSION}" in doc
    for topic, schema in schemas.CHANNELS.items():
        assert re.search(rf"`{re.escape(topic)}` \| `{re.escape(schema['title'])}`", doc), topic
        for field in schema["properties"]:
            assert f"`{field}`" in doc, (schema["title"], field)
    for record in (schemas.RUN_METADATA, schemas.STATISTICS_METADATA):
        assert f"`{record}`" in doc


def test_states_must_cover_the_initial_state_and_every_step(tmp_path):
    plan = Plan((PlanStep("a", ()),))
    with pytest.raises(ValueError, match="initial state"):
        write_run(tmp_path / "run.mcap", plan, {}, states=[["(p)"]])


def test_a_failed_write_leaves_the_previous_file_and_no_temporary(tmp_path):
    path = make_run(tmp_path / "run.mcap", "blocks")
    before = path.read_bytes()
    broken = Plan((PlanStep("a", (), 1, values={"pose": object()}),))  # not JSON: fails inside the writer
    with pytest.raises(TypeError):
        write_run(path, broken, {})
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.mcap"]


def _write_version(tmp_path, version: str, clock_origin: str | None = None) -> Path:
    """A blocks run as a writer of format `version` would write it: copied record by record
    with the mcap library, the version in tamp.run changed."""
    from mcap.reader import make_reader
    from mcap.writer import Writer

    path = make_run(tmp_path / "run.mcap", "blocks")
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        messages = list(reader.iter_messages())
        attachments = list(reader.iter_attachments())
        metadata = list(reader.iter_metadata())
    out = tmp_path / f"run-{version}.mcap"
    with open(out, "wb") as f:
        w = Writer(f)
        w.start()
        ids = {}
        for schema in summary.schemas.values():
            ids[schema.id] = w.register_schema(schema.name, schema.encoding, schema.data)
        channels = {c.id: w.register_channel(c.topic, c.message_encoding, ids[c.schema_id])
                    for c in summary.channels.values()}
        for _, channel, m in messages:
            w.add_message(channels[channel.id], m.log_time, m.data, m.publish_time)
        for a in attachments:
            w.add_attachment(a.create_time, a.log_time, a.name, a.media_type, a.data)
        for record in metadata:
            values = dict(record.metadata)
            if record.name == "tamp.run":
                values["format_version"] = version
                if clock_origin is not None:
                    values["clock_origin_ns"] = clock_origin
            w.add_metadata(record.name, values)
        w.finish()
    return out


def test_any_minor_version_of_the_same_major_is_read(tmp_path):
    assert read_run(_write_version(tmp_path, "1.7")).format_version == "1.7"


def test_another_major_version_is_refused_in_one_line(tmp_path):
    path = _write_version(tmp_path, "2.0")
    with pytest.raises(RunFileError) as info:
        read_run(path)
    message = str(info.value)
    assert "\n" not in message and message.startswith(str(path)) and "format 2.0" in message


def test_an_older_minimal_file_without_optional_records_is_read(tmp_path):
    """What a 1.0 writer had to write: the plan channel, the inputs and tamp.run's version."""
    from mcap.writer import Writer

    domain, problem = task_files("blocks")
    path = tmp_path / "old.mcap"
    with open(path, "wb") as f:
        w = Writer(f)
        w.start()
        sid = w.register_schema("tamp.PlanStep", "jsonschema", schemas.schema_bytes(schemas.PLAN_STEP))
        cid = w.register_channel("/plan", "json", sid)
        for i, step in enumerate(costed_plan("blocks").steps, 1):
            msg = {"index": i, "action": step.action, "args": list(step.args), "cost": 1}
            w.add_message(cid, i, json.dumps(msg).encode(), i)
        w.add_attachment(0, 0, "domain/domain.pddl", "text/x-pddl", domain.read_bytes())
        w.add_attachment(0, 0, "problem/p01.pddl", "text/x-pddl", problem.read_bytes())
        w.add_metadata("tamp.run", {"format_version": "1.0"})
        w.finish()
    run = read_run(path)
    assert len(run.plan) == 6 and run.claimed_cost is None and run.states is None and run.log == ()


def test_message_times_are_on_the_wall_clock_and_read_back_on_the_runs_clock(tmp_path):
    from mcap.reader import make_reader

    origin = 1_766_000_000 * 10 ** 9 + 123          # an afternoon in December 2025
    plan = costed_plan("blocks")
    log = [LogLine("search started", "info", 0.25)]
    path = write_run(tmp_path / "run.mcap", plan, dict(zip(("domain", "problem"), task_files("blocks"))),
                     log=log, clock_origin_ns=origin, channels=[_stamped_channel()])
    with open(path, "rb") as f:
        reader = make_reader(f)
        assert reader.get_header().profile == "tamp"
        raw = [(ch.topic, m.log_time, json.loads(m.data)) for _, ch, m in reader.iter_messages()]
    plan_times = [t - origin for topic, t, _ in raw if topic == "/plan"]
    assert plan_times == [i * 10 ** 9 for i in range(1, len(plan) + 1)]
    (log_message,) = [m for topic, _, m in raw if topic == "/log"]
    assert log_message["timestamp"] == {"sec": 1_766_000_000, "nsec": 250_000_123}
    (tick,) = [m for topic, _, m in raw if topic == "/tick"]
    assert tick["items"][0]["timestamp"] == {"sec": 1_766_000_002, "nsec": 123}      # nested stamps move too
    run = read_run(path)
    assert run.metadata["tamp.run"]["clock_origin_ns"] == origin
    assert run.log[0].time == pytest.approx(0.25)
    assert run.channels["/tick"][0] == {"items": [{"timestamp": {"sec": 2, "nsec": 0}}], "n": 1}


def _stamped_channel():
    from tampcli.record.writer import Channel

    schema = {"title": "test.Tick", "type": "object"}
    return Channel("/tick", schema, [(2 * 10 ** 9, {"items": [{"timestamp": {"sec": 2, "nsec": 0}}], "n": 1})])


@pytest.mark.parametrize("origin", ["-5", "\"soon\"", "true", "1.5"])
def test_a_clock_origin_that_is_not_a_whole_number_of_nanoseconds_is_corrupt(tmp_path, origin):
    path = _write_version(tmp_path, FORMAT_VERSION, clock_origin=origin)
    with pytest.raises(RunFileError, match="clock_origin_ns"):
        read_run(path)
