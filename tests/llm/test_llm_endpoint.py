"""The endpoint: time-outs and a dead server end with one line naming the URL (exit 40); the
cache answers a repeated request, and offline mode answers from it alone."""
import json
import socket
from pathlib import Path

import pytest
from cli_support import tamp
from mcap.reader import make_reader
from scripted_server import ScriptedServer
from test_llm_plan import GRIPPER, RIGHT, printed_plan, proposal

from tampcli import exitcodes
from tampcli.llm.openai_chat import LINE_BREAKS


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_dead_endpoint_is_one_line_naming_the_url(capsys):
    url = f"http://127.0.0.1:{free_port()}/v1"
    code, out, err = tamp(capsys, "plan", *GRIPPER, "-p", "llm", "--llm-url", url)
    assert code == exitcodes.MODEL_UNAVAILABLE
    assert err.strip().count("\n") == 0 and url in err and "no answer" in err
    assert not out.strip()


def test_a_timeout_is_retried_then_one_line(capsys):
    with ScriptedServer([proposal(RIGHT)], delay=1.0) as server:
        code, out, err = tamp(capsys, "plan", *GRIPPER, "-p", "llm", "--llm-url", server.url,
                              "--llm-timeout", "0.2")
    assert code == exitcodes.MODEL_UNAVAILABLE
    assert err.strip().count("\n") == 0 and "timed out" in err and server.url in err
    assert len(server.requests) == 3            # the request and two retries


@pytest.mark.parametrize("status", [400, 404, 500])
def test_an_error_status_that_would_repeat_is_not_retried(capsys, status):
    with ScriptedServer([proposal(RIGHT)], status=status) as server:
        code, _, err = tamp(capsys, "plan", *GRIPPER, "-p", "llm", "--llm-url", server.url)
    assert code == exitcodes.MODEL_UNAVAILABLE
    assert f"refused the request (HTTP {status}, not retried)" in err and len(server.requests) == 1
    assert err.strip().count("\n") == 0


@pytest.mark.parametrize("status", [429, 502, 503, 504])
def test_a_busy_server_is_retried_then_one_line(capsys, status, monkeypatch):
    monkeypatch.setattr("tampcli.llm.openai_chat.BACKOFF_SECONDS", 0.01)
    with ScriptedServer([proposal(RIGHT)], status=status) as server:
        code, _, err = tamp(capsys, "plan", *GRIPPER, "-p", "llm", "--llm-url", server.url)
    assert code == exitcodes.MODEL_UNAVAILABLE
    assert f"no answer from the language model (HTTP {status}" in err and len(server.requests) == 3
    assert err.strip().count("\n") == 0


def test_no_url_at_all_says_how_to_give_one(capsys, monkeypatch):
    monkeypatch.delenv("TAMP_LLM_URL", raising=False)
    monkeypatch.delenv("OPENAI_BASE_URL", raising=False)
    code, _, err = tamp(capsys, "plan", *GRIPPER, "-p", "llm")
    assert code == exitcodes.MODEL_UNAVAILABLE and "--llm-url" in err and "TAMP_LLM_URL" in err


def test_the_url_comes_from_tamp_llm_url(capsys, monkeypatch):
    with ScriptedServer([proposal(RIGHT)]) as server:
        monkeypatch.setenv("TAMP_LLM_URL", server.url)
        code, _, _ = tamp(capsys, "plan", *GRIPPER, "-p", "llm")
    assert code == exitcodes.SUCCESS and len(server.requests) == 1


