"""Reasonable orderings of the landmark graph, and the landmark count that uses them."""
from __future__ import annotations

import itertools

import planning_tasks as pt
from tampcli.search.heuristics.landmarks import LandmarkGraph, _exclusive_groups
from tampcli.search.heuristics.lmcount import LandmarkCount
from tampcli.search.heuristics.relaxed import RelaxedTask


def delivery(package_at: str, truck_at: str, package_to: str, truck_to: str):
    """One truck among three places, one package; the truck must end somewhere too."""
    b = pt.Builder("delivery")
    for x in "abc":
        for y in "abc":
            if x != y:
                b.action(f"drive {x} {y}", pre=[f"at truck {x}"], add=[f"at truck {y}"], delete=[f"at truck {x}"])
    for x in "abc":
        b.action(f"load {x}", pre=[f"at truck {x}", f"at pkg {x}"], add=["in pkg"], delete=[f"at pkg {x}"])
        b.action(f"unload {x}", pre=[f"at truck {x}", "in pkg"], add=[f"at pkg {x}"], delete=["in pkg"])
    return b.build([f"at truck {truck_at}", f"at pkg {package_at}"], [f"at pkg {package_to}", f"at truck {truck_to}"])


def orderings(task):
    rt = RelaxedTask(task)
    graph = LandmarkGraph(rt, task.init)
    name = {i: rt.fact_name(m.bit_length() - 1) for i, m in enumerate(graph.masks) if m.bit_count() == 1}
    return {(name[j], name[i]) for i, r in enumerate(graph.reasonable) for j in range(len(graph.masks)) if r >> j & 1}


def test_the_truck_goes_home_after_its_last_errand():
    # the truck at c must fetch the package at b and bring it to c, then end at a: reaching a
    # first would mean leaving it again
    assert ("(at truck b)", "(at truck a)") in orderings(delivery("b", "c", "c", "a"))


def test_no_ordering_holds_back_what_is_needed_first():
    # the truck must be at a to load there before it is at b: "b before a" would keep the
    # loading from counting until the truck had been to b
    assert orderings(delivery("a", "c", "b", "a")) == set()


def test_a_landmark_whose_every_achiever_deletes_a_goal_comes_before_it():
    # mixing the paint uses up the clean brush the goal also wants: clean it after mixing
    b = pt.Builder("paint")
    b.action("clean", add=["clean"])
    b.action("mix", add=["mixed"], delete=["clean"])
    b.action("paint", pre=["mixed"], add=["painted"])
    assert ("(mixed)", "(clean)") in orderings(b.build([], ["painted", "clean"]))


def test_a_landmark_reached_only_through_a_place_apart_from_a_goal_comes_before_it():
    # the work is done in room 1 and the robot must end in room 2: the work first (the robot
    # cannot be in both rooms, and being in room 1 comes greedy-necessarily before the work)
    b = pt.Builder("rooms")
    for x, y in itertools.permutations("123", 2):
        b.action(f"move {x} {y}", pre=[f"at {x}"], add=[f"at {y}"], delete=[f"at {x}"])
    b.action("work", pre=["at 1"], add=["done"])
    found = orderings(b.build(["at 3"], ["done", "at 2"]))
    assert ("(done)", "(at 2)") in found and ("(at 1)", "(at 2)") in found


def test_exclusive_groups_are_per_object():
    task = delivery("b", "c", "c", "a")
    groups = _exclusive_groups(task, task.init)
    fact = {task.fact_name(f): f for f in range(len(task.facts))}
    assert set(groups) == {fact[n] for n in ("(at truck a)", "(at truck b)", "(at truck c)",
                                             "(at pkg a)", "(at pkg b)", "(at pkg c)", "(in pkg)")}
    # the truck is in one place at a time, the package in one place or in the truck: a group may
    # take one fact of another predicate over the group's other arguments
    assert groups[fact["(in pkg)"]] & groups[fact["(at pkg a)"]]
    assert not groups[fact["(at truck a)"]] & groups[fact["(at pkg a)"]]


def test_landmark_count_with_reasonable_orderings_falls_to_zero_along_a_plan():
    from tampcli.search import solve

    task = delivery("b", "c", "c", "a")
    plan = solve(task, "bfs").plan
    heuristic = LandmarkCount(task, "one")
    state = task.init
    heuristic.notify_initial(state)
    values = [heuristic.evaluate(state)]
    for a in plan:
        child = task.successor(state, task.actions[a])
        heuristic.notify_transition(state, a, child)
        state = child
        values.append(heuristic.evaluate(state))
    assert values[-1] == 0
    assert values[0] >= 3                     # the package's trip and the truck's return


def test_reasonable_orderings_never_form_a_cycle_with_the_others():
    # random tasks have hardly any invariants, so no reasonable orderings: the deliveries have some
    tasks = [delivery(*places) for places in itertools.product("abc", repeat=4)]
    tasks += [pt.random_task(seed, n_facts=8, n_actions=14) for seed in range(60)]
    reasonable = 0
    for task in tasks:
        rt = RelaxedTask(task)
        graph = LandmarkGraph(rt, task.init)
        every = [p | r for p, r in zip(graph.parents, graph.reasonable)]
        seen, stack = set(), []

        def visit(i):
            if i in stack:
                raise AssertionError(f"cycle through landmark {i} in {task.name}")
            if i in seen:
                return
            stack.append(i)
            for j in range(len(every)):
                if every[i] >> j & 1:
                    visit(j)
            stack.pop()
            seen.add(i)

        for i in range(len(every)):
            visit(i)
        reasonable += sum(r.bit_count() for r in graph.reasonable)
    assert reasonable > 0          # the cycle check above met some reasonable orderings


def test_a_fact_of_another_predicate_joins_no_group_an_action_could_break():
    b = pt.Builder("copies")
    for x in "ab":
        b.action(f"load {x}", pre=[f"at pkg {x}"], add=["in pkg"], delete=[f"at pkg {x}"])
        b.action(f"unload {x}", pre=["in pkg"], add=[f"at pkg {x}"], delete=["in pkg"])
    b.action("copy", pre=["at pkg a"], add=["in pkg"])        # in the truck and still at a
    task = b.build(["at pkg a"], ["at pkg b"])
    # without copy, {(at pkg a), (at pkg b), (in pkg)} is a group (unload alone breaks the one
    # of `at` only); copy adds (in pkg) and deletes nothing of it
    assert _exclusive_groups(task, task.init) == {}


def test_without_the_copy_the_package_group_holds():
    b = pt.Builder("no-copies")
    for x in "ab":
        b.action(f"load {x}", pre=[f"at pkg {x}"], add=["in pkg"], delete=[f"at pkg {x}"])
        b.action(f"unload {x}", pre=["in pkg"], add=[f"at pkg {x}"], delete=["in pkg"])
    task = b.build(["at pkg a"], ["at pkg b"])
    assert len(_exclusive_groups(task, task.init)) == 3
