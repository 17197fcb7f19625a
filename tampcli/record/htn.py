"""The HTN part of a run file: the decomposition tree, on a channel of its own.

    channels = [decomposition_channel(outcome.decomposition)]     # for write_run
    run = read_run("run.mcap")
    if is_htn_run(run):
        plan = plan_of(run)        # run.plan with .decomposition set from the channel

The primitive steps stay on /plan, as in every run, so viewers and `tamp replay` read an HTN
plan like any other; the channel carries only what the hierarchy adds (docs/run-format.md,
"HTN runs"). Kept apart from schemas.py because only HDDL runs have it.
"""
from __future__ import annotations

import re
from dataclasses import replace

from .reader import Run, RunFileError
from .writer import Channel

DECOMPOSITION_TOPIC = "/htn/decomposition"

_IDS = {"type": "array", "items": {"type": "integer", "minimum": 0}}

HTN_DECOMPOSITION = {
    "title": "tamp.HtnDecomposition",
    "description": "The decomposition tree of an HTN plan, one message at log_time 0: which method "
                   "decomposed each compound task into which subtasks. Ids are those of the IPC 2020 HTN "
                   "plan format; primitive steps are the /plan steps.",
    "type": "object",
    "properties": {
        "root": {**_IDS, "description": "ids of the tasks of the problem's initial task network, in its order"},
        "steps": {**_IDS, "description": "the id of each /plan step, in plan order: steps[k] is the step "
                                         "with index k+1"},
        "nodes": {
            "type": "array",
            "description": "the compound tasks, each decomposed once, in the order they were decomposed",
            "items": {
                "type": "object",
                "properties": {
                    "id": {"type": "integer", "minimum": 0},
                    "task": {"type": "string", "description": "compound task name, lower case"},
                    "args": {"type": "array", "items": {"type": "string"},
                             "description": "the task's arguments, in order"},
                    "method": {"type": "string", "description": "the method that decomposed it"},
                    "subtasks": {**_IDS, "description": "ids of the method's subtasks, as the method lists them"},
                },
                "required": ["id", "task", "args", "method", "subtasks"],
            },
        },
    },
    "required": ["root", "steps", "nodes"],
}

# what only HDDL has (tampcli/lang/detect.py reads files; a run's attachments are texts)
_HTN_MARK = re.compile(r"\(\s*:(htn|method|task)\b", re.IGNORECASE)
_COMMENT = re.compile(r";[^\n]*")


def decomposition_channel(decomposition) -> Channel:
    """The channel for write_run: one message, the whole tree (it is known before the first step)."""
    from ..htn.decomposition import to_json

    return Channel(DECOMPOSITION_TOPIC, HTN_DECOMPOSITION, [(0, to_json(decomposition))])


def is_htn_run(run: Run) -> bool:
    """A run of an HDDL problem: it has the decomposition channel, or its domain is HDDL."""
    if DECOMPOSITION_TOPIC in run.schema_names:
        return True
    domain = run.inputs.get("domain")
    if domain is None:
        return False
    return domain.name.lower().endswith(".hddl") or bool(_HTN_MARK.search(_COMMENT.sub("", domain.text)))


def decomposition_of(run: Run):
    """The run's Decomposition (tampcli.htn.decomposition), or None if it has no such channel."""
    from ..htn.decomposition import from_json

    if DECOMPOSITION_TOPIC not in run.schema_names:
        return None
    title = run.schema_names[DECOMPOSITION_TOPIC]
    if title != HTN_DECOMPOSITION["title"]:
        raise RunFileError(run.path, f"channel {DECOMPOSITION_TOPIC} has schema {title!r}, "
                                     f"expected {HTN_DECOMPOSITION['title']!r}")
    messages = run.channels.get(DECOMPOSITION_TOPIC, ())
    if len(messages) != 1:
        raise RunFileError(run.path, f"corrupt: {len(messages)} messages on {DECOMPOSITION_TOPIC}; "
                                     "an HTN run has exactly one")
    try:
        return from_json(messages[0], run.plan.steps)
    except (KeyError, TypeError, ValueError) as exc:
        what = f"it lacks the field {exc}" if isinstance(exc, KeyError) else str(exc)
        raise RunFileError(run.path, f"corrupt: the decomposition on {DECOMPOSITION_TOPIC}: {what}") from None


def plan_of(run: Run):
    """The run's Plan with its decomposition (read_run leaves Plan.decomposition unset)."""
    decomposition = decomposition_of(run)
    return run.plan if decomposition is None else replace(run.plan, decomposition=decomposition)
