"""The polygon mesh's own derived arrays."""

import numpy as np
import pytest

from blender_manifold_addon.core.mesh import PolyMesh

POINTS = np.arange(24, dtype=float).reshape(8, 3)


@pytest.mark.parametrize("faces, fans", [
    ([[0, 1, 2, 3], [4, 5, 6, 7]], [[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]]),
    ([[0, 1, 2], [5, 6, 7]], [[0, 1, 2], [5, 6, 7]]),
    ([[0, 1, 2, 3, 4], [5, 6, 7], [7, 6, 1, 0]],
     [[0, 1, 2], [0, 2, 3], [0, 3, 4], [5, 6, 7], [7, 6, 1], [7, 1, 0]]),
])
@pytest.mark.parametrize("dtype", [np.int64, np.int32])
def test_triangles_are_each_faces_fan_in_the_asked_type(faces, fans, dtype):
    triangles = PolyMesh.from_faces(POINTS, faces).triangles(dtype)
    assert triangles.dtype == dtype
    assert triangles.tolist() == fans


@pytest.mark.parametrize("faces", [[[0, 1, 2, 3], [4, 5, 6, 7]], [[0, 1, 2, 3, 4], [5, 6, 7]]])
def test_reversed_corners_wind_each_face_back_from_its_first_corner(faces):
    mesh = PolyMesh.from_faces(POINTS, faces)
    reversed_faces = mesh.corner_verts[mesh.reversed_corners()]
    assert np.split(reversed_faces, mesh.face_offsets[1:-1])[0].tolist() == \
        [faces[0][0]] + faces[0][:0:-1]
    assert reversed_faces.tolist() == sum(([f[0]] + f[:0:-1] for f in faces), [])


def test_vector_areas_of_quads_and_other_faces():
    square = np.array([[0, 0, 0], [2, 0, 0], [2, 3, 0], [0, 3, 0], [0, 0, 1], [0, 3, 1.0]])
    quads = PolyMesh.from_faces(square, [[0, 1, 2, 3], [0, 3, 5, 4]])
    assert np.allclose(quads.vector_areas(), [[0, 0, 6], [3, 0, 0]])
    mixed = PolyMesh.from_faces(square, [[0, 1, 2, 3], [0, 3, 5]])
    assert np.allclose(mixed.vector_areas(), [[0, 0, 6], [1.5, 0, 0]])
