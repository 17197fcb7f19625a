"""Hooks of the whole session: under pytest-xdist the controlling process, which prints the
summary, loads this conftest.py but not those of the subfolders."""
from __future__ import annotations

MUTATION_TALLY = "mutation tally"       # the user property of tests/validate/test_mutations.py's cases


def pytest_terminal_summary(terminalreporter):
    """The counts of the plan mutation test, added up over its cases (xdist's workers send each
    case's user properties with its report)."""
    tallies = [value for reports in terminalreporter.stats.values() for report in reports
               if getattr(report, "when", None) == "call"
               for name, value in getattr(report, "user_properties", ()) if name == MUTATION_TALLY]
    if not tallies:
        return
    by_oracle = {}
    for t in tallies:
        n, agreed = by_oracle.get(t["oracle"], (0, 0))
        by_oracle[t["oracle"]] = n + t["mutants"], agreed + t["agreements"]
    by = ", ".join(f"{name}: {agreed}/{n}" for name, (n, agreed) in sorted(by_oracle.items()))
    terminalreporter.write_line(
        f"plan mutation test: {sum(t['mutants'] for t in tallies)} mutants "
        f"({sum(t['invalid'] for t in tallies)} invalid by tamp) in {len(tallies)} plans, "
        f"{sum(t['agreements'] for t in tallies)} agreements with the independent validators ({by})")
