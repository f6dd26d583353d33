"""Each kind of bad input raises its own error, naming the culprits."""

import warnings

import numpy as np
import pytest

from blender_manifold_addon.core import errors
from blender_manifold_addon.core.mesh import PolyMesh
from blender_manifold_addon.core.validate import validate

from . import surfaces

GRID = np.array([[x, y, 0.0] for y in range(3) for x in range(3)])
QUADS = [[0, 1, 4, 3], [1, 2, 5, 4], [3, 4, 7, 6], [4, 5, 8, 7]]


def bad_meshes():
    """(name, mesh, error class, indices the error must name)."""
    nan = GRID.copy()
    nan[5, 1] = np.nan
    book = np.vstack([GRID, [[1, 0, 1.0], [1, 0, -1.0]]])
    bowtie = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0.0]])
    flat = GRID.copy()
    flat[[1, 4]] = flat[[0, 3]]  # face 0 collapses onto a line
    return [
        ("non-finite", PolyMesh.from_faces(nan, QUADS), errors.NonFiniteVertexError, [5]),
        ("index out of range", PolyMesh.from_faces(GRID, QUADS + [[6, 7, 9]]),
         errors.BadFaceIndexError, [4]),
        ("two corners", PolyMesh.from_faces(GRID, QUADS + [[0, 1]]),
         errors.DegenerateFaceError, [4]),
        ("repeated vertex", PolyMesh.from_faces(GRID, [[0, 1, 4, 1]] + QUADS[1:]),
         errors.RepeatedVertexError, [0]),
        ("zero area", PolyMesh.from_faces(flat, QUADS), errors.ZeroAreaFaceError, [0]),
        ("duplicate face", PolyMesh.from_faces(GRID, QUADS + [[4, 3, 0, 1]]),
         errors.DuplicateFaceError, [[4, 0]]),
        ("book spine", PolyMesh.from_faces(book, QUADS + [[0, 1, 9], [0, 1, 10]]),
         errors.NonManifoldEdgeError, [[0, 1]]),
        ("bow-tie", PolyMesh.from_faces(bowtie, [[0, 1, 2], [0, 3, 4]]),
         errors.NonManifoldVertexError, [0]),
    ]


@pytest.mark.parametrize("name,mesh,error,indices", bad_meshes(), ids=[c[0] for c in bad_meshes()])
def test_each_defect_has_its_own_error(name, mesh, error, indices):
    with pytest.raises(error) as info:
        validate(mesh)
    assert type(info.value) is error
    assert info.value.indices.tolist() == indices
    # the message names the indices too
    for i in np.ravel(indices):
        assert str(i) in str(info.value)


def test_error_classes_are_distinct():
    classes = {c[2] for c in bad_meshes()}
    assert len(classes) == len(bad_meshes())
    assert all(issubclass(c, errors.MeshError) for c in classes)


def test_unreferenced_vertices_warn_and_pass():
    pts = np.vstack([GRID, [[9, 9, 9.0]]])
    with pytest.warns(errors.UnreferencedVertexWarning, match="9"):
        validate(PolyMesh.from_faces(pts, QUADS))


def test_orientation_seams_are_not_errors():
    """A Möbius band has an edge whose faces run the same way: fine."""
    mesh = surfaces.twisted_ring(1).mesh
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        he, sides = validate(mesh)
    assert he.same_dir.any()
    assert set(np.unique(sides).tolist()) <= {-1, 1}


def test_a_bowtie_on_the_border_of_a_larger_mesh():
    """Two grids touching at one corner vertex."""
    second = GRID + [2.0, 2.0, 0.0]
    pts = np.vstack([GRID, np.delete(second, 0, axis=0)])
    # vertex 8 of the first grid is vertex 0 of the second
    remap = np.r_[8, np.arange(9, 17)]
    faces = QUADS + [remap[f].tolist() for f in QUADS]
    with pytest.raises(errors.NonManifoldVertexError) as info:
        validate(PolyMesh.from_faces(pts, faces))
    assert info.value.indices.tolist() == [8]
