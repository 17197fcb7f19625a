"""What makes the stream algorithms scale with the objects: the optimistic closure kept between
iterations, derived facts decided when asked for, the search budget.

Each is checked against what it replaces: the closure brought up to date after samples and with
instances disabled equals one built from nothing; a derived fact asked about alone has the
truth value the whole fixpoint gives it; a budgeted search gives up, an unbudgeted one does not.
"""
from __future__ import annotations

import random

from streams_helpers import example_files

from tampcli import streams
from tampcli.streams.closure import IncrementalClosure, optimistic_closure
from tampcli.streams.engine import Run, StreamOptions


def _run(name: str, seed: int = 0) -> Run:
    domain, problem = example_files(name)
    return Run(streams.load_task(domain, problem), StreamOptions(algorithm="focused", seed=seed))


def _shape(closure):
    """What an algorithm sees of a closure: its facts, who certifies each optimistic one, the cut."""
    return (set(closure.facts.facts), {f: c.label for f, c in closure.certifier.items()}, closure.cut)


def test_the_kept_closure_equals_one_built_afresh_after_samples_and_with_instances_disabled():
    run = _run("continuous-blocks")
    kept = IncrementalClosure()
    rng = random.Random(0)
    disabled: set[int] = set()
    compared = 0
    for _ in range(8):
        def usable(inst):
            return id(inst) not in disabled
        closure = optimistic_closure(run.ev, 3, usable, kept=kept)
        fresh = optimistic_closure(run.ev, 3, usable)
        assert _shape(closure) == _shape(fresh)
        for certifier in closure.certifier.values():
            assert certifier.real is None or (usable(certifier.real) and not certifier.real.exhausted)
            assert all(f in closure.facts for f in certifier.domain_facts)
        compared += len(closure.certifier)
        real = sorted({c.real for c in closure.certifier.values() if c.real is not None}, key=lambda i: i.label())
        for inst in rng.sample(real, min(3, len(real))):
            run.ev.call(inst)                 # new real facts: the kept closure has to grow
            disabled.add(id(inst))            # and leave these out
    assert compared > 0 and run.ev.samples > 0


def test_the_kept_closure_starts_again_at_a_new_limit():
    run = _run("continuous-blocks")
    kept = IncrementalClosure()
    low = optimistic_closure(run.ev, 1, lambda inst: True, kept=kept)
    high = optimistic_closure(run.ev, 3, lambda inst: True, kept=kept)
    assert _shape(high) == _shape(optimistic_closure(run.ev, 3, lambda inst: True))
    assert len(high.certifier) > len(low.certifier)


def test_a_derived_fact_asked_about_alone_has_the_truth_value_of_the_whole_fixpoint():
    run = _run("continuous-blocks")
    closure = optimistic_closure(run.ev, 3, lambda inst: True)
    basic = set(run.initial_basic)
    # states with block a moved to each pose the closure has for it (inside a region or not)
    states = [frozenset(basic)] + [
        frozenset(basic - {f for f in basic if f[:2] == ("at-pose", "a")} | {("at-pose", "a", p[2])})
        for p in closure.facts.of("pose") if p[1] == "a"]
    asked = held = 0
    for evaluator in (run.optimistic_evaluator(closure), run.real_evaluator()):
        objects = sorted(evaluator.world.objects)
        for basic_facts in states:
            everything = set(evaluator.state(basic_facts).derived.facts)     # the whole fixpoint at once
            state = evaluator.state(basic_facts)
            for predicate, rules in evaluator.axioms.items():
                pick = random.Random(predicate)
                candidates = {f for f in everything if f[0] == predicate}
                candidates |= {(predicate, *pick.choices(objects, k=len(rules[0][0]))) for _ in range(20)}
                for fact in sorted(candidates):
                    assert evaluator.derived_holds(fact, state) == (fact in everything), fact
                    asked += 1
            held += len(everything)
            assert not state.derived_known      # answered one by one, without the fixpoint
    assert held > 0 and asked > held


def test_a_budgeted_search_gives_up_and_an_unbudgeted_one_does_not():
    from tampcli.ground import ground
    from tampcli.lang.parser import parse_domain, parse_problem
    from tampcli.search.result import Status
    from tampcli.search.run import solve

    from streams_helpers import ROOT

    gripper = ROOT / "tests" / "data" / "gripper"
    task = ground(parse_domain(gripper / "domain.pddl"), parse_problem(gripper / "p01.pddl"))
    assert solve(task, "lazy-gbfs", ("hff",), max_expansions=1).status == Status.INCOMPLETE
    assert solve(task, "gbfs", ("hff",), max_expansions=1).status == Status.INCOMPLETE
    assert solve(task, "lazy-gbfs", ("hff",)).status == Status.SOLVED


def _ground_actions(domain, problem):
    from tampcli.ground import ground

    return sorted((a.name, a.args, a.cost) for a in ground(domain, problem).actions)


def test_costs_only_for_the_terms_actions_read_ground_the_same_task():
    from dataclasses import replace

    from tampcli.streams.symbolic import ProblemBuilder, _domain_arguments

    run = _run("continuous-blocks")
    closure = optimistic_closure(run.ev, 2, lambda inst: True)     # at 2, few configurations have a motion
    builder = ProblemBuilder(run.ev)
    problem = builder.build(closure)
    distance = next(f for f in run.task.streams.functions if f.name == "distance")
    every = {("distance", args) for args in _domain_arguments(distance, closure.facts)}
    kept = {(n.fluent.name, n.fluent.args) for n in problem.numeric_init if n.fluent.name == "distance"}
    assert kept < every                  # only the configuration pairs a motion joins
    full = replace(problem, numeric_init=problem.numeric_init + tuple(
        builder._cost(distance, args) for name, args in sorted(every - kept)))
    assert _ground_actions(run.task.domain, problem) == _ground_actions(run.task.domain, full)
    assert builder.build(closure) == problem          # built again from what it kept: the same


