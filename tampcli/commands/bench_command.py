"""`tamp bench`: run a suite, here or on a Dask or Ray cluster, and report on its results file.

    tamp bench SUITE.toml [-o RESULTS.jsonl] [-j N | --dask ADDRESS | --cluster local | --ray ADDRESS]
    tamp bench report RESULTS.jsonl [--plot DIR]

The suite format, the results format and the report's figures are in docs/bench.md.
"""
from __future__ import annotations

import os
from collections import Counter

import click

from .. import exitcodes
from ..console import echo
from .output_path import OutputPath


class BenchGroup(click.Group):
    """`tamp bench SUITE.toml` is `tamp bench run SUITE.toml`: a suite is what one benchmarks most."""

    def parse_args(self, ctx, args):
        if args and args[0] not in self.commands and not args[0].startswith("-"):
            args = ["run", *args]
        return super().parse_args(ctx, args)


@click.group("bench", cls=BenchGroup)
def command():
    """Benchmark planner configurations on a suite of problems; report on the results.

    \b
      tamp bench SUITE.toml                  every (problem, configuration, seed) on the local cores
      tamp bench SUITE.toml --cluster local  the same on a Dask cluster of 2 workers on 127.0.0.1
      tamp bench SUITE.toml --dask tcp://HOST:8786
      tamp bench SUITE.toml --ray HOST:6379        on a Ray cluster (--ray local: a new one on 127.0.0.1)
      tamp bench report RESULTS.jsonl --plot DIR

    docs/bench.md describes the suite file and the results file.
    """


@command.command("run")
@click.argument("suite_file", metavar="SUITE.toml", type=click.Path(exists=True, dir_okay=False))
@click.option("-o", "--output", "results_path", type=OutputPath(), default=None, metavar="RESULTS.jsonl",
              help="The results file; runs already in it are skipped (default: SUITE.jsonl here).")
@click.option("-j", "--jobs", type=click.IntRange(min=1), default=None,
              help="Runs at a time on this machine (default: its cores); with --cluster local or --ray local, "
                   "the workers (default 2).")
@click.option("--dask", "dask_address", metavar="ADDRESS", default=None,
              help="Run on the Dask cluster whose scheduler is there (tcp://host:8786); its workers must see "
                   "the suite's files at the same paths.")
@click.option("--cluster", type=click.Choice(["local"]), default=None,
              help="Start a Dask cluster on 127.0.0.1 for this sweep and run on it.")
@click.option("--ray", "ray_address", metavar="ADDRESS", default=None,
              help="Run on the Ray cluster whose head is there (HOST:6379, or ray://HOST:10001 by Ray Client); "
                   "`local` starts one on 127.0.0.1 for this sweep. Its nodes must see the suite's files at the "
                   "same paths.")
@click.option("--dry-run", is_flag=True, help="List the runs to do, run none.")
def run_command(suite_file, results_path, jobs, dask_address, cluster, ray_address, dry_run):
    """Run every (problem, configuration, seed) of SUITE.toml as its own process under the
    suite's limits, and write one row per run to the results file (JSON lines).

    A repeated call resumes: runs already in the results file are skipped.

    \b
    Exit codes: 0 the sweep ran (whatever the planners' outcomes); 2 bad command line, a
    results file of a changed suite, no cluster, runs the cluster lost; 31 a suite or results
    file that cannot be read; 130 interrupted (the runs that ended are kept).
    """
    from ..bench.results import ResultsFile
    from ..bench.suite import load_suite
    from ..lang.errors import UsageError

    engines = [name for name, given in (("--dask", dask_address), ("--cluster", cluster), ("--ray", ray_address))
               if given]
    if len(engines) > 1:
        raise UsageError(f"give one of --dask ADDRESS, --cluster local, --ray ADDRESS, "
                         f"not {' and '.join(engines)} together")
    suite = load_suite(suite_file)
    results_path = results_path or os.path.splitext(os.path.basename(suite_file))[0] + ".jsonl"
    results = ResultsFile(results_path)
    results.check_definitions(suite.configs, suite.time_limit, suite.memory_limit)
    runs = suite.runs()
    todo = [r for r in runs if not results.done(r.key)]
    echo(f"{suite.name}: {len(suite.problems)} problems x {len(suite.configs)} configurations x "
         f"{len(suite.seeds)} seeds = {len(runs)} runs; {len(runs) - len(todo)} in {results_path} already, "
         f"{len(todo)} to do")
    if dry_run:
        for r in todo:
            echo(f"  {r.problem.name}  {r.config.name}  seed {r.seed}")
        return exitcodes.SUCCESS
    if todo:
        _sweep(todo, results, jobs, dask_address, cluster, ray_address)
    rows = results.finish()
    mine = {r.key for r in runs}
    counts = Counter(row["status"] for row in rows if (row["problem"], row["config"], row["seed"]) in mine)
    invalid = sum(1 for row in rows if row.get("valid") is False)
    echo(", ".join(f"{n} {status}" for status, n in counts.most_common())
         + (f"; {invalid} plans INVALID" if invalid else "")
         + f"; tamp bench report {results_path}")
    return exitcodes.SUCCESS


