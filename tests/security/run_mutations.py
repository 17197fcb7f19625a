"""Structured mutations of a run file: the MCAP records are read, one JSON message, metadata
value or attached file is changed, and the file is written again with valid checksums, so each
mutant reaches tamp's readers instead of being stopped at a CRC (tests/security, benchmarks/fuzz_runs.py)."""
from __future__ import annotations

import io
import json
import random

ODD_VALUES = [None, True, False, 0, -1, 1.5, 10**30, -(10**30), 1e308, "", "x", "NaN", "(", [], {}, [[]],
              {"a": 1}, ["(on a b)"], "/etc/passwd", "../../x", 2**63, "\x00\x1b[31m"]


def read_records(data: bytes) -> dict:
    """The parts of an MCAP file a tamp run uses: schemas, channels, messages, attachments, metadata."""
    from mcap.reader import make_reader

    reader = make_reader(io.BytesIO(data))
    summary = reader.get_summary()
    messages = [(channel.topic, message.log_time, message.data) for _, channel, message in reader.iter_messages()]
    attachments = [(a.name, a.media_type, a.data) for a in reader.iter_attachments()]
    metadata = [(m.name, dict(m.metadata)) for m in reader.iter_metadata()]
    channels = {c.topic: summary.schemas[c.schema_id] for c in summary.channels.values()}
    return {"channels": channels, "messages": messages, "attachments": attachments, "metadata": metadata}


def write_records(parts: dict) -> bytes:
    from mcap.writer import CompressionType, Writer

    out = io.BytesIO()
    writer = Writer(out, compression=CompressionType.ZSTD, enable_data_crcs=True)
    writer.start(profile="tamp", library="mutations")
    ids = {}
    for topic, schema in parts["channels"].items():
        schema_id = writer.register_schema(schema.name, schema.encoding, schema.data)
        ids[topic] = writer.register_channel(topic, "json", schema_id)
    for n, (topic, time, data) in enumerate(parts["messages"]):
        writer.add_message(ids[topic], time, data, time, sequence=n)
    for name, media_type, data in parts["attachments"]:
        writer.add_attachment(create_time=0, log_time=0, name=name, media_type=media_type, data=data)
    for name, values in parts["metadata"]:
        writer.add_metadata(name, values)
    writer.finish()
    return out.getvalue()


def _nodes(value, path=()):
    yield path
    if isinstance(value, dict):
        for k, v in value.items():
            yield from _nodes(v, (*path, k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from _nodes(v, (*path, i))


def _replace(value, path, new):
    if not path:
        return new
    head, rest = path[0], path[1:]
    if isinstance(value, dict):
        return {**value, head: _replace(value[head], rest, new)}
    return [_replace(v, rest, new) if i == head else v for i, v in enumerate(value)]


def _mutate_json(value, rnd: random.Random):
    path = rnd.choice(list(_nodes(value)))
    roll = rnd.random()
    if roll < 0.15 and path:                     # drop a key or an item
        parent_path, key = path[:-1], path[-1]
        parent = value
        for k in parent_path:
            parent = parent[k]
        smaller = {k: v for k, v in parent.items() if k != key} if isinstance(parent, dict) else \
            [v for i, v in enumerate(parent) if i != key]
        return _replace(value, parent_path, smaller)
    if roll < 0.2:
        depth = rnd.choice([50, 600, 5000])
        return _replace(value, path, json.loads("[" * depth + "]" * depth) if depth < 900 else "DEEP:%d" % depth)
    return _replace(value, path, rnd.choice(ODD_VALUES))


def _dump(value) -> bytes:
    text = json.dumps(value)
    if "DEEP:" in text:                            # nesting json.dumps would refuse to write
        import re

        text = re.sub(r'"DEEP:(\d+)"', lambda m: "[" * int(m[1]) + "]" * int(m[1]), text)
    return text.encode()


def _mutate_text(text: bytes, rnd: random.Random) -> bytes:
    if not text:
        return b"("
    i = rnd.randrange(len(text))
    j = min(len(text), i + rnd.randrange(1, 40))
    choice = rnd.random()
    if choice < 0.4:
        return text[:i] + text[j:]                # a span cut out
    if choice < 0.7:
        return text[:i] + rnd.choice([b"(", b")", b"?x", b"(and " * 600, b"\xff\xfe", b"-1e999", b"\x00"]) + text[i:]
    return text[:i] + text[j:i + 2 * (j - i)] + text[i:]   # a span doubled elsewhere


def mutate(parts: dict, rnd: random.Random) -> tuple[dict, str]:
    """One mutant of the run (a copy) and a word on what changed."""
    parts = {k: (dict(v) if isinstance(v, dict) else list(v)) for k, v in parts.items()}
    kind = rnd.choices(["message", "metadata", "attachment", "name"], weights=[6, 3, 2, 1])[0]
    if kind == "message" and parts["messages"]:
        i = rnd.randrange(len(parts["messages"]))
        topic, time, data = parts["messages"][i]
        try:
            value = json.loads(data)
            data = _dump(_mutate_json(value, rnd)) if rnd.random() < 0.9 else data[: rnd.randrange(len(data) + 1)]
        except ValueError:
            data = b"{"
        parts["messages"][i] = (topic, time, data)
        return parts, f"message on {topic}"
    if kind == "metadata" and parts["metadata"]:
        i = rnd.randrange(len(parts["metadata"]))
        name, values = parts["metadata"][i]
        values = dict(values)
        if values:
            key = rnd.choice(sorted(values))
            try:
                old = json.loads(values[key])
            except ValueError:
                old = values[key]
            new = _mutate_json(old, rnd)
            values[key] = new if isinstance(new, str) else _dump(new).decode()
        parts["metadata"][i] = (name, values)
        return parts, f"metadata {name}"
    if kind == "attachment" and parts["attachments"]:
        i = rnd.randrange(len(parts["attachments"]))
        name, media_type, data = parts["attachments"][i]
        if name.endswith(".json"):
            try:
                data = _dump(_mutate_json(json.loads(data), rnd))
            except ValueError:
                data = _mutate_text(data, rnd)
        else:
            data = _mutate_text(data, rnd)
        parts["attachments"][i] = (name, media_type, data)
        return parts, f"attachment {name}"
    if parts["attachments"]:
        i = rnd.randrange(len(parts["attachments"]))
        name, media_type, data = parts["attachments"][i]
        parts["attachments"][i] = (rnd.choice(["../../etc/passwd", "/etc/passwd", "domain/../../x", "code/evil.py",
                                               "", "scene/" + "a" * 300]), media_type, data)
        return parts, "attachment name"
    return parts, "nothing"
