"""`tamp bench report`: coverage, scores and time ratios from a results file, and the plots."""
from __future__ import annotations

import json

import pytest
from cli_support import tamp

from tampcli import exitcodes
from tampcli.bench import plots
from tampcli.bench.report import Report, time_score


def row(problem, config, seed=0, status="solved", time=1.0, cost=10, valid=True, limit=100.0):
    return dict(problem=problem, domain=problem.split("/")[0], config=config, seed=seed, status=status,
                wall_time=time, plan_cost=cost if status == "solved" else None,
                valid=valid if status == "solved" else None, time_limit=limit)


ROWS = [
    row("a/p1", "fast", time=1.0, cost=12), row("a/p1", "slow", time=4.0, cost=10),
    row("a/p2", "fast", time=2.0, cost=5), row("a/p2", "slow", status="out-of-time", time=100.0),
    row("b/p1", "fast", seed=0, time=1.0), row("b/p1", "fast", seed=1, status="unsolved", time=3.0),
    row("b/p1", "slow", time=16.0, valid=False),        # an invalid plan does not count
]


def test_coverage_counts_valid_solved_runs_per_domain_with_seeds_as_fractions():
    header, body = Report(ROWS).coverage_table()
    assert header == ["domain", "problems", "fast", "slow"]
    assert body == [["a", "2", "2", "1"], ["b", "1", "0.50", "0"], ["total", "3", "2.50", "1"]]


def test_time_ratios_are_geometric_means_over_the_problems_both_solve():
    header, body = Report(ROWS, baseline="fast").summary_table()
    assert header[4] == "time / fast"
    by_config = {r[0]: r for r in body}
    assert by_config["fast"][4:] == ["1.00", "3"]
    assert by_config["slow"][4:] == ["4.00", "1"]          # a/p1 only: 4.0 / 1.0
    # quality: the best cost over this one's; fast's a/p1 plan costs 12 where slow found 10
    assert by_config["fast"][3] == f"{10 / 12 + 1 + 0.5:.2f}" and by_config["slow"][3] == "1.00"


def test_the_time_score_is_one_within_a_second_and_zero_at_the_limit():
    assert time_score(row("a/p", "c", time=0.5)) == 1.0
    assert time_score(row("a/p", "c", time=10.0)) == pytest.approx(0.5)     # log 10 / log 100
    assert time_score(row("a/p", "c", time=100.0)) == 0.0
    assert time_score(row("a/p", "c", status="out-of-time")) == 0.0


def _results(tmp_path, rows=ROWS):
    path = tmp_path / "results.jsonl"
    path.write_text("".join(json.dumps(r) + "\n" for r in rows))
    return path


def test_the_report_prints_both_tables_and_names_invalid_plans(tmp_path, capsys):
    code, out, _ = tamp(capsys, "bench", "report", _results(tmp_path), "--baseline", "slow")
    assert code == exitcodes.SUCCESS
    assert "coverage" in out and "time / slow" in out and "2.50" in out
    assert "1 plans INVALID (not counted): b/p1 slow seed 0" in out


@pytest.mark.parametrize("args, words", [(["--baseline", "medium"], "--baseline medium: no such configuration"),
                                         (["--scatter", "fast", "x"], "--scatter x: no such configuration")])
def test_an_unknown_configuration_is_a_usage_error(tmp_path, capsys, args, words):
    code, _, err = tamp(capsys, "bench", "report", _results(tmp_path), *args)
    assert code == exitcodes.USAGE_ERROR and words in err and "fast, slow" in err


def test_a_results_file_with_a_broken_line_is_an_input_error(tmp_path, capsys):
    path = tmp_path / "results.jsonl"
    path.write_text('{"problem": "a"}\n' + json.dumps(ROWS[0]) + "\n")
    code, _, err = tamp(capsys, "bench", "report", path)
    assert code == exitcodes.INPUT_ERROR and f"{path}:1: error: not a results row" in err


@pytest.mark.skipif(not plots.have_matplotlib(),
                    reason="matplotlib is not installed: pip install 'tamp[plot]' (make test installs it)")
def test_plots_are_pngs_and_a_page_that_shows_them(tmp_path, capsys):
    folder = tmp_path / "plots"
    code, out, _ = tamp(capsys, "bench", "report", _results(tmp_path), "--plot", folder)
    assert code == exitcodes.SUCCESS
    for name in (plots.CACTUS, plots.SCATTER):
        assert (folder / name).read_bytes().startswith(b"\x89PNG\r\n\x1a\n")
    page = (folder / plots.PAGE).read_text()
    assert f'src="{plots.CACTUS}"' in page and f'src="{plots.SCATTER}"' in page and "<td>2.50</td>" in page


def test_without_matplotlib_the_plots_are_skipped_and_said_so(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(plots, "have_matplotlib", lambda: False)
    folder = tmp_path / "plots"
    code, out, err = tamp(capsys, "bench", "report", _results(tmp_path), "--plot", folder)
    assert code == exitcodes.SUCCESS and "coverage" in out
    assert "plots skipped: matplotlib is not installed" in err and not folder.exists()


SIZED = [dict(row("fam/n1", "fast", time=1.0), size=1), dict(row("fam/n1", "fast", seed=1, time=3.0), size=1),
         dict(row("fam/n2", "fast", time=8.0), size=2),
         dict(row("fam/n2", "fast", seed=1, status="out-of-time", time=100.0), size=2),
         dict(row("fam/n2", "slow", time=50.0, valid=False), size=2)]


def test_generated_problems_are_tabled_by_size_with_the_seeds_solved_and_their_times():
    report = Report(ROWS + SIZED)
    assert report.sizes() == [("fam", 1), ("fam", 2)]
    header, body = report.size_table()
    assert header[:5] == ["domain", "size", "fast solved", "fast median s", "fast worst s"]
    assert body == [["fam", "1", "2/2", "2.00", "3.00", "0/0", "-", "-"],
                    ["fam", "2", "1/2", "8.00", "8.00", "0/1", "-", "-"]]     # the invalid plan is unsolved
    assert Report(ROWS).sizes() == []


@pytest.mark.skipif(not plots.have_matplotlib(),
                    reason="matplotlib is not installed: pip install 'tamp[plot]' (make test installs it)")
def test_generated_problems_get_the_time_by_size_plot_and_table(tmp_path, capsys):
    folder = tmp_path / "plots"
    code, out, _ = tamp(capsys, "bench", "report", _results(tmp_path, ROWS + SIZED), "--plot", folder)
    assert code == exitcodes.SUCCESS and "time by problem size" in out
    assert (folder / plots.SIZES).read_bytes().startswith(b"\x89PNG\r\n\x1a\n")
    assert f'src="{plots.SIZES}"' in (folder / plots.PAGE).read_text()
    code, out, _ = tamp(capsys, "bench", "report", _results(tmp_path), "--plot", folder / "none")
    assert "time by problem size" not in out and not (folder / "none" / plots.SIZES).exists()
