"""A report's plots, with matplotlib (the `plot` extra): solved runs over time per configuration
(a "cactus" plot), each problem's time under two configurations against each other, the time by
problem size of generated problems, and an HTML page with the tables and the plots. Each is
returned as bytes or text; the command writes the files.
"""
from __future__ import annotations

import html
import io
import statistics

from .report import Report

CACTUS = "cactus.png"
SCATTER = "scatter.png"
SIZES = "sizes.png"
PAGE = "index.html"


def have_matplotlib() -> bool:
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        return False
    return True


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")           # files only: no display, whatever the user's default backend
    import matplotlib.pyplot as plt
    return plt


def _png(figure) -> bytes:
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=110, bbox_inches="tight")
    _pyplot().close(figure)
    return buffer.getvalue()


def cactus(report: Report) -> bytes:
    plt = _pyplot()
    figure, axes = plt.subplots(figsize=(6.4, 4.2))
    from matplotlib.ticker import MaxNLocator, ScalarFormatter

    for config in report.configs:
        times = report.times(config)
        if times:       # from 0 solved at the first time to all of them at the last
            axes.step([times[0], *times], range(len(times) + 1), where="post", label=config)
    axes.set_xscale("log")
    axes.xaxis.set_major_formatter(ScalarFormatter())
    axes.yaxis.set_major_locator(MaxNLocator(integer=True))
    axes.set_ylim(bottom=0)
    axes.set_xlabel("wall time per run (s)")
    axes.set_ylabel("runs solved within that time")
    axes.grid(True, which="both", alpha=0.3)
    if any(report.times(c) for c in report.configs):
        axes.legend(loc="lower right")
    return _png(figure)


def scatter(report: Report, x: str, y: str) -> bytes:
    """Unsolved problems sit on the frame's edge at the time limit, marked apart."""
    plt = _pyplot()
    limit = report.time_limit or max((t for _, a, b in report.pairs(x, y) for t in (a, b) if t), default=1.0)
    figure, axes = plt.subplots(figsize=(5, 5))
    both, one = [], []
    for _, a, b in report.pairs(x, y):
        (both if a is not None and b is not None else one).append((a or limit, b or limit))
    low = min([t for point in both + one for t in point] + [limit]) / 2
    if both:
        axes.scatter(*zip(*both), s=14, label="both solved")
    if one:
        axes.scatter(*zip(*one), s=18, marker="x", label="one unsolved (at the limit)")
    axes.plot([low, limit], [low, limit], color="grey", linewidth=0.8)
    axes.set_xscale("log")
    axes.set_yscale("log")
    axes.set_xlim(low, limit * 1.3)
    axes.set_ylim(low, limit * 1.3)
    axes.set_xlabel(f"{x}: wall time (s)")
    axes.set_ylabel(f"{y}: wall time (s)")
    axes.grid(True, which="both", alpha=0.3)
    if both or one:
        axes.legend(loc="upper left")
    return _png(figure)


def by_size(report: Report) -> bytes:
    """Per (domain, configuration), every solved run's time at its problem's size and a line through
    the medians, each median marked with the seeds solved there."""
    plt = _pyplot()
    from matplotlib.ticker import FuncFormatter, MaxNLocator, ScalarFormatter

    figure, axes = plt.subplots(figsize=(6.4, 4.2))
    domains = sorted({d for d, _ in report.sizes()})
    for domain in domains:
        for config in report.configs:
            points = [(n, *report.by_size(domain, n, config)) for d, n in report.sizes() if d == domain]
            solved = [(n, runs, times) for n, runs, times in points if times]
            if not solved:
                continue
            label = config if len(domains) == 1 else f"{domain} {config}"
            medians = [statistics.median(times) for _, _, times in solved]
            line, = axes.plot([n for n, _, _ in solved], medians, marker="o", label=f"{label}: median")
            axes.scatter([n for n, _, times in solved for _ in times], [t for _, _, times in solved for t in times],
                         s=10, alpha=0.4, color=line.get_color())
            for (n, runs, times), median in zip(solved, medians):
                axes.annotate(f"{len(times)}/{runs}", (n, median), textcoords="offset points", xytext=(4, 4),
                              fontsize=7, color=line.get_color())
    axes.set_yscale("log")
    axes.yaxis.set_major_formatter(ScalarFormatter())
    # the 2s and 5s between the powers of ten named too: a curve of a few seconds may cross no power
    axes.yaxis.set_minor_formatter(FuncFormatter(lambda t, _: f"{t:g}" if f"{t:g}".lstrip("0.")[:1] in "25" else ""))
    axes.xaxis.set_major_locator(MaxNLocator(integer=True))
    axes.set_xlabel("problem size ({size} of its generator)")
    axes.set_ylabel("wall time of a solved run (s)")
    axes.grid(True, which="both", alpha=0.3)
    if axes.lines:
        axes.legend(loc="upper left")
    return _png(figure)


def page(report: Report, source: str, scatter_pair: tuple[str, str] | None) -> str:
    def table(header, body):
        head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
        rows = "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in row) + "</tr>" for row in body)
        return f"<table><tr>{head}</tr>{rows}</table>"
    parts = [f"<h1>tamp bench: {html.escape(source)}</h1>",
             "<h2>Coverage per domain</h2>", table(*report.coverage_table()),
             "<h2>Scores and time ratios</h2>", table(*report.summary_table()),
             f'<h2>Solved over time</h2><img src="{CACTUS}" alt="cactus plot">']
    if report.sizes():
        parts += ["<h2>Time by problem size</h2>", table(*report.size_table()),
                  f'<img src="{SIZES}" alt="time by problem size">']
    if scatter_pair:
        parts.append(f"<h2>{html.escape(scatter_pair[0])} against {html.escape(scatter_pair[1])}</h2>"
                     f'<img src="{SCATTER}" alt="per-problem time scatter">')
    style = ("body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
             "td,th{border:1px solid #ccc;padding:2px 8px;text-align:right}td:first-child{text-align:left}")
    return (f"<!doctype html><html><head><meta charset='utf-8'><title>tamp bench</title><style>{style}</style>"
            f"</head><body>{''.join(parts)}</body></html>\n")
