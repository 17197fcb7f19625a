"""The language-model options of `tamp plan` (docs/llm.md), one decorator: `@llm_options`.

    --llm-url, --llm-model, --llm-rounds, --llm-cache DIR, --llm-offline, --llm-timeout, --llm-max-tokens,
    --goal TEXT

The decorated command receives them as one `llm` argument, an LLMSession that makes the model
only when something asks it (`-p llm`, `--goal`), so a classical run never imports `openai`.
With `--goal`, the model's goal is written, checked and printed (on stderr) before anything is
planned, and the problem planned is the given one with that goal: the run file records it, so
`tamp validate run.mcap` checks the plan against the goal that was planned."""
from __future__ import annotations

import functools
from dataclasses import dataclass, field

import click

from ..console import echo

LLM_PLANNER = "llm"
DEFAULT_ROUNDS = 3
# the llm planner's entry in `tamp planners`; it plans from `tamp plan` only (it needs the model)
DESCRIPTION = ("a language model proposes the plan, tamp's validator refuses it with reasons for up to "
               "--llm-rounds rounds (LLM-Modulo); llm(fallback=lama-first) finishes the last proposal by search")


@dataclass
class LLMSession:
    """The model settings of one command, and the model once made."""
    url: str | None = None
    model: str | None = None
    rounds: int = DEFAULT_ROUNDS
    cache: str | None = None
    offline: bool = False
    timeout: float = 60.0
    goal: str | None = None
    max_tokens: int | None = None
    planned: dict = field(default_factory=dict)     # -p llm: proposals asked for, and who made the plan
    _chat: object = field(default=None, repr=False)

    def chat(self):
        if self._chat is None:
            from ..llm.openai_chat import OpenAIChat, default_url

            self._chat = OpenAIChat(self.url or default_url(), self.model, timeout=self.timeout,
                                    cache_dir=self.cache, offline=self.offline, max_tokens=self.max_tokens)
        return self._chat

    @property
    def exchanges(self) -> tuple:
        return tuple(self._chat.exchanges) if self._chat is not None else ()

    def metadata(self) -> dict:
        """What the run file's settings say about the model (no key: it is never recorded)."""
        if self._chat is None:
            return {}
        return {"url": self.url or "", "model": self.model or "", "rounds": self.rounds,
                "offline": self.offline, "goal": self.goal or "", **self.planned}

    def rows(self) -> list[tuple[str, str]]:
        """The statistics rows: requests to the model, and who made the plan."""
        exchanges = self.exchanges
        if not exchanges:
            return []
        cached = sum(e.cached for e in exchanges)
        tokens = sum(e.prompt_tokens + e.completion_tokens for e in exchanges)
        rows = [("model requests", f"{len(exchanges)} ({cached} cached), {tokens:,} tokens, "
                                   f"{sum(e.seconds for e in exchanges):.3f} s")]
        if self.planned:
            made_by = {"model": "the model's proposal, valid as it stood",
                       "repair": "the model's proposal, repaired by search",
                       "fallback": "the fallback search alone"}[self.planned["plan"]]
            rows.append(("plan from", made_by))
        return rows


def register_llm_planner(registry) -> None:
    """The llm planner as an entry of the search registry, so that `-p llm(...)` reads as any planner
    expression and `tamp planners` lists it; search itself knows nothing of models."""
    register_model_planner(registry, LLM_PLANNER, DESCRIPTION)


def register_model_planner(registry, name: str, description: str) -> None:
    """A planner that needs the model (llm, saycan): listed, and refused inside another planner."""
    if name not in registry.entries:
        from ..search.registry import Capabilities

        registry.add_search(name, description, functools.partial(_no_model, name), Capabilities(complete=False),
                            heuristics=(0, 0))


def _no_model(name: str, ctx):
    from ..lang.errors import UsageError

    raise UsageError(f"the {name} planner plans from `tamp plan -p {name}` (it needs --llm-url), "
                     "not inside another planner")


def llm_options(command):
    @functools.wraps(command)
    def run(*args, llm_url, llm_model, llm_rounds, llm_cache, llm_offline, llm_timeout, llm_max_tokens, goal,
            **kwargs):
        # (plan_command registers the llm planner in the search registry, for the families that have one)
        session = LLMSession(llm_url, llm_model, llm_rounds, llm_cache, llm_offline, llm_timeout, goal,
                             llm_max_tokens)
        planner = kwargs.get("planner", "")
        if goal is None and not planner.startswith(LLM_PLANNER):
            return command(*args, llm=session, **kwargs)
        _refuse_other_families(kwargs)
        if goal is None:
            return command(*args, llm=session, **kwargs)
        return _with_model_goal(command, args, kwargs, session)

    for option in reversed(OPTIONS):
        run = option(run)
    return run


