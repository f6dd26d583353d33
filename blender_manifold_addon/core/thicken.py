"""Two-sided thickening on the orientation double cover.

Each surface vertex v gets two offset points, v+ and v-, at ±d along its
normal. A face is copied twice: once wound as stored, each corner placed on
its own side (see ``fans``), and once reversed on the opposite sides. Where a
seam flips the winding, the copy "as stored" of one face meets the reversed
copy of its neighbour, so on a single-sided surface both copies form one
connected sheet: the boundary of the double cover, embedded. Every border
edge gets a rim quad joining the two copies. Each face of the result has its
normal pointing away from the wall's mid-surface, so the solid is closed and
outward oriented.
"""

from dataclasses import dataclass

import numpy as np

from .mesh import PolyMesh


@dataclass
class Solid:
    mesh: PolyMesh
    #: surface face each solid face was made from (for a rim quad: the face of its border edge)
    source_face: np.ndarray
    #: +1 for the copy wound as stored, -1 for the reversed copy, 0 for rims
    sheet: np.ndarray
    #: the surface's vertex normals and face vector areas, which the checks reuse
    normals: np.ndarray
    surface_area: np.ndarray
    thickness: float


def vertex_normals(positions, he, sides, face_area):
    """Area-weighted normals, each face counted on its corner's side."""
    contrib = face_area[he.face] * sides[:, None]
    n = np.stack([np.bincount(he.vert, weights=contrib[:, k], minlength=len(positions))
                  for k in range(3)], axis=1)
    length = np.linalg.norm(n, axis=1)
    return n / np.maximum(length, 1e-300)[:, None]


def thicken(positions, he, sides, thickness, *, even=True, max_stretch=3.0):
    """Build the closed solid of wall thickness ``thickness`` around the
    surface given by ``positions``, connectivity ``he`` and corner ``sides``.

    With ``even``, each vertex moves the distance d along its normal that
    best keeps the wall t measured perpendicular to its faces: d cos = t/2 in
    the least-squares sense over its faces (area-weighted), so a crease of
    90° gets d = t/2 · √2 instead of thinning the wall. ``max_stretch`` caps
    d / (t/2) at sharp spikes."""
    corner_verts = he.vert
    offsets = he.face_offsets()
    surface = PolyMesh(positions, corner_verts, offsets)
    area_vec = surface.vector_areas()
    normals = vertex_normals(positions, he, sides, area_vec)
    half = 0.5 * thickness
    n_v = len(positions)
    if even:
        area = np.linalg.norm(area_vec, axis=1)
        cos = sides * np.einsum("ij,ij->i", area_vec[he.face], normals[corner_verts]) \
            / np.maximum(area[he.face], 1e-300)
        w = area[he.face]
        stretch = np.bincount(corner_verts, weights=w * cos, minlength=n_v) \
            / np.maximum(np.bincount(corner_verts, weights=w * cos * cos, minlength=n_v), 1e-300)
        dist = half * np.clip(stretch, 1.0, max_stretch)
    else:
        dist = np.full(n_v, half)
    shift = normals * dist[:, None]
    points = np.empty((2 * n_v, 3))
    points[0::2] = positions + shift
    points[1::2] = positions - shift

    # offset point of each corner on its own side (+) and on the other (-)
    own = 2 * corner_verts + (sides < 0)
    other = 2 * corner_verts + (sides > 0)
    n_f = he.n_faces
    rev = surface.reversed_corners()
    border = np.flatnonzero(he.twin < 0)
    nb = he.next[border]
    rims = np.stack([own[nb], own[border], other[border], other[nb]], axis=1).ravel()
    corners = np.concatenate([own, other[rev], rims])
    face_offsets = np.concatenate([offsets, offsets[1:] + offsets[-1],
                                   2 * offsets[-1] + 4 * np.arange(1, len(border) + 1)])
    source = np.concatenate([np.arange(n_f), np.arange(n_f), he.face[border]])
    sheet = np.concatenate([np.ones(n_f, np.int8), -np.ones(n_f, np.int8),
                            np.zeros(len(border), np.int8)])
    mesh = PolyMesh(points, corners, face_offsets)
    return Solid(mesh, source, sheet, normals, area_vec, thickness)
