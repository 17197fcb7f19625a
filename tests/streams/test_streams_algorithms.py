"""Every algorithm on both examples (and on a fluent-stream task): solved, reproducible, valid."""
from __future__ import annotations

import statistics
from dataclasses import replace

import pytest

from streams_helpers import ALGORITHMS, DATA, EXAMPLES, solve_example
from tampcli import exitcodes, streams
from tampcli.lang.errors import UsageError
from tampcli.lang.model import Atom, FunctionTerm, NumericInit, TypedName
from tampcli.streams.validation import validate_plan
from tampcli.validate import validate_plan as validate_symbolic

EXAMPLE_NAMES = ("continuous-blocks", "point-robot")


def symbolic_check(task, plan, validation):
    """The project's own validator on the plan, with the certified facts it relies on as initial facts."""
    facts = [Atom(c.fact[0], c.fact[1:]) for c in validation.checks if c.ok]
    names = {a for s in plan.steps for a in s.args} | {a for f in facts for a in f.args}
    names |= {a for atom in task.problem.init for a in atom.args}
    numeric = list(task.problem.numeric_init)
    module = task.code.module
    for step in plan.steps:
        action = task.domain.action(step.action)
        for f in task.streams.functions:
            # the stream function each move costs, from the values the plan records
            if step.action == "move" and f.name in str(action.effect):
                args = step.args[0], step.args[-1]
                values = [step.values[a]["value"] for a in args]
                value = getattr(module, f.name.replace("-", "_"))(*map(tuple, values))
                numeric.append(NumericInit(FunctionTerm(f.name, args), value))
    problem = replace(task.problem, objects=tuple(TypedName(n) for n in sorted(names)),
                      init=task.problem.init + tuple(facts), numeric_init=tuple(numeric))
    return validate_symbolic(task.domain, problem, plan)


@pytest.mark.parametrize("example", EXAMPLE_NAMES)
@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_every_algorithm_solves_every_example_and_the_plan_validates(example, algorithm):
    task, solution = solve_example(example, algorithm=algorithm, seed=0)
    assert solution.status == "solved" and solution.exit_code == exitcodes.SUCCESS
    plan = solution.plan
    assert plan.statistics["samples"] > 0 and plan.statistics["skeletons"] >= 1
    made = {name: v for s in plan.steps for name, v in (s.values or {}).items() if "stream" in v}
    assert made, "the plan binds values that streams made"
    assert all(not a.startswith("#") for s in plan.steps for a in s.args)
    validation = validate_plan(task, plan)
    assert validation.valid, validation.render()
    assert any(c.how == "re-tested" for c in validation.checks)
    report = symbolic_check(task, plan, validation)
    assert report.valid, report.failures


def test_the_blocking_block_is_moved_first():
    _, solution = solve_example("continuous-blocks", algorithm="focused", seed=0)
    picked = [s.args[0] for s in solution.plan.steps if s.action == "pick"]
    assert picked[0] == "b" and picked[-1] == "a"
    place_a = [s for s in solution.plan.steps if s.action == "place" and s.args[0] == "a"][-1]
    x = place_a.values[place_a.args[1]]["value"][0]
    assert 6 <= x <= 9                      # inside red, [5, 10], with the block's width


def test_focused_and_adaptive_sample_far_less_than_incremental_on_the_blocking_example():
    # medians over seeds: adaptive balances sampling against planning by the clock, so one
    # seed's count varies with the machine's load
    samples = {a: statistics.median(solve_example("continuous-blocks", algorithm=a, seed=seed)[1].statistics["samples"]
                                    for seed in range(5))
               for a in ("incremental", "focused", "adaptive")}
    assert samples["incremental"] >= 5 * samples["focused"]
    assert samples["incremental"] >= 5 * samples["adaptive"]


# incremental, focused and binding depend on no clock; adaptive also weighs the time spent sampling
# against the time spent planning, so a busy machine may change its course for one seed
CLOCK_FREE = ("incremental", "focused", "binding")
TIMES = ("time", "search_time", "ground_time", "sample_time")


def sampled(solution) -> list:
    """The values the plan binds that streams made, in plan order."""
    return [v["value"] for s in solution.plan.steps for v in (s.values or {}).values() if "stream" in v]


def run_record(solution) -> tuple:
    """Everything a run decides: its plan with the values it binds, its counters, each stream's calls."""
    return ([(s.label, s.values) for s in solution.plan.steps],
            {k: v for k, v in solution.statistics.items() if k not in TIMES},
            {name: {k: v for k, v in s.items() if k != "time"} for name, s in solution.streams.items()})


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_two_seeds_sample_different_values(algorithm):
    # point-robot's configurations are drawn uniformly in the room (rounded to a millimetre)
    first = sampled(solve_example("point-robot", algorithm=algorithm, seed=4)[1])
    second = sampled(solve_example("point-robot", algorithm=algorithm, seed=5)[1])
    assert first and second and not set(map(tuple, first)) & set(map(tuple, second))


