"""Each example's stated symmetry (``SYMMETRY``) is the largest group its
built solid has: every element of the group maps the solid onto itself, and
no larger group's generators do (``tests/core/symmetry_fit.py``: the 95th
percentile of the vertices' distances to the surface, so that copies meshed
differently count as the same shape and a misplaced part does not). A
failure names the elements that fail and by how much. Solids are built by
the batch at level 1 (subdividing and thickening keep a symmetry of the
control mesh; validity is tested at the examples' own levels) and read
back from the STL. An example whose group's axes are not the ones
``symmetry`` names (*Whole*: its two-fold axis is horizontal) states them
as ``SYMMETRY_FRAME``, and the solid is measured in those axes."""

import importlib

import numpy as np
import pytest

from test_examples import examples, read_stl

symmetry = importlib.import_module("blender_manifold_addon.assembly.symmetry")
fit = importlib.import_module("tests.core.symmetry_fit")


def solid_of(mesh, frame=None):
    """The solid in the coordinates of its group's axes (``SYMMETRY_FRAME``)."""
    vertices = np.asarray(mesh.vertices, dtype=np.float64)
    if frame is not None:
        vertices = vertices @ np.asarray(frame, dtype=np.float64)
    return fit.Solid(vertices, mesh.corner_verts)


@pytest.fixture(scope="module")
def solids(level_one_stl):
    cache = {}

    def solid(name):
        if name not in cache:
            frame = getattr(examples.module(name), "SYMMETRY_FRAME", None)
            cache[name] = solid_of(read_stl(level_one_stl(name)), frame)
        return cache[name]
    return solid


@pytest.mark.parametrize("name", examples.available())
def test_stated_symmetry_is_the_largest_group_the_solid_has(name, solids):
    solid = solids(name)
    stated = examples.module(name).SYMMETRY
    failing = solid.failing(stated)
    assert not failing, f"{name} is not {stated}: " + "; ".join(m.describe() for m in failing)
    found = solid.largest_group()
    larger = [m.describe() for m in (solid.misfit(g) for g in symmetry.generators(found))]
    assert found == stated, f"{name} has {found}, not only {stated}: " + "; ".join(larger)
