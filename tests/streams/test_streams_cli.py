"""The options and output of planning with streams, as `tamp plan` will show them."""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from collections import namedtuple
from pathlib import Path

import pytest

from streams_helpers import EXAMPLES
from tampcli import exitcodes
from tampcli.cli import main
from tampcli.commands.plan_command import wants_streams
from tampcli.planfile import parse_plan_text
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
    assert "focused (planner lazy-gbfs(hff), seed 1)" in out.output
    assert read_run(tmp_path / "run.mcap").plan.steps[0].values
    assert (tmp_path / "plan.txt").read_text().splitlines()[-1].startswith("; cost = ")


def test_piped_stdout_is_the_plan_file_with_its_values_and_validates(tmp_path, capsys):
    with pytest.raises(SystemExit) as info:
        main(["plan", *files("continuous-blocks"), "--seed", "1", "--plan-file", str(tmp_path / "plan.txt")])
    out = capsys.readouterr()
    assert info.value.code == 0 and out.out == (tmp_path / "plan.txt").read_text()
    assert "plan length" in out.err and "plan length" not in out.out
    plan = parse_plan_text(out.out).plan
    assert any(s.label.startswith("(pick b pb g1") for s in plan.steps)
    made = {name: entry for s in plan.steps for name, entry in (s.values or {}).items()}
    assert any(e["stream"] == "sample-placement" and e["inputs"] == ["a", "red"] for e in made.values())
    (tmp_path / "piped.txt").write_text(out.out)
    with pytest.raises(SystemExit) as info:
        main(["validate", *files("continuous-blocks"), str(tmp_path / "piped.txt")])
    assert info.value.code == 0 and "1 valid" in capsys.readouterr().out
    # a value the plan file changed is found out by the streams' tests
    name, entry = next((n, e) for n, e in made.items() if e["stream"] == "plan-motion")
    wrong = out.out.replace(f"; value {name} = " + json.dumps(entry), "; value " + name + " = "
                            + json.dumps({**entry, "value": [[0.0, 0.0], [20.0, 20.0]]}))
    assert wrong != out.out
    (tmp_path / "wrong.txt").write_text(wrong)
    with pytest.raises(SystemExit) as info:
        main(["validate", *files("continuous-blocks"), str(tmp_path / "wrong.txt")])
    assert info.value.code == exitcodes.PLAN_INVALID, capsys.readouterr().out


def test_a_robot_task_with_many_objects_gets_the_robot_planner_when_none_is_named():
    """A stream module with GEOMETRY (tampcli.geometry's streams) whose scene has three movable
    objects or more plans with seq-sat-ff, any other task with lazy greedy h_FF."""
    from types import SimpleNamespace

    from tampcli.streams import DEFAULT_PLANNER, ROBOT_PLANNER, default_planner

    def task(movable=None):
        geometry = SimpleNamespace(scene=SimpleNamespace(movable=movable)) if movable is not None else None
        return SimpleNamespace(code=SimpleNamespace(module=SimpleNamespace(GEOMETRY=geometry)))
    assert default_planner(task(("a", "b", "c"))) == ROBOT_PLANNER == "seq-sat-ff"
    assert default_planner(task(("a", "b"))) == DEFAULT_PLANNER == "lazy-gbfs"
    assert default_planner(task()) == DEFAULT_PLANNER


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


ONE_SCREEN = 24     # lines


def _distributions(requirements):
    """The installed distributions of `requirements` and of everything they need (no extras)."""
    from importlib import metadata

    seen, todo, out = set(), list(requirements), []
    while todo:
        name = re.match(r"[A-Za-z0-9._-]+", todo.pop()).group(0).lower().replace("_", "-")
        if name in seen:
            continue
        seen.add(name)
        try:
            dist = metadata.distribution(name)
        except metadata.PackageNotFoundError:
            continue            # a requirement of another platform
        out.append(dist)
        todo += [r for r in dist.requires or () if "extra ==" not in r]
    return out


def _top_level(dist) -> set[str]:
    """The names a distribution installs at the top of site-packages (packages, modules, its dist-info)."""
    return {Path(str(f)).parts[0] for f in dist.files or ()} - {"..", "__pycache__"}


