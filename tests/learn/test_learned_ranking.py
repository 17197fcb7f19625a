"""A learned ranking of successors, and the choice between it, the regression and h_FF itself."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

pytest.importorskip("numpy", reason="fitting models needs numpy: pip install 'tamp[learn]'")

from cli_support import tamp

from tampcli import exitcodes
from tampcli.ground import ground
from tampcli.lang import load_task
from tampcli.learn import heuristic, ranking
from tampcli.learn.model_file import ModelFileError, header, model_text
from tampcli.learn.training import train_heuristic
from tampcli.search import solve
from tampcli.search.heuristics.hff import HFF

DATA = Path(__file__).resolve().parents[1] / "data"
GRIPPER = DATA / "gripper"


def grounded(domain: str, problem: str):
    d, p, _ = load_task(str(DATA / domain / "domain.pddl"), str(DATA / domain / problem))
    return ground(d, p)


def test_pairs_put_the_plans_next_state_below_its_siblings_and_its_predecessor():
    task = grounded("gripper", "p01.pddl")
    plan = solve(task, "astar", ("lmcut",), time_limit=30).plan
    names, pairs = ranking.rank_pairs(task, plan, seed=0)
    _, features = heuristic.feature_function(task)
    hff = HFF(task)
    # the first pair is the initial state against the plan's next one
    after = task.successor(task.init, task.actions[plan[0]])
    expected = [w - b for w, b in zip(features(task.init, hff.evaluate(task.init)), features(after, hff.evaluate(after)))]
    assert pairs[0] == expected
    siblings = {task.successor(task.init, a) for a in task.actions if a.applicable(task.init)} - {after, task.init}
    assert len(pairs) > len(plan) and len(pairs) >= 1 + len(siblings)
    assert names[0] == "hff"


def test_the_fit_ranks_separable_pairs_right_and_in_h_ffs_units():
    # the "better" state always has one fewer goal left and the same h_FF: the score must weigh goals_left
    names = ["hff", "goals_left", "noise"]
    pairs = [(names, [[0.0, 1.0, (-1) ** i * 0.5] for i in range(20)] + [[1.0, 0.0, 0.0] for _ in range(20)])]
    fitted = ranking.fit_rank(pairs)
    assert fitted is not None
    fitted_names, weights, accuracy = fitted
    assert fitted_names == sorted(names) and accuracy == 1.0
    weight = dict(zip(fitted_names, weights))
    assert weight["hff"] == 0.0 and weight["goals_left"] > 0.5 and abs(weight["noise"]) < 0.1


def test_a_ranking_against_h_ff_is_refused():
    names = ["hff", "goals_left"]
    assert ranking.fit_rank([(names, [[-1.0, 1.0]] * 10)]) is None
    assert ranking.fit_rank([(names, [])]) is None


def test_rank_training_is_deterministic_and_its_model_plans(tmp_path):
    problems = [GRIPPER / "p01.pddl"]
    first = train_heuristic(str(GRIPPER), problems, seed=0, time_limit=30, method="rank")
    again = train_heuristic(str(GRIPPER), problems, seed=0, time_limit=30, method="rank")
    assert model_text(first) == model_text(again)
    assert first["method"] == "rank" and first["resolution"] == ranking.RESOLUTION
    assert 0.5 < first["pairs_ranked_right"] <= 1.0
    path = tmp_path / "h.json"
    path.write_text(model_text(first))
    task = grounded("gripper", "p02.pddl")
    with_model = solve(task, "gbfs", (f"learned(model={path})",), time_limit=60, preferred=True)
    alone = solve(task, "gbfs", ("hff",), time_limit=60, preferred=True)
    assert with_model.plan is not None
    assert with_model.statistics.expanded < alone.statistics.expanded     # gripper's balls left: h_FF's blind spot


def test_selection_keeps_the_method_that_expanded_fewest_on_the_held_out_problem():
    model = train_heuristic(str(GRIPPER), [GRIPPER / "p01.pddl", GRIPPER / "p02.pddl"], seed=0, time_limit=30,
                            method="select")
    chosen = model["selection"]
    assert chosen["validated_on"] == "p02.pddl"          # the longer plan
    expanded = {m: n for m, n in chosen["expanded"].items() if n is not None}
    assert set(expanded) == {"hff", "regression", "rank"}
    assert model["method"] == chosen["method"] == min(expanded, key=lambda m: (expanded[m], m != "hff"))
    assert expanded[model["method"]] < expanded["hff"]


def test_the_hff_method_is_h_ff_itself(tmp_path):
    model = train_heuristic(str(GRIPPER), [GRIPPER / "p01.pddl"], seed=0, time_limit=30, method="hff")
    path = tmp_path / "h.json"
    path.write_text(model_text(model))
    task = grounded("gripper", "p02.pddl")
    learned, hff = heuristic.LearnedHeuristic(task, model=str(path)), HFF(task)
    state = task.init
    for action in solve(task, "gbfs", ("hff",), time_limit=30).plan:
        assert learned.evaluate(state) == hff.evaluate(state)
        state = task.successor(state, task.actions[action])


def test_resolution_scales_the_value(tmp_path):
    task = grounded("gripper", "p01.pddl")
    model = heuristic.model_of("rank", ["goals_left"], [0.25], 0.0, 0, {}, "gripper", resolution=4.0)
    path = tmp_path / "h.json"
    path.write_text(model_text(model))
    learned = heuristic.LearnedHeuristic(task, model=str(path))
    assert learned.evaluate(task.init) == round(4 * (HFF(task).evaluate(task.init) + 0.25 * len(task.goal)))


@pytest.mark.parametrize("field, value, message", [
    ("method", "pickle", "method: 'pickle'; expected one of hff, regression, rank"),
    ("resolution", 0, "resolution: expected a positive number"),
    ("resolution", 10 ** 6, "resolution: 1000000; at most 1000"),
])
def test_a_bad_method_or_resolution_is_a_located_input_error(tmp_path, field, value, message):
    model = header("heuristic", 0, {})
    model.update(features=["hff"], weights=[0.0], intercept=0.0, **{field: value})
    path = tmp_path / "h.json"
    path.write_text(json.dumps(model))
    with pytest.raises(ModelFileError) as error:
        heuristic.load(path)
    assert error.value.exit_code == exitcodes.INPUT_ERROR and message in str(error.value)


def test_learn_command_says_what_it_chose(capsys, tmp_path):
    out_file = tmp_path / "h.json"
    code, out, err = tamp(capsys, "learn", "--heuristic", str(GRIPPER), str(GRIPPER / "p01.pddl"),
                          str(GRIPPER / "p02.pddl"), "-o", str(out_file), "--method", "select")
    assert code == 0
    said = out + err
    model = json.loads(out_file.read_text())
    assert "chosen by expansions on p02.pddl" in said and model["method"] in said
    code, _, err = tamp(capsys, "learn", "--heuristic", str(GRIPPER), "-o", str(tmp_path / "x.json"), "--method", "svm")
    assert code == exitcodes.USAGE_ERROR