@pytest.mark.parametrize("algorithm", CLOCK_FREE)
def test_one_seed_twice_is_the_same_run(algorithm):
    first = solve_example("point-robot", algorithm=algorithm, seed=4)[1]
    second = solve_example("point-robot", algorithm=algorithm, seed=4)[1]
    assert first.solved and run_record(first) == run_record(second)


def test_stream_code_drawing_from_the_random_module_follows_the_seed(tmp_path):
    code = tmp_path / "streams.py"
    code.write_text(f"exec(open({str(EXAMPLES / 'point-robot' / 'streams.py')!r}).read())\n"
                    "import random\n"
                    "def sample_conf(region):\n"
                    "    while True:\n"
                    "        q = (round(random.uniform(region[0], region[2]), 3),\n"
                    "             round(random.uniform(region[1], region[3]), 3))\n"
                    "        yield None if any(_inside(q, box) for box in OBSTACLES) else q\n")

    def run(seed):
        return solve_example("point-robot", streams_code=str(code), algorithm="focused", seed=seed)[1]

    assert run_record(run(4)) == run_record(run(4))
    assert not set(map(tuple, sampled(run(4)))) & set(map(tuple, sampled(run(5))))


def test_a_task_can_be_solved_twice():
    domain, problem = EXAMPLES / "point-robot" / "domain.pddl", EXAMPLES / "point-robot" / "problem.pddl"
    task = streams.load_task(domain, problem)
    first = streams.solve_task(task, algorithm="focused", seed=1)
    second = streams.solve_task(task, algorithm="focused", seed=1)
    assert [s.label for s in first.plan.steps] == [s.label for s in second.plan.steps]
    assert first.statistics["samples"] == second.statistics["samples"]


def test_the_sample_limit_stops_a_run_and_says_so():
    _, solution = solve_example("point-robot", algorithm="focused", seed=0, max_samples=3)
    assert solution.plan is None and solution.status == "sample limit"
    assert solution.exit_code == exitcodes.UNSOLVED_INCOMPLETE
    assert solution.statistics["samples"] == 3
    text = solution.report()
    assert "the sample limit (3) ended the run" in text and "skeleton 1:" in text


def test_an_impossible_region_is_explained(tmp_path):
    narrow = tmp_path / "narrow.py"
    narrow.write_text(f"exec(open({str(EXAMPLES / 'continuous-blocks' / 'streams.py')!r}).read())\n"
                      "VALUES = dict(VALUES, red=(5.0, 6.5))\n")
    _, solution = solve_example("continuous-blocks", streams_code=str(narrow), algorithm="focused")
    assert solution.status == "unsolvable" and solution.exit_code == exitcodes.UNSOLVABLE
    text = "\n".join(solution.explanation)
    assert "stream 'sample-placement' never produced a value in 1 call (sample-placement(a, red))" in text
    assert "the goal fact (in a red) is unreachable even relaxed" in text
    assert "certified facts the domain needs that no real values ever got: (kin ...)" in text


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_fluent_streams_are_called_in_the_state_the_plan_reaches(algorithm):
    import tampcli.streams.stream_code as bindings

    module = bindings.load_module(str(DATA / "lift" / "streams.py"))
    module.CALLS.clear()
    task, solution = solve_example("lift", streams_code=module, algorithm=algorithm, seed=0)
    assert [s.label for s in solution.plan.steps][:2] == ["(lift b2 t1)", "(lift b1 t2)"]
    # the failed call in the initial state taught the planner to lift b2 first
    assert ("plan-lift", "b1", ("b1", "b2")) in module.CALLS
    assert ("plan-lift", "b1", ("b1",)) in module.CALLS
    assert ("test-reachable", "b1", ()) in module.CALLS
    validation = validate_plan(task, solution.plan)
    assert validation.valid, validation.render()


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_a_motion_the_plan_needs_in_two_states_is_made_in_each(algorithm):
    # two-trips: the trip la -> lb is made twice, with a box left at la the first time and one
    # placed at lb the second; the planner assumes one motion placeholder for both
    import tampcli.streams.stream_code as bindings

    module = bindings.load_module(str(DATA / "two-trips" / "streams.py"))
    module.CALLS.clear()
    task, solution = solve_example("two-trips", streams_code=module, algorithm=algorithm, seed=0,
                                   time_limit=30, max_samples=30)
    assert solution.solved, solution.report()
    trips = [s for s in solution.plan.steps if s.action == "move" and s.args[0] == "la"]
    assert len(trips) == 2 and trips[0].args[1] != trips[1].args[1]
    seen = [tuple(map(tuple, t.values[t.args[1]]["value"][3])) for t in trips]
    assert seen == [(("x", "la"),), (("y", "lb"),)] or seen == [(("y", "la"),), (("x", "lb"),)]
    # each made by a call in its own state (adaptive, which weighs the clock, may make more)
    assert {("la", "lb", s) for s in seen} <= set(module.CALLS)
    validation = validate_plan(task, solution.plan)
    assert validation.valid, validation.render()


