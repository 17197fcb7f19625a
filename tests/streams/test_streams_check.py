"""`tamp check` on PDDLStream and robot folders, stream files and scene files: what plan reads is checked."""
from __future__ import annotations

import json
import shutil

import pytest

from streams_helpers import EXAMPLES
from tampcli import exitcodes
from tampcli.cli import main

STREAM_FOLDERS = ["continuous-blocks", "point-robot"]
ROBOT_FOLDERS = ["kitchen", "blocked", "clean-and-cook"]


def check(capsys, *args):
    """`tamp check ARGS`: (exit code, stdout, stderr)."""
    with pytest.raises(SystemExit) as info:
        main(["check", *map(str, args)])
    out = capsys.readouterr()
    return info.value.code, out.out, out.err


def task(folder):
    return folder / "domain.pddl", folder / "problem.pddl"


@pytest.fixture
def blocks(tmp_path):
    """A copy of examples/continuous-blocks to break."""
    folder = tmp_path / "continuous-blocks"
    shutil.copytree(EXAMPLES / "continuous-blocks", folder)
    return folder


def edit(path, old, new):
    text = path.read_text()
    assert text.count(old) >= 1, old
    path.write_text(text.replace(old, new, 1))


@pytest.mark.parametrize("name", STREAM_FOLDERS)
def test_a_stream_folder_checks_the_stream_file_and_the_code_names(name, capsys):
    folder = EXAMPLES / name
    code, out, _ = check(capsys, *task(folder))
    assert code == exitcodes.SUCCESS
    assert f"checked {folder / 'domain.pddl'}, {folder / 'problem.pddl'}, {folder / 'stream.pddl'}, " \
           f"{folder / 'streams.py'}\n" in out
    assert "stream file" in out and out.rstrip().endswith("ok")


@pytest.mark.parametrize("name", ROBOT_FOLDERS)
def test_a_robot_folder_checks_its_scene_too(name, capsys):
    pytest.importorskip("pybullet_data", reason="the scene's URDF comes with the robot extra (pybullet_data)")
    folder = EXAMPLES / name
    code, out, _ = check(capsys, *task(folder))
    assert code == exitcodes.SUCCESS
    assert str(folder / "scene.json") in out and str(folder / "stream.pddl") in out
    # a robot folder's STREAMS is GEOMETRY.streams(): its names are known only when the code runs
    assert f"{folder / 'streams.py'} (names not matched: its STREAMS is computed when it runs)" in out


def test_a_typo_in_the_stream_file_beside_the_domain_is_an_error(blocks, capsys):
    edit(blocks / "stream.pddl", ":inputs", ":inptus")
    code, _, err = check(capsys, *task(blocks))
    assert code == exitcodes.INPUT_ERROR
    assert f"{blocks / 'stream.pddl'}:3:5: error: unexpected ':inptus'" in err
    assert "did you mean ':inputs'?" in err


def test_a_stream_file_is_checked_against_the_domain(blocks, capsys):
    edit(blocks / "stream.pddl", ":certified (and (conf ?q) (kin ?b ?q ?p ?g))", ":certified (kin ?b ?x ?p ?g)")
    code, _, err = check(capsys, *task(blocks))
    assert code == exitcodes.INPUT_ERROR
    assert "variable '?x' in :certified is neither an input nor an output" in err
    assert "output '?q' is in no :certified fact" in err


def test_a_declaration_without_code_is_an_error_and_the_code_is_not_run(blocks, capsys):
    edit(blocks / "streams.py", "def plan_motion(", "def plan_motoin(")
    ran = blocks / "ran"
    (blocks / "streams.py").write_text(f"open({str(ran)!r}, 'w').close()\n" + (blocks / "streams.py").read_text())
    code, _, err = check(capsys, *task(blocks))
    assert code == exitcodes.INPUT_ERROR
    assert f"error: stream 'plan-motion' has no code in {blocks / 'streams.py'}" in err
    assert "define plan_motion(...) there, or add 'plan-motion' to a dict STREAMS" in err
    assert not ran.exists()


def test_names_in_a_literal_streams_dict_count_and_a_computed_one_is_a_note(blocks, capsys):
    edit(blocks / "streams.py", "def plan_motion(", "def _plan_motion(")
    (blocks / "streams.py").write_text((blocks / "streams.py").read_text()
                                       + '\nSTREAMS = {"plan-motion": _plan_motion}\n')
    assert check(capsys, *task(blocks))[0] == exitcodes.SUCCESS
    (blocks / "streams.py").write_text((blocks / "streams.py").read_text() + "\nSTREAMS = dict(STREAMS)\n")
    code, out, _ = check(capsys, "--json", *task(blocks))
    report = json.loads(out)
    assert code == exitcodes.SUCCESS and report["ok"]
    assert report["notes"] == ["names not matched: its STREAMS is computed when it runs"]
    assert report["files"][2:] == [str(blocks / "stream.pddl"), str(blocks / "streams.py")]
    assert [s["name"] for s in report["streams"]["streams"]][:2] == ["sample-placement", "sample-grasp"]


