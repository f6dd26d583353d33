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

from . import memo
from .mesh import HalfEdges, PolyMesh
from .stars import row_blocks, row_sums, stars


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


def thicken(positions: np.ndarray, he: HalfEdges, sides: np.ndarray, thickness: float, *,
            even: bool = True, max_stretch: float = 3.0) -> Solid:
    """Build the closed solid of wall thickness ``thickness`` around the
    surface given by ``positions``, connectivity ``he`` and corner ``sides``.

    With ``even``, each vertex moves the distance d along its normal that
    best keeps the wall t measured perpendicular to its faces: d cos = t/2 in
    the least-squares sense over its faces (area-weighted), so a crease of
    90° gets d = t/2 · √2 instead of thinning the wall. ``max_stretch`` caps
    d / (t/2) at sharp spikes."""
    faces = solid_faces(he, sides)
    surface = PolyMesh(positions, he.vert, faces.surface_offsets)
    area_vec = surface.vector_areas(
        memo.cached(he, "quad columns", (), surface.quad_columns) if he.quads else None)
    n_v, n_f = len(positions), len(area_vec)
    normals = np.empty((n_v, 3))
    # per row: a face's vector area as it counts on either side, and one over
    # its area; then a face of no area for the stars' padding (see
    # ``_face_stars``). Rows of four float64 are gathered about twice as fast
    # as rows of three (numpy copies 32-byte rows whole), and four times as
    # fast as a gather per coordinate.
    # (``empty``, not ``zeros``: a calloc of this size is fresh pages, faulted in)
    a = np.empty((2 * n_f + 1, 4))
    a[:n_f, :3] = area_vec
    np.negative(area_vec, out=a[n_f:-1, :3])
    a[-1] = 0.0
    if even:
        inverse = np.einsum("ij,ij->i", area_vec, area_vec)
        np.sqrt(inverse, out=inverse)
        np.maximum(inverse, 1e-300, out=inverse)
        np.divide(1.0, inverse, out=inverse)
        a[:n_f, 3] = inverse
        a[n_f:-1, 3] = inverse
    half = 0.5 * thickness
    # each vertex's two points, v+ and v-, as rows 2v and 2v + 1, written block
    # by block (no whole-surface temporaries: those were fresh memory to fault
    # in on every build)
    points = np.empty((2 * n_v, 3))
    plus, minus = points[0::2], points[1::2]
    for vertices, face in (block for star in _face_stars(he, sides)
                           for block in row_blocks(*star)):
        at = np.take(a, face, axis=0)
        # sums along the rows (``sum`` is several times slower)
        total = np.einsum("vik->vk", at[:, :, :3])
        length = np.sqrt(np.einsum("ij,ij->i", total, total))
        n = total / np.maximum(length, 1e-300)[:, None]
        normals[vertices] = n
        if even:
            # with w a face's area and cos its angle to the normal, d cos = t/2 in
            # the least-squares sense is d = t/2 · Σ w cos / Σ w cos²; Σ w cos is
            # the unnormalised normal's length, and w cos² = (vector area · normal)² / w
            dot = np.einsum("vik,vk->vi", at[:, :, :3], n)
            dot *= dot
            dot *= at[:, :, 3]
            shift = n * (half * np.clip(length / np.maximum(row_sums(dot), 1e-300), 1.0,
                                        max_stretch))[:, None]
        else:
            shift = n * half
        p = positions[vertices]
        # rounded as STL files and Blender meshes hold them, so the checks see
        # what is written
        plus[vertices] = (p + shift).astype(np.float32)
        minus[vertices] = (p - shift).astype(np.float32)
    mesh = PolyMesh(points, faces.corners, faces.offsets)
    return Solid(mesh, faces.source, faces.sheet, normals, area_vec, thickness)


def _face_stars(he, sides):
    """Per ``stars.Star``: its vertices, and each row's faces as indices into
    the faces' values on the reference side (f), then on the other (n_f + f),
    then one past them (the padding), once per connectivity."""
    def compute():
        n_f = he.n_faces
        return [(star.vertices,
                 star.of(he.face + np.where(sides < 0, n_f, 0), 2 * n_f)) for star in stars(he)]
    return memo.cached(he, "face stars", (sides,), compute)


@dataclass
class SolidFaces:
    """The solid's faces, which connectivity alone decides: corners (as
    offset points: 2v on vertex v's reference side, 2v + 1 on the other),
    face offsets, source faces and sheets (see ``Solid``); and the surface's
    face offsets."""
    corners: np.ndarray
    offsets: np.ndarray
    source: np.ndarray
    sheet: np.ndarray
    surface_offsets: np.ndarray


def solid_faces(he: HalfEdges, sides: np.ndarray) -> "SolidFaces":
    """``SolidFaces`` of the surface ``he`` with corner ``sides``, once per
    connectivity (see ``memo``)."""
    return memo.cached(he, "solid faces", (sides,), lambda: _solid_faces(he, sides))


def _solid_faces(he, sides):
    offsets = he.face_offsets()
    # offset point of each corner on its own side (+) and on the other (-)
    own = 2 * he.vert + (sides < 0)
    other = 2 * he.vert + (sides > 0)
    n_f = he.n_faces
    rev = PolyMesh(np.zeros((0, 3)), he.vert, offsets).reversed_corners()
    border = np.flatnonzero(he.twin < 0)
    nb = he.next[border]
    rims = np.stack([own[nb], own[border], other[border], other[nb]], axis=1).ravel()
    corners = np.concatenate([own, other[rev], rims])
    face_offsets = np.concatenate([offsets, offsets[1:] + offsets[-1],
                                   2 * offsets[-1] + 4 * np.arange(1, len(border) + 1)])
    source = np.concatenate([np.arange(n_f), np.arange(n_f), he.face[border]])
    sheet = np.concatenate([np.ones(n_f, np.int8), -np.ones(n_f, np.int8),
                            np.zeros(len(border), np.int8)])
    return SolidFaces(corners, face_offsets, source, sheet, offsets)


