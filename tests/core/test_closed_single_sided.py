"""Closed single-sided surfaces (an immersed Klein bottle, a projective plane), which no
embedded test surface reaches: their topology holds under renumbering, rotated corners
and flipped faces, and through subdivision; the half-edges pass their invariant check;
and the two-sided offset is one closed orientable shell, the orientation double cover
(χ twice the surface's: a torus round the Klein bottle, a sphere round the plane)."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from blender_manifold_addon.core.mesh import PolyMesh
from blender_manifold_addon.core.pipeline import build
from blender_manifold_addon.core.topology import classify
from blender_manifold_addon.core.validate import validate

from . import surfaces
from .strategies import face_flips

CLOSED = {"klein 16×9": lambda: surfaces.klein_bottle(16, 9),
          "klein 10×5": lambda: surfaces.klein_bottle(10, 5),
          "plane 4": lambda: surfaces.projective_plane(4),
          "plane 6": lambda: surfaces.projective_plane(6)}


def renumbered(mesh, rng, flips):
    """The same surface with vertices and faces in another order, each face's
    corners rotated, and the faces ``flips`` marks wound the other way."""
    faces = mesh.flipped(flips).faces()
    order = rng.permutation(mesh.n_vertices)
    new_index = np.empty_like(order)
    new_index[order] = np.arange(len(order))
    faces = [faces[k] for k in rng.permutation(len(faces))]
    faces = [list(np.roll([new_index[v] for v in f], rng.integers(len(f)))) for f in faces]
    return PolyMesh.from_faces(mesh.vertices[order], faces)


def summary(mesh):
    he, _ = validate(mesh)
    he.check()
    s = classify(he).summary()
    return s["components"], s["euler"], s["borders"], s["sides"], s["genus"]


@settings(max_examples=30, deadline=None)
@given(st.sampled_from(sorted(CLOSED)), st.integers(0, 2 ** 32 - 1), st.data())
def test_topology_ignores_numbering_corners_and_winding(name, seed, data):
    surface = CLOSED[name]()
    flips = data.draw(face_flips(surface.mesh.n_faces))
    mesh = renumbered(surface.mesh, np.random.default_rng(seed), flips)
    assert summary(mesh) == (1, surface.euler, 0, 1, surface.genus)


@pytest.mark.parametrize("name", sorted(CLOSED))
@pytest.mark.parametrize("levels", [1, 2])
def test_subdivision_keeps_the_topology(name, levels):
    surface = CLOSED[name]()
    result = build(surface.mesh, levels, None)
    result.surface.he.check()
    assert summary(result.surface.mesh()) == (1, surface.euler, 0, 1, surface.genus)


@pytest.mark.parametrize("name", sorted(CLOSED))
def test_the_offset_is_the_orientation_double_cover(name):
    surface = CLOSED[name]()
    solid = build(surface.mesh, 1, 0.02, check=False).solid.mesh
    components, euler, borders, sides, _ = summary(solid)
    assert (components, euler, borders, sides) == (1, 2 * surface.euler, 0, 2)
