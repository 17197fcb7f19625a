"""A look that a domain declares: the action named `look`, whose first parameter is the object
looked at (docs/execute.md).

The planner plans looks where the domain needs them (a pick that requires `(observed ?o ?p)`,
which only a look adds); executing one, the executor looks at that object again with the look's
noise (--look-noise, by default a fifth of the pose noise). A look that finds the object more
than LOOK_TOLERANCE from where it was believed replaces the belief's pose with what it sees,
under a new name; the look's facts are then about the new name. A look's facts tied to a pose
(`(observed cup p3)`) go as that pose's name is retired: seen anew, the object needs a new look.
"""
from __future__ import annotations

from ..lang.errors import UsageError
from .belief import GEOMETRIC, effects

LOOK_ACTION = "look"


def look_action(domain):
    """The domain's look, or None; a look that has no object to look at, or moves something, is refused."""
    action = next((a for a in domain.actions if a.name == LOOK_ACTION), None)
    if action is None:
        return None
    if not action.params:
        raise UsageError(f"tamp execute: the action {LOOK_ACTION} has no parameter: its first one is the object "
                         "it looks at (docs/execute.md)")
    adds, deletes = effects(domain, LOOK_ACTION, tuple(p.name for p in action.params))
    moving = sorted({f[0] for f in adds | deletes} & GEOMETRIC)
    if moving:
        raise UsageError(f"tamp execute: the action {LOOK_ACTION} changes {', '.join(moving)}: a look only "
                         "sees (docs/execute.md)")
    return action


def renamed(facts, old: str, new: str) -> frozenset:
    """`facts` with the name `old` replaced by `new`."""
    return frozenset(tuple(new if a == old else a for a in f) for f in facts)
