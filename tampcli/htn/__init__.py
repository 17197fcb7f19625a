"""HTN planning on HDDL: grounding, planners, the IPC 2020 plan format.

    from tampcli import htn
    from tampcli.htn.ipc_format import write_plan
    plan = htn.plan("domain.hddl", "problem.hddl", planner="auto", time_limit=60)
    print(write_plan(plan.decomposition))

`PLANNERS` names the planners, with a one-line description and what they support, for the
registry and `tamp planners`.
"""
from __future__ import annotations

from .load import is_hddl, load_htn
from .planners import PLANNERS, HtnPlannerInfo, plan, plan_task

__all__ = ["PLANNERS", "HtnPlannerInfo", "is_hddl", "load_htn", "plan", "plan_task"]
