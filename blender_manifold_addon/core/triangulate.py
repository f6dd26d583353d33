"""Triangles for a solid built without subdivision.

A fan from each face's first corner is safe on a subdivided level (each
diagonal joins a vertex point to its face's own face point), but not on a
control mesh: where two faces share two edges (a vertex between them only),
both fans may cut along the same diagonal, which then has four triangles.
Here each face's corners are turned so that its fan (from the first corner,
as the solid and the STL cut it) has no diagonal that is an edge of the mesh
or a diagonal of another face, and, where a corner allows it, no triangle
without area. Turning the corners moves no point and keeps
the winding, so the solid is the same, only cut differently."""

from collections import Counter

import numpy as np

from .errors import MeshError
from .fans import corner_sides
from .mesh import HalfEdges, PolyMesh
from .subdivide import Level


class TriangulationError(MeshError):
    element = "face"
    what = ("faces cannot be cut into triangles without an edge of three or more: build "
            "with at least one subdivision level")

    def __init__(self, faces: list[int]):
        super().__init__(f"faces {faces} cannot be cut into triangles without an edge of "
                         f"three or more: build with at least one subdivision level", faces)


def _keys(a, b, n):
    return np.minimum(a, b) * np.int64(n) + np.maximum(a, b)


def _diagonals(corners, apex):
    """The fan diagonals of a face with vertices ``corners`` from corner ``apex``."""
    k = len(corners)
    return [(corners[apex], corners[(apex + j) % k]) for j in range(2, k - 1)]


def _flat(points):
    """Which of the triangles with corners ``points`` (k, 3, 3) have no area."""
    cross = np.cross(points[:, 1] - points[:, 0], points[:, 2] - points[:, 0])
    return np.abs(cross).max(axis=1) == 0


def fan_apexes(mesh: PolyMesh) -> np.ndarray:
    """The corner (0-based within its face) each face's fan starts from:
    the first whose diagonals clash with nothing, and whose triangles all
    have an area where some corner gives that (a face with three corners in
    a line, as where a vertex splits an edge). Raises ``TriangulationError``
    for faces that no corner serves."""
    n = mesh.n_vertices
    apex = np.zeros(mesh.n_faces, dtype=np.int64)
    cv = mesh.corner_verts
    edges = set(_keys(cv, cv[mesh.next_corner()], n).tolist())
    tri = mesh.triangles()
    sizes = mesh.face_sizes
    # the diagonals of the fans from corner 0: each triangle's edge 0-2 but the last's
    last = np.cumsum(sizes - 2) - 1
    inner = np.ones(len(tri), dtype=bool)
    inner[last] = False
    diagonal = _keys(tri[inner, 0], tri[inner, 2], n)
    owner = np.repeat(np.arange(mesh.n_faces), sizes - 2)[inner]
    uniq, counts = np.unique(diagonal, return_counts=True)
    clash = np.isin(diagonal, list(edges)) | np.isin(diagonal, uniq[counts > 1])
    face_of = np.repeat(np.arange(mesh.n_faces), sizes - 2)
    redo = np.union1d(owner[clash], face_of[_flat(mesh.vertices[tri])])
    if not redo.size:
        return apex
    taken = Counter(diagonal.tolist())
    faces = mesh.faces()
    failed = []
    for f in redo.tolist():
        corners = faces[f]
        for d in _diagonals(corners, 0):
            taken[int(_keys(*d, n))] -= 1
        choices = []
        for a in range(len(corners)):
            keys = [int(_keys(*d, n)) for d in _diagonals(corners, a)]
            if not any(k in edges or taken[k] > 0 for k in keys):
                turned = corners[a:] + corners[:a]
                fan = mesh.vertices[[[turned[0], turned[i], turned[i + 1]]
                                     for i in range(1, len(turned) - 1)]]
                choices.append((bool(_flat(fan).any()), a, keys))
        if not choices:
            failed.append(f)
            choices = [(True, 0, [int(_keys(*d, n)) for d in _diagonals(corners, 0)])]
        _, apex[f], keys = min(choices)
        for k in keys:
            taken[k] += 1
    if failed:
        raise TriangulationError(failed)
    return apex


def fans_turned(level: Level) -> Level:
    """The unsubdivided ``level`` with each face's corners turned to start at
    the corner ``fan_apexes`` picks (the same faces, wound as before), or the
    level itself where every fan from the first corner is clash-free."""
    mesh = level.mesh()
    apex = fan_apexes(mesh)
    if not apex.any():
        return level
    sizes = mesh.face_sizes
    start = np.repeat(mesh.face_offsets[:-1], sizes)
    turned = start + (np.arange(mesh.n_corners) - start + np.repeat(apex, sizes)) \
        % np.repeat(sizes, sizes)
    he = HalfEdges.build(PolyMesh(mesh.vertices, mesh.corner_verts[turned], mesh.face_offsets))
    return Level(level.positions, he, np.zeros(he.n_edges), corner_sides(he), level.control_face)
