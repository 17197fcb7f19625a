"""Heuristic values against the true cost-to-go h* of every reachable state of small tasks."""
import pytest

import planning_tasks as pt
from tampcli.search.heuristics import DEAD_END
from tampcli.search.heuristics.blind import Blind
from tampcli.search.heuristics.goalcount import GoalCount
from tampcli.search.heuristics.hadd import HAdd
from tampcli.search.heuristics.hff import HFF
from tampcli.search.heuristics.hmax import HMax
from tampcli.search.heuristics.landmarks import LandmarkGraph
from tampcli.search.heuristics.lmcount import LandmarkCount
from tampcli.search.heuristics.lmcut import LMCut
from tampcli.search.heuristics.relaxed import RelaxedTask

HAND = [pt.gripper(2), pt.blocks(3), pt.roads(), pt.briefcase(), pt.lights(), pt.one_token(), pt.no_achiever(),
        pt.trivial()]
RANDOM = [pt.random_task(seed, costs=seed % 2 == 0, negative=seed % 3 == 0) for seed in range(40)]
RANDOM_CONDITIONAL = [pt.random_task(seed, conditional=True, costs=True) for seed in range(40, 60)]
WITHOUT_CONDITIONAL = [t for t in HAND if not t.has_conditional_effects] + RANDOM
EVERY = HAND + RANDOM + RANDOM_CONDITIONAL


def ids(tasks):
    return [t.name for t in tasks]


def state_values(task, heuristic):
    h_star = pt.optimal_costs(task)
    return [(s, h_star[s], heuristic.evaluate(s)) for s in h_star]


@pytest.mark.parametrize("make", [Blind, HMax, LMCut])
@pytest.mark.parametrize("task", WITHOUT_CONDITIONAL, ids=ids(WITHOUT_CONDITIONAL))
def test_admissible_heuristics_never_overestimate(task, make):
    for state, h_star, h in state_values(task, make(task)):
        assert h <= h_star, task.state_facts(state)


@pytest.mark.parametrize("make", [Blind, HMax, LMCut])
@pytest.mark.parametrize("task", [t for t in EVERY if t.has_conditional_effects], ids=ids(
    [t for t in EVERY if t.has_conditional_effects]))
def test_admissible_with_conditional_effects(task, make):
    for state, h_star, h in state_values(task, make(task)):
        assert h <= h_star


@pytest.mark.parametrize("make", [HMax, HAdd, HFF, LMCut])
@pytest.mark.parametrize("task", WITHOUT_CONDITIONAL, ids=ids(WITHOUT_CONDITIONAL))
def test_relaxed_heuristics_are_safe_and_goal_aware(task, make):
    heuristic = make(task)
    for state, h_star, h in state_values(task, heuristic):
        if h == DEAD_END:
            assert h_star == float("inf"), "a dead end reported where the goal is reachable"
        if task.is_goal(state):
            assert h == 0


@pytest.mark.parametrize("task", WITHOUT_CONDITIONAL, ids=ids(WITHOUT_CONDITIONAL))
def test_lmcut_dominates_hmax_and_hff_is_at_most_hadd(task):
    hmax, lmcut, hadd, hff = HMax(task), LMCut(task), HAdd(task), HFF(task)
    for state in pt.reachable_states(task):
        values = [h.evaluate(state) for h in (hmax, lmcut, hadd, hff)]
        if DEAD_END in values:
            assert values == [DEAD_END] * 4      # they share one relaxed reachability
            continue
        v_max, v_cut, v_add, v_ff = values
        assert v_max <= v_cut
        assert v_max <= v_ff <= v_add


@pytest.mark.parametrize("task", EVERY, ids=ids(EVERY))
def test_preferred_operators_are_relaxed_plan_actions_applicable_in_the_state(task):
    hff = HFF(task)
    for state in pt.reachable_states(task):
        h = hff.evaluate_preferred(state)
        preferred = set(hff.preferred)
        for a in preferred:
            action = task.actions[a]
            assert state & action.pre_mask == action.pre_mask   # positive preconditions hold
        if h != DEAD_END and h > 0 and not task.has_axioms:
            assert preferred, "a relaxed plan always starts with an applicable action"
        assert hff.evaluate(state) == h


