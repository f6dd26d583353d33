"""How big a build gets, known before it starts: each level of Catmull-Clark
makes one quad per corner of the last, so the faces grow fourfold, and a
build that cannot fit in memory is refused with the numbers instead of
growing until the machine gives up.

Two things do not grow with the faces alone, and are counted apart: at level
0 an n-gon goes into the solid as its n - 2 triangles; and the
self-intersection test pays for the pairs of triangles around each vertex
(a vertex of a thousand triangles makes a million pairs, whatever the face
count), counted on the solid before the test runs (``check_pairs``)."""

import os

import numpy as np

from .errors import MeshError
from .mesh import PolyMesh

#: peak bytes per face of the last level, measured on a torus at 3 and 4
#: levels and on triangle meshes of long thin faces (up to 2,400 a face);
#: ``tests/core/test_budget.py`` holds builds to them
BYTES_PER_FACE = {"surface": 500, "solid": 3000}
#: what any build needs, whatever its size: the libraries the checks load on
#: first use (manifold3d, scipy: about 22 MB) and small arrays
BASE_BYTES = 32e6


class BudgetError(MeshError):
    element = "face"


#: bytes per pair of triangles around one vertex beyond ``REGULAR`` (the
#: self-intersection test's peak on fans of 100 to 2,000 triangles, measured
#: at 300 to 1,100, doubled; ``tests/core/test_budget.py`` holds builds to it)
PAIR_BYTES = 2000
#: triangles around a vertex that the per-face figures already pay for
#: (those were measured on meshes of valence 4 to 8)
REGULAR = 16

#: more levels than this make more faces than any memory holds (4^40 > 10^24)
COUNTED_LEVELS = 40


def surface_faces(mesh: PolyMesh, levels: int) -> float:
    """Faces after ``levels`` steps: the corners, then four times as many a
    step (infinite past ``COUNTED_LEVELS``)."""
    if levels > COUNTED_LEVELS:
        return float("inf")
    return mesh.n_faces if levels == 0 else mesh.n_corners * 4 ** (levels - 1)


def counted_faces(mesh: PolyMesh, levels: int) -> float:
    """Faces the budget counts: as ``surface_faces``, but at level 0 each
    n-gon as its n - 2 triangles (what the solid and its checks hold)."""
    return mesh.n_corners - 2 * mesh.n_faces if levels == 0 else surface_faces(mesh, levels)


def needed(mesh: PolyMesh, levels: int, solid: bool) -> float:
    """Bytes a build of ``mesh`` at ``levels`` needs at its peak, about
    (without the pairs ``pair_bytes`` counts on the solid)."""
    per_face = BYTES_PER_FACE["solid" if solid else "surface"]
    return BASE_BYTES + counted_faces(mesh, levels) * per_face


def triangles_around(mesh: PolyMesh) -> np.ndarray:
    """Per vertex, the triangles of ``mesh.triangles()`` (a fan from each
    face's first corner) it is a corner of: the first corner is in n - 2,
    the second and last in one, the others in two."""
    sizes = mesh.face_sizes
    start = np.repeat(mesh.face_offsets[:-1], sizes)
    at = np.arange(mesh.n_corners) - start
    size = np.repeat(sizes, sizes)
    weight = np.where(at == 0, size - 2, np.where((at == 1) | (at == size - 1), 1, 2))
    return np.bincount(mesh.corner_verts, weights=weight, minlength=mesh.n_vertices)


def pair_bytes(solid: PolyMesh) -> float:
    """Bytes the self-intersection test of ``solid`` needs beyond the faces'
    share: ``PAIR_BYTES`` per pair of triangles around a vertex past ``REGULAR``."""
    extra = np.maximum(triangles_around(solid) - REGULAR, 0)
    return PAIR_BYTES * float(extra @ extra)


def available() -> int | None:
    """The memory the system has free for a new task, or None if unknown."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def _limit(limit):
    """(bytes, what they are) of the budget, or (None, …) where there is none."""
    return (available(), "the memory available") if limit is None else (limit, "the limit given")


def check(mesh: PolyMesh, levels: int, solid: bool, limit: float | None = None) -> None:
    """Raise ``BudgetError`` if the build needs more than ``limit`` bytes
    (default: the memory available; no bound where that is unknown)."""
    limit, where = _limit(limit)
    need = needed(mesh, levels, solid)
    if limit is not None and need > limit:
        raise BudgetError(f"{levels} levels on {mesh.n_faces} faces make "
                          f"{counted_faces(mesh, levels):,} faces and would need about "
                          f"{need / 1e9:.3g} GB, more than {where} ({limit / 1e9:.3g} GB): "
                          f"use fewer levels, or raise --max-memory")


def check_pairs(mesh: PolyMesh, levels: int, solid: PolyMesh,
                limit: float | None = None) -> None:
    """Raise ``BudgetError`` if the self-intersection test of ``solid`` (built
    from ``mesh`` at ``levels``) needs more than ``limit`` bytes, its pairs
    around vertices counted (``pair_bytes``) with the faces' share."""
    limit, where = _limit(limit)
    pairs = pair_bytes(solid)
    need = needed(mesh, levels, True) + pairs
    if limit is not None and pairs and need > limit:
        most = int(triangles_around(solid).max())
        raise BudgetError(f"the self-intersection test of {solid.n_faces:,} faces, with up to "
                          f"{most:,} triangles around one vertex, would need about "
                          f"{need / 1e9:.3g} GB, more than {where} ({limit / 1e9:.3g} GB): "
                          f"split the faces around that vertex, skip the test "
                          f"(--no-intersections), or raise --max-memory")
