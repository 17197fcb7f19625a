"""Starting without the cyclic garbage collector.

Start-up makes many objects that live as long as the process (classes, parse tables, the parsed
model, the grounded task) and almost no cyclic garbage, so the collections the allocations trigger
while it runs only traverse survivors: `tamp plan` on a tiny task took 0.134 s with them, 0.115 s
without (docs/performance.md), and grounding a large task gains too. The
console entry point turns the collector off (`begin`); a command turns it back on once it has
loaded what it works on (`loaded`), after moving everything alive then into the permanent
generation (gc.freeze), where later collections, and the one at exit, no longer traverse it.
Library callers never see any of this: only `tampcli.entry` calls `begin`.
"""
from __future__ import annotations

import gc


def begin() -> None:
    gc.disable()


def loaded() -> None:
    """The command's inputs are loaded: collect cycles from here on, as usual."""
    if not gc.isenabled():
        gc.freeze()
        gc.enable()
