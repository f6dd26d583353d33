"""Hypothesis strategies for surfaces of known topology (see ``surfaces``)."""

import numpy as np
from hypothesis import strategies as st

from . import surfaces


@st.composite
def bands_and_holes(draw, max_bands=3, max_holes=2):
    n = draw(st.integers(0, max_bands))
    slots = draw(st.permutations(range(2 * n))) if n else []
    bands = [surfaces.BandSpec(min(slots[2 * i], slots[2 * i + 1]),
                               max(slots[2 * i], slots[2 * i + 1]), draw(st.booleans()))
             for i in range(n)]
    n_holes = draw(st.integers(0, max_holes))
    holes = draw(st.lists(st.integers(0, max(2 * n, 2)), min_size=n_holes, max_size=n_holes,
                          unique=True))
    return bands, holes


@st.composite
def bordered_surfaces(draw):
    """Disks with bands and holes, and twisted rings: every topology with a
    border up to a few handles and cross-caps, orientable or not."""
    if draw(st.integers(0, 4)) == 0:
        return surfaces.twisted_ring(draw(st.integers(0, 3)), around=draw(st.integers(12, 30)))
    bands, holes = draw(bands_and_holes())
    return surfaces.disk_with_bands(bands, holes)


@st.composite
def any_surfaces(draw):
    """Bordered surfaces, closed ones, and unions of two."""
    kind = draw(st.sampled_from(["bordered", "bordered", "bordered", "torus", "sphere", "union"]))
    if kind == "torus":
        return surfaces.torus(draw(st.integers(6, 20)), draw(st.integers(4, 10)))
    if kind == "sphere":
        return surfaces.cube_sphere()
    if kind == "union":
        return surfaces.union(draw(bordered_surfaces()), draw(bordered_surfaces()))
    return draw(bordered_surfaces())


@st.composite
def face_flips(draw, n_faces):
    """A random subset of faces to wind the other way."""
    seed = draw(st.integers(0, 2 ** 32 - 1))
    density = draw(st.sampled_from([0.0, 0.1, 0.5, 1.0]))
    return np.random.default_rng(seed).random(n_faces) < density
