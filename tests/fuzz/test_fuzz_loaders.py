"""Property tests of the user-error boundary over every loader (short budgets; the long run is
``harness.py``): whatever the input, a loader either refuses it with a located user error or accepts
it, and what it accepts renders."""

from __future__ import annotations

import io
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from ruamel.yaml import YAML

sys.path.insert(0, str(Path(__file__).parent))
import harness  # noqa: E402

from facs_engine.errors import DataError  # noqa: E402
from facs_engine.library import KIND_KEYS  # noqa: E402
from facs_engine.yamlio import parse_document, validate  # noqa: E402

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def ctx():
    return harness.Context.make()


@settings(max_examples=80, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 2**31))
def test_mutated_shipped_files_are_refused_located_or_render(ctx, seed):
    outcome, name, detail = harness.check_one(ctx, seed)
    assert outcome in ("refused", "accepted"), f"seed {seed} ({name}): {outcome}\n{detail}"


scalars = st.one_of(
    st.none(), st.booleans(), st.integers(-(10**20), 10**20), st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12), st.sampled_from(["AU12", "L12", "E", "C", "smile", "default", "1e308", ".inf"]),
)
values = st.recursive(scalars, lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8) | st.integers(0, 99), inner, max_size=4), max_leaves=20)


@settings(max_examples=300, deadline=None, derandomize=True)
@given(kind=st.sampled_from(sorted(KIND_KEYS)), fields=st.dictionaries(
    st.sampled_from(["schema_version", "au", "name", "muscles", "rotations", "translations", "expression", "aus",
                     "based_on", "timeline", "fps", "start", "segments", "face", "lattice", "landmarks", "jaw",
                     "components", "description", "subdivision", "neck"]), values, max_size=6))
def test_generated_structures_are_refused_located_or_valid(kind, fields):
    data = {"schema_version": 1, kind: fields.pop(kind, "x"), **fields}
    buf = io.StringIO()
    YAML(typ="safe", pure=True).dump(data, buf)
    try:
        validate(parse_document(buf.getvalue(), "g.yaml"), KIND_KEYS[kind])
    except DataError as exc:
        assert all(str(p).startswith("g.yaml:") for p in exc.problems)