def test_cost_types():
    task = pt.roads()
    assert HMax(task, "one").evaluate(task.init) == 2          # drive a d, buy the ticket
    assert HMax(task).evaluate(task.init) == 8                 # the cheap detour, not the road of cost 10
    assert HFF(task, "plusone").evaluate(task.init) == 11 + 1  # every route costs 11 with plusone; ticket 0+1
    with pytest.raises(ValueError):
        HMax(task, "double")


def test_goal_count_counts_negative_goals():
    task = pt.briefcase()
    assert GoalCount(task).evaluate(task.init) == 2             # paper and key are not at the office
    in_paper = 1 << next(i for i, (p, args) in enumerate(task.facts) if p == "in" and args == ("paper",))
    assert GoalCount(task).evaluate(task.init | in_paper) == 3


def optimal_paths(task, limit=300):
    """Up to `limit` optimal plans, each as the list of states it passes through."""
    h_star = pt.optimal_costs(task)
    paths, done = [[task.init]], []
    while paths and len(done) < limit:
        path = paths.pop()
        state = path[-1]
        if task.is_goal(state):
            done.append(path)
            continue
        for a in task.actions:
            if a.applicable(state):
                t = task.successor(state, a)
                if h_star[t] + a.cost == h_star[state] and (a.cost or t not in path):
                    paths.append(path + [t])
    return done


@pytest.mark.parametrize("task", [pt.gripper(2), pt.blocks(3), pt.lights(), pt.briefcase(), pt.roads()],
                         ids=lambda t: t.name)
def test_landmarks_and_their_orderings_hold_on_optimal_plans(task):
    """Every landmark holds at some point of every plan, once its parents have held (in the same state
    at the latest: axioms derive a fact and what it is ordered after at once)."""
    rt = RelaxedTask(task)
    graph = LandmarkGraph(rt, task.init)
    assert all(any(m >> g & 1 for m in graph.masks) for g in rt.goal)
    paths = optimal_paths(task)
    assert paths
    for path in paths:
        relaxed = [rt.relaxed_state(s) for s in path]
        first = [next((k for k, s in enumerate(relaxed) if s & m), None) for m in graph.masks]
        assert None not in first, [rt.fact_name(f) for i, m in enumerate(graph.masks) if first[i] is None
                                   for f in range(rt.n_facts) if m >> f & 1]
        for i, parents in enumerate(graph.parents):
            for j in range(len(graph.masks)):
                if parents >> j & 1 and first[i] > 0:
                    assert first[j] <= first[i]


@pytest.mark.parametrize("task", [pt.gripper(2), pt.blocks(3), pt.lights(), pt.briefcase(), pt.roads()],
                         ids=lambda t: t.name)
def test_landmark_count_falls_to_zero_along_a_plan(task):
    from tampcli.search import solve

    plan = solve(task, "bfs").plan
    heuristic = LandmarkCount(task, "one")
    state = task.init
    heuristic.notify_initial(state)
    first = heuristic.evaluate(state)
    assert first >= (task.goal_mask & ~state).bit_count()
    for a in plan:
        child = task.successor(state, task.actions[a])
        heuristic.notify_transition(state, a, child)
        state = child
    assert heuristic.evaluate(state) == 0


@pytest.mark.parametrize("reading", ["bytes", "nibbles"])
def test_landmark_count_reads_which_landmarks_hold(monkeypatch, reading):
    """The state is read through tables by chunk (nibbles for large graphs), the last one kept:
    the landmarks found must be those one of whose facts holds, "not x" facts included."""
    import random

    from tampcli.search.heuristics import lmcount
    from tampcli.search.heuristics.relaxed import relaxed_task

    if reading == "nibbles":
        monkeypatch.setattr(lmcount, "BYTE_TABLE_LANDMARKS", 0)
    rng = random.Random(0)
    tasks = [pt.gripper(4), pt.blocks(5), pt.lights(), pt.briefcase(),
             *(pt.random_task(seed, n_facts=30, n_actions=60, negative=True) for seed in range(10))]
    for task in tasks:
        heuristic = LandmarkCount(task, "one")
        rt = relaxed_task(task, "one")
        for _ in range(50):
            state = rng.getrandbits(len(task.facts))
            relaxed = rt.relaxed_state(state)
            expected = sum(1 << i for i, mask in enumerate(heuristic.graph.masks) if mask & relaxed)
            assert heuristic.holding(state) == expected, task.name
            assert heuristic.holding(state) == expected, task.name
    # facts past the first byte, disjunctive landmarks and "not x" ones were read
    assert any(max(m.bit_length() for m in LandmarkCount(t, "one").graph.masks) > 16 for t in tasks)
    assert any(LandmarkCount(t, "one").graph.disjunctive for t in tasks)
    assert any(relaxed_task(t, "one").neg_mask for t in tasks)


