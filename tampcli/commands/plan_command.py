"""`tamp plan DOMAIN PROBLEM`: the command line, and which planner family plans.

HDDL files go to the HTN planners (htn_plan.py), a domain with a stream file (or a stream option)
to the PDDLStream algorithms (stream_plan.py), anything else to classical search
(classical_plan.py). Each gives a PlanResult, and one writer (plan_output.py) prints the plan and
the statistics and writes the plan file and the run file from it; the exit code is the family's
(tampcli/exitcodes.py).
"""
from __future__ import annotations

import click

from ..streams.algorithms import ALGORITHMS
from .limit_options import MemorySize, Seconds
from .llm_options import llm_options
from .output_path import OutputPath, refuse_overwriting

DEFAULT_PLANNER = "lama-first"


def _complete_names(*kinds):
    """Shell completion (docs/cli.md) of the registry's names of `kinds`."""
    def complete(ctx, param, incomplete):
        from ..search.registry import registry

        reg = registry()
        return [e.name for kind in kinds for e in reg.of_kind(kind) if e.name.startswith(incomplete)]
    return complete


@click.command("plan")
@click.argument("domain", type=click.Path(exists=True, dir_okay=False))
@click.argument("problem", type=click.Path(exists=True, dir_okay=False))
@click.option("-p", "--planner", default=DEFAULT_PLANNER, show_default=True, metavar="NAME",
              shell_complete=_complete_names("configuration", "search"),
              help="A search (astar, gbfs, ...) or a named configuration (lama, lama-first, seq-opt-lmcut, ...); "
                   "`tamp planners` lists them. Or an expression with heuristics and options: 'astar(lmcut())', "
                   "'lazy-gbfs(hff, lmcount, preferred=true)'.")
@click.option("-H", "--heuristic", "heuristics", multiple=True, metavar="NAME", shell_complete=_complete_names("heuristic"),
              help="Heuristic of the search; repeat to alternate several (greedy and lazy searches).")
@click.option("--lazy", is_flag=True, default=False, help="Lazy evaluation for gbfs and wastar.")
@click.option("-w", "--weight", type=click.FloatRange(min=0), default=None, metavar="W",
              help="Weight of h in wastar / lazy-wastar (default 5) or astar (default 1).")
@click.option("--preferred/--no-preferred", default=None,
              help="Use the heuristics' preferred operators (configurations choose for themselves).")
@click.option("--time-limit", type=Seconds(), default=None, metavar="SECONDS",
              help="Wall-clock limit for the whole command (parse, ground and search).")
@click.option("--memory-limit", type=MemorySize(), default=None, metavar="SIZE",
              help="Address-space limit, e.g. 4G or 500M (MiB without a unit).")
@click.option("--seed", type=int, default=None,
              help="Shuffle successors with this seed (tie-breaking); streams: the samplers' seed too; HTN: "
                   "htn-dfs-random's method order.")
@click.option("-q", "--quiet", is_flag=True, default=False,
              help="Print only the plan (in IPC format, as on a pipe): no statistics, no progress, no warnings.")
@click.option("--json", "as_json", is_flag=True, default=False,
              help="Print one JSON document instead: the plan, cost, status, statistics, timings, planner "
                   "(docs/cli.md).")
@click.option("--plan-file", type=OutputPath(), default=None, metavar="PATH",
              help="Also write the plan in IPC / Fast Downward format; kept up to date with every better "
                   "plan while an anytime search (lama) runs.")
@click.option("-o", "--output", "run_file", type=OutputPath(), default=None, metavar="RUN.mcap",
              help="Also write a run file (MCAP: the plan, the input files, settings, statistics) for "
                   "`tamp validate` and `tamp replay`; default: none.")
@click.option("--trace", is_flag=True, default=False, help="With -o, also record the state after every step.")
@click.option("--strict", is_flag=True, default=False, help="Treat the checker's warnings as errors.")
@click.option("--keep-irrelevant", is_flag=True, default=False,
              help="Search the whole grounded task, also the facts and actions that cannot help reach the goal.")
# planning with streams
@click.option("--algorithm", type=click.Choice(sorted(ALGORITHMS)), default=None,
              help="Plan with streams (PDDLStream), with this algorithm (default focused when a "
                   "stream file is found next to the domain).")
@click.option("--streams", default=None, metavar="FILE.py|MODULE",
              help="The stream code (default: streams.py next to the domain).")
@click.option("--stream-file", default=None, type=click.Path(exists=True, dir_okay=False),
              help="The stream declarations (default: stream.pddl next to the domain).")
@click.option("--tau", type=click.FloatRange(min=0, min_open=True), default=1.0, show_default=True,
              help="Adaptive algorithm: a binding that failed n times is sampled with p ~ exp(-n / tau).")
@click.option("--max-samples", type=click.IntRange(min=1), default=None, metavar="N",
              help="Stop after N stream calls.")
