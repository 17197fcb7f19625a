"""A ChatModel over any OpenAI-compatible endpoint (llama.cpp's server, ollama, vLLM, LM Studio,
a hosted API) through the `openai` client, an optional extra (`pip install 'tamp[llm]'`).

Requests with a schema ask for `response_format` json_schema (strict), which llama.cpp, vLLM and
OpenAI turn into constrained decoding. A refused or timed-out connection and a busy server (429,
502, 503, 504) are retried with back-off, any other error status is not (it would repeat);
when none answers, ModelUnavailable names the URL in one line. With a cache folder every answer
is kept on disk and a repeated request is answered from it; offline, only from it."""
from __future__ import annotations

import os
import time

from .cache import AnswerCache, request_key
from .chat import Exchange, ModelUnavailable

BACKOFF_SECONDS = 0.5           # the first retry's wait, doubled for each further one
# what a server answers while it is busy, starting or behind a proxy that lost it: asking again may
# succeed; a 500 or a 4xx is what it makes of this very request, and it would say the same again
RETRIED_STATUS = (429, 502, 503, 504)
# llama.cpp's grammar for a json_schema lets a line break and up to 20 blanks stand between any two
# tokens, and a small model indents deeply: on its server (and only there: the form is its own, and
# OpenAI's API refuses it) the tokens that are nothing but such a break are banned, so an answer
# spends its tokens on the plan. A tokenizer may have one token for a break and its indent
# (SmolLM2 has one for each width): the server's /tokenize says which of these texts are one token
# of its model; a text of several is not banned, as its blanks alone may be a policy's indent.
LLAMA_CPP_OWNER = "llamacpp"
LINE_BREAKS = tuple(dict.fromkeys(breaks + blank * width for breaks in ("\n", "\n\n") for blank in (" ", "\t")
                                  for width in range(21)))
NO_NEWLINES = {"\n": -100, "\n\n": -100}    # where /tokenize does not answer: the texts, which it tokenizes


def default_url() -> str | None:
    return os.environ.get("TAMP_LLM_URL") or os.environ.get("OPENAI_BASE_URL") or None


