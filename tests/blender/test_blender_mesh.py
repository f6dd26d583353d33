"""Whether a Blender mesh holds a core mesh's faces (``blender_mesh.same_faces``), which
decides whether a rebuild writes only positions: true exactly when the faces are equal,
for any faces, whether or not it has to read Blender's face starts to tell."""

import bpy
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from blender_manifold_addon.core.mesh import PolyMesh
from test_sculpture import load


@pytest.fixture
def blender_mesh(empty_scene):
    return load("bl.mesh")


def distinct_runs(corners, sizes):
    """Whether each face of ``sizes`` over ``corners`` has distinct vertices (as any
    Blender face has)."""
    offsets = np.r_[0, np.cumsum(sizes)]
    return all(len(set(corners[a:b].tolist())) == b - a for a, b in zip(offsets, offsets[1:]))


@st.composite
def regrouped_faces(draw):
    """Faces over a few vertices, and the same corners in faces of other sizes."""
    n = draw(st.integers(6, 40))
    sizes = draw(st.lists(st.integers(3, 6), min_size=1, max_size=8))
    corners = np.array(draw(st.lists(st.integers(0, n - 1), min_size=sum(sizes),
                                     max_size=sum(sizes))))
    others = [st.permutations(sizes).filter(lambda s: list(s) != sizes)] \
        if len(set(sizes)) > 1 else []
    if sum(sizes) == 4 * len(sizes) and set(sizes) != {4}:
        others.append(st.just([4] * len(sizes)))  # all quads: read at strides
    other = draw(st.one_of(others)) if others else None
    return n, corners, sizes, other


def poly(n, corners, sizes):
    rng = np.random.default_rng(len(corners))
    return PolyMesh(rng.random((n, 3)), corners, np.r_[0, np.cumsum(sizes)])


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(regrouped_faces())
def test_a_mesh_has_the_faces_it_was_written_with_and_no_others(blender_mesh, case):
    n, corners, sizes, other = case
    if not distinct_runs(corners, sizes):
        return
    written = poly(n, corners, sizes)
    mesh = blender_mesh.write_polymesh(written, "faces")
    try:
        assert blender_mesh.same_faces(mesh, written)
        moved = PolyMesh(written.vertices + 1.0, corners, written.face_offsets)
        assert blender_mesh.same_faces(mesh, moved)
        if other is not None and distinct_runs(corners, other):
            assert not blender_mesh.same_faces(mesh, poly(n, corners, other))
        turned = np.roll(corners, 1)
        assert blender_mesh.same_faces(mesh, poly(n, turned, sizes)) == bool(
            np.array_equal(turned, corners))
    finally:
        bpy.data.meshes.remove(mesh)


def test_faces_starting_at_one_vertex_are_told_apart_too(blender_mesh):
    """Consecutive faces from the same first vertex, where the edge at a face's end
    alone could not tell where it ends: the face starts are read."""
    corners = np.array([0, 1, 2, 3, 0, 4, 5])
    written = poly(6, corners, [4, 3])
    mesh = blender_mesh.write_polymesh(written, "fan")
    try:
        assert blender_mesh.same_faces(mesh, written)
        assert not blender_mesh.same_faces(mesh, poly(6, corners, [3, 4]))
    finally:
        bpy.data.meshes.remove(mesh)


@pytest.mark.parametrize("sizes, other", [([3, 5, 4], [4, 4, 4]), ([4, 4, 4], [5, 3, 4]),
                                          ([4, 6, 3, 3], [4, 4, 4, 4])])
def test_quads_and_other_faces_over_the_same_corners_are_told_apart(blender_mesh, sizes, other):
    corners = np.arange(sum(sizes)) % 7
    written = poly(7, corners, sizes)
    mesh = blender_mesh.write_polymesh(written, "regrouped")
    try:
        assert blender_mesh.same_faces(mesh, written)
        assert not blender_mesh.same_faces(mesh, poly(7, corners, other))
    finally:
        bpy.data.meshes.remove(mesh)