def _refuse_other_families(kwargs) -> None:
    from ..lang.detect import is_hddl
    from ..lang.errors import UsageError
    from ..streams.file_names import stream_files_next_to

    domain, problem = kwargs["domain"], kwargs["problem"]
    streams = any(kwargs.get(k) for k in ("algorithm", "streams", "stream_file")) or stream_files_next_to(domain)
    if is_hddl(domain) or is_hddl(problem) or streams:
        raise UsageError("--goal and -p llm plan classical problems (docs/llm.md); "
                         f"{problem} is an HTN or stream problem")


def _with_model_goal(command, args, kwargs, session: LLMSession):
    """Run `command` on the problem with the goal the model wrote for `session.goal`."""
    import os
    import tempfile

    from ..lang import load_task
    from ..lang.writer import write_problem
    from ..llm.goal import write_goal

    from ..lang.errors import TampError

    domain, problem = load_task(kwargs["domain"], kwargs["problem"])[:2]
    try:
        goal, proposed = write_goal(domain, problem, session.goal, session.chat(), session.rounds)
    except TampError as refused:         # rejected or unreachable: the run file still holds what the model said
        if kwargs.get("run_file") and session.exchanges:
            _write_run_without_goal(kwargs, session, refused)
        raise
    if not kwargs.get("quiet"):
        echo(f"goal (written by the model, checked by tamp): {goal}", err=True)
    with tempfile.TemporaryDirectory(prefix="tamp-goal-") as folder:
        path = os.path.join(folder, os.path.basename(kwargs["problem"]))
        with open(path, "w", encoding="utf-8") as f:
            f.write(write_problem(proposed))
        return command(*args, llm=session, **{**kwargs, "problem": path})


def _write_run_without_goal(kwargs, session: LLMSession, refused) -> None:
    from .plan_output import PlanOutput, PlanResult, RunContents

    output = PlanOutput(run_file=kwargs["run_file"], quiet=True)
    output.keep_inputs({"domain": kwargs["domain"], "problem": kwargs["problem"]})
    settings = {"planner": {"name": kwargs.get("planner", "")}, "llm": session.metadata()}
    result = PlanResult(None, refused.exit_code, notes=[(f"no plan: no goal: {str(refused).splitlines()[0]}", True)],
                        run=lambda: RunContents(settings), exchanges=session.exchanges,
                        planner=kwargs.get("planner"))
    output.write_run_without_plan(result)


OPTIONS = [
    click.option("--goal", default=None, metavar="TEXT",
                 help="An instruction in English: a language model writes the goal (checked by tamp, printed) "
                      "and the problem is planned with it instead of its own (docs/llm.md)."),
    click.option("--llm-url", default=None, metavar="URL",
                 help="The OpenAI-compatible endpoint (llama.cpp's server, ollama, vLLM, ...), e.g. "
                      "http://127.0.0.1:8080/v1; default $TAMP_LLM_URL, then $OPENAI_BASE_URL; the key is "
                      "$OPENAI_API_KEY."),
    click.option("--llm-model", default=None, metavar="NAME", help="The model's name (default: the one served)."),
    click.option("--llm-rounds", type=click.IntRange(min=1), default=DEFAULT_ROUNDS, show_default=True,
                 metavar="N", help="Proposals asked for before giving up (goal) or searching (-p 'llm(fallback=...)')."),
    click.option("--llm-cache", type=click.Path(file_okay=False), default=None, metavar="DIR",
                 help="Keep every answer in DIR, keyed by the request; a repeated request is answered from it."),
    click.option("--llm-offline", is_flag=True, default=False,
                 help="Answer from --llm-cache only (a request not in it: exit 40)."),
    click.option("--llm-timeout", type=click.FloatRange(min=0, min_open=True), default=60.0, show_default=True,
                 metavar="SECONDS", help="Time-out of one request (retried twice with back-off)."),
    click.option("--llm-max-tokens", type=click.IntRange(min=1), default=None, metavar="N",
                 help="At most N tokens per answer (default: the server's limit)."),
]
