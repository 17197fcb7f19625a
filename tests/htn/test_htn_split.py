"""Choice tasks: a subtask's own parameters are chosen when the subtask is, not with its method."""
import pytest
from htn_helpers import COFFEE, DATA, parse

from tampcli.htn import plan_task
from tampcli.htn.ground import ground_htn
from tampcli.htn.ipc_format import read_plan, write_plan
from tampcli.htn.split import is_choice, split_choices
from tampcli.validate.htn import verify_htn_plan

DOMAIN = """
(define (domain paint)
  (:requirements :typing :hierarchy :method-preconditions)
  (:types item colour machine)
  (:predicates (prepared ?x - item) (painted ?x - item ?c - colour) (dry ?x - item) (free ?m - machine)
               (likes ?c - colour))
  (:task finish :parameters (?x - item))
  (:task finish-all :parameters ())
  (:method all :parameters (?a ?b - item) :task (finish-all)
    :ordered-subtasks (and (finish ?a) (finish ?b)) :constraints (not (= ?a ?b)))
  (:method m :parameters (?x - item ?c - colour ?m - machine) :task (finish ?x)
    :ordered-subtasks (and (prep ?x) (paint ?x ?c) (dry ?x ?m)))
  (:action prep :parameters (?x - item) :effect (prepared ?x))
  (:action paint :parameters (?x - item ?c - colour) :precondition (and (prepared ?x) (likes ?c))
    :effect (painted ?x ?c))
  (:action dry :parameters (?x - item ?m - machine) :precondition (free ?m) :effect (dry ?x)))
"""
PROBLEM = """
(define (problem two) (:domain paint)
  (:objects i1 i2 - item red green blue - colour m1 m2 m3 - machine)
  (:htn :parameters (?c - colour) :subtasks (and (t1 (finish-all)) (t2 (paint i1 ?c))))
  (:init (likes red) (likes blue) (free m2) (free m3))
  (:goal (and (dry i1) (dry i2))))
"""


@pytest.fixture
def task():
    return parse(DOMAIN, "d.hddl"), parse(PROBLEM, "p.hddl")


def test_own_parameters_move_into_choice_tasks(task):
    domain, problem = split_choices(*task)
    m = next(x for x in domain.methods if x.name == "m")
    assert [p.name for p in m.params] == ["?x"]
    tasks = [s.task for s in m.network.subtasks]
    assert tasks[0] == "prep" and all(is_choice(t) for t in tasks[1:]) and m.network.total_order
    # 'all' keeps ?a and ?b: the constraint ties them together
    assert [p.name for p in next(x for x in domain.methods if x.name == "all").params] == ["?a", "?b"]
    # the initial network's ?c is the second root task's own
    assert problem.htn_params == () and is_choice(problem.htn.subtasks[1].task)


def test_the_grounding_shrinks_and_plans_stay_the_domains(task):
    domain, problem = task
    plain, split = ground_htn(domain, problem, split=False), ground_htn(domain, problem)
    assert len(plain.methods_for(plain.root)) == 2 and len(split.methods_for(split.root)) == 1
    def count(htn, name):
        return sum(htn.methods[k].name == name for ks in htn.methods_of for k in ks)
    assert count(plain, "m") == 2 * 2 * 2 and count(split, "m") == 2   # items x (colours x machines)
    # one choice per item and colour, one per item and machine: a sum where there was a product
    assert count(split, "@choose:m:@1") == 2 * 2 and count(split, "@choose:m:@2") == 2 * 2
    for htn in (plain, split):
        outcome = plan_task(htn, "htn-gbfs", 30)
        text = write_plan(outcome.decomposition)
        assert "@choose" not in text and "@root" not in text
        assert "-> m " in text and "-> all " in text
        assert verify_htn_plan(domain, problem, read_plan(text, "p.plan")).valid


@pytest.mark.parametrize("files", [
    (COFFEE / "domain.hddl", COFFEE / "problem.hddl"),
    (DATA / "transport-po" / "domain.hddl", DATA / "transport-po" / "p01.hddl"),
    (DATA / "feature-tests" / "sortof-domain.hddl", DATA / "feature-tests" / "sortof.hddl"),
])
def test_plans_are_valid_with_and_without_choice_tasks(files):
    from tampcli.htn import load_htn

    domain, problem, _ = load_htn(*files)
    for split in (True, False):
        outcome = plan_task(ground_htn(domain, problem, split=split), "auto", 30)
        assert verify_htn_plan(domain, problem, read_plan(write_plan(outcome.decomposition), "p")).valid


def _with_precondition(precondition: str):
    method = "(:method m :parameters (?x - item ?c - colour ?m - machine) :task (finish ?x)"
    return parse(DOMAIN.replace(method, f"{method} :precondition {precondition}"), "d.hddl"), parse(PROBLEM, "p.hddl")


def test_static_literals_go_with_their_parameter_into_the_choice():
    domain, problem = _with_precondition("(and (likes ?c) (free ?m))")   # no action changes likes or free
    split_domain, _ = split_choices(domain, problem)
    m = next(x for x in split_domain.methods if x.name == "m")
    assert [p.name for p in m.params] == ["?x"] and m.precondition.parts == ()
    chosen = {x.name: str(x.precondition) for x in split_domain.methods if x.name.startswith("@choose:m:")}
    assert "likes" in repr(chosen["@choose:m:@1"]) and "free" in repr(chosen["@choose:m:@2"])
    htn = ground_htn(domain, problem)
    count = lambda name: sum(htn.methods[k].name == name for ks in htn.methods_of for k in ks)  # noqa: E731
    # one method per item; the choices only over the liked colours and the free machines
    assert count("m") == 2 and count("@choose:m:@1") == 2 * 2 and count("@choose:m:@2") == 2 * 2
    outcome = plan_task(htn, "auto", 30)
    assert verify_htn_plan(domain, problem, read_plan(write_plan(outcome.decomposition), "p")).valid


def test_a_literal_an_action_changes_keeps_its_parameter_with_the_method():
    domain, problem = _with_precondition("(and (likes ?c) (not (painted ?x ?c)))")   # paint adds painted
    split_domain, _ = split_choices(domain, problem)
    m = next(x for x in split_domain.methods if x.name == "m")
    assert [p.name for p in m.params] == ["?x", "?c"]
    assert "likes" in repr(m.precondition) and "painted" in repr(m.precondition)