class OpenAIChat:
    def __init__(self, url: str | None, model: str | None = None, api_key: str | None = None,
                 timeout: float = 60.0, retries: int = 2, cache_dir: str | None = None,
                 offline: bool = False, temperature: float = 0.0, seed: int | None = None,
                 max_tokens: int | None = None):
        self.url = url
        self.model = model or ""     # "" : the one the endpoint serves (llama.cpp serves one)
        self.api_key = api_key or os.environ.get("OPENAI_API_KEY") or "none"   # local servers want any
        self.timeout = timeout
        self.retries = retries
        self.cache = AnswerCache(cache_dir) if cache_dir else None
        self.offline = offline
        self.sampling = {"temperature": temperature, **({"seed": seed} if seed is not None else {}),
                         **({"max_tokens": max_tokens} if max_tokens is not None else {})}
        self.exchanges: list[Exchange] = []
        self._client = None
        self._listed: list | None = None       # the endpoint's /models, once asked
        self._llama_cpp: bool | None = None   # the endpoint is llama.cpp's server (None: not asked yet)
        self._line_breaks: dict | None = None     # its logit_bias against line breaks, once asked
        if offline and self.cache is None:
            raise ModelUnavailable("--llm-offline answers from the cache only: give --llm-cache DIR")
        if not offline and not url:
            raise ModelUnavailable("no language model endpoint: give --llm-url URL or set TAMP_LLM_URL "
                                   "(e.g. http://127.0.0.1:8080/v1 for llama.cpp's server; docs/llm.md)")

    def ask(self, messages: list[dict], schema: dict | None, purpose: str) -> Exchange:
        key = request_key(self.model, messages, schema, self.sampling)
        recorded = self.cache.get(key) if self.cache else None
        if recorded is not None:
            exchange = Exchange(purpose, tuple(messages), schema, recorded["answer"], recorded["model"],
                                recorded.get("prompt_tokens", 0), recorded.get("completion_tokens", 0),
                                0.0, cached=True)
        elif self.offline:
            raise ModelUnavailable(f"--llm-offline: no answer in {self.cache.folder} for this {purpose} request "
                                   f"(key {key[:12]}); run once with --llm-url to record it")
        else:
            exchange = self._request(messages, schema, purpose)
            if self.cache:
                self.cache.put(key, {"model": self.model, "messages": messages, "schema": schema,
                                     "sampling": self.sampling},
                               {"answer": exchange.answer, "model": exchange.model,
                                "prompt_tokens": exchange.prompt_tokens,
                                "completion_tokens": exchange.completion_tokens})
        self.exchanges.append(exchange)
        return exchange

    def _request(self, messages: list[dict], schema: dict | None, purpose: str) -> Exchange:
        openai = _import_openai()
        if self._client is None:
            # our own retries (below), so that the last error is the one reported, with the URL
            self._client = openai.OpenAI(base_url=self.url, api_key=self.api_key, timeout=self.timeout,
                                         max_retries=0)
        arguments = dict(messages=messages, **self.sampling)
        if schema is not None:
            arguments["response_format"] = {"type": "json_schema", "json_schema": {
                "name": purpose, "strict": True, "schema": schema}}
        reason = ""
        for attempt in range(self.retries + 1):
            if attempt:
                time.sleep(BACKOFF_SECONDS * 2 ** (attempt - 1))
            start = time.monotonic()
            try:
                model = self.model or self._served_model()
                compact = {"logit_bias": self._line_break_bias()} if schema is not None and self._is_llama_cpp() else {}
                response = self._client.chat.completions.create(model=model, **arguments, **compact)
            except openai.APITimeoutError:
                reason = f"timed out after {self.timeout:g} s"
            except openai.APIConnectionError as exc:
                reason = _one_line(exc)
            except openai.APIStatusError as exc:
                if exc.status_code not in RETRIED_STATUS:
                    raise ModelUnavailable(f"{self.url}: the language model refused the request "
                                           f"(HTTP {exc.status_code}, not retried): {_one_line(exc)}") from None
                reason = f"HTTP {exc.status_code}: {_one_line(exc)}"
            except openai.APIError as exc:      # a reply that is no chat completion: asking again gives the same
                raise ModelUnavailable(f"{self.url}: the language model refused the request: {_one_line(exc)}") from None
            else:
                usage = response.usage
                return Exchange(purpose, tuple(messages), schema, response.choices[0].message.content or "",
                                response.model or model, getattr(usage, "prompt_tokens", 0) or 0,
                                getattr(usage, "completion_tokens", 0) or 0, time.monotonic() - start)
        tries = f"{self.retries + 1} attempts" if self.retries else "1 attempt"
        raise ModelUnavailable(f"{self.url}: no answer from the language model ({reason}; {tries}); "
                               f"is the server running? (--llm-url, docs/llm.md)")

    def _served_model(self) -> str:
        """The model the endpoint serves, when none was named."""
        served = self._models()
        if not served:
            raise ModelUnavailable(f"{self.url}: the endpoint serves no model; give --llm-model NAME")
        return served[0].id

    def _is_llama_cpp(self) -> bool:
        if self._llama_cpp is None:
            try:
                served = self._models()
            except _import_openai().APIStatusError:      # a named model on an endpoint that lists none
                served = []
            self._llama_cpp = any(getattr(m, "owned_by", "") == LLAMA_CPP_OWNER for m in served)
        return self._llama_cpp

    def _line_break_bias(self) -> dict:
        """logit_bias banning every token of the served model that is a line break and blanks."""
        if self._line_breaks is None:
            try:
                ids = {text: self._client.post(self._root() + "/tokenize", cast_to=object,
                                               body={"content": text}).get("tokens", [])
                       for text in LINE_BREAKS}
            except (_import_openai().APIError, AttributeError):    # an older server, or a proxy in front
                self._line_breaks = NO_NEWLINES
            else:
                self._line_breaks = {str(t[0]): -100 for t in ids.values() if len(t) == 1} or NO_NEWLINES
        return self._line_breaks

    def _root(self) -> str:
        """The server's own address: /tokenize is beside /v1, not under it."""
        url = self.url.rstrip("/")
        return url[:-len("/v1")] if url.endswith("/v1") else url

    def _models(self) -> list:
        if self._listed is None:
            self._listed = list(self._client.models.list())
        return self._listed


def _import_openai():
    try:
        import openai
    except ImportError:
        raise ModelUnavailable("language models need the openai package: pip install 'tamp[llm]'") from None
    return openai


def _one_line(exc: Exception) -> str:
    text = " ".join(str(getattr(exc, "message", None) or exc).split())
    return text if len(text) <= 200 else text[:197] + "..."
