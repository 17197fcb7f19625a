"""Symbolic plan validation on the lifted model, independent of the grounder and the planners.

    report = validate_plan(domain, problem, plan, claimed_cost=93)
    report.valid, report.failures, report.to_json()

`execute` gives the states the plan passes through as well (replay uses them).
"""
from .check import Execution, execute, validate_plan
from .explain import Condition
from .report import KINDS, Failure, ValidationReport
from .simulate import Change, Simulator, State

__all__ = [
    "KINDS",
    "Change",
    "Condition",
    "Execution",
    "Failure",
    "Simulator",
    "State",
    "ValidationReport",
    "execute",
    "validate_plan",
]