def test_a_problem_function_builds_the_problem(tmp_path):
    code = tmp_path / "streams.py"
    code.write_text(f"exec(open({str(EXAMPLES / 'point-robot' / 'streams.py')!r}).read())\n"
                    "from tampcli.streams import StreamProblem\n"
                    "def problem():\n"
                    "    return StreamProblem(init=[('conf', (1.0, 1.0)), ('at-conf', (1.0, 1.0)),\n"
                    "                               ('region', 'room'), ('region', 'goal')], goal='(in goal)',\n"
                    "                         values={'room': (0.0, 0.0, 10.0, 10.0),\n"
                    "                                 'goal': (8.0, 0.0, 10.0, 2.0)})\n")
    solution = streams.solve(EXAMPLES / "point-robot" / "domain.pddl", None, streams=str(code),
                             algorithm="adaptive", seed=0, time_limit=20)
    assert solution.solved
    first = solution.plan.steps[0]
    assert first.args[0] == "v1" and first.values["v1"] == {"value": [1.0, 1.0]}


def test_unknown_names_are_usage_errors():
    task = streams.load_task(EXAMPLES / "point-robot" / "domain.pddl", EXAMPLES / "point-robot" / "problem.pddl")
    with pytest.raises(UsageError, match="unknown stream algorithm 'greedy'"):
        streams.solve_task(task, algorithm="greedy")
    with pytest.raises(UsageError, match="unknown planner"):
        streams.solve_task(task, planner="nope")


def test_another_inner_planner_can_be_chosen():
    _, solution = solve_example("point-robot", algorithm="focused", seed=0, planner="astar", heuristics=("hmax",))
    assert solution.solved and solution.plan.planner == "focused[astar(hmax)]"


def test_external_predicates_and_rules_need_no_sampling(tmp_path):
    (tmp_path / "domain.pddl").write_text("""(define (domain carry)
      (:requirements :strips :negative-preconditions)
      (:predicates (block ?b) (movable ?b) (heavy ?b) (carried ?b))
      (:action carry :parameters (?b) :precondition (and (movable ?b) (not (heavy ?b))) :effect (carried ?b)))""")
    (tmp_path / "stream.pddl").write_text("""(define (stream carry)
      (:predicate (heavy ?b) (block ?b))
      (:rule :inputs (?b) :domain (block ?b) :certified (movable ?b)))""")
    (tmp_path / "streams.py").write_text("WEIGHTS = {'a': 3, 'b': 30}\n"
                                         "def heavy(block):\n    return WEIGHTS[block] > 10\n")
    (tmp_path / "problem.pddl").write_text("""(define (problem p) (:domain carry) (:objects a b)
      (:init (block a) (block b)) (:goal (carried a)))""")
    solution = streams.solve(tmp_path / "domain.pddl", tmp_path / "problem.pddl", algorithm="focused")
    assert [s.label for s in solution.plan.steps] == ["(carry a)"]
    (tmp_path / "problem.pddl").write_text("""(define (problem p) (:domain carry) (:objects a b)
      (:init (block a) (block b)) (:goal (carried b)))""")
    solution = streams.solve(tmp_path / "domain.pddl", tmp_path / "problem.pddl", algorithm="focused")
    assert solution.status == "unsolvable"


def test_an_eager_test_is_called_as_soon_as_its_inputs_are_real(tmp_path):
    # point-robot's test-free-path is eager; the same code with it lazy is the comparison
    code = tmp_path / "streams.py"
    code.write_text(f"exec(open({str(EXAMPLES / 'point-robot' / 'streams.py')!r}).read())\n"
                    "test_free_path.eager = False\n")
    task, eager = solve_example("point-robot", algorithm="focused", seed=0)
    _, lazy = solve_example("point-robot", streams_code=str(code), algorithm="focused", seed=0)
    assert eager.solved and validate_plan(task, eager.plan).valid
    # every pair of real configurations is tested when it appears, so fewer skeletons are needed
    assert eager.statistics["skeletons"] < lazy.statistics["skeletons"]


def test_inputs_a_stream_never_served_are_named_when_the_run_ends(tmp_path):
    blocked = tmp_path / "blocked.py"
    blocked.write_text(f"exec(open({str(EXAMPLES / 'continuous-blocks' / 'streams.py')!r}).read())\n"
                       "_reach = inverse_kinematics\n"
                       "def inverse_kinematics(block, pose, grasp):\n"
                       "    return None if pose == VALUES['pa'] else _reach(block, pose, grasp)\n")
    _, solution = solve_example("continuous-blocks", streams_code=str(blocked), algorithm="focused",
                                max_samples=40)
    assert solution.plan is None
    text = "\n".join(solution.explanation)
    assert "stream 'inverse-kinematics' produced values for " in text
    assert "never for inverse-kinematics(a, pa, g" in text


def test_a_time_limit_the_caller_applied_is_explained():
    from tampcli.streams.engine import Run, StreamOptions
    from tampcli.streams.explain import explain
    from tampcli.streams.result import OUT_OF_TIME

    domain, problem = EXAMPLES / "point-robot" / "domain.pddl", EXAMPLES / "point-robot" / "problem.pddl"
    run = Run(streams.load_task(domain, problem), StreamOptions(algorithm="focused", time_limit=None))
    assert explain(run, OUT_OF_TIME, False)[0].startswith("the time limit ended the run after 0 samples")
