"""The self-intersection test's patch shortcut: regions of a solid certified
free of intersections as a whole (``patch_layout.Patches``), built for thickened
solids by ``patch_layout.patches``.

What the shortcut rests on is tested here apart: that the patches' boundary
edges and corner stars are those of the solid's own triangles, that a region
is certified only when its projection really is one-to-one, and that with
the shortcut the check reports exactly the pairs the plain test reports,
also where a surface comes back near itself far along the surface."""

import numpy as np
import pytest
from hypothesis import example, given, settings, strategies as st

import blender_manifold_addon.core.chunks as chunks
import blender_manifold_addon.core.intersect as intersect
import blender_manifold_addon.core.patch_clearing as patch_clearing
from blender_manifold_addon.core.intersect import self_intersections
from blender_manifold_addon.core.patch_layout import Patches
from blender_manifold_addon.core.mesh import PolyMesh
from blender_manifold_addon.core.pipeline import build
from blender_manifold_addon.core.patch_layout import patches
from blender_manifold_addon.core.patch_separation import frames
from blender_manifold_addon.core.slow_checks import patch_block

from . import surfaces
from .strategies import any_surfaces, face_flips


def solid_patches(result, levels, block=None):
    if block is None:
        block = patch_block(result.surface, levels)
    return patches(result.solid, result.surface.he, result.surface.sides, block)


def labels(groups):
    return np.repeat(np.arange(len(groups.first) - 1), np.diff(groups.first))


def brute_boundary(triangles, label):
    """(patch, patch across, start, end) for every triangle edge whose
    reverse lies in another patch."""
    owner = {}
    for t, (a, b, c) in enumerate(triangles.tolist()):
        for e in ((a, b), (b, c), (c, a)):
            assert e not in owner, "the solid is not consistently oriented"
            owner[e] = int(label[t])
    return {(p, owner[(b, a)], a, b) for (a, b), p in owner.items() if owner[(b, a)] != p}


@settings(max_examples=30, deadline=None)
@given(any_surfaces(), st.integers(0, 3), st.booleans(), st.data())
def test_patch_boundaries_and_stars_are_the_solids_own(surface, levels, single, data):
    flips = data.draw(face_flips(surface.mesh.n_faces))
    result = build(surface.mesh.flipped(flips), levels, 0.04, check=False)
    groups = solid_patches(result, levels, 1 if single else None)
    triangles = result.solid.mesh.triangles()
    label = labels(groups)
    assert (np.diff(groups.first) > 0).all()
    listed = list(zip(groups.edge_patch.tolist(), groups.edge_twin.tolist(),
                      groups.edge_verts[:, 0].tolist(), groups.edge_verts[:, 1].tolist()))
    assert len(listed) == len(set(listed))
    assert set(listed) == brute_boundary(triangles, label)
    # each region is all the patches around one offset point, whatever side
    uses = {}
    for t, tri in enumerate(triangles.tolist()):
        for v in tri:
            uses.setdefault(v, set()).add(int(label[t]))
    verts = [set(triangles[groups.first[p]:groups.first[p + 1]].ravel().tolist())
             for p in range(len(groups.first) - 1)]
    for r in range(len(groups.axis)):
        members = set(groups.member[groups.region == r].tolist())
        common = set.intersection(*(verts[p] for p in members))
        assert any(uses[v] == members for v in common)
    assert np.allclose(np.linalg.norm(groups.axis, axis=1), 1.0)


@settings(max_examples=40, deadline=None)
@given(any_surfaces(), st.integers(0, 2), st.sampled_from([0.04, 0.3, 0.8, 2.0]), st.data())
def test_patches_report_exactly_what_the_plain_test_reports(surface, levels, thickness, data):
    # thick walls fold and collide in many places: nothing may go missing
    flips = data.draw(face_flips(surface.mesh.n_faces))
    result = build(surface.mesh.flipped(flips), levels, thickness, check=False)
    mesh = result.solid.mesh
    plain = self_intersections(mesh.vertices, mesh.triangles())
    fast = self_intersections(mesh.vertices, mesh.triangles(),
                              patches=solid_patches(result, levels))
    assert np.array_equal(fast, plain)


