"""Unreadable run files: one line naming the file and what is wrong, exit 31, from every reader."""
from __future__ import annotations

import random

import pytest
from cli_support import tamp
from run_fixtures import DATA, make_run

from tampcli import exitcodes
from tampcli.record import RunFileError, read_run


@pytest.fixture(scope="module")
def good_run(tmp_path_factory):
    return make_run(tmp_path_factory.mktemp("runs") / "run.mcap", "depots").read_bytes()


def _cases(good: bytes):
    rnd = random.Random(4)
    flipped = bytearray(good)
    for i in rnd.sample(range(8, len(good) - 8), 3):
        flipped[i] ^= 0x5A
    return {
        "zero-bytes": (b"", "empty"),
        "magic-only": (good[:8], "truncated"),
        "truncated-early": (good[:100], "truncated"),
        "truncated-half": (good[:len(good) // 2], "truncated"),
        "truncated-last-byte": (good[:-1], "truncated"),
        "random-bytes": (bytes(rnd.randrange(256) for _ in range(4096)), "not an MCAP file"),
        "pddl-file": ((DATA / "depots" / "domain.pddl").read_bytes(), "looks like a PDDL file"),
        "plan-file": ((DATA / "depots" / "plans-fd" / "p01.sat.plan").read_bytes(), "looks like a plan file"),
        "flipped-bytes": (bytes(flipped), "corrupt"),
    }


CASE_NAMES = ["zero-bytes", "magic-only", "truncated-early", "truncated-half", "truncated-last-byte",
              "random-bytes", "pddl-file", "plan-file", "flipped-bytes"]


@pytest.mark.parametrize("case", CASE_NAMES)
def test_read_run_gives_one_line_naming_the_file(tmp_path, good_run, case):
    data, words = _cases(good_run)[case]
    path = tmp_path / f"{case}.mcap"
    path.write_bytes(data)
    with pytest.raises(RunFileError) as info:
        read_run(path)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(f"{path}: error: ") and words in message
    assert info.value.exit_code == exitcodes.INPUT_ERROR


@pytest.mark.parametrize("command", ["validate", "replay"])
@pytest.mark.parametrize("case", ["zero-bytes", "truncated-half", "random-bytes", "pddl-file", "flipped-bytes"])
def test_commands_print_one_line_and_exit_31(tmp_path, capsys, good_run, command, case):
    data, words = _cases(good_run)[case]
    path = tmp_path / f"{case}.mcap"
    path.write_bytes(data)
    code, out, err = tamp(capsys, command, path)
    assert code == exitcodes.INPUT_ERROR
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(str(path)) and words in lines[0]
    assert "Traceback" not in out + err


def test_an_mcap_file_that_is_not_a_run(tmp_path):
    from mcap.writer import Writer

    path = tmp_path / "other.mcap"
    with open(path, "wb") as f:
        w = Writer(f)
        w.start()
        w.add_metadata("robot", {"name": "r2"})
        w.finish()
    with pytest.raises(RunFileError, match="not a tamp run file"):
        read_run(path)


def test_one_unreadable_run_among_good_ones_still_checks_the_rest(tmp_path, capsys):
    good = make_run(tmp_path / "good.mcap", "gripper")
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(good.read_bytes()[:300])
    code, out, err = tamp(capsys, "validate", good, bad, good)
    assert code == exitcodes.INPUT_ERROR and err.startswith(f"{bad}: error: ")
    assert out.count("valid: 13 steps") == 2
    assert "3 plans checked: 2 valid, 0 invalid, 1 unreadable" in out
