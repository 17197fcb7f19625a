"""An OpenAI-compatible chat server on 127.0.0.1 that answers from a written script.

For the loop logic the real model cannot exercise on demand: each answer is the mistake a model
makes (a wrong step, an unknown object, bad arity, code that imports os) or a right one, so a test
can check that tamp catches it, says so in words and repairs or refuses. The wire format is
llama.cpp's server's (POST /v1/chat/completions, GET /v1/models, POST /tokenize); real servers are tested too
(tests/llm/test_llama_server.py)."""
from __future__ import annotations

import json
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Callable, Iterable

Answer = str | Callable[[dict], str]     # a fixed text, or a function of the request body


class ScriptedServer:
    """`with ScriptedServer(["...", "..."]) as server:` then use `server.url`. Answers are given in
    order (the last repeats); `requests` holds every request body received."""

    def __init__(self, answers: Iterable[Answer], model: str = "scripted", delay: float = 0.0,
                 status: int = 200, owned_by: str = "scripted", tokenizer: Callable[[str], list[int]] | None = None):
        self.answers = list(answers)
        self.model = model
        self.owned_by = owned_by      # what /models says of the model: llama.cpp's server says "llamacpp"
        self.tokenizer = tokenizer    # answers llama.cpp's POST /tokenize (None: 404, as other servers)
        self.tokenized: list[str] = []
        self.delay = delay
        self.status = status
        self.requests: list[dict] = []
        self._httpd = None

    @property
    def url(self) -> str:
        host, port = self._httpd.server_address[:2]
        return f"http://{host}:{port}/v1"

    def next_answer(self, body: dict) -> str:
        answer = self.answers[min(len(self.requests) - 1, len(self.answers) - 1)]
        return answer(body) if callable(answer) else answer

    def __enter__(self) -> "ScriptedServer":
        server = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args):      # quiet: pytest shows failures, not access logs
                pass

            def _reply(self, status: int, document: dict) -> None:
                data = json.dumps(document).encode()
                try:
                    self.send_response(status)
                    self.send_header("Content-Type", "application/json")
                    self.send_header("Content-Length", str(len(data)))
                    self.end_headers()
                    self.wfile.write(data)
                except (BrokenPipeError, ConnectionResetError):    # the client timed out: its test says so
                    pass

            def do_GET(self):
                if self.path.rstrip("/").endswith("/models"):
                    self._reply(200, {"object": "list", "data": [{"id": server.model, "object": "model",
                                                                         "owned_by": server.owned_by}]})
                else:
                    self._reply(404, {"error": {"message": "not found"}})

            def do_POST(self):
                length = int(self.headers.get("Content-Length") or 0)
                body = json.loads(self.rfile.read(length) or b"{}")
                if self.path.rstrip("/").endswith("/tokenize"):
                    if server.tokenizer is None:
                        self._reply(404, {"error": {"message": "not found"}})
                    else:
                        server.tokenized.append(body["content"])
                        self._reply(200, {"tokens": server.tokenizer(body["content"])})
                    return
                server.requests.append(body)
                if server.delay:
                    threading.Event().wait(server.delay)
                if server.status != 200:
                    self._reply(server.status, {"error": {"message": f"scripted status {server.status}"}})
                    return
                text = server.next_answer(body)
                self._reply(200, {
                    "id": f"chatcmpl-{len(server.requests)}", "object": "chat.completion",
                    "model": server.model, "created": 0,
                    "choices": [{"index": 0, "finish_reason": "stop",
                                 "message": {"role": "assistant", "content": text}}],
                    "usage": {"prompt_tokens": sum(len(str(m.get("content", "")).split())
                                                   for m in body.get("messages", [])),
                              "completion_tokens": len(text.split()),
                              "total_tokens": 0}})

        self._httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self._httpd.daemon_threads = True
        threading.Thread(target=self._httpd.serve_forever, daemon=True).start()
        return self

    def __exit__(self, *exc) -> None:
        self._httpd.shutdown()
        self._httpd.server_close()
