"""Hostile run files: sizes a chunk lies about, decompression bombs, malformed messages.

Each is refused with one line naming the file and what is wrong, exit 31, without spending
the memory or time the file asks for (peak memory and a wall bound measured on a real process).
"""
from __future__ import annotations

import io
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
from run_fixtures import make_run

from tampcli import exitcodes
from tampcli.record import RunFileError, read_run
from tampcli.record import writer as run_writer

BOMB = 1 << 31          # what a bomb declares or expands to: 2 GiB
WALL_BOUND = 60         # seconds a refusal may take at most on a loaded machine (it takes well under one)
MEMORY_BOUND = 200      # MiB of peak resident memory for the whole refusing process (it needs ~25)


def _chunk_bytes(chunk) -> bytes:
    from mcap.data_stream import RecordBuilder

    builder = RecordBuilder()
    chunk.write(builder)
    return bytes(builder.end())


def _with_chunk(good: bytes, **changes) -> bytes:
    """The run with its first chunk replaced by one with `changes` (data, compression, sizes)."""
    import dataclasses

    from mcap.records import Chunk
    from mcap.stream_reader import StreamReader

    chunk = next(r for r in StreamReader(io.BytesIO(good), emit_chunks=True).records if isinstance(r, Chunk))
    old = _chunk_bytes(chunk)
    assert good.count(old) == 1
    return good.replace(old, _chunk_bytes(dataclasses.replace(chunk, **changes)))


def _zeros_zstd(size: int) -> bytes:
    import zstandard

    out = io.BytesIO()
    with zstandard.ZstdCompressor(level=1).stream_writer(out, closefd=False) as w:
        block = bytes(1 << 20)
        for _ in range(size >> 20):
            w.write(block)
    return out.getvalue()


def _zeros_lz4(size: int) -> bytes:
    import lz4.frame

    c = lz4.frame.LZ4FrameCompressor()
    parts = [c.begin()]
    block = bytes(1 << 20)
    parts += [c.compress(block) for _ in range(size >> 20)]
    parts.append(c.flush())
    return b"".join(parts)


@pytest.fixture(scope="module")
def good(tmp_path_factory):
    return make_run(tmp_path_factory.mktemp("runs") / "run.mcap", "depots").read_bytes()


# `tamp` as its own process, reporting its own peak resident memory (VmHWM, KiB: ru_maxrss would
# count the forking parent's) on its last stderr line
PEAK_REPORTING = ("import re, sys\nfrom tampcli.cli import main\ntry:\n    main(sys.argv[1:])\nfinally:\n"
                  "    status = open('/proc/self/status').read()\n"
                  "    sys.stderr.write('peak %s\\n' % re.search(r'VmHWM:\\s*(\\d+)', status)[1])\n")


def _refuse_in_a_process(path: Path, *extra) -> tuple[int, str, float]:
    """`tamp validate path` in its own process: (exit code, stderr, peak MiB)."""
    proc = subprocess.run([sys.executable, "-c", PEAK_REPORTING, "validate", str(path), *extra],
                          capture_output=True, text=True, timeout=WALL_BOUND)
    *lines, peak = proc.stderr.splitlines()
    assert peak.startswith("peak "), proc.stderr
    return proc.returncode, "".join(line + "\n" for line in lines), int(peak.split()[1]) / 1024


def test_a_chunk_declaring_gigabytes_is_refused_before_it_is_opened(tmp_path, good):
    path = tmp_path / "declared.mcap"
    path.write_bytes(_with_chunk(good, uncompressed_size=BOMB))
    with pytest.raises(RunFileError, match=r"declares 2,147,483,648 bytes uncompressed, more than the run size limit"):
        read_run(path)
    code, err, peak = _refuse_in_a_process(path)
    assert code == exitcodes.INPUT_ERROR
    assert err.count("\n") == 1 and "--max-run-size" in err
    assert peak < MEMORY_BOUND


@pytest.mark.parametrize("compression, compress", [("zstd", _zeros_zstd), ("lz4", _zeros_lz4)])
def test_a_chunk_that_expands_past_its_declared_size_is_cut_off(tmp_path, good, compression, compress):
    # 64 MiB of zeros said to be 100 bytes: the reader stops at the 101st
    path = tmp_path / f"bomb-{compression}.mcap"
    path.write_bytes(_with_chunk(good, compression=compression, data=compress(64 << 20), uncompressed_size=100))
    assert path.stat().st_size < 1 << 20
    with pytest.raises(RunFileError, match="declares 100 bytes uncompressed and holds more"):
        read_run(path)
    code, err, peak = _refuse_in_a_process(path)
    assert code == exitcodes.INPUT_ERROR and "holds more" in err
    assert peak < MEMORY_BOUND


