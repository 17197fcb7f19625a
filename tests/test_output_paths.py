"""Output files (plan files, run files, reports): a path that cannot be written is refused before
the work starts, and a write that fails at the end is a clear usage error, never a traceback."""
import errno
import os
import stat
from pathlib import Path

import pytest
from cli_support import tamp

from tampcli import atomic, exitcodes

GRIPPER = [str(Path(__file__).parent / "data" / "gripper" / name) for name in ("domain.pddl", "p01.pddl")]


@pytest.mark.parametrize("option", ["--plan-file", "-o"])
def test_a_missing_folder_is_refused_before_planning(capsys, tmp_path, monkeypatch, option):
    import tampcli.lang

    def never(*args, **kwargs):
        raise AssertionError("parsed although the output cannot be written")

    monkeypatch.setattr(tampcli.lang, "load_task", never)
    code, out, err = tamp(capsys, "plan", *GRIPPER, option, tmp_path / "missing" / "out")
    assert code == exitcodes.USAGE_ERROR
    assert "does not exist" in err and "Traceback" not in err
    assert out == ""


def test_a_directory_is_not_an_output_file(capsys, tmp_path):
    code, _, err = tamp(capsys, "plan", *GRIPPER, "--plan-file", tmp_path)
    assert code == exitcodes.USAGE_ERROR and "is a directory" in err


def test_a_read_only_folder_is_refused(capsys, tmp_path, monkeypatch):
    # os.access, as a user without root would see a folder with mode 0500 (root may write anywhere)
    folder = os.path.realpath(tmp_path)
    monkeypatch.setattr(os, "access", lambda path, mode: not (mode & os.W_OK and os.path.realpath(path) == folder))
    code, _, err = tamp(capsys, "plan", *GRIPPER, "--plan-file", tmp_path / "plan")
    assert code == exitcodes.USAGE_ERROR and "not writable" in err


@pytest.mark.parametrize("option", ["--plan-file", "-o"])
def test_a_write_that_fails_at_the_end_is_a_usage_error(capsys, tmp_path, monkeypatch, option):
    def disk_full(*args, **kwargs):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(atomic, "_new_temporary", disk_full)
    code, out, err = tamp(capsys, "plan", *GRIPPER, option, tmp_path / "out")
    assert code == exitcodes.USAGE_ERROR
    assert "cannot write it: No space left on device" in err and "Traceback" not in err
    assert "(pick" in out                   # the plan itself was printed before
    assert list(tmp_path.iterdir()) == []   # and nothing half-written is left


def test_the_run_file_holds_the_inputs_as_planned_even_if_they_change_meanwhile(capsys, tmp_path, monkeypatch):
    import shutil

    import tampcli.search
    from tampcli.record import read_run

    domain, problem = (tmp_path / "domain.pddl", tmp_path / "p01.pddl")
    shutil.copy(GRIPPER[0], domain)
    shutil.copy(GRIPPER[1], problem)
    original = domain.read_text()
    real_solve = tampcli.search.solve

    def solve_while_the_files_go(*args, **kwargs):
        domain.unlink()
        problem.write_text("(define (problem other) (:domain gripper-strips))")
        return real_solve(*args, **kwargs)

    monkeypatch.setattr(tampcli.search, "solve", solve_while_the_files_go)
    code, out, err = tamp(capsys, "plan", domain, problem, "-o", tmp_path / "run.mcap")
    assert code == exitcodes.SUCCESS, err
    run = read_run(tmp_path / "run.mcap")
    assert run.inputs["domain"].text == original
    assert run.inputs["problem"].text == Path(GRIPPER[1]).read_text()


def test_the_temporary_file_is_new_private_and_beside_the_target(tmp_path):
    target = tmp_path / "plan"
    first_fd, first = atomic._new_temporary(str(target))
    second_fd, second = atomic._new_temporary(str(target))
    os.close(first_fd)
    os.close(second_fd)
    assert first != second and {os.path.dirname(first), os.path.dirname(second)} == {str(tmp_path)}
    assert os.path.basename(first).startswith(".plan.") and first.endswith(".tmp")
    assert stat.S_IMODE(os.stat(first).st_mode) == 0o600

