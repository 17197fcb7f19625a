"""b1 can be lifted only when b2 is off the table; b1 can be inspected only with the table empty."""
CALLS = []          # (stream, block, blocks on the table): the tests read it


def plan_lift(block, fluents):
    on_table = sorted(b for _, b in fluents)
    CALLS.append(("plan-lift", block, tuple(on_table)))
    if block == "b1" and "b2" in on_table:
        return None
    return ("lift", block, len(on_table))


def test_reachable(block, fluents):
    on_table = sorted(b for _, b in fluents)
    CALLS.append(("test-reachable", block, tuple(on_table)))
    return not on_table
