"""Axiom layers: negation only reads finished layers, positive recursion stays within one."""
from __future__ import annotations

import pytest

from ground_helpers import load_data
from tampcli.ground import ground


@pytest.mark.parametrize("name", ["network", "equalities", "shapes", "ipc/psr-middle", "ipc/miconic-fulladl"])
def test_every_axiom_reads_lower_layers_negatively_and_no_higher_layer(name):
    task = ground(*load_data(name))
    layer_of: dict[int, int] = {}
    for ax in task.axioms:
        assert layer_of.setdefault(ax.head, ax.layer) == ax.layer   # one layer per derived fact
    assert [ax.layer for ax in task.axioms] == sorted(ax.layer for ax in task.axioms)
    for ax in task.axioms:
        for f in ax.body_neg:
            assert layer_of.get(f, -1) < ax.layer
        for f in ax.body:
            assert layer_of.get(f, -1) <= ax.layer
    assert set(layer_of) == set(task.derived)
