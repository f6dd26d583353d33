"""The modelling stages of a skeleton picture (``assembly/stages.py``) on
combined control meshes: two rings on the axis and a band between them,
modelled as a piece that C_n copies."""

import numpy as np
import pytest

from blender_manifold_addon.assembly.combine import combine
from blender_manifold_addon.assembly.stages import StageError, only_faces, stage_faces
from blender_manifold_addon.assembly.symmetry import group
from .test_assembly import ring_part, tube_between, topology

N = 12


def rings_and_band(order):
    a, b = ring_part("A", 1, 0.0, n=N), ring_part("B", 2, 3.0, n=N)
    conn, anchors, _ = tube_between(a, b, rows=3, arc=(0, N // order + 1) if order > 1 else None)
    return combine([a, b], conn, anchors, group("CYCLIC", order)), conn, [a, b]


def touches(mesh, faces, others):
    """Per face of ``faces``: whether it shares a vertex with a face of ``others``."""
    on = np.zeros(mesh.n_vertices, dtype=bool)
    on[mesh.corner_verts[others[mesh.corner_faces]]] = True
    hit = np.zeros(mesh.n_faces, dtype=bool)
    np.logical_or.at(hit, mesh.corner_faces, on[mesh.corner_verts])
    return hit & faces


@pytest.mark.parametrize("order", [2, 3, 4, 6])
def test_each_stage_holds_its_faces(order):
    assembly, piece, rings = rings_and_band(order)
    mesh = assembly.mesh
    ring_faces = sum(r.mesh.n_faces for r in rings)
    features = stage_faces(assembly, "features")
    # the rings lie on the axis: kept once, so the features are exactly their faces
    assert features.sum() == ring_faces
    assert (assembly.face_origin[features, 0] < 2).all()
    quads = stage_faces(assembly, "quads")
    assert (quads >= features).all()
    # the connecting faces drawn are those touching a ring, and all of them
    connecting = ~features
    assert np.array_equal(quads & connecting, touches(mesh, connecting, features))
    assert features.sum() < quads.sum() < mesh.n_faces
    # the piece: the rings and the band's first copy, one n-th of the whole band
    piece_faces = stage_faces(assembly, "piece")
    assert piece_faces.sum() == ring_faces + piece.mesh.n_faces
    assert (mesh.n_faces - ring_faces) == order * piece.mesh.n_faces


def test_a_stage_the_mesh_cannot_show_says_why():
    whole, _, _ = rings_and_band(1)
    with pytest.raises(StageError, match="no symmetry copies"):
        stage_faces(whole, "piece")
    bare = combine([ring_part("A", 1, 0.0, n=N)])
    with pytest.raises(StageError, match="no connecting mesh"):
        stage_faces(bare, "quads")
    assembly, _, _ = rings_and_band(3)
    with pytest.raises(StageError, match="no stage"):
        stage_faces(assembly, "everything")


def test_only_faces_keeps_the_faces_and_their_vertices():
    assembly, _, _ = rings_and_band(3)
    keep = stage_faces(assembly, "features")
    part = only_faces(assembly.mesh, keep)
    assert part.n_faces == keep.sum()
    assert part.n_vertices == len(np.unique(part.corner_verts)) == 4 * N
    # two annuli: χ 0 each, four border loops
    assert topology(part)["borders"] == 4
