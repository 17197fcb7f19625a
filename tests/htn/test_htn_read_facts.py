"""htn-dfs on a goal it must not spoil (tampcli/htn/read_facts.py, heuristics.NeededFacts): as in
Woodworking, a part's first finish in domain order (glaze) leaves a goal fact (varnished) that
only a later task could still add, and that task needs the part untreated: every achiever of
(varnished ?p) needs (untreated ?p), which nothing later adds, so the glazed part is a dead end at
once. And the colour each part is painted is read by nothing: states that differ only in it are
one node."""
from __future__ import annotations

from tampcli.htn import dfs
from tampcli.htn.ground import ground_htn
from tampcli.htn.heuristics import NeededFacts
from tampcli.htn.load import load_htn
from tampcli.htn.read_facts import read_masks

FINISH = """(define (domain finish)
  (:requirements :hierarchy :typing)
  (:types part)
  (:predicates (untreated ?p - part) (glazed ?p - part) (varnished ?p - part) (red ?p - part) (blue ?p - part))
  (:task process :parameters (?p - part))
  (:task paint :parameters (?p - part))
  (:task finish :parameters (?p - part))
  (:task touch-up :parameters ())
  (:method m-process :parameters (?p - part) :task (process ?p) :ordered-subtasks (and (paint ?p) (finish ?p)))
  (:method m-red :parameters (?p - part) :task (paint ?p) :ordered-subtasks (and (paint-red ?p)))
  (:method m-blue :parameters (?p - part) :task (paint ?p) :ordered-subtasks (and (paint-blue ?p)))
  (:method m-glaze :parameters (?p - part) :task (finish ?p) :ordered-subtasks (and (glaze ?p)))
  (:method m-varnish-a :parameters (?p - part) :task (finish ?p) :ordered-subtasks (and (varnish-a ?p)))
  (:method m-varnish-b :parameters (?p - part) :task (finish ?p) :ordered-subtasks (and (varnish-b ?p)))
  (:method m-touch-up :parameters (?q - part) :task (touch-up) :ordered-subtasks (and (varnish-a ?q)))
  (:action paint-red :parameters (?p - part) :precondition () :effect (and (red ?p) (not (blue ?p))))
  (:action paint-blue :parameters (?p - part) :precondition () :effect (and (blue ?p) (not (red ?p))))
  (:action glaze :parameters (?p - part) :precondition (untreated ?p)
   :effect (and (glazed ?p) (not (untreated ?p))))
  (:action varnish-a :parameters (?p - part) :precondition (untreated ?p)
   :effect (and (varnished ?p) (not (untreated ?p))))
  (:action varnish-b :parameters (?p - part) :precondition (untreated ?p)
   :effect (and (varnished ?p) (not (untreated ?p)))))
"""
PARTS = [f"p{i}" for i in range(1, 7)]


def _finish(tmp_path):
    (tmp_path / "d.hddl").write_text(FINISH)
    network = " ".join(f"(process {p})" for p in PARTS)
    init = " ".join(f"(untreated {p})" for p in [*PARTS, "spare"])   # touch-up varnishes spare
    goal = " ".join(f"(varnished {p})" for p in PARTS)
    (tmp_path / "p.hddl").write_text(f"(define (problem f) (:domain finish) (:objects {' '.join(PARTS)} spare - part) "
                                     f"(:htn :parameters () :ordered-subtasks (and {network} (touch-up))) "
                                     f"(:init {init}) (:goal (and {goal})))")
    domain, problem, _ = load_htn(tmp_path / "d.hddl", tmp_path / "p.hddl")
    return ground_htn(domain, problem)


def _fact(htn, name, *args):
    return 1 << htn.classical.facts.index((name, args))


def test_what_every_achiever_needs_is_needed(tmp_path):
    # two actions add (varnished p1), both need (untreated p1): a glazed p1 needs it back
    htn = _finish(tmp_path)
    facts = NeededFacts(htn)
    glazed = htn.classical.init & ~_fact(htn, "untreated", "p1") | _fact(htn, "glazed", "p1")
    assert facts.needed(glazed) & _fact(htn, "untreated", "p1")


def test_htn_dfs_cuts_a_spoilt_goal_at_once(tmp_path):
    # glazing p1 (the first method) spoils its goal; without the cut every part's choices below
    # it are tried before touch-up fails: 2 colours x 3 finishes per part
    htn = _finish(tmp_path)
    status, _, _, stats = dfs.solve(htn, 30)
    assert status == "solved"
    assert stats["cut"] > 0 and stats["expanded"] < 100


def test_a_colour_nothing_reads_makes_no_new_node(tmp_path):
    htn = _finish(tmp_path)
    read = read_masks(htn)
    assert not read[htn.root] & (_fact(htn, "red", "p1") | _fact(htn, "blue", "p1"))
    assert read[htn.root] & _fact(htn, "untreated", "p1")
    counts = [dfs.solve(htn, 30, needed_facts=False, relevant_only=relevant)[3]["expanded"]
              for relevant in (True, False)]
    assert counts[0] * 4 < counts[1]


def test_auto_grounds_before_the_deepening_slice(tmp_path, monkeypatch):
    # where the first lifted slices find nothing, a grounding that ends in its probe's budget
    # and htn-dfs on it come before htn-lifted-deepening-reverse's slice (planners.GROUND_PROBE)
    from tampcli.htn import planners

    _finish(tmp_path)
    tried = []
    monkeypatch.setattr(planners, "plan_lifted", lambda domain, problem, name, *a, **k: tried.append(name))
    domain, problem, _ = load_htn(tmp_path / "d.hddl", tmp_path / "p.hddl")
    outcome = planners.plan_loaded(domain, problem, time_limit=30)
    assert outcome.status.name == "SOLVED" and outcome.planner == "htn-dfs"
    assert tried == [name for name, *_ in planners.LIFTED_PORTFOLIO[:planners.GROUND_PROBE_AT]]
    assert "htn-lifted-deepening-reverse" not in tried
    assert len(outcome.plan.steps) == 2 * len(PARTS) + 1     # a paint and a finish each, one touch-up
