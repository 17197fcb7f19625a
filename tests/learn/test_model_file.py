"""Model files are data: a malformed one is a clean, located error (exit 31), never code run."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

pytest.importorskip("numpy", reason="fitting models needs numpy: pip install 'tamp[learn]'")

from cli_support import tamp

from tampcli import exitcodes
from tampcli.learn import heuristic, sampler_model
from tampcli.learn.model_file import MAX_MODEL_SIZE, ModelFileError, header, model_text
from tampcli.learn.samples import Sample

DATA = Path(__file__).resolve().parents[1] / "data"
GRIPPER = (str(DATA / "gripper" / "domain.pddl"), str(DATA / "gripper" / "p01.pddl"))


def sampler_file(tmp_path) -> dict:
    samples = [Sample("sample-pose", "box table", i, "hand-made", i % 3 == 0, (i / 10, 0.0, 1.0, 0.0, 0.5))
               for i in range(10)]
    return sampler_model.fit(samples, 0)


def write(tmp_path, model, name="model.json") -> Path:
    path = tmp_path / name
    path.write_text(model if isinstance(model, str) else json.dumps(model))
    return path


def broken_sampler_models(tmp_path):
    good = sampler_file(tmp_path)
    entry = good["samplers"]["sample-pose"]

    def changed(edit):
        model = json.loads(json.dumps(good))
        edit(model, model["samplers"]["sample-pose"])
        return model

    yield "not JSON", "{\"format\": ", "not JSON"
    yield "a list", [], "expected an object"
    yield "another format", dict(good, format="pickle"), "format: not a tamp model file"
    yield "a newer version", dict(good, version=2), "version: version 2"
    yield "the other kind", dict(good, kind="heuristic"), "kind: a 'heuristic' model"
    yield "NaN", model_text(good).replace(str(entry["prior"]), "NaN", 1), "NaN is not a number"
    yield "a short row", changed(lambda m, e: e["bindings"]["*"]["successes"].append([1, 2])), \
        "samplers.sample-pose.bindings.*.successes[", "expected 5 numbers"
    yield "a string as a number", changed(lambda m, e: e["bandwidth"].__setitem__(0, "0.1")), \
        "samplers.sample-pose.bandwidth[0]: expected a finite number"
    yield "a zero bandwidth", changed(lambda m, e: e["bandwidth"].__setitem__(1, 0)), \
        "samplers.sample-pose.bandwidth[1]: expected a positive number"
    yield "an unknown stream", changed(lambda m, e: m["samplers"].__setitem__("exec", e)), \
        "samplers.exec: no featurizer"
    yield "a missing field", changed(lambda m, e: e.pop("prior")), "samplers.sample-pose: missing field \"prior\""
    yield "deep nesting", "[" * 100_000 + "]" * 100_000, "nested"


def test_every_malformed_sampler_model_is_a_located_input_error(tmp_path):
    for what, model, *expected in broken_sampler_models(tmp_path):
        path = write(tmp_path, model)
        with pytest.raises(ModelFileError) as error:
            sampler_model.load(str(path))
        message = str(error.value)
        assert error.value.exit_code == exitcodes.INPUT_ERROR, what
        assert message.startswith(f"{path}: error: ") and "\n" not in message, (what, message)
        for part in expected:
            assert part in message, (what, message)


def test_the_good_model_loads(tmp_path):
    path = write(tmp_path, model_text(sampler_file(tmp_path)))
    assert set(sampler_model.load(str(path))) == {"sample-pose"}


def test_a_model_file_larger_than_the_cap_is_refused_before_it_is_parsed(tmp_path):
    path = tmp_path / "huge.json"
    path.write_bytes(b" " * (MAX_MODEL_SIZE + 1))
    with pytest.raises(ModelFileError, match="larger than"):
        sampler_model.load(str(path))


def test_a_malformed_heuristic_model_is_a_located_error(tmp_path):
    model = header("heuristic", 0, {})
    model.update(features=["hff", "goals_left"], weights=[1.0], intercept=0.0)
    path = write(tmp_path, model)
    with pytest.raises(ModelFileError, match=r"weights: expected 2 numbers, found 1"):
        heuristic.load(path)


def test_plan_with_a_malformed_heuristic_model_exits_31_with_one_line(capsys, tmp_path):
    path = write(tmp_path, "{\"format\": \"tamp-learned-model\", \"version\": 1, \"kind\": \"heuristic\"}")
    code, out, err = tamp(capsys, "plan", *GRIPPER, "-p", "gbfs", "-H", f"learned(model={path})")
    assert code == exitcodes.INPUT_ERROR
    assert f"{path}: error: missing field \"features\"" in err and "Traceback" not in err


def test_heuristic_arguments_are_checked(capsys):
    code, _, err = tamp(capsys, "plan", *GRIPPER, "-p", "gbfs", "-H", "learned")
    assert code == exitcodes.USAGE_ERROR and "needs its model file" in err
    code, _, err = tamp(capsys, "plan", *GRIPPER, "-p", "gbfs", "-H", "hff(model=x.json)")
    assert code == exitcodes.USAGE_ERROR and "'hff' takes no arguments" in err
    code, _, err = tamp(capsys, "plan", *GRIPPER, "-p", "gbfs", "-H", "learned(path=x.json)")
    assert code == exitcodes.USAGE_ERROR and "takes model, not path" in err


def test_sampler_on_a_classical_problem_is_a_usage_error(capsys, tmp_path):
    path = write(tmp_path, model_text(sampler_file(tmp_path)))
    code, _, err = tamp(capsys, "plan", *GRIPPER, "--sampler", path)
    assert code == exitcodes.USAGE_ERROR and "--sampler: only for robot problems" in err


def test_a_malformed_samples_message_in_a_run_file_is_a_located_input_error(tmp_path):
    from tampcli.learn.samples import SAMPLES_TOPIC, SCHEMA, read_samples
    from tampcli.plan import Plan, PlanStep
    from tampcli.record.reader import RunFileError
    from tampcli.record.writer import Channel, write_run

    good = {"stream": "sample-pose", "binding": "box table", "call": 1, "sampler": "hand-made", "in_plan": True,
            "features": [0.1, 0.2, 1.0, 0.0, 0.5]}
    bad = dict(good, features=["__import__('os')"])
    run = tmp_path / "run.mcap"
    write_run(run, Plan((PlanStep("noop", ()),)), {"domain": GRIPPER[0]},
              channels=[Channel(SAMPLES_TOPIC, SCHEMA, [(0, good), (1, bad)])])
    with pytest.raises(RunFileError) as error:
        read_samples([run])
    assert str(error.value) == f"{run}: error: {SAMPLES_TOPIC} message 2: \"features\" must be at most 64 finite numbers"
    assert error.value.exit_code == exitcodes.INPUT_ERROR
