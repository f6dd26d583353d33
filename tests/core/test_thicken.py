"""Thickening: every surface gives a closed, outward, printable solid of the
genus its surface implies, whatever the winding of its faces."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.spatial import cKDTree

from blender_manifold_addon.core.mesh import PolyMesh
from blender_manifold_addon.core.pipeline import build

from . import surfaces
from .strategies import any_surfaces, face_flips

THIN = 0.04


@settings(max_examples=25, deadline=None)
@given(any_surfaces(), st.integers(1, 2), st.data())
def test_every_solid_passes_the_print_checks(surface, levels, data):
    flips = data.draw(face_flips(surface.mesh.n_faces))
    result = build(surface.mesh.flipped(flips), levels, THIN)
    report = result.report
    assert report.valid, report.problems
    assert report.manifold == "NoError"
    assert report.folds["count"] == 0
    assert report.self_intersections["count"] == 0
    for comp, shell in zip(result.topology.components, report.shells):
        if comp.borders or comp.sides == 1:
            assert shell["genus"] == [1 - comp.euler]
            assert len(shell["volumes"]) == 1 and shell["volumes"][0] > 0
        else:
            assert shell["genus"] == [comp.genus, comp.genus]
    # a thin wall holds about area x thickness of material
    surface_area = np.linalg.norm(result.surface.mesh().vector_areas(), axis=1).sum()
    assert report.volume == pytest.approx(surface_area * THIN, rel=0.05)
    # a vertex normal offset can keep every face's wall at t only where the
    # surface is smooth, which it gets with each level
    assert THIN * (0.7 if levels == 1 else 0.9) <= report.min_wall["value"] <= THIN * 1.01


@settings(max_examples=15, deadline=None)
@given(any_surfaces(), st.data())
def test_solid_does_not_depend_on_face_winding(surface, data):
    flips = data.draw(face_flips(surface.mesh.n_faces))
    a = build(surface.mesh, 1, THIN, intersections=False)
    b = build(surface.mesh.flipped(flips), 1, THIN, intersections=False)
    pa, pb = a.solid.mesh.vertices, b.solid.mesh.vertices
    dist, idx = cKDTree(pb).query(pa)
    assert dist.max() < 1e-9
    tri_a = {frozenset(idx[t].tolist()) for t in a.solid.mesh.faces()}
    tri_b = {frozenset(t) for t in b.solid.mesh.faces()}
    assert tri_a == tri_b
    assert a.report.volume == pytest.approx(b.report.volume, rel=1e-9)


def test_moebius_band_gives_one_solid_of_genus_one():
    result = build(surfaces.twisted_ring(1, around=40).mesh, 2, 0.05)
    r = result.report
    assert r.valid, r.problems
    assert len(r.shells) == 1 and len(r.shells[0]["volumes"]) == 1
    assert r.genus == 1


def test_folds_are_reported_where_the_wall_is_thicker_than_the_bend():
    """A narrow tube (radius 0.2) thickened by 1: the inner sheet turns over."""
    tube = surfaces.torus(24, 8, radius=2.0, tube=0.2).mesh
    result = build(tube, 1, 1.0, intersections=False)
    folds = result.report.folds
    assert not result.report.valid
    assert folds["count"] > 0
    assert folds["worst"]["ratio"] > 1.0
    assert folds["worst"]["radius"] < 0.5


def test_intersections_are_found_between_close_sheets():
    """Two parallel rings 0.05 apart, thickened by 0.2, must collide."""
    ring = surfaces.twisted_ring(0, around=30)
    both = surfaces.union(ring, ring, shift=(0.0, 0.0, 0.05))
    result = build(both.mesh, 1, 0.2)
    assert result.report.self_intersections["count"] > 0
    assert not result.report.valid


@pytest.mark.parametrize("even,expected", [(True, 1.0), (False, np.sqrt(0.5))])
def test_even_thickness_keeps_the_wall_at_a_crease(even, expected):
    """A strip bent by 90° along a line, not subdivided: with even thickness
    the wall perpendicular to each face stays t; along vertex normals it
    thins to t cos 45°."""
    pts = np.array([[x, y, 0.0] for x in (0, 1, 2) for y in (0, 1)], dtype=float)
    pts[4:, 0] = 1.0
    pts[4:, 2] = 1.0  # second half stands up
    faces = [[0, 2, 3, 1], [2, 4, 5, 3]]
    result = build(PolyMesh.from_faces(pts, faces), 0, 0.1, even=even, intersections=False)
    assert result.report.min_wall["value"] == pytest.approx(0.1 * expected, rel=1e-6)
