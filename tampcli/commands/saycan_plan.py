"""The saycan planner for `tamp plan -p saycan`: its registry entry, so `-p 'saycan(fallback=lama-first)'`
reads as any planner expression and `tamp planners` lists it; the run on a classical problem for
classical_plan.py (tampcli/llm/saycan.py) and on a robot problem for plan_command.py
(tampcli/llm/policy/saycan_scene.py), with the per-step explanation as closing notes (--explain)."""
from __future__ import annotations

SAYCAN_PLANNER = "saycan"
DESCRIPTION = ("SayCan: each step, the applicable action maximising the language model's usefulness score x "
               "its affordance, until the goal holds; saycan(fallback=lama-first) searches on if it does not")


def register_saycan_planner(registry) -> None:
    from .llm_options import register_model_planner

    register_model_planner(registry, SAYCAN_PLANNER, DESCRIPTION)


def plan_saycan(domain_model, problem_model, task, llm, search_options: dict, seed, explain: bool):
    """(the SearchResult, the notes to close with)."""
    from ..llm.saycan import plan_with_saycan

    fallback = search_options.get("fallback")
    outcome = plan_with_saycan(domain_model, problem_model, task, llm.chat(),
                               fallback=fallback if isinstance(fallback, str) else None,
                               search_options={"seed": seed} if seed is not None else {})
    notes = [(choice.render(), True) for choice in outcome.choices] if explain else []
    steps = len(outcome.choices)
    if outcome.reached:
        notes.append((f"saycan: the goal holds after {steps} steps chosen with the model", True))
    elif outcome.result.plan is not None:
        notes.append((f"saycan: {steps} steps chosen with the model did not reach the goal; "
                      f"{fallback} finished the plan ({outcome.finished_by})", True))
    elif outcome.result.message:
        notes.append((f"{outcome.result.message}" + ("" if fallback else
                      " (-p 'saycan(fallback=lama-first)' searches on)"), True))
    return outcome.result, notes


def plan_saycan_in_scene(domain: str, problem: str, output, llm, seed, explain: bool, steps: int | None = None):
    """`tamp plan ROBOT-DOMAIN PROBLEM -p saycan`: SayCan in the scene of a robot problem
    (tampcli/llm/policy/saycan_scene.py), the problem's goal the instruction and the end."""
    from .. import exitcodes
    from ..lang.errors import UsageError
    from ..streams import load_task, task_geometry
    from .policy_command import policy_result
    from .stream_plan import configure_geometry, input_files

    task = load_task(domain, problem)
    if task_geometry(task) is None or task.files.problem is None:
        raise UsageError(f"{domain}: -p saycan plans classical problems and robot problems (a stream module "
                         "with GEOMETRY and a problem file); this stream problem has neither")
    output.keep_inputs(input_files(task))
    configure_geometry(task, {}, seed or 0)
    from ..lang.writer import write_formula
    from ..llm.policy.saycan_scene import MAX_STEPS, saycan_in_scene

    goal = write_formula(task.problem.goal, width=None)
    model = llm.chat()
    outcome, choices = saycan_in_scene(model, f"reach the goal {goal}", task, steps or MAX_STEPS, seed or 0,
                                       until_goal=True)
    return policy_result(outcome, task, model, explain, seed or 0, "saycan", choices, llm.rows(),
                         no_plan=(f"the goal does not hold after the {len(outcome.rounds)} steps chosen with the "
                                  "model", exitcodes.UNSOLVED_INCOMPLETE))
