"""Run files: one MCAP file per run holding the plan, its inputs and how it was found.

    write_run("run.mcap", plan, {"domain": d, "problem": p}, {"planner": {...}, "seed": 0})
    run = read_run("run.mcap")      # run.plan, run.inputs["domain"].text, run.metadata

The layout is in docs/run-format.md and tampcli/record/schemas.py.
"""
from .reader import Run, RunFileError, read_run
from .schemas import FORMAT_VERSION
from .writer import Channel, InputFile, LogLine, StateRecord, write_run

__all__ = ["Channel", "FORMAT_VERSION", "InputFile", "LogLine", "Run", "RunFileError", "StateRecord", "read_run", "write_run"]
