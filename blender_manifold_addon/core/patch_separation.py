"""Which pairs of patches a plane separates, so that none of their triangle pairs need a test.

The planes are across either patch's mean normal, across the first one's frame, or across the
line between their centres, and the patches' extents are boxes in each one's own frame.

Apart from the certificate of whole regions (``patch_certificate``), which clears pairs
within a region: this clears pairs of patches anywhere, by their extents alone.
"""

from collections.abc import Sequence

import numpy as np

from .chunks import run_batches
from .vectors import Corners, Vectors, cross, dot


def frames(normal: np.ndarray, along: Vectors) -> np.ndarray:
    """Orthonormal frames (3 axes, 3 components, M): the first axis is
    ``normal`` (3, M; unit, or zero for a patch of no area), the second
    ``along`` (3, M) made perpendicular to it, or where ``along`` has no part
    across the normal (an edge along it, or of no length), the coordinate
    axis farthest from the normal, made so."""
    along = np.array(along, dtype=np.float64)
    # in units of its largest component: a tiny edge's squares would underflow into
    # subnormals and its direction come out askew (the frame is normalised anyway)
    scale = np.abs(along).max(axis=0)
    along /= np.where(scale > 0, scale, 1.0)
    edge = np.sqrt(dot(along, along))
    along -= dot(along, normal) * normal
    length = np.sqrt(dot(along, along))
    parallel = np.flatnonzero(length <= 1e-9 * edge)
    if parallel.size:
        n = normal[:, parallel]
        axis = np.zeros_like(n)
        axis[np.argmin(np.abs(n), axis=0), np.arange(parallel.size)] = 1.0
        axis -= dot(axis, n) * n
        along[:, parallel] = axis
        length[parallel] = np.sqrt(dot(axis, axis))
    along /= length
    # once more: where the edge was nearly along the normal, the first pass left
    # it across only to a few digits (1e-9 askew, found by hypothesis on numpy 2)
    along -= dot(along, normal) * normal
    along /= np.sqrt(dot(along, along))
    return np.stack([normal, along, cross(normal, along)])


def separated(p: Corners, runs: tuple[np.ndarray, np.ndarray], normal: np.ndarray,
              extent: np.ndarray, box: tuple[np.ndarray, np.ndarray], i: np.ndarray,
              j: np.ndarray, eps: float) -> np.ndarray:
    """Which patch pairs (i, j) a plane separates by more than ``eps``, from
    boxes in each patch's own frame (its mean normal, then its first edge):
    planes across either's mean normal, across the first one's frame or
    across the line between their centres. ``p[corner][axis]`` are the
    triangles' corners, ``runs`` (start, count) each patch's triangles among
    them, ``extent`` (lo, hi) each patch's corners' projections onto its
    normal.

    A first pass bounds each box across the normal by the patch's ordinary
    bounding box ``box`` (lo, hi); only the pairs it leaves get the exact
    extents from the corners (the normal's is exact from the start)."""
    start, count = runs
    frame = frames(normal, [p[1][k][start] - p[0][k][start] for k in range(3)])
    # the box across the normal contains the bounding box's projection
    centre, half = (box[0] + box[1]) / 2, (box[1] - box[0]) / 2
    mid = np.einsum("akp,kp->ap", frame, centre)
    reach = np.einsum("akp,kp->ap", np.abs(frame), half)
    lo, hi = mid - reach, mid + reach
    lo[0], hi[0] = extent
    apart = _apart(frame, lo, hi, i, j, eps)
    rest = np.flatnonzero(~apart)
    if rest.size:
        used = np.unique(np.concatenate([i[rest], j[rest]]))
        for r0, r1, _, q, offsets in run_batches(p, start[used], count[used]):
            u = used[r0:r1]
            axes = [[np.repeat(frame[a, k, u], count[u]) for k in range(3)] for a in (1, 2)]
            lo[1:, u], hi[1:, u] = run_extents(q, axes, offsets)
        apart[rest] = _apart(frame, lo, hi, i[rest], j[rest], eps)
    return apart


def run_extents(p: Corners, axes: Sequence[Vectors], starts: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
    """Least and greatest projections (len(axes), runs) of the triangles'
    corners ``p[corner][axis]`` onto each of ``axes`` (per-triangle
    directions, (3, T) each), over the runs of triangles from ``starts``."""
    lo, hi = np.empty((2, len(axes), len(starts)))
    for a, u in enumerate(axes):
        proj = [dot(p[c], u) for c in range(3)]
        lo[a] = np.minimum.reduceat(np.minimum(np.minimum(proj[0], proj[1]), proj[2]), starts)
        hi[a] = np.maximum.reduceat(np.maximum(np.maximum(proj[0], proj[1]), proj[2]), starts)
    return lo, hi


def _apart(frame, lo, hi, i, j, eps):
    """The test of ``separated`` on boxes ``lo`` to ``hi`` (3, patches) in
    the patches' ``frame``s."""
    centre = np.einsum("ap,akp->kp", (lo + hi) / 2, frame)
    half = (hi - lo) / 2
    # each side's frame and half box gathered once, for all five planes
    sides = [(frame[:, :, x], half[:, x]) for x in (i, j)]
    fi = sides[0][0]
    # the two mean normals, and the line between the centres as seen along
    # the first (it parts neighbours on one sheet)
    gap_vector = centre[:, j] - centre[:, i]
    n0 = fi[0]
    line = gap_vector - dot(gap_vector, n0) * n0
    with np.errstate(invalid="ignore", divide="ignore"):
        line /= np.sqrt(dot(line, line))
    apart = np.zeros(len(i), dtype=bool)
    for u in (n0, sides[1][0][0], line, fi[1], fi[2]):
        reach = [dot(np.abs(np.einsum("kp,akp->ap", u, f)), h) for f, h in sides]
        # the sign of the centres' difference does not matter here
        gap = np.abs(dot(u, gap_vector))
        apart |= gap - reach[0] - reach[1] > eps
    return apart
