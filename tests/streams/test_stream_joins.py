"""joins.py: the static facts a fluent stream's instance needs to be of use, added to its :domain."""
from __future__ import annotations

from dataclasses import replace

from streams_helpers import example_files
from tampcli import streams
from tampcli.lang.model import And, Atom
from tampcli.streams.joins import joined_streams


def domains(task) -> dict[str, list[str]]:
    return {s.name: [str(a) for a in s.domain] for s in joined_streams(task, list(task.streams.streams))}


def test_a_carry_joins_the_pick_before_it_and_the_place_after_it():
    task = streams.load_task(*example_files("stacking"))
    joined = domains(task)
    # held with grasp g, the arm can only have picked o with g where the carry starts, and only
    # place or stack o with g where it ends: not every pair of configurations and every grasp
    assert joined["plan-holding-motion"] == [
        "(conf ?q1)", "(conf ?q2)", "(grasp ?o ?g)",
        "(kin ?o ?join1 ?g ?q1 ?join2)", "(kin ?o ?join3 ?g ?q2 ?join4)"]
    # a free move may be the plan's first step (from the initial configuration, where no pick
    # was), so only where it ends is joined: a pick there
    assert joined["plan-free-motion"] == ["(conf ?q1)", "(conf ?q2)", "(kin ?join1 ?join2 ?join3 ?q2 ?join4)"]
    # streams whose facts the analysis does not cover are as declared
    for s in task.streams.streams:
        if not s.fluents:
            assert joined[s.name] == [str(a) for a in s.domain]


def test_a_move_the_goal_may_need_last_is_not_joined_to_what_follows():
    task = streams.load_task(*example_files("stacking"))
    goal = And((task.problem.goal, Atom("at-conf", ("q0",))))
    task = replace(task, problem=replace(task.problem, goal=goal))
    joined = domains(task)
    # returning to q0 may end the plan: nothing need follow the move
    assert joined["plan-free-motion"] == ["(conf ?q1)", "(conf ?q2)"]
    assert joined["plan-holding-motion"] == ["(conf ?q1)", "(conf ?q2)", "(grasp ?o ?g)",
                                             "(kin ?o ?join1 ?g ?q1 ?join2)"]


def test_the_exclusive_groups_are_the_arm_configuration_and_the_hand():
    from tampcli.streams.joins import _Analysis

    task = streams.load_task(*example_files("stacking"))
    # at-pose is not one: every object has one; can-move is added by actions that do not require it
    assert _Analysis(task).groups == [frozenset({"at-conf"}), frozenset({"at-grasp", "hand-empty"})]
