"""Plan files: the IPC / Fast Downward form, VAL's timestamped form, and located errors."""
from __future__ import annotations

from pathlib import Path

import pytest

from tampcli.lang.errors import SourceError
from tampcli.plan import Plan, PlanStep
from tampcli.planfile import parse_plan_text, read_plan_file

DATA = Path(__file__).resolve().parent.parent / "data"


def test_fast_downward_plan_with_cost_line():
    pf = read_plan_file(DATA / "elevators" / "plans-fd" / "p01.sat.plan")
    assert len(pf.plan) == 22 and pf.claimed_cost == 93 and not pf.plan.unit_cost
    assert pf.plan.steps[0] == PlanStep("move-down-slow", ("slow1-0", "n8", "n6"))
    assert [loc.line for loc in pf.step_locs[:3]] == [1, 2, 3]


def test_comments_case_blank_lines_and_trailing_comments():
    text = "; produced by hand\n\n  (PICK-UP A)   ; first\n(stack a B)\n;cost=2 (unit cost)\n"
    pf = parse_plan_text(text, "hand.plan")
    assert pf.plan.steps == (PlanStep("pick-up", ("a",)), PlanStep("stack", ("a", "b")))
    assert pf.claimed_cost == 2 and pf.plan.unit_cost
    assert (pf.step_locs[0].line, pf.step_locs[0].col) == (3, 3)


def test_val_timestamped_plan_is_read_in_time_order():
    pf = read_plan_file(DATA / "depots" / "plans" / "p01.plan")
    assert len(pf.plan) == 11 and pf.claimed_cost is None
    assert pf.plan.steps[0].label == "(lift hoist0 crate1 pallet0 depot0)"
    shuffled = parse_plan_text("2.0: (b)\n0.5: (a) [1.5]\n2.0: (c)\n")
    assert [s.action for s in shuffled.plan.steps] == ["a", "b", "c"]  # equal times keep file order


def test_a_plan_round_trips_through_its_ipc_text():
    plan = Plan((PlanStep("go", ("x", "y"), 4), PlanStep("go", ("y", "z"), 2)), unit_cost=False)
    pf = parse_plan_text(plan.to_ipc())
    assert [s.label for s in pf.plan.steps] == [s.label for s in plan.steps] and pf.claimed_cost == 6


@pytest.mark.parametrize("text,line,col", [
    ("(a)\npick-up a\n", 2, 1),
    ("(a)\n  ((b))\n", 2, 3),
    ("(a b\n", 1, 1),
    ("; cost = many\n", 1, 1),
])
def test_a_line_that_is_not_a_step_is_a_located_error(text, line, col):
    with pytest.raises(SourceError) as info:
        parse_plan_text(text, "bad.plan")
    d = info.value.first
    assert (d.loc.file, d.loc.line, d.loc.col) == ("bad.plan", line, col)
    assert info.value.render().startswith(f"bad.plan:{line}:{col}: error:")


def test_binary_file_is_refused_with_its_name(tmp_path):
    path = tmp_path / "sas_plan.1"
    path.write_bytes(b"(a)\n\x00\x01\x02")
    with pytest.raises(SourceError, match="sas_plan.1:2:1"):
        read_plan_file(path)


def test_a_value_written_once_reaches_every_step_that_names_it():
    """`tamp plan` writes a value after the first step using it: a place and a later pick of the
    same approach both get its motion back."""
    text = ("(place cup p8 g1 q15 t29)\n"
            '; value t29 = {"value": {"type": "approach"}, "stream": "inverse-kinematics"}\n'
            '; value p8 = {"value": {"xyz": [0, 0, 0]}, "stream": "sample-pose"}\n'
            "(move-free q15 t31 q8)\n"
            "(pick cup p8 g1 q15 t29)\n")
    steps = parse_plan_text(text).plan.steps
    assert set(steps[0].values) == {"t29", "p8"}
    assert steps[1].values is None
    assert steps[2].values == steps[0].values
