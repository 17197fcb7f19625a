"""Against llama.cpp's real server. With the tiny random model (tiny_gguf.py): the wire protocol
through the openai client, schema-constrained decoding, time-outs, and the whole `tamp plan -p
'llm(fallback=lama-first)'` loop, whose random proposals the validator refuses and a search
finishes. With a real model (the `llm` test): Gemma 3 270M, base, from a PyPI package; a model
this small rarely writes a valid plan, so what must hold is that its proposal has the schema's
shape, is judged by the validator, and that the plan returned is valid all the same."""
from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from cli_support import tamp

from tampcli import exitcodes
from tampcli.lang import load_task

openai = pytest.importorskip("openai", reason="the llm extra is not installed: run `make install`")
jsonschema = pytest.importorskip("jsonschema", reason="the llm-server extra is not installed: run `make install`")

from tampcli.llm.chat import ModelUnavailable  # noqa: E402
from tampcli.llm.openai_chat import OpenAIChat  # noqa: E402

DATA = Path(__file__).resolve().parent.parent / "data"
GRIPPER = (str(DATA / "gripper" / "domain.pddl"), str(DATA / "gripper" / "p01.pddl"))
BLOCKS = (str(DATA / "blocks" / "domain.pddl"), str(DATA / "blocks" / "p01.pddl"))


def llm_messages(run: Path) -> list[dict]:
    """The /llm channel's messages, read with the mcap package itself (not tamp's reader)."""
    from mcap.reader import make_reader
    with open(run, "rb") as stream:
        return [json.loads(message.data) for _, channel, message in make_reader(stream).iter_messages()
                if channel.topic == "/llm"]


def test_chat_completions_over_the_wire(tiny_server):
    client = openai.OpenAI(base_url=tiny_server.url, api_key="none", max_retries=0)
    served = [m.id for m in client.models.list()]
    assert len(served) == 1
    answer = client.chat.completions.create(model=served[0], max_tokens=5, temperature=0,
                                            messages=[{"role": "user", "content": "pick up the ball"}])
    choice = answer.choices[0]
    assert isinstance(choice.message.content, str) and choice.message.role == "assistant"
    assert choice.finish_reason in ("stop", "length")
    assert answer.usage.prompt_tokens > len("pick up the ball")     # one token per character, and the template
    assert 1 <= answer.usage.completion_tokens <= 5


def test_the_random_model_answers_what_a_task_schema_allows(tiny_server):
    from tampcli.llm.planner import plan_request
    from tampcli.llm.schema import plan_schema
    domain, problem, _ = load_task(*GRIPPER)
    schema = plan_schema(domain, problem)
    messages = [{"role": "user", "content": plan_request(domain, problem)}]
    chat = OpenAIChat(tiny_server.url)
    constrained = chat.ask(messages, schema, "plan")
    proposal = json.loads(constrained.answer)
    jsonschema.validate(proposal, schema)
    assert proposal["steps"], "the tiny model is built to propose at least one step"
    assert constrained.completion_tokens > 0 and constrained.model
    # the schema is what made it JSON: the same model asked freely writes no JSON at all
    free = chat.ask(messages, None, "plan")
    with pytest.raises(ValueError):
        json.loads(free.answer)


def test_a_request_past_its_time_out_is_one_line_naming_the_server(tiny_server):
    chat = OpenAIChat(tiny_server.url, timeout=0.001, retries=0)
    long_prompt = "(at ball1 rooma) " * 400     # thousands of tokens to read: far past a millisecond
    with pytest.raises(ModelUnavailable) as error:
        chat.ask([{"role": "user", "content": long_prompt}], None, "plan")
    message = str(error.value)
    assert "\n" not in message and tiny_server.url in message and "timed out" in message
    assert error.value.exit_code == exitcodes.MODEL_UNAVAILABLE
    # and the server is still there for the next, patient, request
    assert OpenAIChat(tiny_server.url).ask([{"role": "user", "content": "hi"}], None, "plan").answer is not None


def plan_with_fallback(capsys, tmp_path, task, url, rounds, *options) -> list[dict]:
    """`tamp plan -p 'llm(fallback=lama-first)'`, which must succeed with a plan that `tamp validate`
    accepts, on its own and in the run file; the run's exchanges with the model."""
    run, plan_file = tmp_path / "run.mcap", tmp_path / "plan"
    code, out, err = tamp(capsys, "plan", *task, "-p", "llm(fallback=lama-first)", "--llm-url", url,
                          "--llm-rounds", str(rounds), "-o", str(run), "--plan-file", str(plan_file), *options)
    assert code == exitcodes.SUCCESS, err
    assert tamp(capsys, "validate", str(run))[0] == exitcodes.SUCCESS
    assert tamp(capsys, "validate", *task, str(plan_file))[0] == exitcodes.SUCCESS
    return llm_messages(run)


def test_plan_with_the_random_model_is_refused_and_finished_by_the_fallback(tiny_server, capsys, tmp_path):
    exchanges = plan_with_fallback(capsys, tmp_path, GRIPPER, tiny_server.url, rounds=2)
    assert len(exchanges) == 2, "both random proposals are refused, so both rounds are asked"
    assert all(json.loads(e["answer"])["steps"] for e in exchanges)


def test_a_recorded_run_plans_again_offline_from_the_cache(tiny_server, capsys, tmp_path):
    cache, first, again = tmp_path / "cache", tmp_path / "first", tmp_path / "again"
    common = ("plan", *GRIPPER, "-p", "llm(fallback=lama-first)", "--llm-rounds", "1", "--llm-cache", str(cache))
    assert tamp(capsys, *common, "--llm-url", tiny_server.url, "--plan-file", str(first))[0] == exitcodes.SUCCESS
    assert tamp(capsys, *common, "--llm-offline", "--plan-file", str(again))[0] == exitcodes.SUCCESS
    assert again.read_text() == first.read_text()


@pytest.mark.llm
def test_gemma_proposes_the_validator_judges_and_the_plan_is_valid(real_server, capsys, tmp_path):
    from tampcli.llm.schema import plan_schema
    # a real model on a busy 2-core machine: an answer may take minutes, and a retry would start it over
    exchanges = plan_with_fallback(capsys, tmp_path, BLOCKS, real_server.url, 1, "--llm-timeout", "240")
    assert len(exchanges) == 1
    served = real_server.get("/v1/models")["data"][0]["id"]
    assert exchanges[0]["model"] == served and "gemma" in served.lower()
    answer = exchanges[0]["answer"]
    try:
        proposal = json.loads(answer)
    except ValueError:       # cut off by the server's token limit: what there is has the schema's shape
        assert re.match(r'\s*\{\s*"steps"\s*:\s*\[\s*(\{\s*"action"|\])', answer), answer
    else:
        jsonschema.validate(proposal, plan_schema(*load_task(*BLOCKS)[:2]))
