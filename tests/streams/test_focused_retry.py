"""The focused algorithm after a failed skeleton: first the plan over the values made (everything
called disabled), then the instances behind the failed calls back, then everything back."""
from __future__ import annotations

from types import SimpleNamespace

from tampcli.streams import focused
from tampcli.streams.instances import instance_key
from tampcli.streams.values import Origin, Value


class FakeRun:
    """Enough of a Run for `focused`: `find_skeleton` answers from a script and notes which of the
    instances were usable at each search."""

    def __init__(self, instances, origins, found):
        self.instances = instances
        self.ev = SimpleNamespace(origins=origins, instances={instance_key(*k): v for k, v in instances.items()})
        self.found = list(found)          # per search: a skeleton was found?
        self.usable_at_each_search = []
        self.limit = 0

    def initial_limit(self):
        return 3

    def stop_reason(self):
        return None

    def find_skeleton(self, limit, usable, budgeted=False):
        self.usable_at_each_search.append({name for (name, _), inst in self.instances.items() if usable(inst)})
        return ("skeleton" if self.found.pop(0) else None), SimpleNamespace(cut=False)


def _scene(monkeypatch, found):
    """Three instances: `pose` made the input of `test`, whose call fails; `other` is unrelated.
    The first skeleton calls all three and fails at `test`; the second one is solved."""
    pose = SimpleNamespace(inputs=())
    test = SimpleNamespace(inputs=(Value("p1", 0.5, Origin("pose", (), 0, 1)),))
    other = SimpleNamespace(inputs=())
    instances = {("pose", ()): pose, ("test", ("p1",)): test, ("other", ()): other}
    run = FakeRun(instances, {"p1": [Origin("pose", (), 0, 1)]}, found)
    attempts = iter([(None, [test]), ("solution", [])])

    def attempt(run, skeleton, disabled):
        disabled.update(id(i) for i in (pose, test, other))
        return next(attempts)

    monkeypatch.setattr(focused, "attempt", attempt)
    return run


def test_the_instances_behind_a_failed_call_come_back_before_the_others(monkeypatch):
    run = _scene(monkeypatch, found=[True, False, True])
    assert focused.focused(run) == "solution"
    first, all_disabled, behind_failure = run.usable_at_each_search
    assert first == {"pose", "test", "other"}
    assert all_disabled == set()
    assert behind_failure == {"pose", "test"}


def test_everything_comes_back_when_the_instances_behind_the_failure_are_not_enough(monkeypatch):
    run = _scene(monkeypatch, found=[True, False, False, True])
    assert focused.focused(run) == "solution"
    assert run.usable_at_each_search[2:] == [{"pose", "test"}, {"pose", "test", "other"}]
