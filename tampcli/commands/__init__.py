"""The command layer: `<verb>_command.py` per `tamp` subcommand, loaded lazily by the click group
(group.py); `tamp plan`'s planner families (classical_plan.py, htn_plan.py, stream_plan.py) and the
one writer of their outputs (plan_output.py)."""
