"""Vertex stars (``core.stars``): each vertex's row holds exactly its corners, so sums
along the rows equal sums scattered over the corners, for any surface, winding and
numbering; the subdivision's rings weigh each edge neighbour once and each face point
once, as the smooth vertex rule sums them over edges and faces."""

import numpy as np
from hypothesis import given, settings, strategies as st

from blender_manifold_addon.core.mesh import PolyMesh
from blender_manifold_addon.core import stars as stars_module
from blender_manifold_addon.core.pipeline import build
from blender_manifold_addon.core.stars import row_blocks, stars
from blender_manifold_addon.core.subdivide import _rings
from blender_manifold_addon.core.validate import validate

from . import surfaces
from .strategies import any_surfaces, face_flips


@st.composite
def meshes(draw):
    """Surfaces of every kind, n-gons among them, some faces flipped, vertices renumbered."""
    mesh = draw(st.one_of(any_surfaces().map(lambda s: s.mesh), st.just(surfaces.fan_and_pentagon())))
    mesh = mesh.flipped(draw(face_flips(mesh.n_faces)))
    order = np.random.default_rng(draw(st.integers(0, 2 ** 16))).permutation(mesh.n_vertices)
    new = np.empty_like(order)
    new[order] = np.arange(len(order))
    return PolyMesh(mesh.vertices[order], new[mesh.corner_verts], mesh.face_offsets)


@settings(max_examples=40, deadline=None)
@given(meshes(), st.integers(0, 2 ** 16))
def test_rows_sum_what_a_scatter_over_the_corners_sums(mesh, seed):
    he, _ = validate(mesh)
    values = np.random.default_rng(seed).random(he.n_halfedges)
    summed = np.full(he.n_vertices, np.nan)
    held = []
    for star in stars(he):
        summed[star.vertices] = star.of(values, 0.0).sum(axis=1)
        held.append(star.corner[star.corner >= 0])
    assert np.allclose(summed, np.bincount(he.vert, weights=values, minlength=he.n_vertices))
    held = np.sort(np.concatenate(held))
    assert np.array_equal(held, np.arange(he.n_halfedges))  # every corner once


@settings(max_examples=40, deadline=None)
@given(meshes(), st.integers(0, 2 ** 16))
def test_rings_weigh_every_edge_neighbour_and_face_once(mesh, seed):
    he, _ = validate(mesh)
    rng = np.random.default_rng(seed)
    point, face_point = rng.random(he.n_vertices), rng.random(he.n_faces)
    a, b = he.edge_verts[:, 0], he.edge_verts[:, 1]
    n = he.n_vertices
    expected = (np.bincount(a, weights=point[b], minlength=n)
                + np.bincount(b, weights=point[a], minlength=n)
                + np.bincount(he.vert, weights=face_point[he.face], minlength=n))
    both = np.concatenate([point, face_point])
    got = np.full(n, np.nan)
    for vertices, index, weight in _rings(he):
        got[vertices] = (both[index] * weight).sum(axis=1)
    assert np.allclose(got, expected)


def test_a_regular_mesh_has_one_table_of_width_four():
    he, _ = validate(surfaces.torus(12, 6).mesh)
    [star] = stars(he)
    assert star.vertices == slice(None) and star.corner.shape == (he.n_vertices, 4)


@settings(max_examples=40, deadline=None)
@given(meshes(), st.integers(1, 9))
def test_row_blocks_give_every_row_once_with_its_vertex(mesh, size):
    he, _ = validate(mesh)
    for star in stars(he):
        blocks = list(row_blocks(star.vertices, star.corner, -star.corner, size=size))
        assert all(len(rows) <= size for _, rows, _ in blocks)
        whose = np.arange(he.n_vertices)[star.vertices]
        assert np.array_equal(np.concatenate([np.arange(he.n_vertices)[v] for v, _, _ in blocks]),
                              whose)
        assert np.array_equal(np.concatenate([rows for _, rows, _ in blocks]), star.corner)
        assert np.array_equal(np.concatenate([neg for _, _, neg in blocks]), -star.corner)


@settings(max_examples=20, deadline=None)
@given(meshes(), st.integers(1, 7), st.booleans())
def test_a_solid_thickened_in_blocks_is_the_solid_thickened_whole(mesh, size, even):
    whole = build(mesh, 1, 0.05, even=even, check=False).solid
    before = stars_module.BLOCK
    stars_module.BLOCK = size
    try:
        blocks = build(mesh, 1, 0.05, even=even, check=False).solid
    finally:
        stars_module.BLOCK = before
    assert np.array_equal(blocks.mesh.vertices, whole.mesh.vertices)
    assert np.array_equal(blocks.normals, whole.normals)
    # every point as float32 holds it (what STL files and Blender meshes write)
    points = blocks.mesh.vertices
    assert np.array_equal(points.astype(np.float32).astype(np.float64), points)
    # each vertex's two points lie either side of it along its normal
    surface = build(mesh, 1, check=False).surface.positions
    along = np.einsum("ij,ij->i", points[0::2] - points[1::2], blocks.normals)
    assert np.all(along > 0)
    np.testing.assert_allclose(0.5 * (points[0::2] + points[1::2]), surface, atol=1e-6)
