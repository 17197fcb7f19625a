"""The peers' side of bench_motion.py's exchange: queries in, one answer per query out.

    PEER_PYTHON benchmarks/peer_X.py QUERIES.json RESULTS.json

Each peer script (peer_drake.py, peer_vamp.py) runs in a Python of its own and gives its solve
function here; it needs nothing but the standard library, so any peer's Python can import it."""
from __future__ import annotations

import json
import sys


def answer_queries(solve, argv=None) -> int:
    queries_file, results_file = (argv or sys.argv)[1:3]
    out = []
    for query in json.loads(open(queries_file).read()):
        try:
            out.append(solve(query))
        except Exception as exc:        # a peer's failure on one query is that query's result
            out.append({"solved": False, "seconds": 0.0, "path": None, "error": f"{type(exc).__name__}: {exc}"})
    open(results_file, "w").write(json.dumps(out))
    return 0
