"""Classification against surfaces whose topology is known by construction."""

import numpy as np
from hypothesis import given, settings, strategies as st

from blender_manifold_addon.core.mesh import HalfEdges
from blender_manifold_addon.core.topology import classify, orientation_flips
from blender_manifold_addon.core.validate import validate

from . import surfaces
from .strategies import any_surfaces, face_flips


def summary(mesh):
    he, _ = validate(mesh)
    return classify(he), he


@settings(max_examples=60, deadline=None)
@given(any_surfaces(), st.data())
def test_classification_matches_construction(surface, data):
    flips = data.draw(face_flips(surface.mesh.n_faces))
    top, _ = summary(surface.mesh.flipped(flips))
    s = top.summary()
    assert s["components"] == surface.components
    assert s["euler"] == surface.euler
    assert s["borders"] == surface.borders
    assert s["sides"] == surface.sides
    assert s["genus"] == surface.genus


@settings(max_examples=30, deadline=None)
@given(any_surfaces())
def test_border_loops_are_cycles_of_border_edges(surface):
    top, he = summary(surface.mesh)
    border = {tuple(sorted(e)) for e in he.edge_verts[he.edge_border].tolist()}
    walked = set()
    for comp in top.components:
        assert len(comp.border_loops) == comp.borders
        for loop in comp.border_loops:
            assert len(set(loop)) == len(loop)
            walked |= {tuple(sorted(p)) for p in zip(loop, loop[1:] + loop[:1])}
    assert walked == border


def test_named_examples():
    cases = {
        "disk": (surfaces.disk_with_bands([]), (1, 1, 2, 0)),
        "annulus": (surfaces.twisted_ring(0), (0, 2, 2, 0)),
        "moebius": (surfaces.twisted_ring(1), (0, 1, 1, 1)),
        "punctured torus": (surfaces.disk_with_bands(
            [surfaces.BandSpec(0, 2, False), surfaces.BandSpec(1, 3, False)]), (-1, 1, 2, 1)),
        "punctured klein bottle": (surfaces.disk_with_bands(
            [surfaces.BandSpec(0, 1, True), surfaces.BandSpec(2, 3, True)]), (-1, 1, 1, 2)),
        "torus": (surfaces.torus(), (0, 0, 2, 1)),
        "sphere": (surfaces.cube_sphere(), (2, 0, 2, 0)),
    }
    for name, (surface, (euler, borders, sides, genus)) in cases.items():
        c = summary(surface.mesh)[0].components[0]
        assert (c.euler, c.borders, c.sides, c.genus) == (euler, borders, sides, genus), name


def test_components_are_counted_separately():
    both = surfaces.union(surfaces.twisted_ring(1), surfaces.torus())
    top, _ = summary(both.mesh)
    got = sorted((c.sides, c.borders, c.genus) for c in top.components)
    assert got == [(1, 1, 1), (2, 0, 1)]
    assert np.bincount(top.face_component).tolist() == [c.faces for c in top.components]


@settings(max_examples=30, deadline=None)
@given(any_surfaces(), st.data())
def test_orientation_flips_wind_two_sided_components_consistently(surface, data):
    flips = data.draw(face_flips(surface.mesh.n_faces))
    mesh = surface.mesh.flipped(flips)
    top, he = summary(mesh)
    fixed = HalfEdges.build(mesh.flipped(orientation_flips(he)))
    seams = fixed.face[fixed.same_dir]
    single = [i for i, c in enumerate(top.components) if c.sides == 1]
    assert set(top.face_component[seams].tolist()) <= set(single)
    assert all(fixed.same_dir[np.isin(fixed.face, np.flatnonzero(top.face_component == i))].any()
               for i in single)
