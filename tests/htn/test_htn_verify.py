"""The IPC 2020 HTN plan format, and the verifier's verdicts on good and corrupted plans."""
import json

import pytest
from cli_support import tamp
from htn_helpers import COFFEE, DATA, feature

from tampcli.htn import load_htn, plan
from tampcli.htn.decomposition import Decomposed, Decomposition, Step
from tampcli.htn.ipc_format import read_plan, write_plan
from tampcli.lang.errors import SourceError
from tampcli.validate.htn import verify_htn_plan, verify_htn_plan_file

TRANSPORT = (DATA / "transport" / "domain.hddl", DATA / "transport" / "p01.hddl")
COFFEE_FILES = (COFFEE / "domain.hddl", COFFEE / "problem.hddl")

# transport p01 as tamp writes it; the corruptions below edit this text
GOOD = """==>
0 drive truck_0 city_loc_2 city_loc_1
1 pick_up truck_0 city_loc_1 package_0 capacity_0 capacity_1
2 drive truck_0 city_loc_1 city_loc_0
3 drop truck_0 city_loc_0 package_0 capacity_0 capacity_1
4 drive truck_0 city_loc_0 city_loc_1
5 pick_up truck_0 city_loc_1 package_1 capacity_0 capacity_1
6 drive truck_0 city_loc_1 city_loc_2
7 drop truck_0 city_loc_2 package_1 capacity_0 capacity_1
root 8 13
8 deliver package_0 city_loc_0 -> m_deliver_ordering_0 9 10 11 12
9 get_to truck_0 city_loc_1 -> m_drive_to_ordering_0 0
10 load truck_0 city_loc_1 package_0 -> m_load_ordering_0 1
11 get_to truck_0 city_loc_0 -> m_drive_to_ordering_0 2
12 unload truck_0 city_loc_0 package_0 -> m_unload_ordering_0 3
13 deliver package_1 city_loc_2 -> m_deliver_ordering_0 14 15 16 17
14 get_to truck_0 city_loc_1 -> m_drive_to_ordering_0 4
15 load truck_0 city_loc_1 package_1 -> m_load_ordering_0 5
16 get_to truck_0 city_loc_2 -> m_drive_to_ordering_0 6
17 unload truck_0 city_loc_2 package_1 -> m_unload_ordering_0 7
<==
"""


def verdict(text, files=TRANSPORT):
    domain, problem, _ = load_htn(*files)
    return verify_htn_plan(domain, problem, read_plan(text, "p.plan"), "p.plan")


def test_what_tamp_writes_is_what_it_reads_and_valid():
    outcome = plan(*TRANSPORT)
    text = write_plan(outcome.decomposition)
    assert text == GOOD
    parsed = read_plan(text, "p.plan")
    assert [s.id for s in parsed.steps] == list(range(8)) and parsed.root == (8, 13)
    assert parsed.decompositions[8].method == "m_deliver_ordering_0" and parsed.decompositions[8].line == 11
    report = verdict(text)
    assert report.valid and report.steps == 8 and report.decompositions == 10


def test_writer_layout():
    d = Decomposition((Step(0, "noop", ("a",)),), (Decomposed(1, "task1", (), "donothing", (0,)),), (1,))
    assert write_plan(d) == "==>\n0 noop a\nroot 1\n1 task1 -> donothing 0\n<==\n"


@pytest.mark.parametrize("name, plan_name", [("forall", "forall.plan"), ("sortof", "sortof.plan"),
                                             ("empty-methods-empty-plan", "empty-methods-empty-plan.plan")])
def test_upstream_plans_are_valid(name, plan_name):
    domain, problem, _ = load_htn(*feature(name))
    report = verify_htn_plan_file(domain, problem, DATA / "feature-tests" / "plans" / plan_name)
    assert report.valid, report.render()


def test_reader_is_lenient_about_what_planners_print_around_the_plan():
    text = "found a plan after 3 s\n" + GOOD.replace("root 8 13", "; the tree\n\nROOT 8 13") + "total time 3 s\n"
    assert verdict(text).valid


@pytest.mark.parametrize("text, line, words", [
    ("0 noop\n", 1, "no '==>' line"),
    ("==>\n0 noop\nroot 0\n", 3, "does not end with '<=='"),
    ("==>\n0 noop\n<==\n", 1, "no 'root' line"),
    ("==>\nx noop\nroot 0\n<==\n", 2, "'x' is not a task id"),
    ("==>\n0 noop\n0 noop\nroot 0\n<==\n", 3, "id 0 is used twice"),
    ("==>\n0 noop\nroot 1\n1 task1 ->\n<==\n", 4, "needs a task before '->' and a method after it"),
])
def test_reader_errors_are_located(text, line, words):
    with pytest.raises(SourceError) as exc:
        read_plan(text, "p.plan")
    assert exc.value.first.loc.line == line and words in exc.value.first.message


# --------------------------------------------------------------------------- corrupted plans


def failures(text, files=TRANSPORT):
    report = verdict(text, files)
    assert not report.valid
    return [(f.kind, f.loc.line if f.loc else None, f.message) for f in report.failures]


def first(kind, found):
    """(line, message) of the first failure of a kind."""
    return next((line, message) for k, line, message in found if k == kind)


STEP1 = "1 pick_up truck_0 city_loc_1 package_0 capacity_0 capacity_1"
STEP2 = "2 drive truck_0 city_loc_1 city_loc_0"


def test_wrong_method_name():
    line, message = first("unknown-method", failures(GOOD.replace("-> m_load_ordering_0 1", "-> m_laod_ordering_0 1")))
    assert line == 13 and "task 10: the domain has no method 'm_laod_ordering_0'" in message


