"""Assembly without Blender: anchors, symmetry copies, welding."""

import numpy as np
import pytest

from blender_manifold_addon.assembly.combine import AnchorError, Anchors, Part, combine
from blender_manifold_addon.assembly.symmetry import group
from blender_manifold_addon.core.mesh import PolyMesh
from blender_manifold_addon.core.topology import classify
from blender_manifold_addon.core.validate import validate


def strip(x0, n=4):
    """A 1 × n strip of quads in the plane x = x0 with its border as port 1."""
    pts = np.array([[x0, 0.0, float(j)] for j in range(n + 1)]
                   + [[x0, 1.0, float(j)] for j in range(n + 1)])
    faces = [[j, j + 1, n + 2 + j, n + 1 + j] for j in range(n)]
    loop = list(range(n + 1)) + list(range(2 * n + 1, n, -1))
    port = np.zeros(len(pts), np.int64)
    index = np.full(len(pts), -1, np.int64)
    port[loop] = 1
    index[loop] = np.arange(len(loop))
    return PolyMesh.from_faces(pts, faces), port, index


def feature(name, uid, x0):
    mesh, port, index = strip(x0)
    return Part(name, mesh, uid, port, index)


def bridge(a, b, pairs, flip_second=False):
    """A connector of quads between edge (a0, a1) of strip a and edge (b0, b1)
    of strip b, every vertex anchored (by fraction along the port)."""
    verts, faces, feat, port, frac = [], [], [], [], []
    for (a0, a1), (b0, b1) in pairs:
        if flip_second:
            b0, b1 = b1, b0
        base = len(verts)
        for part, v in ((a, a0), (a, a1), (b, b1), (b, b0)):
            verts.append(part.mesh.vertices[v])
            feat.append(part.uid)
            port.append(1)
            frac.append(part.port_index[v] / np.count_nonzero(part.port))
        faces.append([base, base + 1, base + 2, base + 3])
    mesh = PolyMesh.from_faces(np.array(verts), faces)
    return Part("Connector", mesh), Anchors(np.array(feat), np.array(port), np.array(frac))


def topology(mesh):
    he, _ = validate(mesh)
    return classify(he).summary()


def test_two_strips_and_a_twisted_bridge_make_a_moebius_band():
    a, b = feature("A", 11, 0.0), feature("B", 22, 3.0)
    # strip vertices: j on y=0 are 0..4, on y=1 are 5..9; bridge their ends
    plain, anchors = bridge(a, b, [((4, 9), (4, 9)), ((0, 5), (0, 5))])
    s = topology(combine([a, b], plain, anchors).mesh)
    assert (s["borders"], s["sides"], s["euler"]) == (2, 2, 0)
    b.mesh.vertices[0, 2] = -1.0  # so the twisted quad is not a flat bow-tie
    twisted, anchors = bridge(a, b, [((4, 9), (4, 9)), ((0, 5), (5, 0))])
    s = topology(combine([a, b], twisted, anchors).mesh)
    assert (s["borders"], s["sides"], s["euler"]) == (1, 1, 0)


def test_anchored_vertices_follow_the_feature():
    a, b = feature("A", 11, 0.0), feature("B", 22, 3.0)
    conn, anchors = bridge(a, b, [((4, 9), (4, 9))])
    moved = Part("B", PolyMesh(b.mesh.vertices + [0.0, 0.0, 5.0], b.mesh.corner_verts,
                               b.mesh.face_offsets), 22, b.port, b.port_index)
    before = combine([a, b], conn, anchors).mesh
    after = combine([a, moved], conn, anchors).mesh
    assert before.n_vertices == after.n_vertices == a.mesh.n_vertices * 2
    assert np.array_equal(before.corner_verts, after.corner_verts)


