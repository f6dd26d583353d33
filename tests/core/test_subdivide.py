"""Catmull-Clark: topology kept, independent of face winding, textbook rules."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.spatial import cKDTree

from blender_manifold_addon.core.mesh import PolyMesh
from blender_manifold_addon.core.subdivide import subdivide
from blender_manifold_addon.core.topology import classify
from blender_manifold_addon.core.validate import validate

from . import surfaces
from .strategies import any_surfaces, face_flips


def subdivided(mesh, levels, **kw):
    he, sides = validate(mesh)
    return subdivide(mesh, he, sides, levels, **kw)


def match(a, b, scale):
    """Index in ``b`` of the point equal to each point of ``a`` (or fail)."""
    dist, idx = cKDTree(b).query(a)
    assert dist.max() <= 1e-9 * scale, f"points differ by {dist.max():g}"
    assert len(np.unique(idx)) == len(a)
    return idx


@settings(max_examples=40, deadline=None)
@given(any_surfaces(), st.integers(1, 3), st.data())
def test_subdivision_keeps_topology_and_ignores_winding(surface, levels, data):
    flips = data.draw(face_flips(surface.mesh.n_faces))
    plain = subdivided(surface.mesh, levels)
    other = subdivided(surface.mesh.flipped(flips), levels)

    he, _ = validate(plain.mesh())
    got = [(c.euler, c.borders, c.sides) for c in classify(he).components]
    control, _ = validate(surface.mesh)
    want = [(c.euler, c.borders, c.sides) for c in classify(control).components]
    assert sorted(got) == sorted(want)

    scale = np.ptp(surface.mesh.vertices, axis=0).max()
    idx = match(plain.positions, other.positions, scale)
    faces_a = {frozenset(idx[f].tolist()) for f in plain.mesh().faces()}
    faces_b = {frozenset(f) for f in other.mesh().faces()}
    assert faces_a == faces_b
    # the corner sides must describe the same fans either way
    assert len(plain.sides) == len(other.sides)


def test_level_counts():
    """Each level: V' = V + E + F and one quad per corner."""
    m = surfaces.twisted_ring(1, around=10, across=2).mesh
    he, _ = validate(m)
    one = subdivided(m, 1)
    assert one.he.n_vertices == m.n_vertices + he.n_edges + m.n_faces
    assert one.he.n_faces == m.n_corners
    two = subdivided(m, 2)
    assert two.he.n_vertices == one.he.n_vertices + one.he.n_edges + one.he.n_faces
    assert two.he.n_faces == 4 * one.he.n_faces


def test_single_quad_rules():
    """One square: face point at the centre, border edges at midpoints, corners
    on the B-spline of the border (or kept with keep_corners)."""
    quad = PolyMesh.from_faces(np.array([[0, 0, 0], [2, 0, 0], [2, 2, 0], [0, 2, 0.0]]),
                               [[0, 1, 2, 3]])
    lev = subdivided(quad, 1)
    p = lev.positions
    # border vertex (v- + 6 v + v+) / 8
    v = quad.vertices
    assert np.allclose(p[0], (v[1] + 6 * v[0] + v[3]) / 8)
    assert np.allclose(p[4:8].mean(axis=0), [1, 1, 0])
    assert np.allclose(sorted(map(tuple, p[4:8])), sorted([(1, 0, 0), (2, 1, 0), (1, 2, 0), (0, 1, 0)]))
    assert np.allclose(p[8], [1, 1, 0])
    kept = subdivided(quad, 1, keep_corners=True)
    assert np.allclose(kept.positions[:4], quad.vertices)


def test_interior_vertex_rule():
    """A valence-4 interior vertex of a flat grid with a bump: the smooth rule
    (n-2)/n v + Σ edge-neighbours/n² + Σ face points/n²."""
    pts = np.array([[x, y, 0.0] for y in range(3) for x in range(3)])
    pts[4, 2] = 1.0
    faces = [[0, 1, 4, 3], [1, 2, 5, 4], [3, 4, 7, 6], [4, 5, 8, 7]]
    mesh = PolyMesh.from_faces(pts, faces)
    lev = subdivided(mesh, 1)
    fps = np.array([pts[f].mean(axis=0) for f in faces])
    nbs = pts[[1, 3, 5, 7]]
    want = 0.5 * pts[4] + nbs.sum(axis=0) / 16 + fps.sum(axis=0) / 16
    assert np.allclose(lev.positions[4], want)


def test_ngons_and_triangles():
    """A pentagonal pyramid (a pentagon and five triangles): n-gons become n
    quads and the sphere stays a sphere."""
    ang = np.linspace(0, 2 * np.pi, 6)[:-1]
    pts = np.vstack([np.c_[np.cos(ang), np.sin(ang), np.zeros(5)], [[0, 0, 1.0]]])
    faces = [[4, 3, 2, 1, 0]] + [[i, (i + 1) % 5, 5] for i in range(5)]
    lev = subdivided(PolyMesh.from_faces(pts, faces), 2)
    assert lev.he.n_faces == 4 * (5 + 3 * 5)
    he, _ = validate(lev.mesh())
    c = classify(he).components[0]
    assert (c.euler, c.borders, c.sides) == (2, 0, 2)


@pytest.mark.parametrize("sharp", [np.inf, 1.0, 0.5])
def test_crease_pulls_towards_the_edge(sharp):
    """A creased edge is subdivided like a border: its edge points are the
    midpoints for sharpness >= 1, partway for a semi-sharp crease."""
    m = surfaces.torus(8, 6).mesh
    he, sides = validate(m)
    crease = np.zeros(he.n_edges)
    crease[0] = sharp
    smooth = subdivide(m, he, sides, 1)
    creased = subdivide(m, he, sides, 1, creases=crease)
    a, b = he.edge_verts[0]
    mid = 0.5 * (m.vertices[a] + m.vertices[b])
    e_s = smooth.positions[m.n_vertices]
    e_c = creased.positions[m.n_vertices]
    w = min(sharp, 1.0)
    assert np.allclose(e_c, (1 - w) * e_s + w * mid)
