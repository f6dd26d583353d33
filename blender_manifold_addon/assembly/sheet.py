"""The connecting mesh as a rubber sheet (no bpy).

When a feature moves or changes shape, its anchored connector vertices go
with it. The free vertices inside the sheet follow too: their displacement
is the harmonic blend of the displacements around them (each free vertex
moves by the mean of its neighbours' moves), so a band between two stubs
stretches along when a stub grows, instead of being run through by it.
Free vertices on the sheet's own border stay where they are: they are the
sculpture's free rims or the seams where symmetry copies weld, which must
not drift.
"""

import numpy as np


def edges(mesh):
    """Each edge of a PolyMesh once, as vertex pairs (k, 2)."""
    a, b = mesh.corner_verts, mesh.corner_verts[mesh.next_corner()]
    pairs = np.unique(np.sort(np.stack([a, b], axis=1), axis=1), axis=0)
    return pairs[pairs[:, 0] != pairs[:, 1]]


def follow(mesh, moved, displacement, border):
    """Displacements for every vertex of ``mesh``: ``displacement`` on the
    ``moved`` (anchored) vertices, zero on free ``border`` vertices, and the
    harmonic interpolation of those on the other free vertices."""
    n = mesh.n_vertices
    out = np.zeros((n, 3))
    out[moved] = displacement
    unknown = ~moved & ~border
    if not unknown.any() or not np.any(displacement):
        return out
    e = edges(mesh)
    # Laplace equation on the unknowns: deg_i x_i - Σ_{j unknown} x_j = Σ_{j known} x_j
    both = np.concatenate([e, e[:, ::-1]])
    inner = both[unknown[both[:, 0]] & unknown[both[:, 1]]]
    rim = both[unknown[both[:, 0]] & ~unknown[both[:, 1]]]
    index = np.full(n, -1)
    index[unknown] = np.arange(unknown.sum())
    m = int(unknown.sum())
    degree = np.bincount(index[both[unknown[both[:, 0]], 0]], minlength=m).astype(np.float64)
    rhs = np.stack([np.bincount(index[rim[:, 0]], weights=out[rim[:, 1], k], minlength=m)
                    for k in range(3)], axis=1)
    i, j = index[inner[:, 0]], index[inner[:, 1]]

    def apply(x):
        return degree[:, None] * x - np.stack(
            [np.bincount(i, weights=x[j, k], minlength=m) for k in range(3)], axis=1)

    out[unknown] = conjugate_gradient(apply, rhs)
    return out


def conjugate_gradient(apply, rhs, tolerance=1e-10):
    """Solve ``apply(x) = rhs`` (symmetric positive semi-definite, consistent)
    for each column at once, starting from zero: on a part of the sheet that
    touches no known vertex the right side is zero, and so stays its answer."""
    x = np.zeros_like(rhs)
    r = rhs.copy()
    p = r.copy()
    rr = (r * r).sum(axis=0)
    limit = tolerance ** 2 * np.maximum(rr, 1e-300)
    for _ in range(4 * len(rhs) + 10):
        if (rr <= limit).all():
            break
        q = apply(p)
        pq = (p * q).sum(axis=0)
        alpha = np.divide(rr, pq, out=np.zeros_like(rr), where=pq > 0)
        x += alpha * p
        r -= alpha * q
        new = (r * r).sum(axis=0)
        p = r + np.divide(new, rr, out=np.zeros_like(rr), where=rr > 0) * p
        rr = new
    return x
