"""The generated rearrangement family (examples/rearrange), planned as its README says.

Plain `tamp plan DOMAIN PROBLEM` (a robot task of three objects or more gets seq-sat-ff unasked), then `tamp
validate` on the run file: a returned plan is one the geometric validator accepts (issue 26's
soundness target), for several scenes and seeds.
"""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

pytest.importorskip("pybullet", reason="robot examples need the robot extra: pip install 'tamp[robot]'")
pytest.importorskip("ompl", reason="robot examples need the robot extra: pip install 'tamp[robot]'")

from cli_support import invoke_tamp

from tampcli import exitcodes

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples" / "rearrange"))
import generate  # noqa: E402

TIME_LIMIT = "120"          # a safety net: these scenes solve in seconds


@pytest.mark.parametrize("n, seed", [(3, 0), (3, 1), (4, 2)])
def test_a_plain_plan_of_a_generated_scene_validates(tmp_path, n, seed):
    folder = generate.write(tmp_path / "scene", *generate.rearrange(n, 3, seed))
    run = tmp_path / "run.mcap"
    code, out = invoke_tamp("plan", folder / "domain.pddl", folder / "problem.pddl", "-o", run, "--seed", seed,
                            "--time-limit", TIME_LIMIT)
    assert code == exitcodes.SUCCESS, out
    assert "planner seq-sat-ff" in out
    code, out = invoke_tamp("validate", run)
    assert code == exitcodes.SUCCESS, out
    assert "geometry:" in out and ": ok" in out