@click.option("--explain", is_flag=True, default=False, help="Print the skeletons tried and per-stream statistics.")
@click.option("--anytime", is_flag=True, default=False,
              help="Plan with streams: after the first plan, search on for cheaper ones (each search bounded by "
                   "the best cost so far) until --time-limit or --max-samples; each better plan is reported "
                   "when found and kept in --plan-file.")
@click.option("--motion-planner", default=None, metavar="NAME[(KEY=VALUE,...)]",
              help="Robot problems: the motion streams' planner, one of OMPL's geometric planners (default "
                   "rrtconnect; rrt, rrtstar, prm, bitstar, kpiece1 ...) or a trajectory optimiser from the "
                   "straight line (chomp, stomp, trajopt), with its parameters if wanted: "
                   "'trajopt(iterations=50,margin=0.02)'; `tamp planners` lists them and their parameters.")
@click.option("--smooth", default=None, metavar="OPTIMISER[(KEY=VALUE,...)]",
              help="Robot problems: refine each sampled motion with a trajectory optimiser (chomp, stomp, "
                   "trajopt; parameters as for --motion-planner); a motion it cannot free stays as sampled.")
@click.option("--motion-time", type=click.FloatRange(min=0, min_open=True), default=None, metavar="SECONDS",
              help="Robot problems: the time limit of one motion query (default 2).")
@click.option("--gui", is_flag=True, default=False,
              help="Robot problems: show the pybullet world while planning (needs a display).")
# learned models (tamp learn, docs/learning.md)
@click.option("--sampler", "sampler_model", default=None, type=click.Path(exists=True, dir_okay=False),
              metavar="MODEL.json",
              help="Robot problems: draw grasps and placements from this learned sampler model first, then "
                   "from the streams' own samplers (`tamp learn RUN.mcap ... -o MODEL.json`).")