@pytest.fixture(scope="module")
def tamp_without_robot_extra(tmp_path_factory):
    """`tamp` run where the robot extra is really absent: `python -S` leaves site-packages (where
    the extra is installed) off sys.path, and PYTHONPATH gives back this tamp and its base
    dependencies only, each linked into a folder of its own."""
    from importlib import metadata

    requirements = metadata.requires("tamp") or []
    base = [r for r in requirements if "extra ==" not in r]
    robot = [r for r in requirements if re.search(r"extra == .robot.", r)]
    folder = tmp_path_factory.mktemp("base-dependencies")
    for dist in _distributions(base):
        for name in _top_level(dist):
            if not (folder / name).exists():
                (folder / name).symlink_to(dist.locate_file(name))
    extra_modules = sorted({m.removesuffix(".py") for d in _distributions(robot) for m in _top_level(d)
                            if m.isidentifier() or m.endswith(".py")} | {re.match(r"\w+", r).group(0) for r in robot})
    import tampcli

    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(Path(tampcli.__file__).resolve().parents[1]), str(folder)]))

    def run(*args):
        done = subprocess.run([sys.executable, "-S", *args], env=env, capture_output=True, text=True, timeout=120)
        return done.returncode, done.stdout, done.stderr

    _, found, _ = run("-c", f"import importlib.util; print(*[m for m in {extra_modules!r} if importlib.util.find_spec(m)])")
    if found.strip():
        pytest.skip(f"{found.strip()} (the robot extra) comes with this Python itself, outside site-packages: "
                    "its absence cannot be made real here")

    def tamp(*args) -> tuple[int, str]:
        code, _, err = run("-m", "tampcli", *map(str, args))
        return code, err
    return tamp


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


def test_stream_code_that_needs_the_robot_extra_is_unsupported_without_it(tmp_path, tamp_without_robot_extra):
    code, err = tamp_without_robot_extra("plan", *_with_stream_code(tmp_path, "import pybullet\n"))
    assert code == exitcodes.UNSUPPORTED
    assert "needs pybullet" in err and "pip install 'tamp[robot]'" in err
    assert "Traceback" not in err and len(err.splitlines()) <= ONE_SCREEN


def test_stream_code_that_fails_is_an_input_error_and_a_located_error_keeps_its_code(tmp_path, capsys):
    code, err = _tamp_plan(capsys, *_with_stream_code(tmp_path, "raise RuntimeError('broken on purpose')\n"))
    assert code == exitcodes.INPUT_ERROR
    assert "importing the stream code failed: RuntimeError: broken on purpose" in err
    assert "Traceback" not in err
    code, err = _tamp_plan(capsys, *_with_stream_code(
        tmp_path, "from tampcli.lang.errors import UnsupportedError\nraise UnsupportedError('no such robot')\n"))
    assert code == exitcodes.UNSUPPORTED and "no such robot" in err


def test_a_robot_example_without_the_robot_extra_says_how_to_get_it(tamp_without_robot_extra):
    code, err = tamp_without_robot_extra("plan", *files("kitchen"))
    assert code == exitcodes.UNSUPPORTED
    assert "pybullet" in err and "pip install 'tamp[robot]'" in err
    assert "Traceback" not in err and len(err.splitlines()) <= ONE_SCREEN


def test_a_scene_whose_robot_may_be_in_pybullet_data_needs_the_robot_extra(monkeypatch):
    # what replay and validate meet first when pybullet is not installed: the scene's robot URDF
    from tampcli.geometry import robots, scene_file
    from tampcli.lang.errors import UnsupportedError

    text = (EXAMPLES / "kitchen" / "scene.json").read_text()
    for module in (robots, scene_file):                                      # as without pybullet
        monkeypatch.setattr(module, "pybullet_data_path", lambda: None)
    with pytest.raises(UnsupportedError, match=r"franka_panda/panda.urdf.*pip install 'tamp\[robot\]'"):
        scene_file.parse_scene(text, "scene.json", EXAMPLES / "kitchen")


def test_json_has_the_plan_with_its_values_and_a_sample_limit_says_so(capsys):
    with pytest.raises(SystemExit) as info:
        main(["plan", *files("continuous-blocks"), "--seed", "1", "--json"])
    doc = json.loads(capsys.readouterr().out)
    assert info.value.code == doc["exit_code"] == 0 and doc["status"] == "solved"
    assert doc["planner"] == "lazy-gbfs(hff)" and doc["statistics"]["algorithm"] == "focused"
    assert doc["statistics"]["samples"] > 0 and {"total", "search", "streams"} <= set(doc["timings"])
    steps = parse_plan_text(doc["plan_text"]).plan.steps
    assert [(s["action"], tuple(s["args"])) for s in doc["plan"]] == [(s.action, s.args) for s in steps]
    assert any(e.get("stream") == "plan-motion" for s in doc["plan"] for e in s.get("values", {}).values())
    with pytest.raises(SystemExit) as info:
        main(["plan", *files("point-robot"), "--algorithm", "focused", "--max-samples", "2", "--json"])
    doc = json.loads(capsys.readouterr().out)
    assert info.value.code == doc["exit_code"] == exitcodes.UNSOLVED_INCOMPLETE
    assert doc["status"] == "sample limit" and doc["plan"] is None