def spiral_strip(gap, turns=1.25, around=80):
    """A strip winding 1¼ times around the y axis, each turn ``gap`` inside
    the one before: far along the surface from itself, near in space, and
    everywhere gently bent (radius about 1)."""
    theta = np.linspace(0.0, 2 * np.pi * turns, around + 1)
    r = 1.0 - gap * theta / (2 * np.pi)
    pts = [(ri * np.cos(t), y, ri * np.sin(t)) for t, ri in zip(theta, r) for y in (0, .4, .8)]
    faces = [[3 * i + j, 3 * i + j + 1, 3 * i + j + 4, 3 * i + j + 3]
             for i in range(around) for j in range(2)]
    return PolyMesh.from_faces(np.array(pts), faces)


@pytest.mark.parametrize("levels", [1, 2, 3])
def test_a_surface_coming_back_near_itself_is_caught(levels):
    strip = spiral_strip(gap=0.08)
    # a wall thicker than the gap: the turns' sheets cross, with no fold anywhere
    thick = build(strip, levels, 0.1)
    report = thick.report
    assert report.folds["count"] == 0
    assert report.self_intersections["count"] > 0
    assert not report.valid
    mesh = thick.solid.mesh
    assert report.self_intersections["count"] == len(
        self_intersections(mesh.vertices, mesh.triangles()))
    # the pairs are the two turns' offsets, a whole turn apart on the surface
    faces = np.array(report.self_intersections["pairs"])
    control = thick.surface.control_face[faces]
    assert (np.abs(control[:, 0] - control[:, 1]) // 2 >= 60).all()
    # thinner than the gap: nothing
    thin = build(strip, levels, 0.04)
    assert thin.report.valid, thin.report.problems
    assert thin.report.self_intersections["count"] == 0


def fan(winding, n=12, lift=0.3):
    """A closed fan of n triangles around the origin whose rim turns
    ``winding`` times around the z axis, rising and falling so that every
    triangle faces up. Wound twice it must meet itself (a cone over a
    doubly wound loop always does)."""
    angle = 2 * np.pi * winding * np.arange(n) / n
    height = lift * np.sin(angle / winding / 2 * winding) * (winding > 1)
    rim = np.stack([np.cos(angle), np.sin(angle), height + 0.5 * height * np.cos(angle)], axis=1)
    vertices = np.concatenate([[[0.0, 0.0, 0.0]], rim * (1 + 0.1 * (np.arange(n) % 2))[:, None]])
    triangles = np.array([[0, 1 + i, 1 + (i + 1) % n] for i in range(n)])
    return vertices, triangles


def one_region(vertices, triangles, axis=(0.0, 0.0, 1.0), center=(0.0, 0.0, 0.0)):
    """All triangles as one patch and one region, its boundary the edges no
    other triangle shares."""
    edges = {(a, b) for a, b, c in triangles.tolist() for a, b in ((a, b), (b, c), (c, a))}
    border = np.array(sorted(e for e in edges if e[::-1] not in edges)).reshape(-1, 2)
    return Patches(first=np.array([0, len(triangles)]), region=np.array([0]),
                   member=np.array([0]), axis=np.array([axis]), center=np.array([center]),
                   edge_patch=np.zeros(len(border), dtype=np.int64),
                   edge_twin=np.full(len(border), -1), edge_verts=border)


def cleared_everything(vertices, triangles, groups):
    rows, _, _ = patch_clearing.unresolved(*intersect._validated(vertices, triangles), groups,
                                           intersect.REL_TOL)
    return len(rows) == 0


def test_a_fan_wound_once_is_cleared():
    v, t = fan(1)
    assert cleared_everything(v, t, one_region(v, t))
    assert len(self_intersections(v, t, patches=one_region(v, t))) == 0


def test_a_fan_wound_twice_is_not_cleared():
    v, t = fan(2)
    # every triangle faces up, yet the fan meets itself
    normals = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
    assert (normals[:, 2] > 0.1 * np.linalg.norm(normals, axis=1)).all()
    plain = self_intersections(v, t)
    assert len(plain)
    assert not cleared_everything(v, t, one_region(v, t))
    assert np.array_equal(self_intersections(v, t, patches=one_region(v, t)), plain)


def grid(n=4, bend=0.02):
    x = np.arange(n + 1, dtype=float)
    v = np.stack(np.meshgrid(x, x, indexing="ij"), axis=-1).reshape(-1, 2)
    v = np.concatenate([v, bend * (v[:, :1] - n / 2) ** 2], axis=1)
    idx = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    a, b, c, d = idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]
    t = np.concatenate([np.stack([a, b, c], -1), np.stack([a, c, d], -1)], axis=1).reshape(-1, 3)
    return v, t


