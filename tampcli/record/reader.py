"""Reading a run file back: the Plan, the input texts, metadata, states and log lines.

Every record is read in order with CRCs checked, so a file cut short or damaged anywhere
gives one line naming the file and what is wrong with it, never a traceback.
"""
from __future__ import annotations

import io
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .. import exitcodes
from ..lang.errors import TampError
from ..plan import Plan, PlanStep
from . import schemas as s
from .writer import InputFile, LogLine, StateRecord, shift_stamps

MAGIC = b"\x89MCAP0\r\n"
MAX_RUN_SIZE = 256 * 2**20      # bytes a run file may hold or decompress to, unless the caller says otherwise
MAX_DEPTH = 64                  # levels of nesting in a message: tamp writes at most a handful
_LEVEL_NAMES = {v: k for k, v in s.LEVELS.items() if k != "warn"}


class RunFileError(TampError):
    """A run file that cannot be read: `path: error: what is wrong`, on one line."""
    exit_code = exitcodes.INPUT_ERROR

    def __init__(self, path: str, problem: str):
        self.path, self.problem = path, problem
        super().__init__(f"{path}: error: {problem}")


@dataclass(frozen=True)
class Run:
    path: str
    format_version: str
    plan: Plan
    claimed_cost: int | float | None         # the cost the run records for the whole plan
    inputs: dict[str, InputFile]             # role -> file
    metadata: dict[str, dict[str, Any]]      # record name ('tamp.run', 'tamp.planner' ...) -> values
    states: tuple[StateRecord, ...] | None   # initial state, then after each step; None if not recorded
    log: tuple[LogLine, ...]
    channels: dict[str, tuple[dict, ...]] = field(default_factory=dict)  # any other topic -> its messages, in order
    schema_names: dict[str, str] = field(default_factory=dict)           # every topic -> its schema's title

    @property
    def tamp_version(self) -> str:
        return str(self.metadata.get(s.RUN_METADATA, {}).get("tamp_version", ""))


def _describe(data: bytes) -> str:
    head = data[:24]
    try:
        text = head.decode("utf-8")
    except UnicodeDecodeError:
        return "it starts with the bytes " + " ".join(f"{b:02x}" for b in head[:8])
    shown = " ".join(text.split())
    if shown.startswith("(define"):
        return f"it starts with '{shown}', so it looks like a PDDL file"
    if shown.startswith(("(", ";")):
        return f"it starts with '{shown}', so it looks like a plan file; give the domain and problem too"
    return f"it starts with the text '{shown}'"


def _records(path: str, data: bytes, limit: int) -> list:
    from mcap.exceptions import EndOfFile, McapError
    from mcap.records import Chunk, Footer
    from mcap.stream_reader import CRCValidationError, StreamReader

    out = []
    # chunks come whole and are opened here, within the limit: mcap would trust their declared size
    reader = StreamReader(io.BytesIO(data), validate_crcs=True, emit_chunks=True, record_size_limit=len(data))
    left = limit                        # what the chunks may still decompress to
    try:
        for record in reader.records:  # one at a time: the count says where it broke
            if isinstance(record, Chunk):
                out.extend(_open_chunk(path, record, left))
                left -= record.uncompressed_size
            else:
                out.append(record)
    except RunFileError:
        raise
    except EndOfFile:
        raise RunFileError(path, f"corrupt: an MCAP record after the first {len(out)} runs past the end of "
                                 "the file") from None
    except CRCValidationError as exc:
        kind = type(exc.record).__name__
        raise RunFileError(path, f"corrupt: the checksum of {'the data section' if kind == 'DataEnd' else 'a ' + kind} "
                                 "does not match (the file was damaged after it was written)") from None
    except McapError as exc:
        raise RunFileError(path, f"corrupt MCAP data: {exc}") from None
    except Exception as exc:  # noqa: BLE001  (mcap and its decompressors raise many kinds on bad bytes)
        raise RunFileError(path, f"corrupt MCAP data after {len(out)} records: {exc or type(exc).__name__}") from None
    if not out or not isinstance(out[-1], Footer):
        raise RunFileError(path, "truncated: the MCAP footer is missing")
    _check_summary(path, data, out[-1])
    return out