def _sweep(todo, results, jobs, dask_address, cluster, ray_address) -> None:
    from contextlib import ExitStack

    with ExitStack() as stack:
        if cluster == "local":
            from ..bench.dask_cluster import local_dask_cluster

            dask_address = stack.enter_context(local_dask_cluster(jobs or 2))
        if dask_address:
            from ..bench.dask_cluster import run_dask

            rows = run_dask(todo, dask_address)
        elif ray_address:
            from ..bench.ray_cluster import ray_connection, run_ray

            stack.enter_context(ray_connection(ray_address, jobs or 2))
            rows = run_ray(todo)
        else:
            from ..bench.local import run_local

            rows = run_local(todo, jobs or os.cpu_count() or 1)
        width = len(str(len(todo)))
        try:
            for i, row in enumerate(rows, 1):
                results.add(row)
                valid = {True: "valid", False: "INVALID", None: ""}[row.get("valid")]
                echo(f"[{i:>{width}}/{len(todo)}] {row['problem']}  {row['config']}  seed {row['seed']}: "
                     f"{row['status']} {valid}  {row['wall_time']:.2f} s".rstrip())
        except BaseException:       # Ctrl-C, runs lost on a cluster: the runs that ended are kept, in order
            results.finish()
            raise


@command.command("report")
@click.argument("results_path", metavar="RESULTS.jsonl", type=click.Path(exists=True, dir_okay=False))
@click.option("--baseline", default=None, metavar="CONFIG",
              help="The configuration times are compared with (default: the first by name).")
@click.option("--plot", "plot_dir", type=click.Path(file_okay=False), default=None, metavar="DIR",
              help="Also write cactus.png, scatter.png, sizes.png (generated problems) and index.html there "
                   "(needs matplotlib: the `plot` extra).")
@click.option("--scatter", nargs=2, default=None, metavar="X Y",
              help="The two configurations of the scatter plot (default: the baseline and the next).")
def report_command(results_path, baseline, plot_dir, scatter):
    """Coverage per domain and configuration, the time and quality scores, and each configuration's
    time against the baseline's; with --plot, PNG plots and an HTML page.

    \b
    Exit codes: 0 printed; 2 bad command line (an unknown configuration); 31 a results file
    that cannot be read.
    """
    from rich.console import Console
    from rich.table import Table

    from ..bench.report import Report
    from ..bench.results import read_results
    from ..lang.errors import UsageError

    rows = read_results(results_path)
    if not rows:
        raise UsageError(f"{results_path}: no runs in it yet")
    try:
        report = Report(rows, baseline)
    except KeyError:
        raise UsageError(f"--baseline {baseline}: no such configuration in {results_path} "
                         f"(there are {', '.join(sorted({r['config'] for r in rows}))})") from None
    for name in scatter or ():
        if name not in report.configs:
            raise UsageError(f"--scatter {name}: no such configuration in {results_path} "
                             f"(there are {', '.join(report.configs)})")
    console = Console(highlight=False)
    if not console.is_terminal:
        console.width = 160         # a file or a pipe: rows whole, not folded at 80 columns
    tables = [("coverage", report.coverage_table()), ("scores and time ratios", report.summary_table())]
    if report.sizes():
        tables.append(("time by problem size", report.size_table()))
    for title, (header, body) in tables:
        table = Table(title=title, title_justify="left")
        for i, name in enumerate(header):
            table.add_column(name, justify="left" if i == 0 else "right")
        for i, row in enumerate(body):
            table.add_row(*row, end_section=title == "coverage" and i == len(body) - 2)
        console.print(table)
    invalid = [r for r in rows if r.get("valid") is False]
    if invalid:
        echo(f"{len(invalid)} plans INVALID (not counted): "
             + ", ".join(f"{r['problem']} {r['config']} seed {r['seed']}" for r in invalid[:5])
             + (" ..." if len(invalid) > 5 else ""))
    if plot_dir is not None:
        _plots(report, results_path, plot_dir, scatter)
    return exitcodes.SUCCESS


def _plots(report, results_path, plot_dir, scatter) -> None:
    from ..atomic import write_atomically, write_text_atomically
    from ..bench import plots
    from ..lang.errors import UsageError

    if not plots.have_matplotlib():
        echo("plots skipped: matplotlib is not installed (pip install 'tamp[plot]')", err=True)
        return
    try:
        os.makedirs(plot_dir, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"--plot {plot_dir}: cannot make the folder: {exc.strerror or exc}") from None
    pair = tuple(scatter) if scatter else (
        (report.baseline, next(c for c in report.configs if c != report.baseline)) if len(report.configs) > 1
        else None)
    files = {plots.CACTUS: plots.cactus(report)}
    if pair:
        files[plots.SCATTER] = plots.scatter(report, *pair)
    if report.sizes():
        files[plots.SIZES] = plots.by_size(report)
    for name, data in files.items():
        write_atomically(os.path.join(plot_dir, name), lambda f, data=data: f.write(data))
    write_text_atomically(os.path.join(plot_dir, plots.PAGE), plots.page(report, results_path, pair))
    echo(f"plots: {', '.join(os.path.join(plot_dir, n) for n in [*files, plots.PAGE])}")
