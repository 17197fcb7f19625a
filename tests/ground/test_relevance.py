"""Backward relevance (tampcli/ground/relevance.py): what it takes out, and that it keeps every
optimal cost, solvability, and plans valid in the whole task."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "search"))

import planning_tasks as pt  # noqa: E402
from ground_helpers import ground_text, load_text  # noqa: E402
from tampcli.ground import GroundingStats, ground  # noqa: E402
from tampcli.ground.relevance import prune_irrelevant, relevance_marks  # noqa: E402
from tampcli.lang import load_task  # noqa: E402
from tampcli.search import solve  # noqa: E402

DATA = Path(__file__).resolve().parent.parent / "data"

CAMERA = """
(define (domain camera)
  (:requirements :strips :typing)
  (:types place mode)
  (:predicates (at ?p - place) (road ?a ?b - place) (photo ?p - place ?m - mode) (sent ?p - place ?m - mode)
               (charged) (dusty ?p - place))
  (:action go :parameters (?a ?b - place) :precondition (and (at ?a) (road ?a ?b))
    :effect (and (at ?b) (not (at ?a)) (dusty ?b)))
  (:action shoot :parameters (?p - place ?m - mode) :precondition (and (at ?p) (charged))
    :effect (and (photo ?p ?m) (not (charged))))
  (:action charge :parameters () :precondition () :effect (charged))
  (:action send :parameters (?p - place ?m - mode) :precondition (photo ?p ?m) :effect (sent ?p ?m))
  (:action drain :parameters () :precondition (charged) :effect (not (charged))))
"""

CAMERA_PROBLEM = """
(define (problem camera-1) (:domain camera)
  (:objects a b - place colour mono - mode)
  (:init (at a) (road a b) (road b a))
  (:goal (sent b colour)))
