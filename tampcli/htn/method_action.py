"""A method as an action without effects: its precondition and :constraints as the precondition.

So `tampcli.ground.normalize` does the work on a method's formulas (forall, negation, equality,
types, disjunction) for the grounder (ground.py) and the lifted planner (lifted_methods.py).
"""
from __future__ import annotations

from ..lang import model as m
from ..lang.hddl_model import TaskNetwork

METHOD = "@method:"     # name of the action a method is normalised as
CHOICE = "@choose:"     # prefix of a choice task (and its methods): binds a subtask's own parameters where it starts
ROOT_TASK = "@root"     # the initial network's task and method (the grounded task's names too)
ROOT_METHOD = "@root"


def method_as_action(name: str, params, precondition, network: TaskNetwork) -> m.Action:
    """A method (or the initial network) as an action without effects."""
    narrowed = {tc.variable: (tc.type,) for tc in network.type_constraints}
    params = tuple(m.TypedName(p.name, narrowed.get(p.name, p.types), p.loc) for p in params)
    parts = tuple(f for f in (precondition, network.constraints) if f != m.TRUE)
    return m.Action(name, params, parts[0] if len(parts) == 1 else m.And(parts))
