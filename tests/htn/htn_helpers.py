"""Paths and helpers shared by the HTN tests."""
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "htn"
COFFEE = ROOT / "examples" / "htn-coffee"

# ten free choices that a small domain puts between two tasks, so that a pruning that waits for
# the later task shows as 2^10 states: the predicates, the task with its methods and actions, and
# the objects and the network's tasks of a problem
WORKS = [f"i{k}" for k in range(10)]
WORK_PREDICATES = "(l ?i - idx) (r ?i - idx)"
WORK_DECLARATIONS = """(:task work :parameters (?i - idx))
  (:method m-left :parameters (?i - idx) :task (work ?i) :ordered-subtasks (and (left ?i)))
  (:method m-right :parameters (?i - idx) :task (work ?i) :ordered-subtasks (and (right ?i)))
  (:action left :parameters (?i - idx) :effect (l ?i))
  (:action right :parameters (?i - idx) :effect (r ?i))"""
WORK_OBJECTS = f"{' '.join(WORKS)} - idx"
WORK_TASKS = " ".join(f"(work {i})" for i in WORKS)


def feature(name: str) -> tuple[Path, Path]:
    return DATA / "feature-tests" / f"{name}-domain.hddl", DATA / "feature-tests" / f"{name}.hddl"


def parse(text: str, name: str = "t.hddl"):
    from tampcli.lang.parser import parse_text

    return parse_text(text, name, grammar="hddl")


def errors_of(domain_text: str, problem_text: str | None = None) -> list[str]:
    """The checker's error messages for HDDL source texts."""
    from tampcli.htn.load import check_htn
    from tampcli.lang.errors import SourceError

    domain = parse(domain_text, "d.hddl")
    problem = parse(problem_text, "p.hddl") if problem_text else None
    sources = {"d.hddl": domain_text, **({"p.hddl": problem_text} if problem_text else {})}
    try:
        check_htn(domain, problem, sources=sources)
    except SourceError as exc:
        return [d.render() for d in exc.diagnostics if d.severity == "error"]
    return []


def lifted_under_hash_seeds(tmp_path, domain: str, problem: str, shown: str) -> set[str]:
    """The distinct values of the expression `shown` over `lifted` (the LiftedProblem of the two
    HDDL texts), each made in a fresh interpreter under another hash seed."""
    from cli_support import outputs_under_hash_seeds

    (tmp_path / "domain.hddl").write_text(domain)
    (tmp_path / "p.hddl").write_text(problem)
    script = ("import sys; from tampcli.htn.load import load_htn; from tampcli.htn.lifted import LiftedProblem;"
              f"lifted = LiftedProblem(*load_htn(sys.argv[1], sys.argv[2])[:2]); print({shown})")
    return outputs_under_hash_seeds("-c", script, tmp_path / "domain.hddl", tmp_path / "p.hddl")