def test_lost_and_colliding_anchors_are_named():
    a, b = feature("A", 11, 0.0), feature("B", 22, 3.0)
    conn, anchors = bridge(a, b, [((4, 9), (4, 9))])
    with pytest.raises(AnchorError) as info:
        combine([a], conn, anchors)
    assert info.value.indices.tolist() == [2, 3]
    assert "no longer exists" in str(info.value)
    anchors.port[:] = 7
    with pytest.raises(AnchorError, match="no such port"):
        combine([a, b], conn, anchors)
    anchors.port[:] = 1
    anchors.fraction[1] = anchors.fraction[0]
    with pytest.raises(AnchorError, match="collapse onto one feature vertex") as info:
        combine([a, b], conn, anchors)
    assert info.value.indices.tolist() == [0, 1, 2, 3]


def test_connector_vertices_may_share_a_feature_vertex_across_faces():
    a, b = feature("A", 11, 0.0), feature("B", 22, 3.0)
    # two separate quads, both using the corner vertex 4 of A (and 9 of A)
    conn, anchors = bridge(a, b, [((3, 4), (3, 4)), ((4, 9), (4, 9))])
    mesh = combine([a, b], conn, anchors).mesh
    assert mesh.n_vertices == 2 * a.mesh.n_vertices
    s = topology(mesh)
    assert s["components"] == 1


@pytest.mark.parametrize("n", [3, 5])
def test_cyclic_copies_weld_into_the_full_ring(n):
    """A sector of an annulus, rotated n times, equals the annulus made whole."""
    k = 4  # quads per sector
    ang = np.linspace(0, 2 * np.pi / n, k + 1)
    pts = np.array([[r * np.cos(t), r * np.sin(t), 0.0] for t in ang for r in (1.0, 2.0)])
    faces = [[2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1] for i in range(k)]
    sector = Part("Sector", PolyMesh.from_faces(pts, faces))
    whole = combine([], sector, None, group("CYCLIC", n))
    s = topology(whole.mesh)
    assert (s["components"], s["borders"], s["sides"], s["euler"]) == (1, 2, 2, 0)
    assert whole.mesh.n_vertices == 2 * k * n
    assert whole.describe_vertices([whole.mesh.n_vertices - 1])[0].startswith("Sector vertex")


@pytest.mark.parametrize("na,nb,closed", [(8, 8, True), (8, 5, True), (5, 12, True),
                                          (6, 6, False), (7, 3, False)])
@pytest.mark.parametrize("twist,reverse", [(0, False), (2, True)])
def test_bridge_band_is_an_annulus_or_a_strip(na, nb, closed, twist, reverse):
    from blender_manifold_addon.assembly.bridge import arc, bridge

    def ring(n, z, turn=1.0, start=0.0):
        t = turn * 2 * np.pi * (np.arange(n) + start) / n
        return np.c_[np.cos(t), np.sin(t), np.full(n, z)]

    band = bridge(arc(na), arc(nb), closed=closed, twist=twist, reverse=reverse)
    # the second loop runs the other way round when reversed, and starts later by
    # the twist, so that the band itself is not twisted in space
    second = ring(nb, 1.0, -1.0 if reverse else 1.0, -twist if reverse else twist)
    pts = np.where(band.side[:, None] == 0, ring(na, 0.0)[band.slot % na],
                   second[band.slot % nb])
    s = topology(PolyMesh.from_faces(pts, band.faces))
    assert (s["borders"], s["euler"], s["sides"]) == ((2, 0, 2) if closed else (1, 1, 2))
    quads = sum(len(f) == 4 for f in band.faces)
    if na == nb:
        assert quads == len(band.faces)
    steps = (na + nb) if closed else (na + nb - 2)
    assert len(band.faces) == steps - quads


def test_an_unanchored_gap_is_named():
    a, b = feature("A", 11, 0.0), feature("B", 22, 3.0)
    conn, anchors = bridge(a, b, [((4, 9), (4, 9)), ((3, 4), (3, 4))])
    anchors.feature[[4, 5, 6, 7]] = 0  # the second quad sits on the ports, unanchored
    with pytest.raises(AnchorError, match="gap") as info:
        combine([a, b], conn, anchors)
    assert set(info.value.indices.tolist()) <= {4, 5, 6, 7}
    assert len(info.value.indices)
