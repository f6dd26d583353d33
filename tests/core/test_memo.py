"""Reusing what the faces decide between builds (core/memo.py): a build
that reuses it must equal, to the bit, a build from nothing; new faces
must never be served old connectivity; the checks that depend on the
positions still run; nothing cached can be changed by accident."""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from blender_manifold_addon.core import errors, memo
from blender_manifold_addon.core.mesh import PolyMesh
from blender_manifold_addon.core.pipeline import build

from . import surfaces
from .strategies import any_surfaces, face_flips

THIN = 0.04


def moved(mesh, rng, amount=1e-3):
    """The same faces with every vertex moved a little."""
    size = np.ptp(mesh.vertices, axis=0).max()
    return PolyMesh(mesh.vertices + amount * size * rng.standard_normal(mesh.vertices.shape),
                    mesh.corner_verts.copy(), mesh.face_offsets.copy())


def cold(mesh, levels, **options):
    """A build from nothing: no plan, nothing kept."""
    return build(mesh, levels, THIN, **options)


def assert_same(a, b):
    assert np.array_equal(a.solid.mesh.vertices, b.solid.mesh.vertices)
    assert np.array_equal(a.solid.mesh.corner_verts, b.solid.mesh.corner_verts)
    assert np.array_equal(a.solid.mesh.face_offsets, b.solid.mesh.face_offsets)
    assert np.array_equal(a.surface.positions, b.surface.positions)
    da, db = a.as_dict(), b.as_dict()
    da.pop("timings"), db.pop("timings")
    assert da == db


@settings(max_examples=20, deadline=None)
@given(any_surfaces(), st.integers(1, 2), st.data())
def test_a_build_that_reuses_the_faces_equals_one_from_nothing(surface, levels, data):
    rng = np.random.default_rng(data.draw(st.integers(0, 2 ** 32 - 1)))
    plan = memo.Recent(2)
    first = build(surface.mesh, levels, THIN, plan=plan)
    # the next mesh: the same faces moved, or some of them wound the other way
    flips = data.draw(face_flips(surface.mesh.n_faces))
    mesh = moved(surface.mesh.flipped(flips), rng)
    warm = build(mesh, levels, THIN, plan=plan)
    assert (warm.surface.he is first.surface.he) == (not flips.any())
    assert_same(warm, cold(mesh, levels))


def test_moved_vertices_reuse_every_level_and_the_solid_faces():
    mesh = surfaces.twisted_ring(1, around=24).mesh
    plan = memo.Recent(2)
    a = build(mesh, 2, THIN, plan=plan)
    b = build(moved(mesh, np.random.default_rng(1)), 2, THIN, plan=plan)
    assert b.surface.he is a.surface.he
    assert b.solid.mesh.corner_verts is a.solid.mesh.corner_verts
    assert b.topology is a.topology
    assert not np.array_equal(b.solid.mesh.vertices, a.solid.mesh.vertices)


def test_same_counts_other_faces_are_analysed_afresh():
    # an annulus, then a Möbius band: as many vertices and faces, glued otherwise
    annulus = surfaces.twisted_ring(0, around=24).mesh
    band = surfaces.twisted_ring(1, around=24).mesh
    assert (annulus.n_vertices, annulus.n_faces) == (band.n_vertices, band.n_faces)
    plan = memo.Recent(2)
    first = build(annulus, 1, THIN, plan=plan)
    warm = build(band, 1, THIN, plan=plan)
    assert warm.surface.he is not first.surface.he
    assert (warm.topology.components[0].sides, warm.topology.components[0].borders) == (1, 1)
    assert_same(warm, cold(band, 1))


@pytest.mark.parametrize("spoil,error", [
    (lambda v, f: v.__setitem__((5, 1), np.nan), errors.NonFiniteVertexError),
    (lambda v, f: v.__setitem__(list(f[3]), v[f[3][0]]), errors.ZeroAreaFaceError),
])
def test_the_position_checks_run_on_reused_faces(spoil, error):
    mesh = surfaces.torus(8, 6).mesh
    plan = memo.Recent(2)
    build(mesh, 1, THIN, plan=plan)
    vertices = mesh.vertices.copy()
    faces = mesh.faces()
    spoil(vertices, faces)
    bad = PolyMesh(vertices, mesh.corner_verts, mesh.face_offsets)
    with pytest.raises(error) as warm:
        build(bad, 1, THIN, plan=plan)
    with pytest.raises(error) as fresh:
        cold(bad, 1)
    assert str(warm.value) == str(fresh.value)


def test_unreferenced_vertices_are_warned_about_and_dropped_every_time():
    base = surfaces.torus(8, 6).mesh
    mesh = PolyMesh(np.vstack([base.vertices, [[9.0, 9.0, 9.0]]]), base.corner_verts,
                    base.face_offsets)
    plan = memo.Recent(2)
    results = []
    for _ in range(2):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            results.append(build(mesh, 1, THIN, plan=plan))
        assert [type(w.message) for w in caught] == [errors.UnreferencedVertexWarning]
        assert "48" in str(caught[0].message)
    assert results[1].surface.he is results[0].surface.he
    assert_same(results[0], results[1])
    assert len(results[1].surface.positions) == len(results[0].surface.positions)


