import sys
from pathlib import Path

# helper modules of this folder (plan_mutants, validation_oracles) are imported by name
sys.path.insert(0, str(Path(__file__).resolve().parent))

from plan_mutants import TALLY  # noqa: E402  (found through the line above)


def pytest_terminal_summary(terminalreporter):
    """The counts of the plan mutation test, added up over its cases (which pytest-xdist's workers
    report to this process with their user properties)."""
    tallies = [value for reports in terminalreporter.stats.values() for report in reports
               if getattr(report, "when", None) == "call"
               for name, value in getattr(report, "user_properties", ()) if name == TALLY]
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
