"""Assembly without Blender: anchors, symmetry copies, welding."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from blender_manifold_addon.assembly.combine import (AnchorError, Anchors, Part, border_vertices,
                                                     combine)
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


def ring_part(name, uid, z, n=8, radius=1.0):
    """A flat annulus in the plane z, its inner loop as port 1."""
    t = 2 * np.pi * np.arange(n) / n
    ring = np.stack([np.cos(t), np.sin(t), np.full(n, z)], axis=1)
    pts = np.concatenate([radius * ring * [1, 1, 0] + [0, 0, z],
                          2 * radius * ring * [1, 1, 0] + [0, 0, z]])
    faces = [[k, (k + 1) % n, n + (k + 1) % n, n + k] for k in range(n)]
    port = np.r_[np.ones(n, np.int64), np.zeros(n, np.int64)]
    index = np.r_[np.arange(n), np.full(n, -1)]
    return Part(name, PolyMesh.from_faces(pts, faces), uid, port, index)


def tube_between(a, b, rows=4, arc=None):
    """A connector band from port 1 of ``a`` to port 1 of ``b`` with free rows
    in between (the Bridge tool's), every loop vertex anchored."""
    from blender_manifold_addon.assembly.bridge import arc as slots, bridge, inner_points
    n = int((a.port == 1).sum())
    s = slots(n, *(arc or ()))
    band = bridge(s, s, closed=arc is None, rows=rows)
    loop_a = a.mesh.vertices[np.argsort(np.where(a.port == 1, a.port_index, 1 << 30))[:n]]
    loop_b = b.mesh.vertices[np.argsort(np.where(b.port == 1, b.port_index, 1 << 30))[:n]]
    on_a = band.side == 0
    anchored = np.where(on_a[:, None], loop_a[band.slot], loop_b[band.slot])
    inner = inner_points(anchored[on_a], anchored[~on_a], band.inner_t, band.inner_pair)
    k = len(inner)
    feat = np.r_[np.where(on_a, a.uid, b.uid), np.zeros(k, np.int64)]
    frac = np.r_[band.slot / n, np.zeros(k)]
    port = np.r_[np.ones(len(on_a), np.int64), np.zeros(k, np.int64)]
    mesh = PolyMesh.from_faces(np.vstack([anchored, inner]), band.faces)
    return Part("Connector", mesh), Anchors(feat, port, frac), len(on_a)


def moved(part, by):
    return Part(part.name, PolyMesh(part.mesh.vertices + by, part.mesh.corner_verts,
                                    part.mesh.face_offsets), part.uid, part.port, part.port_index)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(-2, 2), min_size=6, max_size=6), st.integers(2, 6))
def test_free_sheet_vertices_blend_the_moves_of_the_anchors(moves, rows):
    a, b = ring_part("A", 1, 0.0), ring_part("B", 2, 3.0)
    conn, anchors, n_anchored = tube_between(a, b, rows)
    still = combine([a, b], conn, anchors).connector_positions
    assert np.allclose(still, conn.mesh.vertices)  # nothing moved: nothing changes
    da, db = np.array(moves[:3]), np.array(moves[3:])
    now = combine([moved(a, da), moved(b, db)], conn, anchors).connector_positions
    shift = (now - conn.mesh.vertices)[n_anchored:]
    # harmonic: every free vertex moves by one blend λ·da + (1 − λ)·db, 0 ≤ λ ≤ 1
    # (the two loops are symmetric, so λ depends only on the row)
    if np.allclose(da, db):
        assert np.allclose(shift, da)
        return
    lam = (shift - db) @ (da - db) / ((da - db) @ (da - db))
    assert np.allclose(shift, lam[:, None] * da + (1 - lam[:, None]) * db, atol=1e-8)
    assert (lam > -1e-9).all() and (lam < 1 + 1e-9).all()
    by_row = lam.reshape(rows - 1, -1)
    assert np.allclose(by_row, by_row[:, :1])
    assert (np.diff(by_row[:, 0]) < 0).all()  # rows nearer b follow b more


def test_with_symmetry_the_free_border_of_the_sheet_stays_on_its_seam():
    a, b = ring_part("A", 1, 0.0), ring_part("B", 2, 3.0)
    conn, anchors, n_anchored = tube_between(a, b, rows=3, arc=(0, 5))
    lift = [0.0, 0.0, 0.5]
    plain = combine([a, moved(b, lift)], conn, anchors).connector_positions
    mirrored = combine([a, moved(b, lift)], conn, anchors, group("MIRROR")).connector_positions
    free = np.arange(n_anchored, conn.mesh.n_vertices)
    rim = free[np.isin(free, np.flatnonzero(border_vertices(conn.mesh)))]
    inside = np.setdiff1d(free, rim)
    assert len(rim) and len(inside)
    assert np.array_equal(mirrored[rim], conn.mesh.vertices[rim])
    assert not np.allclose(plain[rim], conn.mesh.vertices[rim])
    assert (mirrored[inside, 2] > conn.mesh.vertices[inside, 2] + 1e-3).all()


@pytest.mark.parametrize("order", [2, 3, 4, 6])
def test_features_on_the_axis_are_kept_once_under_symmetry(order):
    """A third (say) of a band between two rings on the axis, copied by C_n,
    is the whole band: the rings, which C_n maps onto themselves, are not
    copied, and the copies of the band are anchored to them."""
    n = 12
    a, b = ring_part("A", 1, 0.0, n=n), ring_part("B", 2, 3.0, n=n)
    full_conn, full_anchors, _ = tube_between(a, b, rows=3)
    full = combine([a, b], full_conn, full_anchors).mesh
    piece_conn, piece_anchors, _ = tube_between(a, b, rows=3, arc=(0, n // order + 1))
    sym = combine([a, b], piece_conn, piece_anchors, group("CYCLIC", order)).mesh
    assert (sym.n_vertices, sym.n_faces) == (full.n_vertices, full.n_faces)
    assert topology(sym) == topology(full)
    assert np.allclose(np.sort(sym.vertices, axis=0), np.sort(full.vertices, axis=0))


def test_a_feature_off_the_axis_is_still_copied():
    a = ring_part("A", 1, 0.0, n=12)
    off = moved(a, [2.0, 0.0, 0.0])
    copies = combine([off], None, None, group("CYCLIC", 3)).mesh
    assert copies.n_faces == 3 * off.mesh.n_faces
