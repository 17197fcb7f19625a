"""A motion is planned among the boxes standing: a path for one state is another state's too only
if the same boxes stand in the same places there."""
CALLS = []          # (q1, q2, boxes standing with their places): the tests read it


def plan_motion(q1, q2, fluents):
    standing = tuple(sorted((o, q) for _, o, q in fluents))
    CALLS.append((q1, q2, standing))
    return ("path", q1, q2, standing)
