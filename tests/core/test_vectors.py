"""The print checks' row lengths and boxes are numpy's to the last bit: a
verdict must not move when a faster sum replaces ``np.linalg.norm``, or a
column-wise reduction ``min(axis=0)``."""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from blender_manifold_addon.core.vectors import column_bounds, row_norms

finite = st.floats(-1e150, 1e150, allow_nan=False, allow_subnormal=True)


@given(st.lists(st.tuples(finite, finite, finite), min_size=1, max_size=40),
       st.integers(1, 3))
def test_row_norms_are_numpys_bit_for_bit(rows, stride):
    x = np.array(rows, float)[::stride]  # strided rows too, as gathers and slices give
    assert row_norms(x).tobytes() == np.linalg.norm(x, axis=1).tobytes()


def test_row_norms_of_many_rows_at_every_scale():
    rng = np.random.default_rng(7)
    for scale in (1e-300, 1e-3, 1.0, 1e6, 1e150):
        x = rng.normal(size=(10_007, 3)) * scale
        assert row_norms(x).tobytes() == np.linalg.norm(x, axis=1).tobytes()


@given(st.lists(st.lists(finite, min_size=2, max_size=2), min_size=1, max_size=40),
       st.integers(1, 3))
def test_column_bounds_are_numpys_min_and_max(rows, stride):
    x = np.array(rows, float)[::stride]
    lo, hi = column_bounds(x)
    assert lo.tobytes() == x.min(axis=0).tobytes() and hi.tobytes() == x.max(axis=0).tobytes()
    x3 = np.c_[x, -x[:, ::-1]]
    lo, hi = column_bounds(x3)
    assert lo.tobytes() == x3.min(axis=0).tobytes() and hi.tobytes() == x3.max(axis=0).tobytes()