def _open_chunk(path: str, chunk, left: int) -> list:
    """The records of a chunk, decompressed to at most `left` bytes (what is left of the run's size
    limit); a chunk whose declared or actual size passes it is refused before the memory is spent."""
    import dataclasses

    from mcap.stream_reader import breakup_chunk

    size = chunk.uncompressed_size
    if size > left:
        raise RunFileError(path, f"a chunk declares {size:,} bytes uncompressed, more than the run size limit "
                                 f"leaves ({left:,} bytes; --max-run-size)")
    data = _decompress(path, chunk.compression, chunk.data, size)
    if len(data) != size:
        holds = "more" if len(data) > size else f"only {len(data):,}"
        raise RunFileError(path, f"corrupt: a chunk declares {size:,} bytes uncompressed and holds {holds}")
    return breakup_chunk(dataclasses.replace(chunk, compression="", data=data), validate_crc=True)


def _decompress(path: str, compression: str, data: bytes, size: int) -> bytes:
    """At most `size + 1` bytes of the chunk's data: one more than declared shows the lie."""
    if compression == "":
        return data
    if compression == "zstd":
        import zstandard

        with zstandard.ZstdDecompressor().stream_reader(io.BytesIO(data)) as stream:
            return stream.read(size + 1)
    if compression == "lz4":
        import lz4.frame

        return lz4.frame.LZ4FrameDecompressor().decompress(data, max_length=size + 1)
    raise RunFileError(path, f"a chunk is compressed with {compression!r}, which tamp does not read (zstd, lz4)")


def _check_summary(path: str, data: bytes, footer):
    """MCAP's summary CRC covers the summary section and the footer up to the CRC itself."""
    import zlib

    if footer.summary_crc and footer.summary_start:
        covered = data[footer.summary_start:len(data) - len(MAGIC) - 4]
        if zlib.crc32(covered) != footer.summary_crc:
            raise RunFileError(path, "corrupt: the checksum of the summary section does not match "
                                     "(the file was damaged after it was written)")


def _check_version(path: str, version: str):
    try:
        major = int(version.split(".")[0])
    except ValueError:
        raise RunFileError(path, f"format version {version!r} is not of the form MAJOR.MINOR") from None
    if major != s.FORMAT_MAJOR:
        raise RunFileError(path, f"run format {version}, but this tamp reads format {s.FORMAT_MAJOR}.x "
                                 f"({'a newer' if major > s.FORMAT_MAJOR else 'an older'} tamp wrote it)")


def _no_constant(name: str):
    raise ValueError(f"{name} is not a JSON number")


def _decode(path: str, topic: str, record, origin: int) -> dict:
    try:
        value = json.loads(record.data, parse_constant=_no_constant)
    except RecursionError:
        raise RunFileError(path, f"corrupt: a message on {topic} is nested too deeply") from None
    except ValueError as exc:
        raise RunFileError(path, f"corrupt: a message on {topic} is not JSON ({exc})") from None
    if not isinstance(value, dict):
        raise RunFileError(path, f"corrupt: a message on {topic} is not a JSON object")
    # deeper than MAX_DEPTH takes more opening brackets than that: most messages need no walk
    data = record.data
    if data.count(b"[") + data.count(b"{") > MAX_DEPTH and _depth(value) > MAX_DEPTH:
        raise RunFileError(path, f"corrupt: a message on {topic} is nested deeper than {MAX_DEPTH} levels")
    return shift_stamps(value, -origin) if origin and b'"timestamp"' in data else value


def _depth(value) -> int:
    """How deeply lists and objects nest in a decoded JSON value (walked without recursion)."""
    deepest, todo = 0, [(value, 1)]
    while todo:
        item, depth = todo.pop()
        if isinstance(item, (list, dict)):
            deepest = max(deepest, depth)
            todo.extend((child, depth + 1) for child in (item.values() if isinstance(item, dict) else item))
    return deepest


