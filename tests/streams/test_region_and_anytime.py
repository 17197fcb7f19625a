"""Plan quality with streams: the region test (a goal that holds where a block stands needs no
step) and anytime planning (after the first plan, cheaper ones within the limits)."""
from __future__ import annotations

import pytest

from streams_helpers import EXAMPLES, example_files
from tampcli import exitcodes, streams
from tampcli.streams.anytime import anytime, bound
from tampcli.streams.engine import Run, StreamOptions
from tampcli.streams.focused import focused
from tampcli.streams.result import OUT_OF_TIME, SAMPLE_LIMIT
from tampcli.streams.validation import validate_plan

DOMAIN, PROBLEM = example_files("continuous-blocks")
WASTEFUL_SEED = 3       # focused's first plan on continuous-blocks moves b twice: 13 steps where 9 do


def problem_with_goal(tmp_path, goal: str):
    path = tmp_path / "problem.pddl"
    path.write_text(PROBLEM.read_text().replace("(:goal (and (in a red) (at-conf q0)))", f"(:goal (and {goal}))"))
    return path


def lazy_region_test(tmp_path):
    """continuous-blocks' code with its region test an ordinary (lazy, optimistic) test."""
    code = tmp_path / "lazy_region.py"
    code.write_text(f"exec(open({str(EXAMPLES / 'continuous-blocks' / 'streams.py')!r}).read())\n"
                    "test_region.eager = False\ntest_region.optimistic = True\n")
    return str(code)


# ------------------------------------------------------------------ the region test

@pytest.mark.parametrize("seed", [0, 1])
def test_a_block_already_in_its_goal_region_is_not_moved(tmp_path, seed):
    # c stands at x = -9, inside grey: (in c grey) holds from the start, only a has to move
    problem = problem_with_goal(tmp_path, "(in a red) (in c grey) (at-conf q0)")
    task = streams.load_task(DOMAIN, problem)
    solution = streams.solve_task(task, algorithm="focused", seed=seed)
    assert solution.solved
    assert not any("c" in step.args for step in solution.plan.steps)
    assert validate_plan(task, solution.plan).valid


def test_a_goal_that_holds_at_the_start_needs_no_step(tmp_path):
    problem = problem_with_goal(tmp_path, "(in c grey) (in b grey)")
    task = streams.load_task(DOMAIN, problem)
    solution = streams.solve_task(task, algorithm="focused", seed=0)
    assert solution.solved and len(solution.plan) == 0
    assert validate_plan(task, solution.plan).valid


def test_the_region_test_is_never_assumed_for_a_pose_not_sampled_yet(tmp_path):
    # assumed for a placeholder, "a pose sampled in grey lies in red" makes skeletons that fail
    # on the test once the pose is drawn
    _, region = solve_example_with("focused", 0)
    _, assumed = solve_example_with("focused", 0, streams_code=lazy_region_test(tmp_path))
    assert region.solved and assumed.solved
    placeholder_tests = [line for s in region.skeletons for line in s.lines if "test-region(a, #" in line]
    assert placeholder_tests == []
    assert any("test-region(a, #" in line for s in assumed.skeletons for line in s.lines)
    assert region.statistics["skeletons"] < assumed.statistics["skeletons"]


def solve_example_with(algorithm, seed, streams_code=None, **options):
    task = streams.load_task(DOMAIN, PROBLEM, streams=streams_code)
    return task, streams.solve_task(task, algorithm=algorithm, seed=seed, **options)


# ------------------------------------------------------------------ anytime

@pytest.mark.parametrize("algorithm", ["focused", "binding", "adaptive"])
def test_anytime_returns_a_plan_no_costlier_than_the_first(algorithm):
    task, solution = solve_example_with(algorithm, 0, anytime=True, max_samples=150)
    assert solution.solved
    costs = [i["cost"] for i in solution.statistics["anytime"]]
    assert costs == sorted(costs, reverse=True) and len(set(costs)) == len(costs)    # each one cheaper
    assert solution.plan.cost == pytest.approx(costs[-1]) and solution.plan.cost <= costs[0]
    assert solution.statistics["anytime_end"] == SAMPLE_LIMIT
    assert validate_plan(task, solution.plan).valid


def test_anytime_improves_a_wasteful_first_plan():
    task, first = solve_example_with("focused", WASTEFUL_SEED)
    _, better = solve_example_with("focused", WASTEFUL_SEED, anytime=True, max_samples=200)
    assert len(first.plan) == 13
    assert better.statistics["anytime"][0]["cost"] == pytest.approx(first.plan.cost)
    assert better.plan.cost < first.plan.cost and len(better.plan) == 9
    assert validate_plan(task, better.plan).valid


def test_anytime_stops_at_the_time_limit():
    # the placements never run out, so only the limit ends the rounds; the best plan is kept
    task, solution = solve_example_with("focused", 0, anytime=True, time_limit=3)
    assert solution.solved and solution.exit_code == exitcodes.SUCCESS
    assert solution.statistics["anytime_end"] == OUT_OF_TIME
    assert validate_plan(task, solution.plan).valid