@llm_options
def command(domain, problem, planner, heuristics, lazy, weight, preferred, time_limit, memory_limit, seed,
            quiet, as_json, plan_file, run_file, trace, strict, keep_irrelevant, algorithm, streams, stream_file, tau,
            max_samples, explain, anytime, motion_planner, smooth, motion_time, gui, sampler_model, llm) -> int:
    """Find a plan for PROBLEM of DOMAIN.

    On a terminal: the numbered plan and a statistics table. On a pipe or a file (or with -q):
    stdout is the plan in IPC format, the text --plan-file writes, and the statistics go to
    stderr, so `tamp plan D P > plan.txt && tamp validate D P plan.txt` works.

    \b
    Examples:
      tamp plan domain.pddl p01.pddl                         # lama-first
      tamp plan domain.pddl p01.pddl -p astar -H lmcut       # optimal
      tamp plan domain.pddl p01.pddl -p gbfs -H hff --lazy --preferred
      tamp plan domain.pddl p01.pddl -p 'wastar(hff, w=3)'   # or FD style: 'eager_wastar([ff()], w=3)'
      tamp plan domain.pddl p01.pddl -p lama --time-limit 60 --plan-file sas_plan
      tamp plan domain.pddl p01.pddl > plan.txt && tamp validate domain.pddl p01.pddl plan.txt
      tamp plan domain.pddl p01.pddl --json | jq .cost
      tamp plan examples/kitchen/domain.pddl examples/kitchen/problem.pddl -o run.mcap
      tamp plan examples/kitchen/domain.pddl examples/kitchen/problem.pddl --motion-planner prm
      tamp plan examples/kitchen/domain.pddl examples/kitchen/problem.pddl --smooth trajopt
      tamp plan examples/kitchen/domain.pddl examples/kitchen/problem.pddl --anytime --time-limit 30
      tamp plan examples/blocked/domain.pddl examples/blocked/problem.pddl --sampler model.json
      tamp plan domain.pddl p05.pddl -p gbfs -H 'learned(model=h.json)'
    """
    from ..lang.detect import is_hddl
    from ..lang.errors import UsageError
    from ..search.limits import parse_memory
    from .error_handling import supervise
    from .plan_output import PlanOutput

    memory_bytes = parse_memory(memory_limit) if memory_limit is not None else None
    refuse_overwriting({"--plan-file": plan_file, "-o": run_file},
                       plan_input_files(domain, problem, streams, stream_file))
    hddl = is_hddl(domain) or is_hddl(problem)
    # An HTN plan runs Python only (parsing, grounding, the planners; htn-gbfs's heuristic is one
    # short call into C per network), which the alarm interrupts: a time limit alone needs no
    # supervising process there, whose fork every plan would pay (docs/performance.md)
    supervise(None if hddl else time_limit, memory_bytes)

    extra_options: dict = {}        # search options only an expression can set (cost_type, boost, ...)
    if "(" in planner:              # an expression: astar(lmcut())
        planner, heuristics, lazy, weight, preferred, extra_options = _from_expression(
            planner, heuristics, lazy, weight, preferred)
    search_options = dict(lazy=lazy or None, weight=weight, preferred=preferred, **extra_options)
    output = PlanOutput(plan_file, run_file, quiet, as_json)

    if not hddl:    # `-p llm(...)` reads as any search expression; the HTN planners have no registry
        from ..search.registry import registry
        from .llm_options import register_llm_planner

        register_llm_planner(registry())
    with_streams = not hddl and wants_streams(domain, algorithm, streams, stream_file)
    if anytime and not with_streams:
        raise UsageError("--anytime: only for planning with streams; classical search has anytime planners "
                         "of its own (-p lama)")
    if anytime and time_limit is None and max_samples is None:
        raise UsageError("--anytime needs --time-limit (or --max-samples): it searches for cheaper plans "
                         "until one of them ends the run")
    if hddl:
        from ..htn.planners import takes_seed
        from .htn_plan import plan_htn

        htn_planner = "auto" if planner == DEFAULT_PLANNER else planner
        ignored = [flag for flag, given in (("--heuristic", heuristics), ("--lazy", lazy), ("--weight", weight),
                                            ("--preferred", preferred is not None),
                                            ("--seed", seed is not None and not takes_seed(htn_planner)),
                                            ("--keep-irrelevant", keep_irrelevant),
                                            *((f"{k}=", True) for k in extra_options))
                   if given]
        if ignored:
            raise UsageError(f"{', '.join(ignored)}: only for classical and stream planning, not for the HTN "
                             f"planner {htn_planner} (`tamp planners`)"
                             + ("; of the HTN planners htn-dfs-random takes --seed, and auto, whose last planner "
                                "it is" if "--seed" in ignored else ""))
        result = plan_htn(domain, problem, output, planner=htn_planner, time_limit=time_limit,
                          memory_bytes=memory_bytes, strict=strict, trace=trace, seed=seed)
    elif with_streams and planner == "saycan":
        if anytime:
            raise UsageError("--anytime: not with -p saycan, which asks a language model for one plan")
        from .saycan_plan import plan_saycan_in_scene      # a robot problem: SayCan over the scene's skills

        result = plan_saycan_in_scene(domain, problem, output, llm, seed, explain)
    elif with_streams:
        from .stream_plan import plan_with_streams

        result = plan_with_streams(
            domain, problem, output, algorithm=algorithm, streams=streams, stream_file=stream_file,
            planner=None if planner == DEFAULT_PLANNER else planner, heuristics=heuristics, seed=seed,
            time_limit=time_limit, memory_limit=memory_bytes, max_samples=max_samples, tau=tau, explain=explain,
            strict=strict, search_options=search_options, anytime=anytime,
            geometry=dict(motion_planner=motion_planner, smooth=smooth, motion_time=motion_time, gui=gui),
            sampler_model=sampler_model)
    else:
        robot_flags = [f for f, v in (("--motion-planner", motion_planner), ("--smooth", smooth),
                                      ("--motion-time", motion_time), ("--gui", gui),
                                      ("--sampler", sampler_model)) if v]
        if robot_flags:
            raise UsageError(f"{', '.join(robot_flags)}: only for robot problems (streams with a scene); "
                             f"{domain} is a classical problem")
        from .classical_plan import plan_classical

        result = plan_classical(domain, problem, output, planner=planner, heuristics=heuristics,
                                search_options=search_options, seed=seed, time_limit=time_limit,
                                memory_limit=memory_limit, memory_bytes=memory_bytes, strict=strict,
                                keep_irrelevant=keep_irrelevant, trace=trace, llm=llm,
                                explain=explain)
    return output.write(result)


def plan_input_files(domain, problem, streams, stream_file) -> list[str]:
    """The files `tamp plan` may read: its arguments, and the stream files next to the domain."""
    import os

    from ..streams.file_names import CODE_FILE_NAMES, STREAM_FILE_NAMES

    folder = os.path.dirname(domain)
    return [domain, problem, *(f for f in (streams, stream_file) if f and os.path.isfile(f)),
            *(os.path.join(folder, name) for name in (*STREAM_FILE_NAMES, *CODE_FILE_NAMES))]


def wants_streams(domain: str, algorithm: str | None, streams: str | None, stream_file: str | None) -> bool:
    """Plan with streams when asked to, or when the convention's stream file and code are next to the domain."""
    from ..streams.file_names import stream_files_next_to

    return bool(algorithm or streams or stream_file) or stream_files_next_to(domain)


def _from_expression(expression, heuristics, lazy, weight, preferred):
    """-p 'astar(lmcut())' -> the planner, heuristics, the flags' values and the other options."""
    from ..lang.errors import UsageError
    from ..search.spec import parse_planner

    spec = parse_planner(expression)
    if heuristics:
        raise UsageError(f"--heuristic: {expression!r} names its heuristics already")
    options = dict(spec.options)
    for key, flag in (("lazy", lazy or None), ("weight", weight), ("preferred", preferred)):
        if key in options and flag is not None and flag != options[key]:
            raise UsageError(f"--{key} contradicts {key}= in --planner")
    return (spec.planner, spec.heuristics, options.pop("lazy", lazy), options.pop("weight", weight),
            options.pop("preferred", preferred), options)
