"""Issue 12: ``HalfEdges.check`` holds on every control mesh and level, and
each level's child connectivity, made by formula, equals the connectivity
rebuilt from its faces."""

import numpy as np
import pytest
from hypothesis import given, settings

from blender_manifold_addon.core.mesh import HalfEdges
from blender_manifold_addon.core.subdivide import refine, subdivide
from blender_manifold_addon.core.validate import validate

from . import strategies, surfaces


def same_connectivity(made, rebuilt):
    assert np.array_equal(made.vert, rebuilt.vert)
    assert np.array_equal(made.next, rebuilt.next) and np.array_equal(made.face, rebuilt.face)
    assert np.array_equal(made.twin, rebuilt.twin)
    assert np.array_equal(made.same_dir, rebuilt.same_dir)
    # edges are the same sets of half-edges, whatever their numbers
    pairs = np.unique(np.stack([made.edge, rebuilt.edge], axis=1), axis=0)
    assert len(pairs) == made.n_edges == rebuilt.n_edges
    assert np.array_equal(made.edge_border[made.edge], rebuilt.edge_border[rebuilt.edge])
    assert made.quads == rebuilt.quads


@given(strategies.any_surfaces(), strategies.face_flips(10 ** 4))
@settings(max_examples=25, deadline=None)
def test_each_level_equals_its_faces_rebuilt(surface, flips):
    mesh = surface.mesh.flipped(flips[:surface.mesh.n_faces])
    he, sides = validate(mesh)
    he.check()
    level = subdivide(mesh, he, sides, 0)
    for _ in range(2):
        level = refine(level)
        level.he.check()
        same_connectivity(level.he, HalfEdges.build(level.mesh()))


@pytest.mark.parametrize("breakage", ["twin", "next", "edge", "same_dir"])
def test_check_names_a_broken_invariant(breakage):
    he, _ = validate(surfaces.twisted_ring(1).mesh)
    setattr(he, breakage, getattr(he, breakage).copy())
    arr = getattr(he, breakage)
    if breakage == "same_dir":
        arr[0] = not arr[0]
    else:
        arr[0], arr[1] = arr[1], arr[0]
    with pytest.raises(ValueError, match="half-edges: "):
        he.check()