def test_lmcut_on_larger_random_tasks_terminates_and_stays_between_hmax_and_h_star():
    """Many cuts per state, free actions and supporter changes back and forth: an operator must
    never be cut twice (its cost would go negative and the loop would never end)."""
    import signal

    def hang(signum, frame):
        raise AssertionError("LM-cut did not terminate")

    previous = signal.signal(signal.SIGALRM, hang)
    try:
        for seed in range(150, 250):
            task = pt.random_task(seed, n_facts=9, n_actions=25, costs=True)
            lmcut, hmax = LMCut(task), HMax(task)
            h_star = pt.optimal_costs(task)
            for state, star in h_star.items():
                signal.setitimer(signal.ITIMER_REAL, 2.0)
                value = lmcut.evaluate(state)
                signal.setitimer(signal.ITIMER_REAL, 0)
                assert hmax.evaluate(state) <= value <= star
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


@pytest.mark.parametrize("task", EVERY, ids=ids(EVERY))
def test_incremental_lmcut_from_the_parent_stays_admissible(task):
    lmcut = LMCut(task)
    h_star = pt.optimal_costs(task)
    for parent in h_star:
        for a, action in enumerate(task.actions):
            if action.applicable(parent):
                child = task.successor(parent, action)
                value = lmcut.evaluate_successor(parent, a, child)
                assert value <= h_star[child]
                if task.is_goal(child):
                    assert value == 0
                if value == DEAD_END:
                    assert lmcut.evaluate(child) == DEAD_END


def _ipc_task(domain: str, problem: str):
    """A problem copied from the IPC into tests/data, grounded."""
    from pathlib import Path

    from tampcli.ground import ground
    from tampcli.lang import load_task

    folder = Path(__file__).parents[2] / "data" / domain
    return ground(*load_task(folder / "domain.pddl", folder / f"{problem}.pddl")[:2])


def test_lmcut_breaks_supporter_ties_as_an_exploration_from_scratch_would():
    """freecell p01 (optimum 8): with the old supporter kept on ties after a cut, LM-cut gave 5 in
    the initial state and A* expanded 586 states; choosing as the first exploration does gives 8."""
    task = _ipc_task("freecell", "p01")
    assert LMCut(task).evaluate(task.init) == 8


def test_lmcut_prefers_a_goal_no_free_operator_reaches_among_tied_goals():
    """visitall p07 (optimum 24, Fast Downward's LM-cut 24): taking the highest-numbered of the tied
    goals made the plateau grow back through moves earlier cuts had made free, so cuts merged the
    moves into several cells: 16, and A* expanded 37,258 states."""
    from tampcli.search import solve

    task = _ipc_task("visitall", "p07")
    assert LMCut(task).evaluate(task.init) == 24
    result = solve(task, "astar", ("lmcut",))
    assert result.cost == 24 and result.statistics.expanded < 100


def test_lmcut_breaks_ties_of_free_operators_towards_the_plateau_border():
    """freecell p02 (optimum 14): while the plateau is marked, a free operator whose supporter ties
    with another precondition takes one in the plateau or reached by no free operator (Fast
    Downward's goal-zone and border detection); without that A* expanded 142 states."""
    from tampcli.search import solve

    task = _ipc_task("freecell", "p02")
    assert LMCut(task).evaluate(task.init) == 13
    result = solve(task, "astar", ("lmcut",))
    assert result.cost == 14 and result.statistics.expanded < 60
