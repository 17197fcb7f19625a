"""Writing a run file: the plan, its inputs and how it was found, in one MCAP file."""
from __future__ import annotations

import datetime
import json
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .. import STARTED_NS, __version__
from ..plan import Plan
from . import schemas as s
from ..atomic import write_atomically


@dataclass(frozen=True)
class InputFile:
    """An input file stored in the run: its role ('domain', 'problem', ...), file name and text."""
    role: str
    name: str
    text: str


@dataclass(frozen=True)
class Channel:
    """A channel beyond the plan, state and log ones (robot motion, an HTN decomposition ...).

    `schema` is a JSON schema whose "title" names it (e.g. "foxglove.FrameTransforms");
    `messages` are (log_time in nanoseconds, JSON object) pairs, in time order."""
    topic: str
    schema: dict
    messages: Sequence[tuple[int, dict]]


@dataclass(frozen=True)
class StateRecord:
    """The state after a step: its true facts ('(at a b)') and numeric fluents."""
    facts: tuple[str, ...]
    fluents: Mapping[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class LogLine:
    """A planner log line; `time` is seconds since the run started."""
    message: str
    level: str = "info"           # debug | info | warning | error | fatal
    time: float = 0.0
    name: str = "tamp"
    file: str = ""
    line: int = 0


def _fact_text(fact) -> str:
    if isinstance(fact, str):
        return fact
    return f"({' '.join(fact)})"


def _state_record(state) -> StateRecord:
    if isinstance(state, StateRecord):
        return StateRecord(tuple(sorted(state.facts)), dict(state.fluents))
    return StateRecord(tuple(sorted(_fact_text(f) for f in state)))


def _input_file(role: str, source) -> InputFile:
    if isinstance(source, InputFile):
        return InputFile(role, source.name, source.text)
    p = Path(source)
    return InputFile(role, p.name, p.read_text(encoding="utf-8", errors="replace"))


def read_inputs(inputs: Mapping[str, Path | str | InputFile]) -> dict[str, InputFile]:
    """The input files as they are now, for `write_run` later: a command reads them when it has
    parsed them, so the run holds the text that was planned on even if a file changes or
    disappears while the planner runs."""
    return {role: _input_file(role, source) for role, source in inputs.items()}


def _json(obj) -> bytes:
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), allow_nan=False).encode()


def _number(x):
    if isinstance(x, float) and x.is_integer() and abs(x) < 2 ** 53:
        return int(x)
    return x


def _log_level(level) -> int:
    if isinstance(level, int):
        return level
    try:
        return s.LEVELS[level.lower()]
    except KeyError:
        raise ValueError(f"unknown log level {level!r}; use one of {', '.join(sorted(s.LEVELS))}") from None