def test_a_gently_curved_sheet_is_cleared():
    v, t = grid()
    assert cleared_everything(v, t, one_region(v, t, center=(2.0, 2.0, 0.0)))


def test_a_triangle_folded_over_is_not_cleared():
    v, t = grid(bend=0.0)
    # the corner of a flat sheet pulled in over its neighbours: the boundary
    # still turns one way around the centre, but a triangle faces down
    v[0] = (1.2, 0.9, 0.0)
    plain = self_intersections(v, t)
    assert len(plain)
    groups = one_region(v, t, center=(2.0, 2.0, 0.0))
    assert not cleared_everything(v, t, groups)
    assert np.array_equal(self_intersections(v, t, patches=groups), plain)


def own_regions(vertices, triangles, first):
    """Patches ``first`` (triangle offsets), each its own region seen along
    +z from its centroid, none sharing an edge with another."""
    parts = [one_region(vertices, triangles[a:b], center=vertices[np.unique(triangles[a:b])]
                        .mean(axis=0)) for a, b in zip(first[:-1], first[1:])]
    return Patches(first=np.array(first), region=np.arange(len(parts)),
                   member=np.arange(len(parts)), axis=np.concatenate([p.axis for p in parts]),
                   center=np.concatenate([p.center for p in parts]),
                   edge_patch=np.repeat(np.arange(len(parts)), [len(p.edge_patch) for p in parts]),
                   edge_twin=np.concatenate([p.edge_twin for p in parts]),
                   edge_verts=np.concatenate([p.edge_verts for p in parts]))


def strips(offset, direction=(1.0, 1.0), width=0.1, length=4.0):
    """Two flat strips of two triangles facing up, along ``direction`` in the
    xy plane, the second moved ``offset`` across it."""
    d = np.array([*direction, 0.0]) / np.hypot(*direction)
    across = np.array([-d[1], d[0], 0.0])
    corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * [length / 2, width / 2]
    strip = corners[:, :1] * d + corners[:, 1:] * across
    vertices = np.concatenate([strip, strip + offset * across])
    triangles = np.array([[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]])
    return vertices, triangles


@pytest.mark.parametrize("direction", [(1.0, 0.0), (1.0, 1.0), (1.0, 3.0)])
def test_patches_apart_across_their_plane_are_cleared_and_overlapping_ones_not(direction):
    # Slanted strips' bounding boxes overlap far beyond their gap: only their
    # own frames show the gap. Overlapping ones must never be cleared.
    for offset, apart in ((0.3, True), (0.101, True), (0.099, False), (0.05, False)):
        v, t = strips(offset, direction)
        assert cleared_everything(v, t, own_regions(v, t, [0, 2, 4])) == apart, offset
        assert len(self_intersections(v, t, patches=own_regions(v, t, [0, 2, 4]))) == \
            len(self_intersections(v, t))


def test_patches_apart_along_their_normal_are_cleared():
    v, t = strips(0.0)
    for lift, apart in ((0.01, True), (0.0, False)):
        v[4:, 2] = lift
        assert cleared_everything(v, t, own_regions(v, t, [0, 2, 4])) == apart, lift


@pytest.mark.parametrize("levels", [1, 2])
def test_a_smooth_thin_solid_is_cleared_whole(levels):
    # every region of patches is certified and every pair of patches across
    # the wall is separated, so no triangle pair is left to test
    result = build(surfaces.torus(50, 30).mesh, levels, 0.05, check=False)
    mesh = result.solid.mesh
    assert cleared_everything(mesh.vertices, mesh.triangles(), solid_patches(result, levels))


def test_strongly_curved_patches_are_cleared_by_their_quarters(monkeypatch):
    # twelve control faces around: each patch bends further across its own
    # normal than the wall is thick, so a patch and the one opposite it on
    # the other sheet are apart only quarter by quarter
    result = build(surfaces.torus(12, 8).mesh, 3, 0.02, check=False)
    mesh = result.solid.mesh
    groups = solid_patches(result, 3)
    assert cleared_everything(mesh.vertices, mesh.triangles(), groups)
    monkeypatch.setattr(patch_clearing, "_SPLITS", 0)
    assert not cleared_everything(mesh.vertices, mesh.triangles(), groups)