def test_the_run_size_limit_holds_for_what_chunks_expand_to(tmp_path, good):
    path = tmp_path / "run.mcap"
    path.write_bytes(good)
    read_run(path)                                  # within the default limit
    with pytest.raises(RunFileError, match="larger than the run size limit"):
        read_run(path, max_size=len(good) - 1)
    honest = _zeros_zstd(8 << 20)
    path.write_bytes(_with_chunk(good, compression="zstd", data=honest, uncompressed_size=8 << 20))
    with pytest.raises(RunFileError, match="declares 8,388,608 bytes uncompressed, more than the run size limit"):
        read_run(path, max_size=4 << 20)


def test_a_device_is_read_no_further_than_the_limit():
    with pytest.raises(RunFileError, match="larger than the run size limit"):
        read_run("/dev/zero", max_size=1 << 20)


def _run_with_plan_message(tmp_path, monkeypatch, payload: bytes) -> Path:
    """A run whose first /plan message is `payload`, written by tamp's own writer otherwise."""
    real = run_writer._json

    def json_of(msg):
        return payload if msg.get("index") == 1 and "action" in msg else real(msg)

    monkeypatch.setattr(run_writer, "_json", json_of)
    try:
        return make_run(tmp_path / "hostile.mcap", "depots")
    finally:
        monkeypatch.setattr(run_writer, "_json", real)


HOSTILE_STEPS = {
    # deeper than the JSON reader recurses, or within it and deeper than a message may nest
    "nested": (b"[" * 10_000 + b"]" * 10_000, "nested too deeply|is not a JSON object"),
    "nested-object": (b'{"index": 1, "action": "a", "args": ' + b"[" * 10_000 + b"]" * 10_000 + b"}",
                      "nested (too deeply|deeper than 64 levels)"),
    "nan-cost": (b'{"index": 1, "action": "drive", "args": [], "cost": NaN}', "NaN is not a JSON number"),
    "args-not-a-list": (b'{"index": 1, "action": "drive", "args": 7}', "'args' is not a list of strings"),
    "args-objects": (b'{"index": 1, "action": "drive", "args": [{"a": 1}]}', "'args' is not a list of strings"),
    "action-number": (b'{"index": 1, "action": 5, "args": []}', "'action' is not a string"),
    "index-text": (b'{"index": "one", "action": "drive", "args": []}', "'index' is not a whole number"),
    "negative-cost": (b'{"index": 1, "action": "drive", "args": [], "cost": -3}', "'cost' is not a non-negative"),
    "values-list": (b'{"index": 1, "action": "drive", "args": [], "values": [1]}', "'values' is not an object"),
}


@pytest.mark.parametrize("case", sorted(HOSTILE_STEPS))
def test_malformed_plan_messages_are_bad_input_with_one_line(tmp_path, monkeypatch, capsys, case):
    from cli_support import tamp

    payload, message = HOSTILE_STEPS[case]
    path = _run_with_plan_message(tmp_path, monkeypatch, payload)
    with pytest.raises(RunFileError, match=message):
        read_run(path)
    for command in ("validate", "replay"):
        code, out, err = tamp(capsys, command, path)
        assert code == exitcodes.INPUT_ERROR, (command, err)
        assert err.strip().count("\n") == 0 and re.search(message, err), (command, err)


def test_a_hostile_metadata_value_stays_text(tmp_path):
    from tampcli.record.schemas import decode_value

    assert decode_value("[" * 10_000) == "[" * 10_000
    assert decode_value("NaN") == "NaN"
    assert decode_value(json.dumps({"a": [1, 2]})) == {"a": [1, 2]}


def test_junit_from_inputs_with_control_characters_is_well_formed():
    import xml.etree.ElementTree as ET

    from tampcli.validate.junit import Outcome, junit_xml

    nasty = "run\x1b[31m\x00\x08.mcap: error: (on a\x0cb) \ud800"
    xml = junit_xml([Outcome(nasty, error=nasty)])
    root = ET.fromstring(xml)                       # ill-formed XML raises here
    case = root.find("testsuite/testcase")
    assert case.get("name") == "run\\x1b[31m\\x00\\x08.mcap: error: (on a\\x0cb) \\ud800"
    assert case.find("error").text == case.get("name")
