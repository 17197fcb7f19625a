"""Paths and helpers shared by the HTN tests."""
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "htn"
COFFEE = ROOT / "examples" / "htn-coffee"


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
