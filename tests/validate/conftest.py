import sys
from pathlib import Path

# helper modules of this folder (plan_mutants, validation_oracles) are imported by name
sys.path.insert(0, str(Path(__file__).resolve().parent))


def pytest_terminal_summary(terminalreporter):
    tally = sys.modules.get("test_mutations")
    tally = getattr(tally, "TALLY", None)
    if not tally or not tally["mutants"]:
        return
    by = ", ".join(f"{name}: {agreed}/{n}" for name, (n, agreed) in sorted(tally["by_oracle"].items()))
    terminalreporter.write_line(
        f"plan mutation test: {tally['mutants']} mutants ({tally['invalid']} invalid by tamp), "
        f"{tally['agreements']} agreements with the independent validators ({by})")
