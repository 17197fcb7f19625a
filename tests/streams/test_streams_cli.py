"""The options and output of planning with streams, as `tamp plan` will show them."""
from __future__ import annotations

from collections import namedtuple

import pytest

from streams_helpers import EXAMPLES
from tampcli import exitcodes
from tampcli.cli import main
from tampcli.commands.plan_command import wants_streams
from tampcli.record import read_run


Ended = namedtuple("Ended", "exit_code output")


def plan(capsys, *args) -> Ended:
    """`tamp plan ARGS`: the exit code, and stdout and stderr together."""
    with pytest.raises(SystemExit) as info:
        main(["plan", *map(str, args)])
    out = capsys.readouterr()
    return Ended(info.value.code, out.out + out.err)


def files(name):
    return str(EXAMPLES / name / "domain.pddl"), str(EXAMPLES / name / "problem.pddl")


def test_the_convention_needs_no_other_argument(tmp_path, capsys):
    out = plan(capsys, *files("continuous-blocks"), "--seed", "1", "-o", tmp_path / "run.mcap",
               "--plan-file", tmp_path / "plan.txt")
    assert out.exit_code == 0, out.output
    assert "(pick b pb g1" in out.output and "(sample-placement a red)" in out.output
    assert "focused (planner lazy-gbfs(hff), seed 1)" in out.output
    assert read_run(tmp_path / "run.mcap").plan.steps[0].values
    assert (tmp_path / "plan.txt").read_text().splitlines()[-1].startswith("; cost = ")


def test_explain_prints_skeletons_and_stream_statistics(capsys):
    out = plan(capsys, *files("point-robot"), "--algorithm", "focused", "--explain")
    assert out.exit_code == 0
    assert "skeleton 1: (move q0 #q" in out.output and "-> solved" in out.output
    assert "test-free-path" in out.output.split("streams:")[1]


def test_without_a_plan_the_exit_code_and_the_reasons(capsys):
    out = plan(capsys, *files("point-robot"), "--algorithm", "focused", "--max-samples", "2")
    assert out.exit_code == exitcodes.UNSOLVED_INCOMPLETE
    assert "no plan: sample limit" in out.output and "the sample limit (2) ended the run" in out.output


def test_streams_are_wanted_when_asked_for_or_found_next_to_the_domain():
    assert wants_streams(files("point-robot")[0], None, None, None)
    assert not wants_streams(str(EXAMPLES / "kitchen-symbolic" / "domain.pddl"), None, None, None)
    assert wants_streams(str(EXAMPLES / "kitchen-symbolic" / "domain.pddl"), "focused", None, None)


def _with_stream_code(tmp_path, source: str):
    """continuous-blocks with its streams.py replaced by `source`."""
    import shutil

    for name in ("domain.pddl", "problem.pddl", "stream.pddl"):
        shutil.copy(EXAMPLES / "continuous-blocks" / name, tmp_path / name)
    (tmp_path / "streams.py").write_text(source)
    return str(tmp_path / "domain.pddl"), str(tmp_path / "problem.pddl")


def _tamp_plan(capsys, domain, problem):
    with pytest.raises(SystemExit) as info:
        main(["plan", domain, problem])
    return info.value.code, capsys.readouterr().err


def test_stream_code_that_needs_the_robot_extra_is_unsupported_without_it(tmp_path, monkeypatch, capsys):
    import sys

    monkeypatch.setitem(sys.modules, "pybullet", None)          # as if pybullet were not installed
    code, err = _tamp_plan(capsys, *_with_stream_code(tmp_path, "import pybullet\n"))
    assert code == exitcodes.UNSUPPORTED
    assert "needs pybullet" in err and "tamp[robot]" in err


def test_stream_code_that_fails_is_an_input_error_and_a_located_error_keeps_its_code(tmp_path, capsys):
    code, err = _tamp_plan(capsys, *_with_stream_code(tmp_path, "raise RuntimeError('broken on purpose')\n"))
    assert code == exitcodes.INPUT_ERROR
    assert "importing the stream code failed: RuntimeError: broken on purpose" in err
    assert "Traceback" not in err
    code, err = _tamp_plan(capsys, *_with_stream_code(
        tmp_path, "from tampcli.lang.errors import UnsupportedError\nraise UnsupportedError('no such robot')\n"))
    assert code == exitcodes.UNSUPPORTED and "no such robot" in err


def test_a_robot_example_without_the_robot_extra_says_how_to_get_it(monkeypatch, capsys):
    import sys

    monkeypatch.setitem(sys.modules, "pybullet", None)          # as if pybullet were not installed
    for name in [m for m in sys.modules if m.startswith("tamp_streams_")]:
        monkeypatch.delitem(sys.modules, name)                  # stream modules an earlier test imported
    code, err = _tamp_plan(capsys, *files("kitchen"))
    assert code == exitcodes.UNSUPPORTED
    assert "need pybullet" in err and "tamp[robot]" in err


def test_a_scene_whose_robot_may_be_in_pybullet_data_needs_the_robot_extra(monkeypatch):
    # what replay and validate meet first when pybullet is not installed: the scene's robot URDF
    from tampcli.geometry import robots, scene_file
    from tampcli.lang.errors import UnsupportedError

    text = (EXAMPLES / "kitchen" / "scene.json").read_text()
    for module in (robots, scene_file):                                      # as without pybullet
        monkeypatch.setattr(module, "pybullet_data_path", lambda: None)
    with pytest.raises(UnsupportedError, match=r"franka_panda/panda.urdf.*pip install 'tamp\[robot\]'"):
        scene_file.parse_scene(text, "scene.json", EXAMPLES / "kitchen")
