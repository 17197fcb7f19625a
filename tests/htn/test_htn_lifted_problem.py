"""One LiftedProblem for every lifted slice of `auto`: made once, its schemas in the domain's
order whatever order a search tries the methods in, nothing half-known after a search ran out
of time."""
import pytest
from htn_helpers import parse
from test_htn_lifted_pruning import OBSERVED, WATCHED

from tampcli.htn import lifted, planners
from tampcli.htn.state_match import OutOfTime


def test_auto_makes_the_lifted_problem_once_for_all_its_slices(monkeypatch):
    made, searched = [], []

    class Counted(lifted.MethodSchemas):
        def __init__(self, *args):
            made.append(self)
            super().__init__(*args)

    def exhausted(problem, time_limit, **options):
        searched.append(problem)
        return "exhausted", None, {}

    monkeypatch.setattr(lifted, "MethodSchemas", Counted)
    monkeypatch.setattr(lifted, "search", exhausted)
    planners.plan_loaded(parse(OBSERVED), parse(WATCHED), time_limit=10)
    assert len(searched) >= 3          # the slices before the grounding probe (which solves it)
    assert len(made) == 1 and all(p is searched[0] for p in searched)


def test_a_reverse_search_leaves_the_schemas_in_the_domains_order():
    domain, problem = parse(OBSERVED), parse(WATCHED)
    shared = lifted.LiftedProblem(domain, problem)
    order = [m.name for m in shared.schemas.methods["cgo"]]
    assert order == ["go-unobserved", "go-observed"]
    reverse = lifted.search(shared, 10, method_order="reverse")
    assert reverse[0] == "solved"
    assert [m.name for m in shared.schemas.methods["cgo"]] == order
    after = lifted.search(shared, 10)
    fresh = lifted.search(lifted.LiftedProblem(domain, problem), 10)
    assert after[0] == fresh[0] == "solved"
    assert after[2]["expanded"] == fresh[2]["expanded"]
    assert [(s.action, s.args) for s in after[1].steps] == [(s.action, s.args) for s in fresh[1].steps]


def test_a_feasibility_test_cut_off_by_the_clock_is_not_remembered(monkeypatch):
    static = lifted.LiftedProblem(parse(OBSERVED), parse(WATCHED)).static
    task = ("cgo", ("home", "p3"))
    matcher = static.schemas.matcher

    def late(*args):
        raise OutOfTime

    monkeypatch.setattr(matcher, "first", late)
    with pytest.raises(OutOfTime):
        static.feasible(task)
    assert not static.open and not static.known        # neither feasible nor infeasible
    monkeypatch.undo()
    assert static.feasible(task)


def test_the_bounds_of_a_deepening_search_share_the_goals_needed_atoms(monkeypatch):
    made = []

    class Counted(lifted.GoalAtoms):
        def __init__(self, *args):
            made.append(self)
            super().__init__(*args)

    monkeypatch.setattr(lifted, "GoalAtoms", Counted)
    shared = lifted.LiftedProblem(parse(OBSERVED), parse(WATCHED))
    status, _, stats = lifted.search(shared, 10, deepening=True)
    assert status == "solved" and stats["depth_bound"] > 2
    lifted.search(shared, 10, method_order="reverse")
    assert len(made) == 1
