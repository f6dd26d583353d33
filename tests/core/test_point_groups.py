"""Every symmetry mode, proper and improper: its group is a group of the
order its Schönflies name says; a sculpture modelled as one generic piece
and copied by it is mapped onto itself by every element, and by nothing
more; copies by mirrors weld into consistently wound surfaces; a feature
that a mirror maps onto itself is kept once per copy it really has."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree

from blender_manifold_addon.assembly.combine import Part, combine, distinct_copies
from blender_manifold_addon.assembly.symmetry import (GROUPS, ORDERED, elements, group, mirror,
                                                      rotation, schoenflies)
from blender_manifold_addon.core.mesh import PolyMesh
from blender_manifold_addon.core.pipeline import build
from blender_manifold_addon.core.topology import classify
from blender_manifold_addon.core.validate import validate

#: every mode at the orders the tests try
MODES = [(m, n) for m in GROUPS for n in ((1, 2, 3, 5) if m in ORDERED else (1,))]
ORDER = {"C1": 1, "Ci": 2, "Cs": 2, "C3": 3, "C3v": 6, "C3h": 6, "S2": 2, "S4": 4, "S6": 6,
         "D3": 6, "D3h": 12, "D3d": 12, "D5d": 20, "T": 12, "Td": 24, "Th": 24, "O": 24,
         "Oh": 48, "I": 60, "Ih": 120}
AXES = [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0), (1, -1, 0), (1, 0, 1), (1, 0, -1),
        (0, 1, 1), (0, 1, -1), (1, 1, 1), (1, -1, 1), (-1, 1, 1), (-1, -1, 1)]


def candidates():
    """The inversion; mirrors about AXES; rotations by 360°/k (k = 2..8) and
    the rotoreflections with them."""
    out = [-np.eye(3)]
    for axis in AXES:
        out.append(mirror(axis))
        for k in range(2, 9):
            turn = rotation(axis, 2 * np.pi / k)
            out += [turn, mirror(axis) @ turn]
    return out


def in_group(g, members):
    return bool((np.abs(np.asarray(members) - g).max(axis=(1, 2)) < 1e-9).any())


def test_names_give_groups_of_their_order():
    assert {name: len(elements(name)) for name in ORDER} == ORDER
    for bad in ("Q7", "C3d", "S3", "S0"):
        with pytest.raises(ValueError):
            elements(bad)


@pytest.mark.parametrize("mode, n", MODES)
def test_each_mode_is_a_group_of_orthogonal_matrices(mode, n):
    members = group(mode, n)
    assert np.allclose(members[0], np.eye(3))
    for a in members:
        assert np.allclose(a @ a.T, np.eye(3), atol=1e-9)
        assert in_group(a.T, members)
        for b in members[:6]:
            assert in_group(a @ b, members)
    name = schoenflies(mode, n)
    proper = name in ("T", "O", "I") or (name[0] in "CD" and name[-1].isdigit())
    improper = sum(np.linalg.det(g) < 0 for g in members)
    assert improper == (0 if proper else len(members) // 2)


def generic_piece(rng):
    """A small bent quad patch (3 × 2 quads) in general position, off every
    axis and plane of symmetry."""
    u, v = np.meshgrid(np.arange(4), np.arange(3), indexing="ij")
    flat = np.stack([u.ravel() * 0.12, v.ravel() * 0.1, 0.02 * (u * v).ravel()], axis=1)
    frame = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    pts = flat @ frame.T + rng.uniform(0.35, 0.6, 3) * rng.choice([-1, 1], 3)
    pts += rng.normal(scale=0.01, size=pts.shape)
    faces = [[3 * i + j, 3 * (i + 1) + j, 3 * (i + 1) + j + 1, 3 * i + j + 1]
             for i in range(3) for j in range(2)]
    return Part("Piece", PolyMesh.from_faces(pts, faces))


def misfit(tree, g, every=1):
    """How far g moves the tree's points (every ``every``-th) from the
    nearest of them, per size."""
    size = float(np.ptp(tree.data, axis=0).max())
    return tree.query(tree.data[::every] @ g.T)[0].max() / size


@pytest.mark.parametrize("mode, n", MODES)
@settings(max_examples=2, deadline=None)
@given(seed=st.integers(0, 2 ** 31))
def test_the_solid_of_a_generic_piece_has_exactly_its_group(mode, n, seed):
    members = group(mode, n)
    piece = generic_piece(np.random.default_rng(seed))
    mesh = combine([], piece, None, members).mesh
    tree = cKDTree(build(mesh, levels=1, thickness=0.01, check=False).solid.mesh.vertices)
    for g in members:
        assert misfit(tree, g) < 1e-6, (mode, n, g.round(3))
    for g in candidates():
        if not in_group(g, members):
            assert misfit(tree, g, every=7) > 1e-3, (mode, n, g.round(3))


def wound_consistently(mesh):
    """No edge is run twice the same way (on a surface: its two faces run it
    one way each)."""
    a, b = mesh.corner_verts, mesh.corner_verts[mesh.next_corner()]
    return len(set(zip(a.tolist(), b.tolist()))) == len(a)


def band_sector(n, rows=2, cols=3):
    """Quads on the cylinder r = 1 from 0° to 180°/n and z = 0 to 1: a
    fundamental piece of D_nh (the mirrors through 0° and 180°/n, the
    horizontal one through z = 0)."""
    t = np.linspace(0, np.pi / n, cols + 1)
    z = np.linspace(0, 1, rows + 1)
    pts = np.array([[np.cos(a), np.sin(a), h] for a in t for h in z])
    faces = [[i * (rows + 1) + j, (i + 1) * (rows + 1) + j, (i + 1) * (rows + 1) + j + 1,
              i * (rows + 1) + j + 1] for i in range(cols) for j in range(rows)]
    return Part("Sector", PolyMesh.from_faces(pts, faces))


@pytest.mark.parametrize("mode, n, pieces", [
    ("DIHEDRAL_HORIZONTAL", 2, 8), ("DIHEDRAL_HORIZONTAL", 3, 12), ("CYCLIC_MIRROR", 4, 8),
    ("CYCLIC_HORIZONTAL", 1, 2)])
def test_mirror_copies_weld_into_one_consistently_wound_band(mode, n, pieces):
    """D_nh's copies of the sector tile the whole cylinder from z = -1 to 1;
    C_nv's the band from 0 to 1 (its piece the sector of 180°/n); C1h's the
    sector and its image below z = 0."""
    piece = band_sector(n)
    whole = combine([], piece, None, group(mode, n)).mesh
    he, _ = validate(whole)
    s = classify(he).summary()
    closed = mode != "CYCLIC_HORIZONTAL"
    assert (s["components"], s["borders"], s["euler"], s["sides"]) == \
        ((1, 2, 0, 2) if closed else (1, 1, 1, 2))
    assert whole.n_faces == pieces * piece.mesh.n_faces
    assert wound_consistently(whole)


def ring_in_mirror(segments=8):
    """A flat annulus in the xz plane centred at (2, 0, 0.5): the mirror
    y → -y maps it onto itself, vertex by vertex."""
    t = 2 * np.pi * np.arange(segments) / segments
    inner = np.stack([2 + 0.2 * np.cos(t), np.zeros(segments), 0.5 + 0.2 * np.sin(t)], axis=1)
    outer = np.stack([2 + 0.4 * np.cos(t), np.zeros(segments), 0.5 + 0.4 * np.sin(t)], axis=1)
    faces = [[k, (k + 1) % segments, segments + (k + 1) % segments, segments + k]
             for k in range(segments)]
    port = np.r_[np.ones(segments, np.int64), np.zeros(segments, np.int64)]
    index = np.r_[np.arange(segments), np.full(segments, -1)]
    return Part("Ring", PolyMesh.from_faces(np.vstack([inner, outer]), faces), 1, port, index)


@pytest.mark.parametrize("mode, n, copies", [("CYCLIC_MIRROR", 3, 3), ("MIRROR", 1, 2),
                                             ("DIHEDRAL_HORIZONTAL", 2, 4),
                                             ("CYCLIC_HORIZONTAL", 3, 6), ("INVERSION", 1, 2)])
def test_a_feature_on_a_mirror_is_kept_once_per_copy_it_has(mode, n, copies):
    """C3v's mirror through the xz plane maps the ring onto itself: 3 copies,
    not 6; the yz mirror of Cs does not (2); D2h's xz mirror does (4 of 8)."""
    ring = ring_in_mirror()
    members = group(mode, n)
    assert distinct_copies(ring.mesh.vertices, members).sum() == copies
    mesh = combine([ring], None, None, members).mesh
    assert mesh.n_faces == copies * ring.mesh.n_faces
    he, _ = validate(mesh)
    assert classify(he).summary()["components"] == copies