def _alarm_in_search(monkeypatch, number: int) -> list:
    """The run's alarm rings inside its `number`-th symbolic search (as SIGALRM would, between
    bytecodes); the searches begun are counted in the list returned."""
    from tampcli.search.context import SearchContext
    from tampcli.search.limits import OutOfTime

    heuristics, begun = SearchContext.heuristics, []

    def ringing(self, *args, **kwargs):
        begun.append(1)
        if len(begun) == number:
            raise OutOfTime()
        return heuristics(self, *args, **kwargs)

    monkeypatch.setattr(SearchContext, "heuristics", ringing)
    return begun


@pytest.mark.parametrize("anytime", [False, True])
def test_an_alarm_inside_a_search_ends_the_run_out_of_time(monkeypatch, anytime):
    # solve() answers a deadline that reaches it with a status; the stream run took that for a
    # failed search and went on: on CI an anytime run ended "no cheaper plan" before its 3 s
    begun = _alarm_in_search(monkeypatch, 3 if anytime else 1)
    task, solution = solve_example_with("focused", 0, anytime=anytime, time_limit=60)
    assert len(begun) == (3 if anytime else 1)           # no search after the alarm
    if anytime:
        assert solution.solved and solution.statistics["anytime_end"] == OUT_OF_TIME
        assert validate_plan(task, solution.plan).valid
    else:
        assert not solution.solved and solution.status == OUT_OF_TIME


def test_each_plan_is_handed_over_when_found():
    heard = []
    _, solution = solve_example_with("focused", WASTEFUL_SEED, anytime=True, max_samples=200,
                                     on_plan=lambda plan, better: heard.append((plan.cost, better.cost)))
    assert [c for c, _ in heard] == [i["cost"] for i in solution.statistics["anytime"]]
    assert all(plan_cost == cost for plan_cost, cost in heard) and len(heard) >= 2


def test_the_search_is_bounded_by_the_best_cost():
    # the first plan needs no sampling any more: without the bound the search finds it again
    task = streams.load_task(DOMAIN, PROBLEM)
    run = Run(task, StreamOptions("focused", seed=0))
    first = focused(run)
    bound(run, first.plan)
    skeleton, _ = run.find_skeleton(run.limit, lambda inst: True)
    assert skeleton is not None
    assert list(skeleton.steps) != [(s.action, tuple(s.args)) for s in first.plan.steps]
    assert dict(run.options.planner.options)["bound"] == 103066       # the search's costs: x 1000
    assert run.cost_bound == first.plan.cost == pytest.approx(103.066)


def test_a_first_round_without_a_plan_is_the_answer():
    task = streams.load_task(DOMAIN, PROBLEM)
    run = Run(task, StreamOptions("focused", seed=0, max_samples=1))
    solution = anytime(run, focused)
    assert not solution.solved and solution.status == SAMPLE_LIMIT


# ------------------------------------------------------------------ tamp plan --anytime

def test_the_command_line_reports_each_better_plan_and_keeps_the_best_in_the_plan_file(tmp_path, capsys):
    from cli_support import tamp
    from tampcli.planfile import parse_plan_text

    plan_file = tmp_path / "plan.txt"
    code, out, err = tamp(capsys, "plan", DOMAIN, PROBLEM, "--seed", WASTEFUL_SEED, "--anytime", "--max-samples",
                          "200", "--plan-file", plan_file)
    assert code == exitcodes.SUCCESS, err
    found = [line for line in err.splitlines() if line.startswith("anytime: plan of cost")]
    assert len(found) >= 2 and "(13 steps)" in found[0]
    assert "plans, cost 130.792 -> " in err and "ended: sample limit" in err
    assert len(parse_plan_text(plan_file.read_text()).plan) == 9


def test_a_better_plan_goes_into_the_plan_file_as_soon_as_it_is_found(tmp_path, capsys):
    from tampcli.commands.plan_output import PlanOutput
    from tampcli.planfile import parse_plan_text

    _, first = solve_example_with("focused", WASTEFUL_SEED)
    output = PlanOutput(plan_file=str(tmp_path / "plan.txt"))
    output.improved(first.plan, "anytime: the first plan")
    assert "anytime: the first plan" in capsys.readouterr().err
    assert len(parse_plan_text((tmp_path / "plan.txt").read_text()).plan) == 13


def test_the_json_document_lists_the_plans(capsys):
    import json

    from cli_support import tamp

    code, out, _ = tamp(capsys, "plan", DOMAIN, PROBLEM, "--seed", WASTEFUL_SEED, "--anytime", "--max-samples",
                        "200", "--json")
    document = json.loads(out)
    assert code == exitcodes.SUCCESS and document["statistics"]["anytime_end"] == SAMPLE_LIMIT
    assert document["statistics"]["anytime"][-1]["cost"] == pytest.approx(document["cost"])


@pytest.mark.parametrize("args, says", [
    ((), "--anytime needs --time-limit"),
    (("--time-limit", "5", "--planner", "saycan"), "not with -p saycan"),
])
def test_anytime_without_a_limit_is_a_usage_error(capsys, args, says):
    from cli_support import tamp

    code, _, err = tamp(capsys, "plan", DOMAIN, PROBLEM, "--anytime", *args)
    assert code == exitcodes.USAGE_ERROR and says in err


def test_anytime_is_for_stream_planning_only(capsys):
    from cli_support import tamp

    gripper = EXAMPLES.parent / "tests" / "data" / "gripper"
    code, _, err = tamp(capsys, "plan", gripper / "domain.pddl", gripper / "p01.pddl", "--anytime", "--time-limit", "5")
    assert code == exitcodes.USAGE_ERROR and "-p lama" in err
