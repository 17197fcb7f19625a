"""`tamp plan --sampler` on a robot problem: the learned samplers come first, the streams' own
after them, so a model that has never seen the problem (or points the wrong way) still plans."""
from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("pybullet", reason="robot problems need the robot extra: pip install 'tamp[robot]'")
pytest.importorskip("ompl", reason="robot problems need the robot extra: pip install 'tamp[robot]'")

from cli_support import invoke_tamp

from tampcli import exitcodes
from tampcli.learn import sampler_model
from tampcli.learn.model_file import model_text
from tampcli.learn.samples import SAMPLES_TOPIC, Sample, read_samples
from tampcli.learn.training import train_sampler

ROOT = Path(__file__).resolve().parents[2]
BLOCKED = ROOT / "examples" / "blocked"
CLEAN_AND_COOK = ROOT / "examples" / "clean-and-cook"


def plan(folder: Path, run: Path, *options) -> None:
    code, out = invoke_tamp("plan", folder / "domain.pddl", folder / "problem.pddl", "-q", "-o", run,
                            "--time-limit", "120", *options)
    assert code == exitcodes.SUCCESS, out


def misleading_model(path: Path) -> Path:
    """Successes only where no plan of blocked has its values (the far corner of every surface, a
    grasp from below), one learned draw per stream instance."""
    samples = []
    for i in range(40):
        good = i % 2 == 0
        samples.append(Sample("sample-pose", "nothing here", i, "hand-made", good,
                              (0.99, 0.99, 1.0, 0.0, 0.5) if good else (i / 40, -i / 40, 0.0, 1.0, 0.1)))
        samples.append(Sample("sample-grasp", "nothing here", i, "hand-made", good,
                              (0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.5) if good else (1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.1)))
    model = sampler_model.fit(samples, 0)
    for entry in model["samplers"].values():
        entry["learned_draws"] = 1          # then the streams' own samplers
    path.write_text(model_text(model))
    return path


def test_a_model_that_never_saw_the_problem_still_plans_and_the_run_says_which_sampler_made_what(tmp_path):
    run = tmp_path / "run.mcap"
    # seed 1: a seed whose learned draws do not all serve, so the streams' own samplers are asked too
    plan(BLOCKED, run, "--seed", "1", "--sampler", misleading_model(tmp_path / "model.json"))
    code, out = invoke_tamp("validate", run)
    assert code == exitcodes.SUCCESS, out
    samples, summary = read_samples([run])
    assert {s.sampler for s in samples} == {"learned", "hand-made"}
    assert {s.stream for s in samples} == {"sample-pose", "sample-grasp"}
    assert any(s.in_plan for s in samples)


def test_runs_written_with_the_hand_made_samplers_train_a_model_the_planner_takes(tmp_path):
    runs = []
    for seed in (0, 1):
        runs.append(tmp_path / f"run{seed}.mcap")
        plan(CLEAN_AND_COOK, runs[-1], "--seed", str(seed))
    samples, _ = read_samples(runs)
    assert samples and {s.sampler for s in samples} == {"hand-made"}
    model = tmp_path / "model.json"
    code, out = invoke_tamp("learn", *runs, "-o", model)
    assert code == exitcodes.SUCCESS, out
    assert set(sampler_model.load(str(model))) == {"sample-pose", "sample-grasp"}
    assert model_text(train_sampler(runs, 0)) == model.read_text()
    plan(CLEAN_AND_COOK, tmp_path / "learned.mcap", "--seed", "5", "--sampler", model)
