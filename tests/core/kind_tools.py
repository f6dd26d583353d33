"""Shared helpers for the feature-kind tests."""

import numpy as np
from hypothesis import strategies as st


@st.composite
def param_values(draw, kind, shape_only=False, count_span=12):
    """Overrides across each parameter's whole range, extremes and defaults
    often; counts kept within ``count_span`` of their minimum so examples stay
    quick (left out entirely with ``shape_only``)."""
    out = {}
    for p in kind.params:
        if p.integer:
            if not shape_only:
                out[p.name] = draw(st.integers(int(p.min), int(min(p.max, p.min + count_span))))
        else:
            out[p.name] = draw(st.one_of(st.sampled_from([p.min, p.max, p.default]),
                                         st.floats(p.min, p.max)))
    return out


@st.composite
def values(draw, kind, count_span=12):
    """Every parameter's value (clamped), drawn as ``param_values``."""
    return kind.values(draw(param_values(kind, count_span=count_span)))


def port_points(fm, number):
    """A port's vertex positions in port order."""
    verts = np.flatnonzero(fm.port == number)
    return fm.mesh.vertices[verts[np.argsort(fm.port_index[verts])]]