def test_a_stream_file_without_code_beside_it_is_checked_with_a_warning(blocks, capsys):
    (blocks / "streams.py").unlink()
    code, out, err = check(capsys, *task(blocks))
    assert code == exitcodes.SUCCESS
    assert "no stream code beside" in err and "plans this domain without its streams" in err
    assert str(blocks / "stream.pddl") in out


def test_a_broken_scene_beside_the_robot_code_is_an_error(tmp_path, capsys):
    pytest.importorskip("pybullet_data", reason="the scene's URDF comes with the robot extra (pybullet_data)")
    folder = tmp_path / "kitchen"
    shutil.copytree(EXAMPLES / "kitchen", folder)
    edit(folder / "scene.json", '"box": [0.2, 0.2, 0.7]', '"box": [0.2, 0.2]')
    code, _, err = check(capsys, *task(folder))
    assert code == exitcodes.INPUT_ERROR
    assert f"{folder / 'scene.json'}:" in err and "'box'" in err


def test_a_stream_file_alone(blocks, capsys):
    code, out, _ = check(capsys, blocks / "stream.pddl")
    assert code == exitcodes.SUCCESS
    assert "stream file continuous-blocks" in out and "sample-placement" in out
    assert f"checked {blocks / 'stream.pddl'}\nok" in out
    edit(blocks / "stream.pddl", ":outputs (?p)", ":outputs (?p ?extra)")
    code, _, err = check(capsys, blocks / "stream.pddl")
    assert code == exitcodes.INPUT_ERROR and "output '?extra' is in no :certified fact" in err
    edit(blocks / "stream.pddl", ":inputs", ":inptus")
    code, _, err = check(capsys, blocks / "stream.pddl")
    assert code == exitcodes.INPUT_ERROR and "unexpected ':inptus'" in err


def test_a_scene_file_alone(tmp_path, capsys):
    pytest.importorskip("pybullet_data", reason="the scene's URDF comes with the robot extra (pybullet_data)")
    scene = tmp_path / "scene.json"
    shutil.copy(EXAMPLES / "kitchen" / "scene.json", scene)
    code, out, _ = check(capsys, scene)
    assert code == exitcodes.SUCCESS
    assert "scene kitchen" in out and "pedestal table counter" in out and "cup plate" in out
    edit(scene, '"version": 1', '"version": 2')
    code, _, err = check(capsys, scene)
    assert code == exitcodes.INPUT_ERROR and "scene format version 2 is not supported" in err


def test_a_stream_file_with_a_problem_is_a_usage_error(capsys):
    code, _, err = check(capsys, EXAMPLES / "point-robot" / "stream.pddl", EXAMPLES / "point-robot" / "problem.pddl")
    assert code == exitcodes.USAGE_ERROR and "check it alone" in err


def test_a_plain_pddl_folder_checks_only_its_files(capsys):
    folder = EXAMPLES / "kitchen-symbolic"
    code, out, _ = check(capsys, *task(folder))
    assert code == exitcodes.SUCCESS
    assert f"checked {folder / 'domain.pddl'}, {folder / 'problem.pddl'}\n" in out


def test_what_only_the_domain_can_tell_is_checked_beside_it_not_alone(blocks, capsys):
    edit(blocks / "stream.pddl", ":certified (and (pose ?b ?p) (inside ?b ?p ?r))",
         ":certified (and (pose ?b ?p) (at-pose ?b ?p))")
    code, _, err = check(capsys, *task(blocks))
    assert code == exitcodes.INPUT_ERROR and "'at-pose' is certified here, but actions change it" in err
    assert check(capsys, blocks / "stream.pddl")[0] == exitcodes.SUCCESS


def test_a_scene_of_several_robots_lists_them_all_and_wants_each_ones_start(tmp_path, capsys):
    pytest.importorskip("pybullet_data", reason="the scene's URDF comes with the robot extra (pybullet_data)")
    folder = EXAMPLES / "handover-direct"
    code, out, _ = check(capsys, *task(folder))
    assert code == exitcodes.SUCCESS and "left (panda.urdf) right (panda.urdf)" in out, out
    copy = tmp_path / "handover-direct"
    shutil.copytree(folder, copy)
    edit(copy / "problem.pddl", "goal q0-left q0-right", "goal q0 q0-left q0-right")
    code, _, err = check(capsys, *task(copy))
    assert code == exitcodes.INPUT_ERROR and "their start configurations are q0-left, q0-right, not q0" in err, err
