"""`tamp bench`: suites of (problem, configuration, seed) runs, each a separate process under
limits, on this machine or on a Dask or Ray cluster; the results file; coverage tables and plots.

A driver: it runs `tamp plan`, `tamp validate` and peers' commands, and reads what they print
and write; it knows nothing of how a planner works.
"""
