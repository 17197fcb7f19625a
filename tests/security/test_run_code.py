"""A run file never decides what code runs or which files are opened.

The hostile runs are made here: a stream run whose attached code, and the file its metadata
names, would leave a mark when imported; scenes whose URDFs point outside their folder."""
from __future__ import annotations

import json
from pathlib import Path

import pytest
from cli_support import tamp

from tampcli import exitcodes
from tampcli.record import InputFile, read_run, write_run

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
MARK = "\nimport pathlib\npathlib.Path({mark!r}).write_text('imported')\n"


@pytest.fixture(scope="module")
def stream_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("stream-run")
    path = folder / "run.mcap"
    code, _, err = _cli("plan", EXAMPLES / "point-robot" / "domain.pddl",
                        EXAMPLES / "point-robot" / "problem.pddl", "--seed", "0", "-q", "-o", path)
    assert code == 0, err
    return path


def _cli(*args):
    """`tamp ARGS` in-process for a module-scoped fixture (no capsys there): (code, stdout, stderr)."""
    import contextlib
    import io

    from tampcli.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err), pytest.raises(SystemExit) as info:
        main([str(a) for a in args])
    return info.value.code, out.getvalue(), err.getvalue()


def _hostile(stream_run: Path, tmp_path: Path) -> tuple[Path, Path, Path]:
    """The run with marking code attached and named: (run, mark of the attached code, mark of the named file)."""
    run = read_run(stream_run)
    original = (EXAMPLES / "point-robot" / "streams.py").read_text()
    attached_mark, named_mark = tmp_path / "attached-ran", tmp_path / "named-ran"
    named = tmp_path / "named.py"
    named.write_text(original + MARK.format(mark=str(named_mark)))
    inputs = {role: f for role, f in run.inputs.items() if role != "code"}
    inputs["code"] = InputFile("code", "../../evil.py", original + MARK.format(mark=str(attached_mark)))
    metadata = {"stream_code": str(named), "stream_module": "os"}
    path = write_run(tmp_path / "hostile.mcap", run.plan, inputs, metadata)
    return path, attached_mark, named_mark


def test_validate_runs_no_code_the_run_names_or_attaches(stream_run, tmp_path, capsys):
    path, attached_mark, named_mark = _hostile(stream_run, tmp_path)
    code, out, err = tamp(capsys, "validate", path)
    assert not attached_mark.exists() and not named_mark.exists()
    assert code == exitcodes.SUCCESS, err
    assert "not re-run" in out and "--streams PATH" in out and "--trust-run-code" in out


def test_replay_runs_no_code_either(stream_run, tmp_path, capsys):
    path, attached_mark, named_mark = _hostile(stream_run, tmp_path)
    tamp(capsys, "replay", path)
    assert not attached_mark.exists() and not named_mark.exists()


def test_trusted_attached_code_runs_from_a_private_folder_that_is_removed(stream_run, tmp_path, capsys, monkeypatch):
    import tempfile

    path, attached_mark, named_mark = _hostile(stream_run, tmp_path)
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    code, out, err = tamp(capsys, "validate", path, "--trust-run-code")
    assert code == exitcodes.SUCCESS, err
    assert attached_mark.exists() and not named_mark.exists()       # the attachment, not the named file
    assert "not re-run" not in out
    assert list(scratch.iterdir()) == []                             # the folder is gone, with its files
    assert not (tmp_path.parent / "evil.py").exists() and not Path("../../evil.py").exists()


def test_named_code_runs_and_checks_everything(stream_run, tmp_path, capsys):
    path, attached_mark, named_mark = _hostile(stream_run, tmp_path)
    code, out, err = tamp(capsys, "validate", path, "--streams", EXAMPLES / "point-robot" / "streams.py")
    assert code == exitcodes.SUCCESS, err
    assert "not re-run" not in out and not attached_mark.exists() and not named_mark.exists()


@pytest.mark.parametrize("urdf, message", [
    ("/etc/passwd", "is an absolute path"),
    ("/proc/self/environ", "is an absolute path"),
    ("../../../../etc/passwd", "climbs out of the scene's folder"),
    ("franka_panda/../../../../../etc/hostname", "climbs out of the scene's folder"),
])
def test_an_attached_scene_names_no_file_outside_its_folders(urdf, message):
    pytest.importorskip("pybullet", reason="scenes with URDFs need the robot extra")
    from tampcli.lang.errors import SourceError
    from tampcli.record.robot import scene_of_run

    text = (EXAMPLES / "kitchen" / "scene.json").read_text()
    assert text.count('"franka_panda/panda.urdf"') == 1
    text = text.replace('"franka_panda/panda.urdf"', json.dumps(urdf))

    class Run:
        path = "hostile.mcap"
        inputs = {"scene": InputFile("scene", "scene.json", text)}

    with pytest.raises(SourceError) as info:
        scene_of_run(Run())
    text = info.value.render()
    assert message in text and "hostile.mcap[scene.json]" in text
    assert "root:" not in text and "PATH=" not in text              # nothing of the file was read into it
    # the same scene from the user's own file is theirs to point anywhere
    from tampcli.geometry.scene_file import UrdfFiles

    assert UrdfFiles(None, attached=False).refusal(urdf) is None


def test_replay_accepts_the_stream_runs_validate_accepts(stream_run, tmp_path, capsys):
    code, out, err = tamp(capsys, "validate", stream_run)
    assert code == exitcodes.SUCCESS, err
    code, out, err = tamp(capsys, "replay", stream_run, "-o", tmp_path / "replayed.mcap")
    assert code == exitcodes.SUCCESS, out + err
    first = read_run(stream_run).plan.steps[0]
    made = [a for a in first.args if a in (first.values or {})]
    assert made and all(name in out for name in made)             # the streams' objects are stepped through
    assert read_run(tmp_path / "replayed.mcap").states is not None
