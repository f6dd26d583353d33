"""A feature parameter written as text (``batch --set``): numbers within range kept,
others clamped with a warning, anything else refused with a reason."""

import pytest
from hypothesis import given, strategies as st

from blender_manifold_addon.generators import KINDS

PARAMS = [(kind, p) for kind in KINDS.values() for p in kind.params]


@given(st.sampled_from(PARAMS), st.floats(allow_nan=False, allow_infinity=False))
def test_a_finite_number_is_clamped_into_range(kind_param, value):
    kind, param = kind_param
    if param.integer:
        value = float(round(max(min(value, 1e12), -1e12)))
    got, warning = kind.parse(param.name, repr(value))
    assert param.min <= got <= param.max
    assert (warning is None) == (got == value)


@pytest.mark.parametrize("text", ["inf", "-inf", "nan", "1e400", "-1e400"])
@pytest.mark.parametrize("kind, param", PARAMS[:3] + [next((k, p) for k, p in PARAMS if p.integer)])
def test_non_finite_numbers_are_refused(kind, param, text):
    with pytest.raises(ValueError, match="not a finite number"):
        kind.parse(param.name, text)


def test_text_that_is_no_number_is_named():
    kind, param = PARAMS[0]
    with pytest.raises(ValueError, match="'twelve' is not a number"):
        kind.parse(param.name, "twelve")