def test_a_problem_whose_search_failed_is_not_searched_again_with_no_more_budget(monkeypatch):
    from tampcli.streams import engine

    run = _run("continuous-blocks")
    searched = []
    real_plan = engine.symbolic_plan

    def no_plan(*args, **kwargs):
        searched.append(args[5])                 # the budget
        result = real_plan(*args, **kwargs)
        result.steps = None
        return result

    monkeypatch.setattr(engine, "symbolic_plan", no_plan)
    usable = lambda inst: True       # noqa: E731
    assert run.find_skeleton(3, usable, budgeted=True)[0] is None
    assert run.find_skeleton(3, usable, budgeted=True)[0] is None       # the same problem: not searched
    assert len(searched) == 1
    run.most_expansions = 1000                                           # a larger budget: searched
    assert run.find_skeleton(3, usable, budgeted=True)[0] is None
    assert searched[1] > searched[0]
    run.ev.call(next(i for i in run.ev.instances.values() if not i.exhausted))
    assert run.find_skeleton(3, usable)[0] is None                        # a sample since: searched
    assert len(searched) == 3


def test_costs_stay_narrowed_when_failed_fluent_calls_rename_the_motion_facts():
    from tampcli.streams.fluents import blocked_domain
    from tampcli.streams.symbolic import ProblemBuilder

    run = _run("continuous-blocks")
    closure = optimistic_closure(run.ev, 2, lambda inst: True)
    # as for a fluent motion stream's failed call (the robot domains'): the move's motion fact is guarded
    failures = [("plan-motion", ("q0", "q0"), frozenset())]
    domain, renamed = blocked_domain(run.task.domain, run.task.streams, failures)
    assert "motion" in renamed
    builder = ProblemBuilder(run.ev)
    assert builder.build(closure, domain).numeric_init == builder.build(closure).numeric_init


def test_a_failed_motion_call_takes_out_its_own_moves_and_grounds_no_axiom_per_object():
    from tampcli.ground import ground
    from tampcli.ground.normalize import normalize
    from tampcli.ground.reachability import explore
    from tampcli.streams.fluents import blocked_domain
    from tampcli.streams.symbolic import ProblemBuilder

    run = _run("continuous-blocks")
    closure = optimistic_closure(run.ev, 4, lambda inst: True)
    _, q1, _, q2 = next(f for f in closure.facts.of("motion") if f[1] == "q0" != f[3])
    domain, guarded = blocked_domain(run.task.domain, run.task.streams, [("plan-motion", (q1, q2), frozenset())])
    builder = ProblemBuilder(run.ev)
    problem = builder.build(closure, domain)
    moves = {(a.name, a.args) for a in ground(run.task.domain, builder.build(closure), keep_irrelevant=True).actions}
    blocked = {(a.name, a.args) for a in ground(domain, problem, keep_irrelevant=True).actions}
    assert blocked == {m for m in moves if not (m[0] == "move" and (m[1][0], m[1][2]) == (q1, q2))}
    assert len(blocked) < len(moves)
    # the guard is grounded for the failed call's own motion facts, not for every object as the
    # trajectory they leave free
    model = explore(normalize(domain, problem))
    assert 0 < len(model[guarded["motion"]]) == sum(1 for f in closure.facts.of("motion") if (f[1], f[3]) == (q1, q2))
    assert len(problem.objects) > 10 * len(model[guarded["motion"]])


def test_a_later_call_makes_values_as_deep_as_the_first_and_the_closure_uses_them_at_the_same_limit():
    from tampcli.streams.closure import real_instances

    run = _run("continuous-blocks")
    inst = next(i for i in real_instances(run.ev) if i.stream.name == "sample-placement")
    made = []
    while len(made) < 3 and not inst.exhausted:
        made.extend(outputs[0] for outputs in run.ev.call(inst))
    assert len(made) == 3 and inst.calls >= 3
    assert {v.level for v in made} == {inst.level}
    # an inverse-kinematics instance on the 3rd pose is no more complex than one on the 1st: at the
    # limit the 1st needs, the closure offers a configuration for each
    closure = optimistic_closure(run.ev, inst.level + 1, lambda i: True)
    posed = {c.inputs[1].name for c in closure.certifier.values()
             if c.stream is not None and c.stream.name == "inverse-kinematics"}
    assert {v.name for v in made} <= posed


def test_a_failed_search_is_made_again_harder_before_the_limit_goes_up(monkeypatch):
    from tampcli.streams import engine
    from tampcli.streams.symbolic import SymbolicResult

    run = _run("continuous-blocks")
    run.limit = 2
    budgets = []

    def failing_search(ev, closure, config, domain, goal, budget, builder):
        budgets.append((run.limit, budget))
        return SymbolicResult(None, "incomplete", 0.0, 0.0)

    monkeypatch.setattr(engine, "symbolic_plan", failing_search)
    for _ in range(3):
        skeleton, closure = run.find_skeleton(run.limit, lambda inst: True)
        assert skeleton is None and closure.cut
        run.widen()
    floor, harder = engine.SEARCH_BUDGET_FLOOR, engine.SEARCH_BUDGET_FLOOR * engine.HARDER_SEARCH
    assert budgets == [(2, floor), (2, harder), (3, floor)] and run.limit == 3
