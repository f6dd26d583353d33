"""Check that a PolyMesh is a 2-manifold the pipeline can work on.

Cheap per-element checks run first so that the error names the most basic
defect; the connectivity checks (edges, fans) need a well-formed face list."""

import warnings

import numpy as np

from . import errors
from .fans import corner_sides
from .mesh import HalfEdges, PolyMesh


def _zero_area_faces(mesh):
    area = np.linalg.norm(mesh.vector_areas(), axis=1)
    v = mesh.vertices
    seg = np.linalg.norm(v[mesh.corner_verts[mesh.next_corner()]] - v[mesh.corner_verts], axis=1)
    perimeter = np.bincount(mesh.corner_faces, weights=seg, minlength=mesh.n_faces)
    return np.flatnonzero(area <= 1e-12 * perimeter ** 2)


def _repeated_vertex_faces(mesh):
    keys = mesh.corner_faces * np.int64(max(mesh.n_vertices, 1)) + mesh.corner_verts
    s = np.sort(keys)
    dup = s[1:][s[1:] == s[:-1]]
    return np.unique(dup // max(mesh.n_vertices, 1))


def _duplicate_faces(mesh):
    """Pairs (face, earlier face with the same vertex set)."""
    pairs = []
    sizes = mesh.face_sizes
    for k in np.unique(sizes):
        ids = np.flatnonzero(sizes == k)
        rows = np.sort(mesh.corner_verts[mesh.face_offsets[ids][:, None] + np.arange(k)], axis=1)
        _, first, inverse = np.unique(rows, axis=0, return_index=True, return_inverse=True)
        inverse = inverse.ravel()
        dup = np.flatnonzero(first[inverse] != np.arange(len(ids)))
        pairs.append(np.stack([ids[dup], ids[first[inverse[dup]]]], axis=1))
    return np.concatenate(pairs) if pairs else np.zeros((0, 2), dtype=np.int64)


def _check_coordinates(mesh):
    bad = np.flatnonzero(~np.isfinite(mesh.vertices).all(axis=1))
    if bad.size:
        raise errors.NonFiniteVertexError(bad)
    bad = np.flatnonzero((np.abs(mesh.vertices) > errors.MAX_COORDINATE).any(axis=1))
    if bad.size:
        raise errors.CoordinateRangeError(bad)


def _check_areas(mesh):
    bad = _zero_area_faces(mesh)
    if bad.size:
        raise errors.ZeroAreaFaceError(bad)


def validate_positions(mesh: PolyMesh) -> None:
    """The checks of ``validate`` that depend on the vertex positions, for a
    mesh whose faces have passed ``validate`` before (same errors, same order)."""
    _check_coordinates(mesh)
    _check_areas(mesh)


def validate(mesh: PolyMesh) -> tuple[HalfEdges, np.ndarray]:
    """Raise the matching ``MeshError`` subclass for the first kind of defect
    found; warn about unreferenced vertices. Returns ``(halfedges, sides)`` so
    callers do not rebuild the connectivity."""
    if not mesh.n_faces:
        raise errors.EmptyMeshError(mesh.n_vertices)
    _check_coordinates(mesh)
    cv = mesh.corner_verts
    out = (cv < 0) | (cv >= mesh.n_vertices)
    if out.any():
        raise errors.BadFaceIndexError(np.unique(mesh.corner_faces[out]), mesh.n_vertices)
    bad = np.flatnonzero(mesh.face_sizes < 3)
    if bad.size:
        raise errors.DegenerateFaceError(bad)
    bad = _repeated_vertex_faces(mesh)
    if bad.size:
        raise errors.RepeatedVertexError(bad)
    _check_areas(mesh)
    bad = _duplicate_faces(mesh)
    if bad.size:
        raise errors.DuplicateFaceError(bad)
    he = HalfEdges.build(mesh)
    sides = corner_sides(he)
    unused = np.flatnonzero(np.bincount(cv, minlength=mesh.n_vertices) == 0)
    if unused.size:
        warnings.warn(errors.UnreferencedVertexWarning(unused), stacklevel=2)
    return he, sides