def shift_stamps(value, by: int):
    """`value` with every `timestamp` ({sec, nsec}) in it moved by `by` nanoseconds: the writer moves
    a message's stamps from the run's clock to the wall clock, the reader moves them back."""
    if isinstance(value, list):
        return [shift_stamps(v, by) if isinstance(v, (dict, list)) else v for v in value]
    if not isinstance(value, dict):
        return value
    out = {k: shift_stamps(v, by) if isinstance(v, (dict, list)) else v for k, v in value.items()}
    stamp = value.get("timestamp")
    if isinstance(stamp, dict) and isinstance(stamp.get("sec"), int) and isinstance(stamp.get("nsec"), int):
        ns = max(0, stamp["sec"] * s.SECOND + stamp["nsec"] + by)
        out["timestamp"] = {**stamp, "sec": ns // s.SECOND, "nsec": ns % s.SECOND}
    return out


def _run_metadata(plan: Plan, claimed_cost, origin: int, extra: dict[str, Any]) -> dict[str, str]:
    run = {
        "format_version": s.FORMAT_VERSION,
        s.CLOCK_ORIGIN: origin,
        "tamp_version": __version__,
        "created": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "planner": plan.planner,
        "steps": len(plan.steps),
        "cost": _number(plan.cost if claimed_cost is None else claimed_cost),
        "unit_cost": plan.unit_cost,
    }
    for key, value in extra.items():
        if key in run:
            raise ValueError(f"metadata key {key!r} is reserved in the {s.RUN_METADATA} record")
        run[key] = value
    return {k: s.encode_value(v) for k, v in run.items()}


def write_run(path: str | Path, plan: Plan, inputs: Mapping[str, Path | str | InputFile],
              metadata: Mapping[str, Any] | None = None, states: Sequence | None = None,
              log: Iterable[LogLine | str] = (), *, claimed_cost=None, channels: Sequence[Channel] = (),
              clock_origin_ns: int | None = None) -> Path:
    """Write the run file `path` atomically and return its path.

    `inputs`: role ('domain', 'problem', ...) -> the file (a path, or an InputFile), stored as
    attachments. `metadata`: a key whose value is a mapping becomes its own metadata record
    `tamp.<key>` (e.g. planner={...}, limits={...}, timings={...}); other keys join the
    `tamp.run` record. `states`: the initial state, then the state after each step, each an
    iterable of facts ('(at a b)' or ('at', 'a', 'b')) or a StateRecord. `log`: planner log
    lines. `claimed_cost`: the total to record if not the sum of the steps' costs. `channels`:
    further channels (`Channel`), each registered with its own schema. Every time given here is
    on the run's own clock (seconds or nanoseconds since its start); the file holds them moved to
    the wall clock, its 0 at `clock_origin_ns` (default: when this process started tamp), so
    Foxglove shows when the run happened; `read_run` moves them back.
    """
    from mcap.writer import CompressionType, Writer

    metadata = dict(metadata or {})
    records = {k: v for k, v in metadata.items() if isinstance(v, Mapping)}
    scalars = {k: v for k, v in metadata.items() if not isinstance(v, Mapping)}
    files = [_input_file(role, src) for role, src in inputs.items()]
    state_records = [_state_record(st) for st in states] if states is not None else None
    if state_records is not None and len(state_records) != len(plan.steps) + 1:
        raise ValueError(f"{len(state_records)} states for {len(plan.steps)} steps: "
                         "give the initial state and the state after every step")
    lines = [LogLine(x) if isinstance(x, str) else x for x in log]
    origin = STARTED_NS if clock_origin_ns is None else int(clock_origin_ns)
    for step in plan.steps:
        if not math.isfinite(step.cost):
            raise ValueError(f"step {step.label} has cost {step.cost}, which a run file cannot record")

    def write(f):
        writer = Writer(f, compression=CompressionType.ZSTD, enable_data_crcs=True)  # so readers catch any flipped byte
        writer.start(profile=s.PROFILE, library=f"tamp {__version__}")

        def add(channel: int, ns: int, message: dict, sequence: int):
            at = origin + int(ns)
            writer.add_message(channel, at, _json(shift_stamps(message, origin)), at, sequence=sequence)

        channel_ids = {}
        for topic, schema in s.CHANNELS.items():
            schema_id = writer.register_schema(schema["title"], s.SCHEMA_ENCODING, s.schema_bytes(schema))
            channel_ids[topic] = writer.register_channel(topic, s.MESSAGE_ENCODING, schema_id)
        for i, step in enumerate(plan.steps, 1):
            msg = {"index": i, "action": step.action, "args": list(step.args), "cost": _number(step.cost),
                   "values": step.values}
            add(channel_ids[s.PLAN_TOPIC], i * s.SECOND, msg, i)
        if state_records is not None:
            _write_states(add, channel_ids[s.STATE_TOPIC], plan, state_records)
        for n, line in enumerate(lines):
            ns = max(0, round(line.time * s.SECOND))
            msg = {"timestamp": {"sec": ns // s.SECOND, "nsec": ns % s.SECOND}, "level": _log_level(line.level),
                   "message": line.message, "name": line.name, "file": line.file, "line": line.line}
            add(channel_ids[s.LOG_TOPIC], ns, msg, n)
        for extra in channels:
            if extra.topic in s.CHANNELS:
                raise ValueError(f"channel {extra.topic} is one of the run file's own")
            schema_id = writer.register_schema(extra.schema["title"], s.SCHEMA_ENCODING, s.schema_bytes(extra.schema))
            channel_id = writer.register_channel(extra.topic, s.MESSAGE_ENCODING, schema_id)
            for n, (ns, payload) in enumerate(extra.messages):
                add(channel_id, ns, payload, n)
        for file in files:
            writer.add_attachment(create_time=0, log_time=0, name=s.attachment_name(file.role, file.name),
                                  media_type=s.media_type(file.name), data=file.text.encode("utf-8"))
        writer.add_metadata(s.RUN_METADATA, _run_metadata(plan, claimed_cost, origin, scalars))
        writer.add_metadata(s.STATISTICS_METADATA, {k: s.encode_value(v) for k, v in plan.statistics.items()})
        for name, values in records.items():
            writer.add_metadata(s.METADATA_PREFIX + name, {str(k): s.encode_value(v) for k, v in values.items()})
        writer.finish()

    return Path(write_atomically(path, write))


def _write_states(add, channel: int, plan: Plan, states: list[StateRecord]):
    previous: set[str] | None = None
    for k, st in enumerate(states):
        facts = set(st.facts)
        msg = {"step": k, "action": plan.steps[k - 1].label if k else None, "facts": list(st.facts),
               "fluents": {key: _number(v) for key, v in st.fluents.items()}}
        if previous is not None:
            msg["added"] = sorted(facts - previous)
            msg["deleted"] = sorted(previous - facts)
        add(channel, k * s.SECOND, msg, k)
        previous = facts