@pytest.mark.parametrize("splits", [0, 1, 3])
def test_quartered_patches_report_exactly_what_the_plain_test_reports(monkeypatch, splits):
    # a wall thicker than the spiral's gap: crossings that only the
    # triangle test finds, after any number of quarterings
    monkeypatch.setattr(patch_clearing, "_SPLITS", splits)
    result = build(spiral_strip(gap=0.08), 3, 0.1, check=False)
    mesh = result.solid.mesh
    plain = self_intersections(mesh.vertices, mesh.triangles())
    assert len(plain)
    fast = self_intersections(mesh.vertices, mesh.triangles(), patches=solid_patches(result, 3))
    assert np.array_equal(fast, plain)


@pytest.mark.parametrize("chunk", [1, 7, 100])
def test_patch_tests_in_small_batches_report_the_same_pairs(monkeypatch, chunk):
    # the patch tests work a batch of whole runs (patches, parts, regions'
    # boundaries) at a time: batches of one run, of a few runs, and runs
    # larger than a batch must all clear and keep exactly the same
    result = build(spiral_strip(gap=0.08), 2, 0.1, check=False)
    mesh = result.solid.mesh
    groups = solid_patches(result, 2)
    whole = self_intersections(mesh.vertices, mesh.triangles(), patches=groups)
    assert len(whole)
    rows = patch_clearing.unresolved(*intersect._validated(mesh.vertices, mesh.triangles()),
                                     groups, intersect.REL_TOL)[0]
    assert 0 < len(rows) < len(mesh.triangles())
    monkeypatch.setattr(chunks, "CHUNK", chunk)
    assert np.array_equal(self_intersections(mesh.vertices, mesh.triangles(), patches=groups),
                          whole)
    assert np.array_equal(patch_clearing.unresolved(
        *intersect._validated(mesh.vertices, mesh.triangles()), groups, intersect.REL_TOL)[0], rows)


UNIT = st.tuples(*[st.floats(-1, 1)] * 3).filter(lambda v: np.dot(v, v) > 1e-6).map(
    lambda v: np.asarray(v) / np.linalg.norm(v))


@settings(max_examples=200, deadline=None)
# an edge so short its squares underflow (found by hypothesis: the frame came out askew)
@example([(np.array([1.0, 0.0, 0.0]), "any", (0.0, 1.7e-160, 3e-161), 0.0)], False)
# an edge all but along the normal (found by hypothesis: 1.2e-9 askew after one pass)
@example([(np.array([0.0, 1.0, 7.94728597e-08]) / np.hypot(1.0, 7.94728597e-08), "any",
           (0.0, 1.0, 0.0), 0.0)], False)
@given(st.lists(st.tuples(UNIT, st.sampled_from(["any", "along the normal", "none"]),
                          st.tuples(*[st.floats(-10, 10)] * 3), st.floats(-5, 5)),
                min_size=1, max_size=6),
       st.booleans())
def test_patch_frames_are_orthonormal_whatever_the_first_edge(patches, flat):
    """A patch's frame (its normal, then its first edge across it) is
    orthonormal also where that edge runs along the normal or has no length;
    a patch of no area (zero normal) gets finite axes."""
    normal = np.stack([n for n, _, _, _ in patches], axis=1)
    along = np.stack([n * s if kind == "along the normal" else
                      np.zeros(3) if kind == "none" else np.asarray(e)
                      for n, kind, e, s in patches], axis=1)
    if flat:
        normal[:, 0] = 0.0
    with np.errstate(divide="raise", invalid="raise"):
        frame = frames(normal, along)
    assert np.isfinite(frame).all()
    gram = np.einsum("akm,bkm->abm", frame, frame)
    whole = slice(1, None) if flat else slice(None)
    np.testing.assert_allclose(gram[:, :, whole],
                               np.broadcast_to(np.eye(3)[:, :, None], gram[:, :, whole].shape),
                               atol=1e-9)
    # where the first edge has a part across the normal, the second axis follows it
    across = along - np.einsum("km,km->m", along, normal) * normal
    keep = np.linalg.norm(across, axis=0) > 1e-6 * np.maximum(np.linalg.norm(along, axis=0), 1)
    keep[0] &= not flat
    assert np.all(np.einsum("km,km->m", frame[1], across)[keep] > 0)
