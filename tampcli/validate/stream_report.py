"""A stream plan's validation (tampcli/streams/validation.py) as the report `tamp validate` prints."""
from __future__ import annotations

from ..plan import Plan
from ..streams.facts import fact_text
from .report import Failure, ValidationReport


def stream_report(validation, name: str, plan: Plan) -> ValidationReport:
    """The verdict of a StreamValidation as a ValidationReport: a failed check is a precondition
    failure of the step that relies on the fact."""
    failures = []
    if validation.failure and not validation.failed_checks:
        kind = "goal" if "goal" in validation.failure else "precondition"
        failures.append(Failure(kind, validation.failure))
    for c in validation.failed_checks:
        step = c.state + 1 if c.state < len(plan.steps) else None
        action = plan.steps[c.state].label if step is not None else None
        where = f"step {step} {action}" if step is not None else "the goal"
        failures.append(Failure("goal" if step is None else "precondition",
                                f"{where} relies on {fact_text(c.fact)}, which '{c.stream}' does not certify "
                                "for the plan's values", step, action))
    notes = (validation.skipped_note(),) if validation.skipped else ()
    return ValidationReport(name, validation.valid, len(plan.steps), len(plan.steps), plan.cost, None,
                            plan.unit_cost, tuple(failures), tuple(s.cost for s in plan.steps), notes)