"""


def _labels(task):
    return {a.label for a in task.actions}


def test_actions_that_cannot_help_go_with_the_facts_only_they_touch(tmp_path):
    whole = ground_text(tmp_path, CAMERA, CAMERA_PROBLEM)
    task, (facts, actions, _) = prune_irrelevant(whole)
    kept = _labels(task)
    # photos and messages of the unwanted place and mode help nothing; draining only hurts
    assert {"(shoot b colour)", "(send b colour)", "(go a b)", "(go b a)", "(charge)"} <= kept
    assert not kept & {"(shoot a colour)", "(shoot a mono)", "(shoot b mono)", "(send a colour)", "(drain)"}
    names = {task.fact_name(f) for f in range(len(task.facts))}
    assert "(dusty b)" not in names and "(photo b mono)" not in names and "(sent a colour)" not in names
    assert {"(at a)", "(at b)", "(charged)", "(photo b colour)", "(sent b colour)"} <= names
    assert (facts, actions) == (len(whole.facts) - len(task.facts), len(whole.actions) - len(task.actions))
    # a kept action keeps its harmful effect: shooting still uses the charge up
    shoot = next(a for a in task.actions if a.label == "(shoot b colour)")
    assert [task.fact_name(f) for f in shoot.delete] == ["(charged)"]


def test_a_fact_needed_false_makes_its_deleters_relevant():
    b = pt.Builder("negative")
    b.action("open", ["closed"], ["open"], ["closed"])
    b.action("close", ["open"], ["closed"], ["open"])
    b.action("unlock", [], [], ["locked"])
    b.action("paint", [], ["painted"])
    b.action("enter", ["open"], ["inside"], pre_neg=["locked"])
    b.fact("locked")
    task, _ = prune_irrelevant(b.build(["closed", "locked"], ["inside"]))
    # unlock only deletes, yet (not locked) is needed; close counts: it adds what open needs
    assert _labels(task) == {"(open)", "(close)", "(unlock)", "(enter)"}


def test_a_harmful_conditional_effect_keeps_what_decides_it():
    b = pt.Builder("conditional")
    b.action("build", [], ["tower"])
    b.action("step", ["start", "tower"], ["end"], when=[(("armed",), (), ("tower",))])   # armed: it breaks the tower
    b.action("arm", [], ["armed"])
    b.action("disarm", ["armed"], [], ["armed"])
    b.action("decorate", [], ["flag"])
    task, _ = prune_irrelevant(b.build(["start", "armed"], ["end", "tower"]))
    # arm counts (disarm needs armed): the analysis follows preconditions, not intentions
    assert _labels(task) == {"(build)", "(step)", "(disarm)", "(arm)"}
    step = next(a for a in task.actions if a.name == "step")
    assert [task.fact_name(f) for f in step.conditional[0].condition] == ["(armed)"]
    assert pt.replay(task, solve(task, "astar", ("blind",)).plan) == 3


def test_derived_facts_keep_the_facts_of_their_bodies_in_both_directions():
    b = pt.Builder("derived")
    b.axiom("safe", ["guarded"], ["broken"])
    b.action("guard", [], ["guarded"])
    b.action("break", [], ["broken"])
    b.action("repair", ["broken"], [], ["broken"])
    b.action("finish", ["safe"], ["done"])
    b.action("sing", [], ["song"])
    task, _ = prune_irrelevant(b.build(["broken"], ["done"]))
    assert _labels(task) == {"(guard)", "(repair)", "(break)", "(finish)"}
    assert len(task.axioms) == 1
    assert pt.replay(task, solve(task, "astar", ("blind",)).plan) == 3


def test_effects_that_change_nothing_go_and_so_do_actions_left_without_one():
    b = pt.Builder("noop")
    b.action("stay", ["here"], ["here"])
    b.action("forget", ["here"], ["here", "goal"], pre_neg=["lost"], delete=["lost"])
    b.fact("lost")
    task, (_, actions, _) = prune_irrelevant(b.build(["here"], ["goal"]))
    assert _labels(task) == {"(forget)"} and actions == 1
    forget = task.actions[0]
    assert [task.fact_name(f) for f in forget.add] == ["(goal)"] and not forget.delete


@pytest.mark.parametrize("seed", range(120))
def test_random_tasks_keep_their_optimal_cost_and_plans(seed):
    whole = pt.random_task(seed, n_facts=7, n_actions=12, costs=seed % 2 == 1, negative=seed % 3 == 0,
                           conditional=seed % 4 == 0)
    task, _ = prune_irrelevant(whole)
    assert pt.optimal_costs(task)[task.init] == pt.optimal_costs(whole)[whole.init]
    result = solve(task, "astar", ("blind",))
    if result.plan is not None:
        assert _replay_labels(whole, [task.actions[a].label for a in result.plan]) == pt.replay(task, result.plan)


@pytest.mark.parametrize("domain", ["satellite", "rovers", "depots", "psr-middle", "miconic-fulladl",
                                    "briefcaseworld", "schedule", "elevators"])
def test_ipc_plans_of_the_pruned_task_are_plans_of_the_whole_one(domain):
    d, p, _ = load_task(DATA / domain / "domain.pddl", DATA / domain / "p01.pddl")
    stats = GroundingStats()
    task = ground(d, p, stats)
    whole = ground(d, p, keep_irrelevant=True)
    assert len(task.facts) == len(whole.facts) - stats.irrelevant_facts
    assert len(task.actions) == len(whole.actions) - stats.irrelevant_actions
    result = solve(task, "lama-first", ())
    assert _replay_labels(whole, [task.actions[a].label for a in result.plan]) == pt.replay(task, result.plan)


def _replay_labels(task, labels) -> int:
    """The cost of a plan given by action names in `task`, where several ground actions may share a
    name (the variants of a disjunctive precondition): each step takes one that applies."""
    state, cost = task.init, 0
    for step, label in enumerate(labels):
        action = next((a for a in task.actions if a.label == label and a.applicable(state)), None)
        assert action is not None, f"step {step + 1}: {label} does not apply"
        state = task.successor(state, action)
        cost += action.cost
    assert task.is_goal(state)
    return cost


def test_satellite_loses_the_images_nobody_asked_for():
    d, p, _ = load_task(DATA / "satellite" / "domain.pddl", DATA / "satellite" / "p01.pddl")
    whole, task = ground(d, p, keep_irrelevant=True), ground(d, p)
    goal_images = {task.facts[g] for g in task.goal if task.facts[g][0] == "have_image"}
    kept_images = {(a.args[1], a.args[3]) for a in task.actions if a.name == "take_image"}
    assert kept_images == {args for _, args in goal_images} and len(task.actions) < len(whole.actions)


def test_an_unsolvable_task_stays_unsolvable(tmp_path):
    domain, problem = load_text(tmp_path, CAMERA, CAMERA_PROBLEM.replace("(road b a)", "").replace(
        "(road a b)", ""))
    task = ground(domain, problem)
    assert not task.actions
    assert solve(task, "astar", ("blind",)).plan is None


@pytest.mark.parametrize("domain", ["depots", "satellite", "psr-middle", "miconic-fulladl", "schedule", "freecell"])
def test_the_ascending_shortcut_prunes_the_same_task(domain):
    # ground() tells prune_irrelevant that build_task's fact tuples are ascending: where no fact
    # goes, an action that loses nothing is the very object it was; the task is the same either way
    d, p, _ = load_task(DATA / domain / "domain.pddl", DATA / domain / "p01.pddl")
    whole = ground(d, p, keep_irrelevant=True)
    shortcut, counted = prune_irrelevant(whole, ascending=True)
    assert (shortcut, counted) == prune_irrelevant(whole)
    originals = {id(a) for a in whole.actions}
    reused = [a for a in shortcut.actions if id(a) in originals]
    if counted[0] == 0:                 # no fact went: every action equal to one of the whole task is it
        unchanged = set(whole.actions)
        assert reused and reused == [a for a in shortcut.actions if a in unchanged]
    else:
        assert reused == []


@pytest.mark.parametrize("seed", range(200))
def test_random_tasks_mark_what_the_sweeps_marked(seed):
    # the worklist's marks against the rules of the module docstring applied in sweeps until
    # nothing changes, the way the first version computed them
    whole = pt.random_task(seed, n_facts=8, n_actions=14, negative=seed % 2 == 0, conditional=seed % 3 != 2)
    assert relevance_marks(whole) == _marks_by_sweeps(whole)


def _marks_by_sweeps(task):
    n = len(task.facts)
    pos, neg, relevant = bytearray(n), bytearray(n), bytearray(len(task.actions))

    def mark(facts, flags):
        new = False
        for f in facts:
            if not flags[f]:
                flags[f] = new = 1
        return bool(new)

    def useful(add, delete, needed, unwanted):
        return any(needed[f] for f in add) or any(unwanted[f] for f in delete)

    mark(task.goal, pos)
    mark(task.goal_neg, neg)
    changed = True
    while changed:
        changed = False
        for ax in task.axioms:
            if pos[ax.head]:
                changed |= mark(ax.body, pos) | mark(ax.body_neg, neg)
            if neg[ax.head]:
                changed |= mark(ax.body, neg) | mark(ax.body_neg, pos)
        for i, a in enumerate(task.actions):
            if not relevant[i] and (useful(a.add, a.delete, pos, neg)
                                    or any(useful(ce.add, ce.delete, pos, neg) for ce in a.conditional)):
                relevant[i] = 1
                changed = True
                mark(a.pre, pos)
                mark(a.pre_neg, neg)
            if relevant[i]:
                for ce in a.conditional:
                    if useful(ce.add, ce.delete, pos, neg):
                        changed |= mark(ce.condition, pos) | mark(ce.condition_neg, neg)
                    if useful(ce.add, ce.delete, neg, pos):
                        changed |= mark(ce.condition, neg) | mark(ce.condition_neg, pos)
    return pos, neg, relevant
