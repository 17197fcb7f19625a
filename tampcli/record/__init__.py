"""Run files: one MCAP file per run holding the plan, its inputs and how it was found.

    write_run("run.mcap", plan, {"domain": d, "problem": p}, {"planner": {...}, "seed": 0})
    run = read_run("run.mcap")      # run.plan, run.inputs["domain"].text, run.metadata

A robot plan's run also carries its motion: `robot_channels(scene, world, frames)` in robot.py,
imported from there (it needs the robot stack, tampcli.geometry, which no other run file does).
The layout is in docs/run-format.md and tampcli/record/schemas.py.
"""
from .reader import Run, RunFileError, read_run
from .schemas import FORMAT_VERSION
from .writer import Channel, InputFile, LogLine, StateRecord, read_inputs, write_run

__all__ = ["FORMAT_VERSION", "Channel", "InputFile", "LogLine", "Run", "RunFileError", "StateRecord", "read_inputs",
           "read_run", "write_run"]
