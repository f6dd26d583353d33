"""The orientation seam (core/seam.py): empty exactly on two-sided surfaces, closed curves
and paths ending on the border, carried through subdivision onto the solid, and moved
onto the faces the artist prefers whenever the rest of the surface is orientable."""

import numpy as np
from hypothesis import given, settings, strategies as st

from blender_manifold_addon.core import labels, seam
from blender_manifold_addon.core.graph import components
from blender_manifold_addon.core.pipeline import build
from blender_manifold_addon.core.topology import classify, orientation_flips
from blender_manifold_addon.core.validate import validate

from . import surfaces
from .strategies import any_surfaces, face_flips


def wound(surface, flips):
    mesh = surface.mesh.flipped(flips)
    he, _ = validate(mesh)
    return mesh, he


def face_mask(draw, n):
    seed = draw(st.integers(0, 2 ** 32 - 1))
    return np.random.default_rng(seed).random(n) < draw(st.sampled_from([0.0, 0.05, 0.3]))


def orientable_without(he, prefer):
    """Whether the faces outside ``prefer``, joined across the edges between them, can be
    wound consistently (independently of ``seam``: on the orientation double cover)."""
    h = np.flatnonzero(he.twin > np.arange(he.n_halfedges))
    f, g = he.face[h], he.face[he.twin[h]]
    keep = ~prefer[f] & ~prefer[g]
    f, g, flip = f[keep], g[keep], he.same_dir[h][keep].astype(np.int64)
    cover = components(2 * he.n_faces, np.concatenate([2 * f, 2 * f + 1]),
                       np.concatenate([2 * g + flip, 2 * g + 1 - flip]))
    return not (cover[0::2] == cover[1::2])[~prefer].any()


@settings(max_examples=40, deadline=None)
@given(any_surfaces(), st.data())
def test_the_seam_is_empty_exactly_on_two_sided_components(surface, data):
    mesh, he = wound(surface, data.draw(face_flips(surface.mesh.n_faces)))
    prefer = face_mask(data.draw, he.n_faces)
    flips = seam.winding(he, prefer)
    on_seam = he.face[seam.seam_halfedges(he, flips)]
    topology = classify(he)
    single = {i for i, c in enumerate(topology.components) if c.sides == 1}
    assert set(topology.face_component[on_seam].tolist()) == single
    assert bool(single) == (surface.sides == 1)


@settings(max_examples=40, deadline=None)
@given(any_surfaces(), st.data())
def test_the_seam_is_closed_curves_and_paths_ending_on_the_border(surface, data):
    mesh, he = wound(surface, data.draw(face_flips(surface.mesh.n_faces)))
    edges = seam.seam_edges(he, seam.winding(he, face_mask(data.draw, he.n_faces)))
    degree = np.bincount(edges.ravel(), minlength=he.n_vertices)
    border = np.zeros(he.n_vertices, dtype=bool)
    border[he.edge_verts[he.edge_border].ravel()] = True
    assert not (degree % 2 == 1)[~border].any()
    # the paths use every edge once, and a path ends only where an odd number of edges meet
    paths = seam.chains(edges)
    assert sum(len(p) - 1 for p in paths) == len(edges)
    walked = {tuple(sorted(e)) for p in paths for e in zip(p[:-1].tolist(), p[1:].tolist())}
    assert walked == {tuple(sorted(e)) for e in edges.tolist()}
    for p in paths:
        assert p[0] == p[-1] or (degree[p[0]] % 2 and degree[p[-1]] % 2)


@settings(max_examples=40, deadline=None)
@given(any_surfaces(), st.data())
def test_the_seam_runs_along_the_preferred_faces_when_the_rest_is_orientable(surface, data):
    mesh, he = wound(surface, data.draw(face_flips(surface.mesh.n_faces)))
    prefer = face_mask(data.draw, he.n_faces)
    h = seam.seam_halfedges(he, seam.winding(he, prefer))
    off = ~prefer[he.face[h]] & ~prefer[he.face[he.twin[h]]]
    # any winding has a seam edge on every loop that reverses the sides: only then off them
    assert off.any() == (not orientable_without(he, prefer))


def test_a_strip_across_a_moebius_band_holds_the_seam_wherever_it_is():
    surface = surfaces.twisted_ring(1, around=24, across=3)
    he, _ = validate(surface.mesh)
    for column in (0, 7, 15):
        prefer = np.zeros(he.n_faces, dtype=bool)
        prefer[3 * column:3 * column + 3] = True  # faces go round the band, 3 across
        h = seam.seam_halfedges(he, seam.winding(he, prefer))
        assert len(h) == 3  # straight across the band, border to border
        assert (prefer[he.face[h]] | prefer[he.face[he.twin[h]]]).all()


@settings(max_examples=25, deadline=None)
@given(any_surfaces(), st.data())
def test_the_winding_of_two_sided_components_is_their_orientation(surface, data):
    mesh, he = wound(surface, data.draw(face_flips(surface.mesh.n_faces)))
    flips = seam.winding(he, face_mask(data.draw, he.n_faces))
    topology = classify(he)
    two = np.array([c.sides == 2 for c in topology.components])[topology.face_component]
    assert np.array_equal(flips[two], orientation_flips(he)[two])


@settings(max_examples=20, deadline=None)
@given(any_surfaces(), st.data(), st.integers(1, 2))
def test_the_seam_goes_through_subdivision_onto_both_sides_of_the_wall(surface, data, levels):
    mesh, he = wound(surface, data.draw(face_flips(surface.mesh.n_faces)))
    result = build(mesh, levels, 0.02, check=False)
    flips = seam.winding(result.control, face_mask(data.draw, he.n_faces))
    fine = result.surface
    fine_flips = flips[fine.control_face]
    control_seam = seam.seam_edges(result.control, flips)
    fine_seam = seam.seam_edges(fine.he, fine_flips)
    assert len(fine_seam) == 2 ** levels * len(control_seam)
    sheet = labels.sheet_labels(result.solid, fine.he, fine_flips)
    solid_seam = seam.solid_seam_edges(result.solid.mesh, sheet)
    # each seam edge on both sides of the wall: solid points 2v and 2v + 1 of vertex v
    assert len(solid_seam) == 2 * len(fine_seam)
    assert {tuple(sorted(e)) for e in (solid_seam // 2).tolist()} == \
        {tuple(sorted(e)) for e in fine_seam.tolist()}
