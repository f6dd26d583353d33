"""What the result carries to show its topology (core/labels.py): border labels count
the border loops, the two sheets of the wall meet without a rim only across seams, and
there are seams exactly on single-sided surfaces."""

from collections import defaultdict

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from blender_manifold_addon.core import labels
from blender_manifold_addon.core.pipeline import build

from . import surfaces
from .strategies import any_surfaces, face_flips


def built(surface, levels=1):
    result = build(surface.mesh, levels, 0.02, check=False)
    return result.solid, result.surface


def seam_edges(solid, he):
    """Solid edges whose two faces are of different sheets, neither a rim."""
    sheet = labels.sheet_labels(solid, he)
    faces_of = defaultdict(list)
    for f, face in enumerate(solid.mesh.faces()):
        for a, b in zip(face, face[1:] + face[:1]):
            faces_of[(min(a, b), max(a, b))].append(f)
    return [e for e, fs in faces_of.items()
            if len(fs) == 2 and labels.RIM not in sheet[fs] and sheet[fs[0]] != sheet[fs[1]]]


@settings(max_examples=25, deadline=None)
@given(any_surfaces())
def test_border_labels_number_the_border_loops(surface):
    solid, level = built(surface)
    found = labels.border_labels(level.he)
    assert set(np.unique(found)) - {0} == set(range(1, surface.borders + 1))
    assert set(np.unique(labels.solid_border_labels(solid, level.he))) == set(np.unique(found))
    # border vertices are exactly those of the border edges
    assert np.array_equal(np.flatnonzero(found), np.unique(level.he.edge_verts[level.he.edge_border]))


@settings(max_examples=25, deadline=None)
@given(any_surfaces(), st.data())
def test_seams_exactly_on_single_sided_surfaces_however_the_faces_are_wound(surface, data):
    flips = data.draw(face_flips(surface.mesh.n_faces))
    solid, level = built(surfaces.Surface(surface.mesh.flipped(flips), surface.euler,
                                          surface.borders, surface.sides, surface.components))
    sheets = set(np.unique(labels.sheet_labels(solid, level.he)))
    assert {labels.STORED, labels.REVERSED} <= sheets
    assert (labels.RIM in sheets) == (surface.borders > 0)
    assert bool(seam_edges(solid, level.he)) == (surface.sides == 1)


@pytest.mark.parametrize("surface", [surfaces.klein_bottle(), surfaces.projective_plane(4)],
                         ids=["klein bottle", "projective plane"])
def test_closed_single_sided_surfaces_have_seams_and_no_rim(surface):
    solid, level = built(surface)
    assert labels.RIM not in labels.sheet_labels(solid, level.he) and seam_edges(solid, level.he)


def test_solid_points_two_per_surface_vertex_either_side_of_it():
    surface = surfaces.twisted_ring(1, around=24)
    solid, level = built(surface)
    pairs = solid.mesh.vertices.reshape(-1, 2, 3)
    assert np.allclose(pairs.mean(axis=1), level.positions, atol=1e-6)
