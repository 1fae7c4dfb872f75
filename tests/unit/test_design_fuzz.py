"""Fuzz the loader: whatever the structure, types and values, only DesignError escapes."""

from __future__ import annotations

from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from podsim.core.errors import DesignError
from podsim.design import Design, Intent, from_dict, to_dict

scalars = st.one_of(
    st.none(), st.booleans(), st.integers(-10**6, 10**6),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12),
    st.sampled_from(["0.8 mm", "26 t", "3 kg", "-1 m", "1e400 m", "nan Pa", "1 m/s", "inf"]),
)
trees = st.recursive(
    scalars,
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner,
                                                                 max_size=4),
    max_leaves=20,
)


def _load(data: Any) -> None:
    try:
        from_dict(data)
    except DesignError:
        pass


@settings(max_examples=150, deadline=None, derandomize=True)
@given(trees)
def test_random_structures(data: Any) -> None:
    _load(data)


@pytest.mark.parametrize("which", ["intent", "design"])
@settings(max_examples=120, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_mutated_preset(intent: Intent, design: Design, which: str, data: st.DataObject) -> None:
    tree = to_dict(intent if which == "intent" else design)
    # Walk to a random node and replace it with a random value.
    node: Any = tree
    for _ in range(data.draw(st.integers(1, 4))):
        if not isinstance(node, dict) or not node:
            break
        key = data.draw(st.sampled_from(sorted(node)))
        child = node[key]
        if isinstance(child, list) and child and data.draw(st.booleans()):
            child = child[data.draw(st.integers(0, len(child) - 1))]
        if isinstance(child, dict) and data.draw(st.booleans()):
            node = child
            continue
        node[key] = data.draw(trees)
        break
    _load(tree)
