"""The quick checks of the wall itself: folds, the thinnest wall, and its thickness against
the model.

Folds are offset faces that turned over (with the bend that made them); a wall may also be as
thick as the model is wide, or too thin for float32 at the model's coordinates.

Apart from the shells (``shells``): these weigh the wall against its thickness, and name
where it fails.
"""

import numpy as np

from .check_wording import Wording
from .mesh import HalfEdges
from .thicken import Solid


def folded_faces(solid: Solid, surface_area: np.ndarray, face_area2: np.ndarray) -> np.ndarray:
    """Surface faces whose offset copy turned over: its normal (from the
    solid faces' doubled vector areas ``face_area2``, (3, F)) no longer
    points the way of the surface face it was offset from."""
    sheet_faces = np.flatnonzero(solid.sheet != 0)
    expected = np.take(surface_area, solid.source_face[sheet_faces], axis=0) \
        * solid.sheet[sheet_faces, None]
    dot = np.einsum("ki,ik->i", np.take(face_area2, sheet_faces, axis=1), expected)
    return np.unique(solid.source_face[sheet_faces[dot <= 0]])


def curvature_radius(positions: np.ndarray, he: HalfEdges, normals: np.ndarray) -> np.ndarray:
    """Per vertex, the smallest radius of curvature along its edges, estimated
    from the turn of the (sign-free) vertex normal over the edge length."""
    a, b = he.edge_verts[:, 0], he.edge_verts[:, 1]
    cos = np.abs(np.einsum("ij,ij->i", normals[a], normals[b]))
    angle = np.arccos(np.clip(cos, -1.0, 1.0))
    length = np.linalg.norm(positions[a] - positions[b], axis=1)
    kappa = angle / np.maximum(length, 1e-300)
    k_v = np.zeros(len(positions))
    np.maximum.at(k_v, a, kappa)
    np.maximum.at(k_v, b, kappa)
    with np.errstate(divide="ignore"):
        return 1.0 / k_v


def fold_report(solid: Solid, positions: np.ndarray, he: HalfEdges, surface_area: np.ndarray,
                face_area2: np.ndarray) -> tuple[dict, np.ndarray]:
    """The JSON of the fold check, and every folded surface face."""
    faces = folded_faces(solid, surface_area, face_area2)
    out = {"count": int(len(faces)), "faces": faces[:100].tolist()}
    if len(faces):
        radius = curvature_radius(positions, he, solid.normals)
        # the tightest bend among the folded faces' corners says how much
        folded = np.zeros(he.n_faces, dtype=bool)
        folded[faces] = True
        verts = he.vert[folded[he.face]]
        worst = verts[np.argmin(radius[verts])]
        out["worst"] = {"vertex": int(worst), "radius": float(radius[worst]),
                        "half_thickness": float(0.5 * solid.thickness),
                        "ratio": float(0.5 * solid.thickness / radius[worst])}
    return out, faces


def wall_report(solid: Solid, he: HalfEdges, surface_area: np.ndarray, sides: np.ndarray) -> dict:
    """Thinnest wall: the distance between a vertex's two offset points,
    measured along each of its faces' normals."""
    a = surface_area
    inv = 1.0 / np.maximum(np.sqrt(a[:, 0] ** 2 + a[:, 1] ** 2 + a[:, 2] ** 2), 1e-300)
    points = solid.mesh.vertices
    quads = he.quads
    wall = np.zeros(he.n_halfedges)
    # per coordinate: contiguous gathers instead of rows of (n, 3) arrays
    for k in range(3):
        gap = np.take(points[0::2, k] - points[1::2, k], he.vert)
        unit = a[:, k] * inv
        gap *= np.repeat(unit, 4) if quads else np.take(unit, he.face)
        wall += gap
    wall *= sides
    i = int(np.argmin(wall))
    return {"value": float(wall[i]), "vertex": int(he.vert[i]), "target": float(solid.thickness)}


#: the coarsest float32 step (STL's and Blender's precision) allowed, as a
#: fraction of the wall
FLOAT32_STEP = 1e-3


def float32_problem(points: np.ndarray, thickness: float, say: Wording = Wording()) -> str | None:
    """Why float32 cannot hold a wall of ``thickness`` among ``points``, or
    None: its step at the largest coordinate must be under ``FLOAT32_STEP``
    of the wall, or the written file is not the solid checked."""
    reach = float(np.abs(points).max())
    step = float(np.spacing(np.float32(reach)))
    if step <= FLOAT32_STEP * thickness:
        return None
    return (f"coordinates reach {say.length(reach)}, where float32 (the precision of STL) "
            f"steps by {say.length(step)}, more than {FLOAT32_STEP:g} of the wall "
            f"{say.length(thickness)}: move the model nearer the origin")


def wall_size_problem(positions: np.ndarray, thickness: float,
                      say: Wording = Wording()) -> str | None:
    """Why a wall of ``thickness`` cannot be built around the surface at
    ``positions``, or None: one at least as thick as the model is wide has
    offsets that swallow the model's own shape (its points collapse and
    overlap), whatever the other checks make of it."""
    # per coordinate: several times faster than along axis 0 of (V, 3)
    extent = max(float(np.ptp(positions[:, k])) for k in range(3)) if len(positions) else 0.0
    if thickness < extent:
        return None
    return (f"the wall, {say.length(thickness)} thick, is as thick as the whole model is "
            f"wide ({say.length(extent)}): scale the model up or make the wall thinner")