def test_cached_arrays_are_read_only_and_the_input_is_not():
    mesh = surfaces.torus(8, 6).mesh
    result = cold(mesh, 1)
    for array in (result.surface.he.vert, result.solid.mesh.corner_verts,
                  result.surface.control_face, result.surface.sides):
        with pytest.raises(ValueError):
            array[0] = 1
    mesh.corner_verts[0] = mesh.corner_verts[0]
    mesh.face_offsets[0] = 0
    # positions are never cached
    result.solid.mesh.vertices[0] += 0.0


def test_only_the_most_recent_faces_are_kept():
    plan = memo.Recent(2)
    meshes = [surfaces.torus(8 + k, 6).mesh for k in range(plan.size + 1)]
    first = [build(m, 1, None, plan=plan).surface.he for m in meshes]
    assert len(plan.entries) == plan.size
    again = [build(m, 1, None, plan=plan).surface.he for m in reversed(meshes)]
    # the oldest was dropped; the others were found again
    assert again[-1] is not first[0]
    assert all(a is b for a, b in zip(again[:-1], reversed(first[1:])))


def test_recent_compares_keys_by_content():
    recent = memo.Recent(2)
    key = (3, np.arange(4))
    recent.put(key, "a")
    assert recent.get((3, np.arange(4))) == "a"
    assert recent.get((3, np.arange(4).astype(np.int32))) is None
    assert recent.get((4, np.arange(4))) is None
    assert recent.get((3, np.arange(5))) is None
    key[1][0] = 7  # the stored key is a copy
    assert recent.get((3, np.arange(4))) == "a"


@pytest.mark.parametrize("sharpness", [0.5, 1.0, 3.0])
def test_creases_and_kept_corners_on_reused_faces(sharpness):
    # the rules' index arrays are reused; the crease blend and corners are not
    band = surfaces.twisted_ring(1, around=24).mesh
    edges = np.array([band.corner_verts[:2], band.corner_verts[4:6]])
    options = dict(creases=(edges, sharpness), keep_corners=True)
    plan = memo.Recent(2)
    build(band, 2, THIN, plan=plan)  # the same faces built before without creases
    mesh = moved(band, np.random.default_rng(3))
    warm = build(mesh, 2, THIN, plan=plan, **options)
    assert_same(warm, cold(mesh, 2, **options))


def test_a_build_without_a_plan_keeps_nothing():
    mesh = surfaces.torus(8, 6).mesh
    assert cold(mesh, 1).surface.he is not cold(mesh, 1).surface.he


def test_each_owner_keeps_its_own_faces():
    """Three sculptures rebuilt in turn, each with its plan: none evicts another."""
    meshes = [surfaces.torus(8 + k, 6).mesh for k in range(3)]
    plans = [memo.Recent(1) for _ in meshes]
    first = [build(m, 2, THIN, plan=p).surface.he for m, p in zip(meshes, plans)]
    again = [build(moved(m, np.random.default_rng(k)), 2, THIN, plan=p).surface.he
             for k, (m, p) in enumerate(zip(meshes, plans))]
    assert all(a is b for a, b in zip(first, again))


def test_a_plan_stays_within_its_bytes():
    mesh = surfaces.torus(12, 8).mesh
    unbounded = memo.Recent(2)
    build(mesh, 2, THIN, plan=unbounded)
    size = unbounded.nbytes()
    # what the faces decide at level 2, solid and checks included, well above the control mesh
    assert size > 10 * (mesh.corner_verts.nbytes + mesh.face_offsets.nbytes)
    roomy, tight = memo.Recent(2, max_bytes=size), memo.Recent(2, max_bytes=size - 1)
    for plan in (roomy, tight):
        build(mesh, 2, THIN, plan=plan)
        assert plan.nbytes() <= plan.max_bytes
    assert len(roomy.entries) == 1 and tight.entries == []
    # two face sets in a plan with room for one: the newer is kept
    other = surfaces.torus(10, 8).mesh
    kept = build(other, 2, THIN, plan=roomy).topology
    assert [value.topology for _, value in roomy.entries] == [kept]


class Plan:
    """What a build plan hangs its arrays on (``memo.cached``'s owner)."""


@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_a_plan_gives_manifold3d_s_own_verdict_for_any_positions(data):
    """The plan runs manifold3d once per triangles; for any later positions
    (finite, NaN, infinite, beyond float32) and triangles that may be
    broken, its verdict is what manifold3d says afresh."""
    from blender_manifold_addon.core.refereeing import manifold_status
    from blender_manifold_addon.core.referee import in_process
    solid = cold(surfaces.torus(8, 5).mesh, 1).solid.mesh
    triangles = solid.triangles(np.int32)
    if data.draw(st.booleans(), label="break the triangles"):
        drop = data.draw(st.integers(0, len(triangles) - 1), label="dropped triangle")
        triangles = np.delete(triangles, drop, axis=0)
    plan = Plan()
    special = st.sampled_from([np.nan, np.inf, -np.inf, 1e39, -3.5e38, 0.0])
    for _ in range(3):
        vertices = solid.vertices * data.draw(st.floats(0.5, 2.0), label="scale")
        for _ in range(data.draw(st.integers(0, 2), label="special values")):
            at = data.draw(st.integers(0, vertices.size - 1), label="where")
            vertices.flat[at] = data.draw(special, label="value")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # float32 overflow
            assert manifold_status(vertices, triangles, plan) == in_process(vertices, triangles)
