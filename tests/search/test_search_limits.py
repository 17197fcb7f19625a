"""Limits, interruption and the plugin protocol: the search stops cleanly and keeps what it found."""
import pytest

import planning_tasks as pt
from tampcli import exitcodes
from tampcli.search.registry import Capabilities, Registry, registry
from tampcli.search import Status, solve
from tampcli.search.limits import limits, parse_memory, release
from tampcli.search.result import SearchResult


def switches(n: int = 22):
    """2^n reachable states and an unreachable goal: a blind search takes far longer than the limit."""
    b = pt.Builder("switches")
    for i in range(n):
        b.action(f"on s{i}", [], [f"on s{i}"], pre_neg=[f"on s{i}"])
        b.action(f"off s{i}", [f"on s{i}"], [], [f"on s{i}"])
    b.action("win", ["on s0", "never"], ["won"])
    b.fact("never")
    return b.build([], ["won"], goal_neg=["on s1"])


def test_time_limit_stops_the_search():
    task = switches()
    with limits(time_limit=0.3):
        result = solve(task, "astar", ("blind",))
    assert result.status is Status.OUT_OF_TIME
    assert result.exit_code == exitcodes.OUT_OF_TIME
    assert result.plan is None and result.statistics.expanded > 0


def test_time_limit_of_one_call():
    result = solve(switches(), "astar", ("blind",), time_limit=0.3)
    assert result.status is Status.OUT_OF_TIME


def test_nested_limits_keep_the_outer_deadline():
    import time

    from tampcli.search.limits import OutOfTime

    with pytest.raises(OutOfTime):
        with limits(time_limit=0.4) as outer:
            with limits(time_limit=0.05) as inner:    # the earlier: its own alarm
                with pytest.raises(OutOfTime):
                    time.sleep(2)
            assert inner.rang and not outer.rang
            with limits(time_limit=30) as later:       # the outer one comes first: no alarm of its own
                pass
            assert not later.rang
            time.sleep(2)                              # the outer alarm was set again for what was left
    assert outer.rang


def test_an_alarm_while_a_stopped_search_frees_its_tables_is_let_pass():
    # freeing a large search's tables takes seconds; the alarm that rings meanwhile must not
    # take the counts the search is about to return
    import time

    class SlowToFree(list):
        def clear(self):
            time.sleep(2.0)         # the alarm's handler runs inside it, as in a long free

    with limits(0.05) as alarm:
        release(SlowToFree(), [1, 2])
        returned = "the counts"
    assert alarm.rang and returned == "the counts"
    emptied = [1, 2]
    release(emptied, {3: 4})
    assert emptied == []


def test_memory_sizes():
    assert parse_memory("4G") == 4 * 1024 ** 3
    assert parse_memory("500M") == parse_memory("500") == 500 * 1024 ** 2
    assert parse_memory("1.5GiB") == int(1.5 * 1024 ** 3)
    with pytest.raises(ValueError):
        parse_memory("lots")


def test_memory_error_becomes_out_of_memory(monkeypatch):
    reg = registry()

    def hungry(ctx):
        raise MemoryError()

    monkeypatch.setitem(reg.entries, "test-hungry", reg.entries["bfs"].__class__(
        "search", "test-hungry", "raises MemoryError", hungry, heuristics=(0, 0)))
    result = solve(pt.gripper(2), "test-hungry")
    assert result.status is Status.OUT_OF_MEMORY and result.exit_code == exitcodes.OUT_OF_MEMORY


def test_interrupt_keeps_the_best_plan_found(monkeypatch):
    task = pt.gripper(2)
    reference = solve(task, "bfs").plan

    def anytime_then_ctrl_c(ctx):
        ctx.report_plan(list(reference))
        raise KeyboardInterrupt

    reg = registry()
    monkeypatch.setitem(reg.entries, "test-interrupted", reg.entries["bfs"].__class__(
        "search", "test-interrupted", "reports a plan, then is interrupted", anytime_then_ctrl_c,
        heuristics=(0, 0)))
    result = solve(task, "test-interrupted")
    assert result.status is Status.INTERRUPTED
    assert result.plan == reference
    assert result.exit_code == exitcodes.SUCCESS            # a plan was found before Ctrl-C


def test_plugins_join_through_entry_points(monkeypatch):
    import importlib.metadata

    calls = []

    def register(reg):
        calls.append(reg)
        reg.add_heuristic("test-zero", "always 0", "tampcli.search.heuristics.blind:Blind", Capabilities(admissible=True))

        def first_plan(ctx):
            result = solve(ctx.task, "bfs")
            return SearchResult(Status.SOLVED, result.plan, ctx.report_plan(result.plan))

        reg.add_search("test-bfs", "breadth-first, by a plugin", first_plan, heuristics=(0, 1))
        reg.add_configuration("test-config", "A* with test-zero", "astar", ("test-zero",))

    def broken(reg):
        raise RuntimeError("plugin bug")

    class EntryPoint:
        def __init__(self, name, target):
            self.name, self.value, self.target = name, f"tests:{name}", target

        def load(self):
            return self.target

    monkeypatch.setattr(importlib.metadata, "entry_points",
                        lambda group: [EntryPoint("good", register), EntryPoint("bad", broken)] if group == "tamp.planners"
                        else [])
    reg = Registry()
    reg.load_plugins()
    assert calls == [reg]
    assert reg.get("test-zero").origin.startswith("plugin good")
    assert any("plugin bug" in message for message in reg.plugin_errors)
    search, heuristics, options = reg.resolve("test-config")
    assert search.name == "astar" and [h.name for h in heuristics] == ["test-zero"]
    assert reg.configuration_capabilities(reg.get("test-config")).optimal
    with pytest.raises(ValueError, match="already registered"):
        reg.add_heuristic("test-zero", "again", "x:y")
    # a name the broken plugin would have added: the lookup says the plugin failed, and why
    from tampcli.lang.errors import UsageError

    with pytest.raises(UsageError, match=r"unknown planner 'bad-config'(.|\n)*plugin 'bad' .* failed to load: plugin bug"):
        reg.get("bad-config", ("search", "configuration"))


def test_the_collector_is_paused_inside_the_block_and_as_it_was_after():
    import gc

    from tampcli.search.limits import collector_paused

    assert gc.isenabled()
    try:
        with collector_paused():
            assert not gc.isenabled()
            raise KeyError("a search that fails")
    except KeyError:
        pass
    assert gc.isenabled()
    gc.disable()
    try:
        with collector_paused():
            pass
        assert not gc.isenabled()       # off before: left off
    finally:
        gc.enable()