def test_offline_answers_from_the_cache_and_a_miss_fails_cleanly(capsys, tmp_path):
    cache = str(tmp_path / "cache")
    with ScriptedServer([proposal(RIGHT[:-1]), proposal(RIGHT)]) as server:
        code, online, _ = tamp(capsys, "plan", *GRIPPER, "-p", "llm", "--llm-url", server.url, "--llm-cache", cache)
    assert code == exitcodes.SUCCESS and len(list(Path(cache).iterdir())) == 2
    run = tmp_path / "run.mcap"
    code, offline, statistics = tamp(capsys, "plan", *GRIPPER, "-p", "llm", "--llm-offline", "--llm-cache", cache,
                            "-o", str(run))
    assert code == exitcodes.SUCCESS
    assert printed_plan(online).steps and printed_plan(online) == printed_plan(offline)
    assert "2 (2 cached)" in statistics
    with open(run, "rb") as f:
        cached = [json.loads(m.data)["cached"] for _, c, m in make_reader(f).iter_messages() if c.topic == "/llm"]
    assert cached == [True, True]
    # another problem: a request the cache has never seen
    other = GRIPPER[1].replace("p01", "p02")
    code, out, err = tamp(capsys, "plan", GRIPPER[0], other, "-p", "llm", "--llm-offline", "--llm-cache", cache)
    assert code == exitcodes.MODEL_UNAVAILABLE
    assert err.strip().count("\n") == 0 and "--llm-offline" in err and cache in err and not out.strip()


def test_offline_without_a_cache_is_refused(capsys):
    code, _, err = tamp(capsys, "plan", *GRIPPER, "-p", "llm", "--llm-offline")
    assert code == exitcodes.MODEL_UNAVAILABLE and "--llm-cache" in err


def test_sampling_settings_are_sent(capsys):
    with ScriptedServer([proposal(RIGHT)]) as server:
        tamp(capsys, "plan", *GRIPPER, "-p", "llm", "--llm-url", server.url, "--llm-max-tokens", "512",
             "--llm-model", "tiny")
    request = server.requests[0]
    assert request["max_tokens"] == 512 and request["temperature"] == 0 and request["model"] == "tiny"


def test_on_llama_cpps_server_a_json_answer_may_not_break_lines(capsys):
    # its schema grammar allows a newline and 20 blanks between tokens, which a small model fills;
    # SmolLM2's tokenizer has one token for each: every text that is one token is banned
    one_token_each = {text: number for number, text in enumerate(LINE_BREAKS, 1000)}
    with ScriptedServer([proposal(RIGHT[:-1]), proposal(RIGHT)], owned_by="llamacpp",
                        tokenizer=lambda text: [one_token_each[text]]) as server:
        code, _, _ = tamp(capsys, "plan", *GRIPPER, "-p", "llm", "--llm-url", server.url)
    assert code == exitcodes.SUCCESS
    assert len(server.requests) == 2
    assert all(r["logit_bias"] == {str(n): -100 for n in one_token_each.values()} for r in server.requests)
    assert sorted(server.tokenized) == sorted(LINE_BREAKS), "asked once, not once a request"


def test_a_line_break_of_several_tokens_is_not_banned(capsys):
    # "\n" then four blanks in two tokens: the blanks alone may be a policy's indent
    with ScriptedServer([proposal(RIGHT)], owned_by="llamacpp", tokenizer=lambda text: [ord(c) for c in text]) as server:
        tamp(capsys, "plan", *GRIPPER, "-p", "llm", "--llm-url", server.url)
    assert server.requests[0]["logit_bias"] == {str(ord("\n")): -100}


def test_a_llama_cpp_server_without_tokenize_gets_the_texts(capsys):
    with ScriptedServer([proposal(RIGHT)], owned_by="llamacpp") as server:
        tamp(capsys, "plan", *GRIPPER, "-p", "llm", "--llm-url", server.url)
    assert server.requests[0]["logit_bias"] == {"\n": -100, "\n\n": -100}


def test_elsewhere_no_logit_bias_is_sent(capsys):
    # OpenAI's API takes token ids only: the string form is llama.cpp's own
    with ScriptedServer([proposal(RIGHT)]) as server:
        code, _, _ = tamp(capsys, "plan", *GRIPPER, "-p", "llm", "--llm-url", server.url, "--llm-model", "scripted")
    assert code == exitcodes.SUCCESS
    assert "logit_bias" not in server.requests[0]
