"""Arithmetic on arrays held component by component: dot and cross products, gathers,
triangles' corners and normals.

The arrays are (3, M), or lists of three (M,) arrays.

The self-intersection test (``narrow_phase``, the patch modules) and the
print checks work on such arrays because per-coordinate work on contiguous rows is several
times faster than on the strided columns of (M, 3) arrays; the few helpers they all share
live here, importing none of them.
"""

from collections.abc import Sequence

import numpy as np
from numpy.typing import DTypeLike

#: (3, M) array, or a list of three (M,) arrays
Vectors = np.ndarray | Sequence[np.ndarray]
#: the corners of T triangles as ``p[corner][axis]``, each (T,)
Corners = list[list[np.ndarray]]

#: relative size of rounding noise in the self-intersection test's distances: no tolerance
#: goes below it
NOISE = 64 * np.finfo(float).eps


def dot(a: Vectors, b: Vectors) -> np.ndarray:
    """Dot products of (3, ...) arrays (or lists of three)."""
    # in place: two temporaries fewer, the same sums
    out = a[0] * b[0]
    out += a[1] * b[1]
    out += a[2] * b[2]
    return out


def cross(a: Vectors, b: Vectors) -> np.ndarray:
    """Cross product of (3, ...) arrays (or lists of three)."""
    out = np.empty((3,) + np.broadcast(a[0], b[0]).shape)
    for k in range(3):
        i, j = (k + 1) % 3, (k + 2) % 3
        np.multiply(a[i], b[j], out=out[k])
        out[k] -= a[j] * b[i]
    return out


def row_norms(x: np.ndarray) -> np.ndarray:
    """The lengths of the rows of an (m, 3) array: ``np.linalg.norm(x, axis=1)``
    to the last bit (the same squares summed in the same order), several times
    faster (no reduction along the short axis)."""
    out = x[:, 0] * x[:, 0]
    out += x[:, 1] * x[:, 1]
    out += x[:, 2] * x[:, 2]
    return np.sqrt(out, out=out)


def column_bounds(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``x.min(axis=0)`` and ``x.max(axis=0)`` of an (m, k) array (m > 0), a
    column at a time: the same values, several times faster for few columns
    (numpy reduces the rows k elements at a time)."""
    return (np.array([x[:, k].min() for k in range(x.shape[1])]),
            np.array([x[:, k].max() for k in range(x.shape[1])]))


def gather(arrays: Sequence[np.ndarray], index: np.ndarray,
           dtype: DTypeLike = np.float64) -> np.ndarray:
    """(len(arrays), len(index)) array of ``arrays[k][index]``."""
    out = np.empty((len(arrays), len(index)), dtype=dtype)
    for k, a in enumerate(arrays):
        np.take(a, index, out=out[k])
    return out


def corner_coordinates(vertices: np.ndarray, triangles: np.ndarray,
                       columns: list[np.ndarray] | None = None) -> Corners:
    """The triangles' corners as contiguous arrays ``p[corner][axis]`` (T,):
    per-coordinate work on them is several times faster than on (T, 3, 3).
    ``columns``: the vertices' coordinates as three arrays, where the caller
    has them."""
    xyz = columns or [np.ascontiguousarray(vertices[:, k]) for k in range(3)]
    return [[np.take(xyz[k], triangles[:, c]) for k in range(3)] for c in range(3)]


def triangle_normals(p: Corners) -> tuple[np.ndarray, np.ndarray]:
    """Normals (3, T), twice the area long, and twice the areas (T,) of
    triangles with corners ``p[corner][axis]``."""
    n = cross([p[1][k] - p[0][k] for k in range(3)], [p[2][k] - p[0][k] for k in range(3)])
    return n, np.sqrt(dot(n, n))