def read_run(path: str | Path, max_size: int | None = None) -> Run:
    """The run in `path`; raises RunFileError (exit 31) when the file is not a readable run file,
    or when it, or what its chunks decompress to, is larger than `max_size` bytes (None: MAX_RUN_SIZE)."""
    from mcap.records import Attachment, Channel, Message, Metadata, Schema

    max_size = MAX_RUN_SIZE if max_size is None else max_size
    name = str(path)
    try:
        with open(path, "rb") as file:      # whatever it is (a pipe, /dev/zero): never more than the limit
            data = file.read(max_size + 1)
    except FileNotFoundError:
        raise RunFileError(name, "no such file") from None
    except IsADirectoryError:
        raise RunFileError(name, "is a directory, not a run file") from None
    except OSError as exc:
        raise RunFileError(name, f"cannot read it: {exc.strerror}") from None
    if len(data) > max_size:
        raise RunFileError(name, f"larger than the run size limit ({max_size:,} bytes; --max-run-size)")
    if not data:
        raise RunFileError(name, "the file is empty (0 bytes), not an MCAP run file")
    if not data.startswith(MAGIC):
        raise RunFileError(name, f"not an MCAP file: {_describe(data)}")
    if not data.endswith(MAGIC) or len(data) < 2 * len(MAGIC):
        raise RunFileError(name, f"truncated: the file ({len(data)} bytes) does not end with MCAP's closing magic "
                                 "bytes (cut short, or the writer was interrupted)")
    records = _records(name, data, max_size)

    schemas = {r.id: r for r in records if isinstance(r, Schema)}
    topics = {}
    for r in records:
        if isinstance(r, Channel):
            topics[r.id] = r.topic
            expected = s.CHANNELS.get(r.topic)
            got = schemas.get(r.schema_id)
            if expected is not None and (got is None or got.name != expected["title"]):
                raise RunFileError(name, f"channel {r.topic} has schema {got.name if got else 'none'!r}, "
                                         f"expected {expected['title']!r}")
    metadata = {r.name: {k: s.decode_value(v) for k, v in r.metadata.items()}
                for r in records if isinstance(r, Metadata)}
    run_info = metadata.get(s.RUN_METADATA)
    if run_info is None or "format_version" not in run_info:
        raise RunFileError(name, f"an MCAP file, but not a tamp run file (it has no {s.RUN_METADATA} "
                                 "metadata record)")
    # read raw: decoding would turn "1.10" into the number 1.1
    version = next(r.metadata["format_version"] for r in records
                   if isinstance(r, Metadata) and r.name == s.RUN_METADATA)
    _check_version(name, version)
    origin = run_info.get(s.CLOCK_ORIGIN, 0)       # format 1.0 wrote the run's clock as it is
    if not (isinstance(origin, int) and not isinstance(origin, bool) and origin >= 0):
        raise RunFileError(name, f"corrupt: {s.CLOCK_ORIGIN} in {s.RUN_METADATA} is {origin!r}, "
                                 "not a whole number of nanoseconds")

    by_topic: dict[str, list[dict]] = {}
    for r in records:
        if isinstance(r, Message) and r.channel_id in topics:
            topic = topics[r.channel_id]
            by_topic.setdefault(topic, []).append(_decode(name, topic, r, origin))
    steps = _plan_steps(name, by_topic.get(s.PLAN_TOPIC, []))
    if "steps" in run_info and run_info["steps"] != len(steps):
        raise RunFileError(name, f"truncated or corrupt: {run_info['steps']} plan steps recorded, "
                                 f"{len(steps)} found on {s.PLAN_TOPIC}")
    plan = Plan(tuple(steps), unit_cost=bool(run_info.get("unit_cost", True)),
                planner=str(run_info.get("planner", "")), statistics=metadata.get(s.STATISTICS_METADATA, {}))
    inputs = {}
    for r in records:
        if isinstance(r, Attachment):
            role, file_name = s.split_attachment_name(r.name)
            inputs[role] = InputFile(role, file_name, r.data.decode("utf-8", errors="replace"))
    states = _states(name, by_topic[s.STATE_TOPIC]) if s.STATE_TOPIC in by_topic else None
    log = tuple(_log_line(m) for m in by_topic.get(s.LOG_TOPIC, []))
    claimed = run_info.get("cost")
    if claimed is not None and not (_is_number(claimed) and claimed >= 0):
        raise RunFileError(name, f"corrupt: the plan's cost in {s.RUN_METADATA} is {claimed!r}, not a non-negative number")
    others = {topic: tuple(messages) for topic, messages in by_topic.items() if topic not in s.CHANNELS}
    schema_names = {topic: schemas[r.schema_id].name for r in records
                    if isinstance(r, Channel) and (topic := r.topic) and r.schema_id in schemas}
    return Run(name, version, plan, claimed, inputs, metadata,
               states, log, others, schema_names)