def test_method_of_another_task():
    line, message = first("task-mismatch", failures(GOOD.replace("-> m_load_ordering_0 1", "-> m_unload_ordering_0 1")))
    assert line == 13 and "method 'm_unload_ordering_0' decomposes 'unload', not 'load'" in message


def test_swapped_steps_break_the_ordering():
    found = failures(GOOD.replace(STEP1, "@").replace(STEP2, STEP1).replace("@", STEP2))
    line, message = first("precondition", found)   # the truck is not where it picks the package up
    assert line == 4 and "pick_up" in message
    line, message = first("ordering", found)
    assert line == 11 and "method 'm_deliver_ordering_0' orders task1 before task2" in message


def test_missing_subtask():
    found = failures(GOOD.replace("m_deliver_ordering_0 9 10 11 12", "m_deliver_ordering_0 9 10 11"))
    line, message = first("subtasks", found)
    assert line == 11 and "(4 subtasks, the line lists 3)" in message and "m_deliver_ordering_0" in message
    # the decomposition of task 12 and its step hang below nothing
    assert {line for k, line, _ in found if k == "orphan"} == {5, 15}


def test_extra_step_is_an_orphan():
    found = failures(GOOD.replace("root 8 13", "99 drive truck_0 city_loc_2 city_loc_1\nroot 8 13"))
    assert [k for k, _, _ in found] == ["orphan"]
    line, message = first("orphan", found)
    assert line == 10 and "step 99 (drive truck_0 city_loc_2 city_loc_1) is not part of the decomposition" in message


def test_wrong_arguments_root_and_structure():
    found = failures(GOOD.replace("10 load truck_0 city_loc_1 package_0 ->", "10 load truck_0 city_loc_1 package_1 ->"))
    assert first("subtasks", found)[0] == 11
    line, message = first("root", failures(GOOD.replace("root 8 13", "root 8")))
    assert line == 10 and "root lists 1 task, but the problem's initial network has 2" in message
    line, message = first("structure", failures(GOOD.replace("root 8 13", "root 8 13 99")))
    assert line == 10 and "id 99 is listed as a subtask but has no line of its own" in message
    line, message = first("structure", failures(GOOD.replace("14 15 16 17", "14 15 16 16")))
    assert line == 16 and "id 16 is a subtask twice" in message


def test_method_precondition_must_hold_where_the_method_is_applied():
    # coffee: beans-in-cupboard needs (have-beans), which holds in no state before grinding
    text = """==>
0 boil
1 grind
2 brew coffee
3 pour coffee blue-mug
root 4
4 prepare-drink coffee -> make-coffee 5 1 0 2 6
5 get-beans -> beans-in-cupboard
6 serve coffee -> pour-into 3
<==
"""
    found = failures(text, COFFEE_FILES)
    line, message = first("method-precondition", found)
    assert line == 8 and "the precondition of method 'beans-in-cupboard' does not hold before step 1" in message
    assert first("precondition", found)[0] == 3   # and grinding without beans fails


def test_method_precondition_may_hold_anywhere_in_its_window():
    # buying beans before get-beans is decomposed (they are orphans here, but they make the
    # precondition true within the window): the precondition failure is not reported
    text = """==>
0 boil
1 go-to market
2 buy market
3 go-home market
4 grind
5 brew coffee
6 pour coffee blue-mug
root 7
7 prepare-drink coffee -> make-coffee 8 4 0 5 9
8 get-beans -> beans-in-cupboard
9 serve coffee -> pour-into 6
<==
"""
    assert {k for k, _, _ in failures(text, COFFEE_FILES)} == {"orphan"}


def test_goal_is_checked():
    text = """==>
0 go-to market
1 buy market
2 go-home market
3 grind
4 boil
5 brew coffee
6 pour coffee chipped-mug
root 7
7 prepare-drink coffee -> make-coffee 8 3 4 5 9
8 get-beans -> buy-beans 0 1 2
9 serve coffee -> pour-into 6
<==
"""
    assert [k for k, _, _ in failures(text, COFFEE_FILES)] == ["goal"]


def test_decomposition_survives_json():
    from tampcli.htn.decomposition import from_json, to_json

    d = plan(*TRANSPORT).decomposition
    assert from_json(to_json(d), d.steps) == d


def test_plan_and_validate_commands(tmp_path, capsys):
    plan_file = tmp_path / "plan.txt"
    code, out, err = tamp(capsys, "plan", *TRANSPORT, "--plan-file", plan_file)
    assert code == 0 and plan_file.read_text() == GOOD
    # a pipe: the plan file's text; auto found it with htn-lifted, before any grounding
    assert out == GOOD and "planner      htn-lifted\n" in err and "plan length  8\n" in err
    (tmp_path / "piped.txt").write_text(out)
    code, out, err = tamp(capsys, "validate", *TRANSPORT, tmp_path / "piped.txt")
    assert code == 0 and "valid HTN plan" in out
    code, out, err = tamp(capsys, "validate", *TRANSPORT, plan_file)
    assert code == 0 and "valid HTN plan" in out
    code, out, err = tamp(capsys, "plan", *TRANSPORT, "--json")
    doc = json.loads(out)
    assert code == doc["exit_code"] == 0 and doc["plan_text"] == GOOD and doc["planner"] == "htn-lifted"
    assert doc["length"] == len(doc["plan"]) and doc["statistics"]["expanded"] > 0
    plan_file.write_text(GOOD.replace("m_load_ordering_0 1", "m_laod_ordering_0 1"))
    code, out, err = tamp(capsys, "validate", *TRANSPORT, plan_file)
    assert code == 1 and "INVALID: line 13" in out