def _plan_steps(path: str, messages: list[dict]) -> list[PlanStep]:
    steps, indices = [], []
    for m in messages:
        where = f"corrupt: plan step {m.get('index', len(steps) + 1)!r} on {s.PLAN_TOPIC}"
        index, action, args, cost, values = (m.get(k) for k in ("index", "action", "args", "cost", "values"))
        if not isinstance(index, int) or isinstance(index, bool):
            raise RunFileError(path, f"{where}: 'index' is not a whole number")
        if not isinstance(action, str):
            raise RunFileError(path, f"{where}: 'action' is not a string")
        if not isinstance(args, list) or not all(isinstance(a, str) for a in args):
            raise RunFileError(path, f"{where}: 'args' is not a list of strings")
        if cost is None:
            cost = 1
        elif not _is_number(cost) or cost < 0:
            raise RunFileError(path, f"{where}: 'cost' is not a non-negative number")
        if values is not None and not (isinstance(values, dict) and all(isinstance(v, dict) for v in values.values())):
            raise RunFileError(path, f"{where}: 'values' is not an object of objects")
        indices.append(index)
        steps.append(PlanStep(action, tuple(args), cost, values))
    order = sorted(range(len(steps)), key=indices.__getitem__)
    if [indices[i] for i in order] != list(range(1, len(indices) + 1)):
        raise RunFileError(path, f"corrupt: the plan steps on {s.PLAN_TOPIC} are not numbered 1..{len(indices)}")
    return [steps[i] for i in order]


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _states(path: str, messages: list[dict]) -> tuple[StateRecord, ...]:
    records = []
    for m in messages:
        step, facts, fluents = m.get("step", 0), m.get("facts", []), m.get("fluents") or {}
        where = f"corrupt: a state on {s.STATE_TOPIC}"
        if not isinstance(step, int) or isinstance(step, bool):
            raise RunFileError(path, f"{where}: 'step' is not a whole number")
        if not isinstance(facts, list) or not all(isinstance(f, str) for f in facts):
            raise RunFileError(path, f"{where} (step {step}): 'facts' is not a list of strings")
        if not isinstance(fluents, dict) or not all(_is_number(v) for v in fluents.values()):
            raise RunFileError(path, f"{where} (step {step}): 'fluents' is not an object of numbers")
        records.append((step, StateRecord(tuple(facts), dict(fluents))))
    records.sort(key=lambda r: r[0])
    return tuple(r for _, r in records)


def _log_line(m: dict) -> LogLine:
    # a log line is shown, never acted on: whatever is malformed in it is shown as empty
    stamp = m.get("timestamp")
    stamp = stamp if isinstance(stamp, dict) else {}
    sec, nsec = stamp.get("sec", 0), stamp.get("nsec", 0)
    time = (sec if _is_number(sec) else 0) + (nsec if _is_number(nsec) else 0) / s.SECOND
    line = m.get("line", 0)
    return LogLine(str(m.get("message", "")), _LEVEL_NAMES.get(m.get("level"), "unknown"), time,
                   str(m.get("name", "")), str(m.get("file", "")), line if isinstance(line, int) else 0)
